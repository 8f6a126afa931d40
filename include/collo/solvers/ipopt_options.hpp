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
  std::map<std::string, std::string> string_options;
  std::map<std::string, int> integer_options;
  std::map<std::string, double> numeric_options;
};

}  // namespace collo
