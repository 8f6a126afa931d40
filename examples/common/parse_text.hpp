// SPDX-License-Identifier: MIT
#pragma once
// Strict numbers from text for the example programs' parsers (Ipopt settings, selection rules,
// CSV files): the whole text or nothing. std::strtod/std::stoi accept leading spaces, "0x1p3",
// "inf", a locale's decimal comma and trailing garbage ("3abc" as 3); these accept only what
// a user or a CSV writer means by a number, and say which text they refused.

#include <cctype>
#include <charconv>
#include <cmath>
#include <collo/error.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace examples {

/// The text for an error message: bytes outside printable ASCII as \xNN, so that a NUL does
/// not end the message early and a control character does not garble the terminal.
inline std::string printable(std::string_view text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c >= ' ' && c <= '~') {
      out += ch;
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

/// "12", "-3", "+7": an int without spaces, or nothing (also when out of int's range).
inline std::optional<int> parse_int(std::string_view text) {
  // from_chars takes a '-' itself but no '+'; after a '+', any second sign is garbage.
  const bool plus = !text.empty() && text.front() == '+';
  if (plus) text.remove_prefix(1);
  if (text.empty() || text.front() == '+' || (plus && text.front() == '-')) return std::nullopt;
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size()) return std::nullopt;
  return value;
}

/// A finite decimal number ("1", "-0.5", "2.5e-3", ".5", "+1"), or nothing: no spaces, no hex,
/// no "inf"/"nan", no overflow to infinity.
inline std::optional<double> parse_double(std::string_view text) {
  const bool plus = !text.empty() && text.front() == '+';
  if (plus) text.remove_prefix(1);
  if (text.empty() || text.front() == '+' || (plus && text.front() == '-')) return std::nullopt;
  // from_chars(general) refuses hex without "0x" but takes "inf"/"nan": only digits may start
  // the mantissa (after a '-').
  const std::string_view mantissa = text.front() == '-' ? text.substr(1) : text;
  if (mantissa.empty() ||
      !(std::isdigit(static_cast<unsigned char>(mantissa.front())) || mantissa.front() == '.'))
    return std::nullopt;
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

/// A list option's items, each once: "--setups has 1 twice (expected each setup once: a
/// repeated item would run the same work again)". Items compare by value (1.5 and 1.50 are
/// one speed).
template <class T>
void check_no_repeats(const std::vector<T>& items, const std::string& option,
                      const std::string& item) {
  for (std::size_t i = 0; i < items.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (items[k] == items[i]) {
        std::ostringstream s;
        s << option << " has " << items[i] << " twice (expected each " << item
          << " once: a repeated one would only run the same work again)";
        throw collo::Error(s.str());
      }
}

}  // namespace examples
