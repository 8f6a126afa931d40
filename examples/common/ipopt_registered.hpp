// SPDX-License-Identifier: MIT
#pragma once
// --ipopt / --ipopt2 name=value checked against the linked Ipopt before any work
// (collo/solvers/ipopt_registry.hpp): the name is one of Ipopt's options, the value has its type,
// lies in its range or is one of its strings, and Ipopt starts with the settings. Needs Ipopt
// (collo::ipopt); the text parser itself is ipopt_settings.hpp, which does not.

#include <collo/solvers/ipopt_registry.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "ipopt_settings.hpp"

namespace examples {

inline collo::IpoptValue ipopt_value_of(const IpoptSetting& s) {
  switch (s.kind) {
    case IpoptSetting::Kind::integer:
      return collo::IpoptValue::of(s.integer);
    case IpoptSetting::Kind::number:
      return collo::IpoptValue::of(s.number);
    default:
      return collo::IpoptValue::of(s.text);
  }
}

/// Parses and checks each setting (a message names `option`, the setting as typed and why), applies
/// them in order (a later one of the same name wins), then starts Ipopt with `ipopt` as it now
/// is: a setting Ipopt cannot start with (linear_solver=ma57 without HSL's library) is refused by
/// name with Ipopt's message.
inline void apply_checked_ipopt_settings(collo::IpoptOptions& ipopt,
                                         const std::vector<std::string>& settings,
                                         std::string_view option = "--ipopt") {
  const collo::IpoptOptions before = ipopt;
  for (const std::string& text : settings) {
    const IpoptSetting s = parse_ipopt_setting(text, option);
    const collo::IpoptValue v = collo::check_ipopt_setting(
        s.name, ipopt_value_of(s), std::string(option) + " '" + printable(text) + "'");
    ipopt.integer_options.erase(s.name);
    ipopt.numeric_options.erase(s.name);
    ipopt.string_options.erase(s.name);
    switch (v.kind) {
      case collo::IpoptValue::Kind::integer:
        ipopt.integer_options[s.name] = v.integer;
        break;
      case collo::IpoptValue::Kind::number:
        ipopt.numeric_options[s.name] = v.number;
        break;
      case collo::IpoptValue::Kind::text:
        ipopt.string_options[s.name] = v.text;
        break;
    }
  }
  if (settings.empty()) return;
  if (collo::check_ipopt_settings_start(collo::ipopt_settings_of(ipopt)).empty()) return;
  // Which one: the first setting with which, alone on top of the others' absence, Ipopt fails.
  for (const std::string& text : settings) {
    collo::IpoptOptions one = before;
    const IpoptSetting s = parse_ipopt_setting(text, option);
    apply_ipopt_settings(one, {text}, option);
    if (s.kind == IpoptSetting::Kind::integer && ipopt.numeric_options.count(s.name)) {
      one.integer_options.erase(s.name);
      one.numeric_options[s.name] = s.integer;
    }
    const std::string problem = collo::check_ipopt_settings_start(collo::ipopt_settings_of(one));
    COLLO_CHECK(problem.empty(), option << " '" << printable(text)
                                        << "': Ipopt does not start with it (" << problem << ")");
  }
  const std::string problem = collo::check_ipopt_settings_start(collo::ipopt_settings_of(ipopt));
  std::string all;
  for (const std::string& t : settings) all += (all.empty() ? "" : " ") + printable(t);
  COLLO_CHECK(false, option << " " << all << ": Ipopt does not start with these settings together ("
                            << problem << ")");
}

}  // namespace examples
