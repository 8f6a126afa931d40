// SPDX-License-Identifier: MIT
#pragma once
// A journal of a long job's results, one line per finished piece of work, that a killed job
// resumes from (baleka sweep's results.jsonl, docs/sweep.md): its first line says what job it
// belongs to, each later line is appended whole, written and fsynced before the next, and a
// last line without its newline (a kill during a write) is torn and left out. The file lives in
// a directory locked for the journal's lifetime, so two jobs never write one journal.
//
//   examples::JournalFile file(dir, "results.jsonl", "--out");   // takes dir.lock
//   examples::JournalLines lines = examples::read_journal_lines(in);
//   file.rewrite(header, kept);  // whole, atomically: drops a torn tail before any append
//   file.open();
//   file.append(row_text);

#include <cerrno>
#include <cstring>
#include <fstream>
#include <istream>
#include <string>
#include <utility>
#include <vector>

#include <collo/atomic_file.hpp>
#include <collo/directory_lock.hpp>
#include <collo/error.hpp>

#if defined(__unix__)
#include <fcntl.h>
#include <unistd.h>
#endif

namespace examples {

/// A journal's text as lines: the first, the whole lines after it with their line numbers, and
/// whether the last line was torn (no newline after it; left out of `lines`). A header without
/// its newline is torn too: nothing may be appended after it.
struct JournalLines {
  std::string header;
  std::vector<std::pair<int, std::string>> lines;  ///< (line number, text)
  bool torn = false;
};

inline JournalLines read_journal_lines(std::istream& in) {
  JournalLines out;
  std::getline(in, out.header);
  out.torn = in.eof();
  std::string line;
  int number = 1;
  while (!out.torn && std::getline(in, line)) {
    ++number;
    if (in.eof()) {  // no newline after it: torn by a kill
      out.torn = true;
      break;
    }
    out.lines.emplace_back(number, std::move(line));
  }
  return out;
}

/// The journal file `name` in `dir`, with `dir` locked (collo::PathLock, `dir.lock`; `option`
/// names the directory in messages) from construction to destruction.
class JournalFile {
 public:
  JournalFile(const std::string& dir, const std::string& name, const std::string& option)
      : lock_(dir, option), path_(dir + "/" + name) {}
  ~JournalFile() {
#if defined(__unix__)
    if (fd_ >= 0) ::close(fd_);
#endif
  }
  JournalFile(const JournalFile&) = delete;
  JournalFile& operator=(const JournalFile&) = delete;

  const std::string& path() const { return path_; }

  /// The file written whole and atomically: `header`, then `lines`, each with its newline.
  void rewrite(const std::string& header, const std::vector<std::string>& lines) {
    collo::write_atomically(path_, [&](std::ostream& out) {
      out << header << '\n';
      for (const std::string& l : lines) out << l << '\n';
    });
  }

  /// Opens the file to append (after any rewrite).
  void open() {
#if defined(__unix__)
    fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    COLLO_CHECK(fd_ >= 0,
                "cannot open '" << path_ << "' to append (" << std::strerror(errno) << ")");
#endif
  }

  /// Appends `line` and its newline, durably (write, fsync) before returning.
  void append(const std::string& line) {
    const std::string text = line + "\n";
#if defined(__unix__)
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      COLLO_CHECK(n > 0, "cannot append to '" << path_ << "' (" << std::strerror(errno) << ")");
      done += static_cast<std::size_t>(n);
    }
    ::fsync(fd_);
#else
    std::ofstream(path_, std::ios::app) << text << std::flush;
#endif
  }

 private:
  collo::PathLock lock_;  ///< first: taken before the directory is read or changed
  std::string path_;
  int fd_ = -1;
};

}  // namespace examples
