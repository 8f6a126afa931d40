// SPDX-License-Identifier: MIT
#pragma once
// What every fuzz target shares: the input as a string, and the one exception a parser may
// throw. A collo::Error is the parser refusing bad text, as it should; any other exception
// escapes to libFuzzer (a finding), as do crashes and sanitizer reports.

#include <collo/error.hpp>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace collo_fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs parse(text); a collo::Error is an accepted outcome, and must say something.
template <class Parse>
void refuse_only_with_collo_error(const std::string& text, Parse&& parse) {
  try {
    parse(text);
  } catch (const collo::Error& e) {
    if (std::string(e.what()).empty()) std::abort();  // an error must name what was wrong
  }
}

/// A property of an accepted input that does not hold: a finding, like a crash.
inline void require(bool property) {
  if (!property) std::abort();
}

}  // namespace collo_fuzz
