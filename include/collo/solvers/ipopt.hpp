// SPDX-License-Identifier: MIT
#pragma once
// The Ipopt backend: an Ipopt::TNLP that only delegates to collo's SparseNlp.
//
//   #include <collo/solvers/ipopt.hpp>     // link collo::ipopt
//   collo::IpoptOptions options;
//   options.exact_hessian = false;         // L-BFGS instead of the AD Hessian
//   collo::Solution s = collo::solve(problem, options);
//
// The Solution carries Ipopt's own status name (Solve_Succeeded, Infeasible_Problem_Detected,
// ...) and collo's SolveStatus for it; only Solve_Succeeded maps to SolveStatus::success.
//
// WARNINGS
// 1. This header needs Ipopt: it is not included by collo/collo.hpp.
// Tutorial: docs/tutorial.md, steps 1 and 8.

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <chrono>
#include <cstring>
#include <exception>

#include "collo/nlp/sparse_nlp.hpp"
#include "collo/solution.hpp"
#include "collo/solvers/ipopt_options.hpp"
#include "collo/solvers/ipopt_registry.hpp"
#include "collo/solvers/solve.hpp"

namespace collo {
namespace detail {

inline const char* ipopt_status_name(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded:
      return "Solve_Succeeded";
    case Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Diverging_Iterates:
      return "Diverging_Iterates";
    case User_Requested_Stop:
      return "User_Requested_Stop";
    case Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Restoration_Failed:
      return "Restoration_Failed";
    case Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Invalid_Option:
      return "Invalid_Option";
    case Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Insufficient_Memory:
      return "Insufficient_Memory";
    case Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

inline SolveStatus ipopt_status(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded:
      return SolveStatus::success;
    case Solved_To_Acceptable_Level:
      return SolveStatus::acceptable;
    case Infeasible_Problem_Detected:
      return SolveStatus::infeasible;
    case Maximum_Iterations_Exceeded:
      return SolveStatus::iteration_limit;
    case Maximum_CpuTime_Exceeded:
      return SolveStatus::time_limit;
    case Search_Direction_Becomes_Too_Small:
    case Diverging_Iterates:
    case Restoration_Failed:
    case Error_In_Step_Computation:
    case Invalid_Number_Detected:
      return SolveStatus::numerical_error;
    case Not_Enough_Degrees_Of_Freedom:
    case Invalid_Problem_Definition:
    case Invalid_Option:
      return SolveStatus::invalid_problem;
    default:
      return SolveStatus::error;
  }
}

class IpoptAdapter final : public Ipopt::TNLP {
 public:
  IpoptAdapter(nlp::SparseNlp& nlp, bool warm_duals) : nlp_(nlp), warm_duals_(warm_duals) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_hess,
                    IndexStyleEnum& style) override {
    n = nlp_.variables();
    m = nlp_.constraints();
    nnz_jac = nlp_.jacobian_pattern().size();
    nnz_hess = nlp_.hessian_pattern().size();
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    std::memcpy(xl, nlp_.variable_lower().data(), sizeof(double) * n);
    std::memcpy(xu, nlp_.variable_upper().data(), sizeof(double) * n);
    std::memcpy(gl, nlp_.constraint_lower().data(), sizeof(double) * m);
    std::memcpy(gu, nlp_.constraint_upper().data(), sizeof(double) * m);
    return true;
  }
  // Ipopt asks for multipliers only with warm_start_init_point = yes, which solve_nlp sets when
  // the NLP brings them (a warm start from an earlier solution of the same layout).
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override {
    const nlp::Duals& duals = nlp_.initial_duals();
    if ((init_z || init_lambda) && !(warm_duals_ && duals.fit(n, m))) return false;
    if (init_x) std::memcpy(x, nlp_.initial_guess().data(), sizeof(double) * n);
    if (init_z) {
      std::memcpy(z_L, duals.lower.data(), sizeof(double) * n);
      std::memcpy(z_U, duals.upper.data(), sizeof(double) * n);
    }
    if (init_lambda) std::memcpy(lambda, duals.constraints.data(), sizeof(double) * m);
    return true;
  }
  // Every evaluation is checked for NaN and Inf: one that has any returns false, which Ipopt
  // takes as an evaluation error (at a trial point it cuts the step back; elsewhere it stops),
  // and the first is recorded in words for the result's message.
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = nlp_.objective(x);
    if (std::isfinite(f)) return true;
    note_invalid([&] { return "the objective is " + number(f); });
    return false;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    nlp_.gradient(x, grad);
    const int i = first_not_finite(grad, n);
    if (i < 0) return true;
    note_invalid([&] {
      return "the objective's gradient is " + number(grad[i]) + " for variable " +
             std::to_string(i);
    });
    return false;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    nlp_.constraint_values(x, g);
    const int i = first_not_finite(g, m);
    if (i < 0) return true;
    note_invalid([&] { return nlp_.describe_row(i) + " is " + number(g[i]); });
    return false;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      const auto& p = nlp_.jacobian_pattern();
      std::copy(p.rows.begin(), p.rows.end(), rows);
      std::copy(p.cols.begin(), p.cols.end(), cols);
    } else {
      nlp_.jacobian_values(x, values);
      const auto& p = nlp_.jacobian_pattern();
      const int e = first_not_finite(values, static_cast<int>(p.size()));
      if (e >= 0) {
        note_invalid([&] {
          return "the Jacobian of " + nlp_.describe_row(p.rows[e]) + " is " + number(values[e]) +
                 " for variable " + std::to_string(p.cols[e]);
        });
        return false;
      }
    }
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      const auto& p = nlp_.hessian_pattern();
      std::copy(p.rows.begin(), p.rows.end(), rows);
      std::copy(p.cols.begin(), p.cols.end(), cols);
    } else {
      nlp_.hessian_values(x, sigma, lambda, values);
      const auto& p = nlp_.hessian_pattern();
      const int e = first_not_finite(values, static_cast<int>(p.size()));
      if (e >= 0) {
        note_invalid([&] {
          return "the Hessian of the Lagrangian is " + number(values[e]) + " for variables " +
                 std::to_string(p.rows[e]) + " and " + std::to_string(p.cols[e]);
        });
        return false;
      }
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    primal = Eigen::Map<const Eigen::VectorXd>(x, n);
    multipliers = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    lower_multipliers = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    upper_multipliers = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    objective = obj;
  }

  Eigen::VectorXd primal, multipliers, lower_multipliers, upper_multipliers;
  double objective = std::numeric_limits<double>::quiet_NaN();
  long invalid_evaluations = 0;  ///< evaluations that gave NaN or Inf
  std::string first_invalid;     ///< the first of them, in words

 private:
  static int first_not_finite(const double* v, int n) {
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(v[i])) return i;
    return -1;
  }
  static std::string number(double v) { return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf"; }
  template <class Describe>
  void note_invalid(Describe&& describe) {
    if (invalid_evaluations++ == 0) first_invalid = describe();
  }

  nlp::SparseNlp& nlp_;
  bool warm_duals_ = false;
};

