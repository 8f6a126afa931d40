// SPDX-License-Identifier: MIT
#pragma once
// Defaults that follow the speed class, as the subcommands' help prints them.

#include <iomanip>
#include <sstream>
#include <string>

#include "baleka_speed_class.hpp"

namespace baleka::cli {

/// "<run's> below 2.75 m/s, else <fast run's>": a default that follows the speed class
/// (baleka_speed_class.hpp).
template <class Rule>
std::string by_class(Rule rule) {
  std::ostringstream s;
  s << rule(rules_of(SpeedClass::run)) << " below " << kFastRunSpeed << " m/s, else "
    << rule(rules_of(SpeedClass::fast_run));
  return s.str();
}

/// A duration as the help prints it: one decimal.
inline std::string seconds(double t) {
  return (std::ostringstream() << std::fixed << std::setprecision(1) << t).str();
}

}  // namespace baleka::cli
