// SPDX-License-Identifier: MIT
#pragma once
// collo::Error and the run-time checks every public entry point uses.
//
// Every error collo throws is a collo::Error. A failed check's message names what is wrong and
// what was expected; a check in a public function also names the caller's line, the file's base
// name only (never a directory of the machine that built it):
//
//   collo::Mesh::fixed(0, 2.0);  // in cartpole.cpp, line 17
//   // -> "mesh has 0 intervals (expected N >= 1) [cartpole.cpp:17]"
//
// How a public function reports its caller's location (apply this to a new entry point):
//
//   1. Take `std::source_location where = std::source_location::current()` as the last
//      parameter. The default argument is evaluated at the call site, so `where` is the caller's
//      file and line.
//   2. Check with COLLO_CHECK_AT(where, condition, message) / COLLO_CHECK_SIZE_AT(where, ...).
//   3. Pass `where` on to every collo function it calls that takes one (and to helpers that check
//      on its behalf), so that the error names the user's line, not collo's.
//   4. A check made later on the user's behalf (a cost's size check at attach()) stores the
//      `where` of the call that supplied the data and reports that.
//
// Checks with no caller to blame (internal invariants, examples' own input checks) use
// COLLO_CHECK / COLLO_CHECK_SIZE, whose message carries no location at all.

#include <cstdint>
#include <source_location>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace collo {

namespace detail {
/// The file's base name: whatever follows the last '/' or '\'.
inline std::string base_name(std::string_view path) {
  const auto slash = path.find_last_of("/\\");
  return std::string(slash == std::string_view::npos ? path : path.substr(slash + 1));
}
}  // namespace detail

/// Every error collo reports about its input or state. The message (what()) is complete on its
/// own; with a location it ends in " [file.cpp:42]", the caller's file (base name) and line.
class Error : public std::runtime_error {
 public:
  /// A message with no location.
  explicit Error(const std::string& message) : std::runtime_error(message), reason_(message) {}
  /// The message followed by " [<base name of where's file>:<line>]".
  Error(const std::string& message, const std::source_location& where)
      : std::runtime_error(message + " [" + detail::base_name(where.file_name()) + ':' +
                           std::to_string(where.line()) + ']'),
        reason_(message),
        file_(detail::base_name(where.file_name())),
        line_(where.line()) {}

  /// The message without the location.
  const std::string& reason() const noexcept { return reason_; }
  /// The base name of the file the error was raised from (the caller's), empty if none.
  const std::string& file() const noexcept { return file_; }
  /// Its line, 0 if none.
  std::uint_least32_t line() const noexcept { return line_; }

 private:
  std::string reason_, file_;
  std::uint_least32_t line_ = 0;
};

namespace detail {

/// Throws collo::Error(message, where): the message ends in the caller's file and line.
[[noreturn]] inline void throw_error(const std::string& message,
                                     const std::source_location& where) {
  throw Error(message, where);
}

/// Throws collo::Error(message), with no location (internal checks).
[[noreturn]] inline void throw_error(const std::string& message) { throw Error(message); }

}  // namespace detail
}  // namespace collo

/// Throws collo::Error with the streamed message and the location `where` (a
/// std::source_location, normally a public function's defaulted last parameter) when `condition`
/// is false.
#define COLLO_CHECK_AT(where, condition, message)                     \
  do {                                                                \
    if (!(condition)) {                                               \
      std::ostringstream collo_check_stream_;                         \
      collo_check_stream_ << message;                                 \
      ::collo::detail::throw_error(collo_check_stream_.str(), where); \
    }                                                                 \
  } while (false)

/// Throws collo::Error with the streamed message, and no location, when `condition` is false.
#define COLLO_CHECK(condition, message)                        \
  do {                                                         \
    if (!(condition)) {                                        \
      std::ostringstream collo_check_stream_;                  \
      collo_check_stream_ << message;                          \
      ::collo::detail::throw_error(collo_check_stream_.str()); \
    }                                                          \
  } while (false)

/// Throws "<what> has size A (expected E) [file:line]" when the sizes differ.
#define COLLO_CHECK_SIZE_AT(where, actual, expected, what)                          \
  COLLO_CHECK_AT(where, static_cast<long>(actual) == static_cast<long>(expected),   \
                 what << " has size " << static_cast<long>(actual) << " (expected " \
                      << static_cast<long>(expected) << ")")

/// Throws "<what> has size A (expected E)" when the sizes differ.
#define COLLO_CHECK_SIZE(actual, expected, what)                                 \
  COLLO_CHECK(static_cast<long>(actual) == static_cast<long>(expected),          \
              what << " has size " << static_cast<long>(actual) << " (expected " \
                   << static_cast<long>(expected) << ")")
