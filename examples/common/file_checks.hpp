// SPDX-License-Identifier: MIT
#pragma once
// Checks of the files a program is given, before any work: an output file (or directory) that
// can be written, an input file that can be read. Each throws collo::Error naming the option
// as the user typed it, the path and what is expected (docs/input-checks.md).

#include <unistd.h>
#include <collo/error.hpp>
#include <filesystem>
#include <string>
#include <system_error>

namespace examples {

/// The nearest existing directory at or above `path`'s parent (where a new path would be made).
inline std::filesystem::path nearest_existing_parent(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path at = fs::absolute(path, ec).parent_path();
  while (!at.empty() && !fs::exists(at, ec) && at != at.root_path()) at = at.parent_path();
  return at;
}

/// An output file `path` given as `option`: checked before any work, so that a solve is never
/// lost to a path it cannot write. It must not be a directory, and its directory must exist and
/// be writable (as must the file, if it exists).
inline void check_output_file(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  COLLO_CHECK(!path.empty(), option << " is empty (expected a file path)");
  std::error_code ec;
  COLLO_CHECK(!fs::is_directory(path, ec),
              option << " '" << path << "' is a directory (expected a file path)");
  const fs::path parent = fs::absolute(path, ec).parent_path();
  COLLO_CHECK(fs::is_directory(parent, ec), option << " '" << path << "': cannot open, directory '"
                                                   << parent.string()
                                                   << "' does not exist (expected an existing "
                                                      "directory)");
  COLLO_CHECK(::access(parent.c_str(), W_OK) == 0,
              option << " '" << path << "': cannot open, directory '" << parent.string()
                     << "' is not writable");
  COLLO_CHECK(!fs::exists(path, ec) || ::access(path.c_str(), W_OK) == 0,
              option << " '" << path << "': cannot open, the file is not writable");
}

/// An input file `path` given as `option`: an existing, readable regular file.
inline void check_input_file(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  COLLO_CHECK(!path.empty(), option << " is empty (expected a file path)");
  std::error_code ec;
  COLLO_CHECK(fs::exists(path, ec), option
                                        << " '" << path
                                        << "' cannot be opened: no such file (expected a readable "
                                           "file)");
  COLLO_CHECK(fs::is_regular_file(path, ec),
              option << " '" << path << "' is not a regular file (expected a readable file)");
  COLLO_CHECK(::access(path.c_str(), R_OK) == 0,
              option << " '" << path << "' cannot be opened: not readable");
}

/// An output directory `path` given as `option`: an existing directory, or a new path whose
/// nearest existing parent is a writable directory (it is created when the outputs are written).
inline void check_output_directory(const std::string& option, const std::string& path) {
  namespace fs = std::filesystem;
  COLLO_CHECK(!path.empty(), option << " is empty (expected a directory path)");
  std::error_code ec;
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
