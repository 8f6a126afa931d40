// SPDX-License-Identifier: MIT
#pragma once
// Checks of the files a program is given, before any work: an output file (or directory) that
// can be written, an input file that can be read. Each throws collo::Error naming the option
// as the user typed it, the path and what is expected (docs/input-checks.md).

#include <unistd.h>
#include <collo/error.hpp>
#include <cstddef>
#include <filesystem>
#include <string>
#include <system_error>

#include "parse_text.hpp"

namespace examples {

/// The nearest existing directory at or above `path`'s parent (where a new path would be made).
inline std::filesystem::path nearest_existing_parent(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path at = fs::absolute(path, ec).parent_path();
  while (!at.empty() && !fs::exists(at, ec) && at != at.root_path()) at = at.parent_path();
  return at;
}

/// What a node of the file system is, for the messages: "a FIFO", "a character device", ...
inline const char* file_kind(std::filesystem::file_type type) {
  using std::filesystem::file_type;
  switch (type) {
    case file_type::regular:
      return "a regular file";
    case file_type::directory:
      return "a directory";
    case file_type::symlink:
      return "a symbolic link";
    case file_type::block:
      return "a block device";
    case file_type::character:
      return "a character device";
    case file_type::fifo:
      return "a FIFO";
    case file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

/// `path` for a message: the first 80 characters of a longer one, and bytes outside printable
/// ASCII as \xNN (printable()).
inline std::string path_text(const std::string& path) {
  std::string out = printable(std::string_view(path).substr(0, 80));
  if (path.size() > 80) out += "... (" + std::to_string(path.size()) + " bytes)";
  return out;
}

/// The names of `path` given as `option`: each within NAME_MAX (255 bytes on Linux), the whole
/// within PATH_MAX (4096), and no loop of symbolic links. `what` is what is expected ("a file
/// path").
inline void check_path_names(const std::string& option, const std::string& path, const char* what) {
  namespace fs = std::filesystem;
  const std::size_t name_max = 255, path_max = 4095;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    COLLO_CHECK(end - start <= name_max, option << " '" << path_text(path) << "' has a name of "
                                                << end - start << " bytes (expected " << what
                                                << " whose names are at most " << name_max
                                                << " bytes)");
    start = end + 1;
  }
  COLLO_CHECK(path.size() <= path_max, option << " '" << path_text(path) << "' is " << path.size()
                                              << " bytes long (expected " << what << " of at most "
                                              << path_max << " bytes)");
  std::error_code ec;
  (void)fs::status(path, ec);
  COLLO_CHECK(ec != std::errc::too_many_symbolic_link_levels,
              option << " '" << path_text(path) << "' is a loop of symbolic links (expected "
                     << what << ")");
}

/// The checks every output path shares: not empty, check_path_names, and, if it exists
/// (through symbolic links), a node of the kind expected: never a device, a FIFO or a socket,
/// which a write would block on or replace with a regular file.
inline void check_output_path(const std::string& option, const std::string& path,
                              std::filesystem::file_type expected, const char* what) {
  namespace fs = std::filesystem;
  COLLO_CHECK(!path.empty(), option << " is empty (expected " << what << ")");
  check_path_names(option, path, what);
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && status.type() != expected) {
    const bool link = fs::is_symlink(fs::symlink_status(path, ec));
    COLLO_CHECK(false, option << " '" << path_text(path) << "' is "
                              << (link ? "a symbolic link to " : "") << file_kind(status.type())
                              << " (expected " << what << ")");
  }
}

/// An output file `path` given as `option`: checked before any work, so that a solve is never
/// lost to a path it cannot write. check_output_path's rules (a regular file if it exists: not
/// a directory, a device, a FIFO or a socket, nor a symbolic link to one), and its directory
/// must exist and be writable (as must the file, if it exists).
inline void check_output_file(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  COLLO_CHECK(!path.empty(), option << " is empty (expected a file path)");
  std::error_code ec;
  COLLO_CHECK(!fs::is_directory(path, ec),
              option << " '" << path_text(path) << "' is a directory (expected a file path)");
  check_output_path(option, path, fs::file_type::regular, "a file path");
  const fs::path parent = fs::absolute(path, ec).parent_path();
  COLLO_CHECK(fs::is_directory(parent, ec), option << " '" << path_text(path)
                                                   << "': cannot open, directory '"
                                                   << path_text(parent.string())
                                                   << "' does not exist (expected an existing "
                                                      "directory)");
  COLLO_CHECK(::access(parent.c_str(), W_OK) == 0,
              option << " '" << path_text(path) << "': cannot open, directory '"
                     << path_text(parent.string()) << "' is not writable");
  COLLO_CHECK(!fs::exists(path, ec) || ::access(path.c_str(), W_OK) == 0,
              option << " '" << path_text(path) << "': cannot open, the file is not writable");
}

/// An input file `path` given as `option`: an existing, readable regular file.
inline void check_input_file(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  COLLO_CHECK(!path.empty(), option << " is empty (expected a file path)");
  check_path_names(option, path, "a readable file");
  std::error_code ec;
  COLLO_CHECK(fs::exists(path, ec), option
                                        << " '" << path
                                        << "' cannot be opened: no such file (expected a readable "
                                           "file)");
  const fs::file_type type = fs::status(path, ec).type();
  COLLO_CHECK(type == fs::file_type::regular,
              option << " '" << path_text(path)
                     << "' is not a regular file (expected a readable file); it is "
                     << (fs::is_symlink(fs::symlink_status(path, ec)) ? "a symbolic link to " : "")
                     << file_kind(type));
  COLLO_CHECK(::access(path.c_str(), R_OK) == 0,
              option << " '" << path << "' cannot be opened: not readable");
}

/// An output directory `path` given as `option`: an existing directory, or a new path whose
/// nearest existing parent is a writable directory (it is created when the outputs are written).
inline void check_output_directory(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  COLLO_CHECK(!path.empty(), option << " is empty (expected a directory path)");
  std::error_code ec;
  // (a regular file is refused below, as "a file")
  if (!fs::is_regular_file(path, ec))
    check_output_path(option, path, fs::file_type::directory, "a directory path");
  if (fs::exists(path, ec)) {
    COLLO_CHECK(fs::is_directory(path, ec),
                option << " '" << path << "' is a file (expected a directory)");
    COLLO_CHECK(::access(path.c_str(), W_OK) == 0,
                option << " '" << path << "': cannot create output directory, it is not writable");
    return;
  }
  const fs::path parent = nearest_existing_parent(path);
  COLLO_CHECK(fs::is_directory(parent, ec) && ::access(parent.c_str(), W_OK) == 0,
              option << " '" << path << "': cannot create output directory under '"
                     << parent.string() << "' (expected a writable place)");
}

}  // namespace examples
