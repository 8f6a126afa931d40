// SPDX-License-Identifier: MIT
#pragma once
// Writing a file so that it is complete or absent: the content goes to `path`.tmp, which is
// renamed to `path` only when every write succeeded; on any failure the temporary file is
// removed and collo::Error thrown.
//
//   collo::write_atomically("out/traj.csv", [&](std::ostream& out) { out << "t,x\n"; });

#include <filesystem>
#include <fstream>
#include <source_location>
#include <string>
#include <system_error>

#include "collo/error.hpp"

namespace collo {

template <class Write>
void write_atomically(const std::string& path, Write&& write,
                      std::source_location where = std::source_location::current()) {
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  bool written = false;
  try {
    std::ofstream out(tmp);
    COLLO_CHECK_AT(where, out.good(), "cannot open '" << tmp << "' for writing");
    write(static_cast<std::ostream&>(out));
    out.flush();
    written = out.good();
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
  if (!written) {
    std::filesystem::remove(tmp, ec);
    COLLO_CHECK_AT(where, false, "failed writing '" << tmp << "'");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string reason = ec.message();
    std::filesystem::remove(tmp, ec);
    COLLO_CHECK_AT(where, false, "cannot rename '" << tmp << "' to '" << path << "': " << reason);
  }
}

}  // namespace collo
