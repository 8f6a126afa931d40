// SPDX-License-Identifier: MIT
#pragma once
// Extra Ipopt options from the command line (--ipopt name=value, baleka's --ipopt2): the value
// is an integer option ("300"), a numeric one ("1e-6", "0.5") or a string one ("yes",
// "limited-memory", "ipopt.out"); anything else is refused with a collo::Error.

#include <collo/error.hpp>
#include <collo/solvers/ipopt_options.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "parse_text.hpp"

namespace examples {

struct IpoptSetting {
  enum class Kind { integer, number, text };
  std::string name;
  Kind kind = Kind::text;
  int integer = 0;
  double number = 0;
  std::string text;
};

/// One "name=value". A name is Ipopt's: lowercase letters, digits and '_'. A value that starts
/// like a number (a digit, a sign or '.') must be one: an int without '.', 'e' or 'E' (and in
/// int's range), else a finite decimal number; so "3abc", "1e999" or "99999999999" are errors,
/// not a string option or an overflow. Any other value is a string of printable characters
/// without spaces. `option` names the command-line option in the message.
inline IpoptSetting parse_ipopt_setting(std::string_view setting,
                                        std::string_view option = "--ipopt") {
  const auto refuse = [&](std::string_view expected) {
    COLLO_CHECK(false, option << " '" << printable(setting) << "' (expected " << expected << ")");
  };
  const std::size_t eq = setting.find('=');
  if (eq == std::string_view::npos) refuse("name=value");
  IpoptSetting s;
  s.name = std::string(setting.substr(0, eq));
  const std::string_view value = setting.substr(eq + 1);
  if (s.name.empty()) refuse("a name before '='");
  for (char c : s.name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
      refuse("an Ipopt option name: lowercase letters, digits and '_'");
  if (value.empty()) refuse("a value after '='");
  const char first = value.front();
  if ((first >= '0' && first <= '9') || first == '-' || first == '+' || first == '.') {
    if (value.find_first_of(".eE") == std::string_view::npos) {
      const std::optional<int> i = parse_int(value);
      if (!i) refuse("an integer value in int's range, or a number with '.' or 'e'");
      s.kind = IpoptSetting::Kind::integer;
      s.integer = *i;
    } else {
      const std::optional<double> d = parse_double(value);
      if (!d) refuse("a finite number value");
      s.kind = IpoptSetting::Kind::number;
      s.number = *d;
    }
    return s;
  }
  for (char c : value)
    if (c <= ' ' || c > '~') refuse("a value of printable characters without spaces");
  s.kind = IpoptSetting::Kind::text;
  s.text = std::string(value);
  return s;
}

/// Applies each setting in order (a later one of the same name wins, whatever its kind).
inline void apply_ipopt_settings(collo::IpoptOptions& ipopt,
                                 const std::vector<std::string>& settings,
                                 std::string_view option = "--ipopt") {
  for (const std::string& text : settings) {
    const IpoptSetting s = parse_ipopt_setting(text, option);
    ipopt.integer_options.erase(s.name);
    ipopt.numeric_options.erase(s.name);
    ipopt.string_options.erase(s.name);
    switch (s.kind) {
      case IpoptSetting::Kind::integer:
        ipopt.integer_options[s.name] = s.integer;
        break;
      case IpoptSetting::Kind::number:
        ipopt.numeric_options[s.name] = s.number;
        break;
      case IpoptSetting::Kind::text:
        ipopt.string_options[s.name] = s.text;
        break;
    }
  }
}

}  // namespace examples