/// The message of a failed solve: non-finite evaluations, infeasibility, and the largest
/// violation at the last iterate (empty for a success).
inline std::string failure_message(const nlp::SparseNlp& nlp, Ipopt::ApplicationReturnStatus status,
                                   const IpoptAdapter& adapter) {
  if (status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level) return "";
  std::string message;
  const auto add = [&](const std::string& part) {
    if (!message.empty()) message += "; ";
    message += part;
  };
  if (adapter.invalid_evaluations > 0)
    add("the model was not finite at " + std::to_string(adapter.invalid_evaluations) +
        " evaluation(s) (the first: " + adapter.first_invalid +
        "), each reported to Ipopt as an evaluation error");
  if (status == Ipopt::Infeasible_Problem_Detected)
    add("Ipopt converged to a point of local infeasibility: the dynamics, constraints and bounds "
        "(boundary conditions included) cannot all be met from here");
  if (adapter.primal.size() == nlp.variables()) {
    const std::string worst = describe_worst_violation(nlp, adapter.primal, 1e-6);
    if (!worst.empty()) add("largest violation at the last iterate: " + worst);
  }
  return message;
}

}  // namespace detail

/// Solves a finalised SparseNlp with Ipopt.
inline NlpResult solve_nlp(nlp::SparseNlp& nlp, const IpoptOptions& options) {
  COLLO_CHECK(nlp.finalized(), "internal: solve_nlp needs a finalised NLP");
  options.check();
  NlpResult result;
  result.solver = options.exact_hessian ? "ipopt" : "ipopt-lbfgs";
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->RethrowNonIpoptException(false);
  bool ok = true;
  auto set_option = [&](const std::string& name, auto value) {
    bool accepted;
    if constexpr (std::is_same_v<decltype(value), std::string>)
      accepted = app->Options()->SetStringValue(name, value);
    else if constexpr (std::is_same_v<decltype(value), int>)
      accepted = app->Options()->SetIntegerValue(name, value);
    else
      accepted = app->Options()->SetNumericValue(name, value);
    if (!accepted && ok) {
      ok = false;
      result.solver_status = "Invalid_Option";
      result.status = SolveStatus::invalid_problem;
      result.message = "Ipopt rejected option '" + name + "'";
      try {  // why, in words (collo/solvers/ipopt_registry.hpp)
        (void)check_ipopt_setting(name, IpoptValue::of(value), "option '" + name + "'");
      } catch (const Error& e) {
        result.message = std::string("Ipopt rejected ") + e.what();
      }
    }
  };
  set_option("print_level", options.print_level);
  set_option("tol", options.tol);
  set_option("max_iter", options.max_iter);
  set_option("max_cpu_time", options.max_cpu_time);
  set_option("linear_solver", options.linear_solver);
  if (options.linear_solver == "mumps") {
    set_option("mumps_mem_percent", options.mumps_mem_percent);
    set_option("mumps_scaling", options.mumps_scaling);
    set_option("mumps_pivot_order", options.mumps_pivot_order);
  }
  set_option("mu_strategy", options.mu_strategy);
  if (options.mu_strategy == "adaptive")
    set_option("adaptive_mu_globalization", options.adaptive_mu_globalization);
  set_option("bound_mult_init_method", options.bound_mult_init_method);
  set_option("honor_original_bounds", std::string(options.honor_original_bounds ? "yes" : "no"));
  set_option("hessian_approximation",
             std::string(options.exact_hessian ? "exact" : "limited-memory"));
  if (options.print_level == 0) set_option("sb", std::string("yes"));  // no banner
  const bool warm_duals =
      options.warm_start_duals && nlp.initial_duals().fit(nlp.variables(), nlp.constraints());
  if (warm_duals) {
    set_option("warm_start_init_point", std::string("yes"));
    set_option("warm_start_bound_push", options.warm_start_push);
    set_option("warm_start_bound_frac", options.warm_start_push);
    set_option("warm_start_slack_bound_push", options.warm_start_push);
    set_option("warm_start_slack_bound_frac", options.warm_start_push);
    set_option("warm_start_mult_bound_push", options.warm_start_push);
    if (options.warm_start_mu_init > 0) set_option("mu_init", options.warm_start_mu_init);
  }
  for (const auto& [k, v] : options.string_options) set_option(k, v);
  for (const auto& [k, v] : options.integer_options) set_option(k, v);
  for (const auto& [k, v] : options.numeric_options) set_option(k, v);
  if (!ok) return result;

  const auto start = std::chrono::steady_clock::now();
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status != Ipopt::Solve_Succeeded) {
    result.solver_status = detail::ipopt_status_name(status);
    result.status = detail::ipopt_status(status);
    result.message = "Ipopt failed to initialise";
    return result;
  }
  Ipopt::SmartPtr<detail::IpoptAdapter> adapter = new detail::IpoptAdapter(nlp, warm_duals);
  status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(adapter)));
  result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.solver_status = detail::ipopt_status_name(status);
  result.status = detail::ipopt_status(status);
  if (Ipopt::IsValid(app->Statistics())) result.iterations = app->Statistics()->IterationCount();
  result.primal = adapter->primal;
  result.constraint_multipliers = adapter->multipliers;
  result.bound_multipliers_lower = adapter->lower_multipliers;
  result.bound_multipliers_upper = adapter->upper_multipliers;
  result.objective = adapter->objective;
  result.message = detail::failure_message(nlp, status, *adapter);
  return result;
}

}  // namespace collo
