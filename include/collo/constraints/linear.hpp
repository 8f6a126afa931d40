// SPDX-License-Identifier: MIT
#pragma once
// One linear row on NLP variables and, optionally, the horizon t_N:
//
//   lower <= sum_i c_i z[v_i] + c_T t_N <= upper
//
//   collo::add_linear_constraint(problem, {problem.variable(x(0), 0), problem.variable(x(0),
//   last)},
//                                {1.0, -1.0}, 0.0, 0.0);
//
// The variables are NLP indices from problem.variable(handle, point). The other couplings in
// this folder (periodicity, links, average rates, rate limits) are lists of these rows.

#include <cmath>
#include <memory>
#include <source_location>
#include <vector>

#include "collo/error.hpp"
#include "collo/nlp/linear.hpp"
#include "collo/transcription/grid.hpp"
#include "collo/transcription/variable_names.hpp"

namespace collo {

/// lower <= sum_i c_i z[v_i] + c_T t_N <= upper (see the file comment); t_N enters only if
/// final_time_coefficient != 0.
template <class Problem>
void add_linear_constraint(Problem& problem, std::vector<int> variables,
                           std::vector<double> coefficients, double lower, double upper,
                           double final_time_coefficient = 0.0,
                           std::source_location where = std::source_location::current()) {
  COLLO_CHECK_AT(where, variables.size() == coefficients.size(),
                 "linear constraint has " << variables.size() << " variables and "
                                          << coefficients.size()
                                          << " coefficients (expected equal)");
  COLLO_CHECK_AT(
      where, !std::isnan(lower) && !std::isnan(upper) && lower <= upper,
      "linear constraint bounds are [" << lower << ", " << upper << "] (expected lower <= upper)");
  const int size = problem.grid().nlp_variables();
  for (int v : variables)
    COLLO_CHECK_AT(
        where, v >= 0 && v < size,
        "linear constraint names NLP variable " << v << " (expected 0.." << size - 1 << ")");
  for (double c : coefficients)
    COLLO_CHECK_AT(where, std::isfinite(c),
                   "linear constraint coefficient " << c << " is not finite");
  for (std::size_t i = 0; i < variables.size(); ++i)
    for (std::size_t j = i + 1; j < variables.size(); ++j)
      COLLO_CHECK_AT(where, variables[i] != variables[j],
                     "linear constraint names " << describe_variable(problem, variables[i])
                                                << " twice (NLP variable " << variables[i] << ")");
  if (final_time_coefficient != 0.0) {
    LinearForm row;
    row.variables = std::move(variables);
    row.coefficients = std::move(coefficients);
    const LinearForm T = problem.grid().final_time();
    for (std::size_t i = 0; i < T.variables.size(); ++i)
      row.add(T.variables[i], final_time_coefficient * T.coefficients[i]);
    lower -= final_time_coefficient * T.constant;
    upper -= final_time_coefficient * T.constant;
    variables = std::move(row.variables);
    coefficients = std::move(row.coefficients);
  }
  problem.add_component(std::make_shared<nlp::LinearConstraint>(
                            std::move(variables), std::move(coefficients), lower, upper),
                        "linear constraint", where);
}

}  // namespace collo
