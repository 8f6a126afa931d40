// SPDX-License-Identifier: MIT
#pragma once
// FinalTime: weight * t_N, for minimum-time problems on a variable or free-final-time mesh.
//
//   problem.add_cost(collo::FinalTime(1.0));

#include <cmath>

#include "collo/error.hpp"

namespace collo {

class FinalTime {
 public:
  explicit FinalTime(double weight = 1.0) : weight_(weight) {}
  template <class Problem>
  void attach(Problem& problem) const {
    problem.add_final_time_cost(weight_);
  }

 private:
  double weight_;
};

}  // namespace collo
