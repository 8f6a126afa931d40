// SPDX-License-Identifier: MIT
#pragma once
// collo::Error and the run-time checks every public entry point uses.
//
// A failed check throws collo::Error whose message names what is wrong, what was expected, and
// where the check sits:
//
//   COLLO_CHECK_SIZE(x0.size(), Policy::nx, "initial state");
//   // -> "initial state has size 3 (expected 4) [collo/transcription/problem.hpp:120]"

#include <source_location>
#include <sstream>
#include <stdexcept>
#include <string>

namespace collo {

/// Every error collo reports about its input or state. The message is complete on its own.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

[[noreturn]] inline void throw_error(const std::string& message,
                                     std::source_location where = std::source_location::current()) {
  std::string file = where.file_name();
  if (auto pos = file.rfind("collo/"); pos != std::string::npos) file = file.substr(pos);
  std::ostringstream out;
  out << message << " [" << file << ':' << where.line() << ']';
  throw Error(out.str());
}

}  // namespace detail
}  // namespace collo

/// Throws collo::Error with the streamed message when `condition` is false.
#define COLLO_CHECK(condition, message)                        \
  do {                                                         \
    if (!(condition)) {                                        \
      std::ostringstream collo_check_stream_;                  \
      collo_check_stream_ << message;                          \
      ::collo::detail::throw_error(collo_check_stream_.str()); \
    }                                                          \
  } while (false)

/// Throws "<what> has size A (expected E)" when the sizes differ.
#define COLLO_CHECK_SIZE(actual, expected, what)                                 \
  COLLO_CHECK(static_cast<long>(actual) == static_cast<long>(expected),          \
              what << " has size " << static_cast<long>(actual) << " (expected " \
                   << static_cast<long>(expected) << ")")
