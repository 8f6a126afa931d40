// SPDX-License-Identifier: MIT
#pragma once
// Options for the Ipopt backend. Every default is written here, next to its reason; nothing is
// set behind the user's back. Anything else Ipopt accepts goes through the three maps.

#include <map>
#include <string>

namespace collo {

struct IpoptOptions {
  double tol = 1e-8;          ///< Ipopt's own default
  int max_iter = 3000;        ///< Ipopt's own default
  double max_cpu_time = 1e6;  ///< seconds; Ipopt's own default
  int print_level = 0;        ///< silent: a library returns results, it does not print (Ipopt: 5)
  bool exact_hessian = true;  ///< false: hessian_approximation = limited-memory (L-BFGS)
  std::string linear_solver = "mumps";  ///< the one Debian's Ipopt ships
  /// Ipopt's default ("yes") moves its final point back inside the variable bounds, which it
  /// relaxed by bound_relax_factor (1e-8) while solving. With a stiff equality on a variable at
  /// its bound that move alone breaks the equality: Baleka's foot spring (10^4 N/m) at its
  /// deflection bound left dynamics residuals of 1e-4 that Ipopt never saw. collo returns
  /// Ipopt's own last iterate instead, within 1e-8 of the bounds.
  bool honor_original_bounds = false;
  std::map<std::string, std::string> string_options;
  std::map<std::string, int> integer_options;
  std::map<std::string, double> numeric_options;
};

}  // namespace collo
