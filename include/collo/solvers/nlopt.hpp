// SPDX-License-Identifier: MIT
#pragma once
// The NLopt backend: SLSQP (default) or AUGLAG on the same SparseNlp.
//
//   #include <collo/solvers/nlopt.hpp>     // link collo::nlopt
//   collo::Solution s = collo::solve(problem, collo::NloptOptions{});
//
// NLopt reports convergence of the search, not feasibility, so collo checks the constraint
// violation at the end: a "converged" run whose violation exceeds constraint_tolerance is
// reported as SolveStatus::infeasible, with NLopt's own result name kept in solver_status.
//
// WARNINGS
// 1. NLopt's constraint callbacks take a dense m x n Jacobian: memory and time grow with m * n.
//    Use it for small problems (a few hundred variables); use Ipopt for the rest.
// 2. This header needs NLopt: it is not included by collo/collo.hpp.
// Tutorial: docs/tutorial.md, step 8.

#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

#include "collo/nlp/sparse_nlp.hpp"
#include "collo/solution.hpp"
#include "collo/solvers/nlopt_options.hpp"
#include "collo/solvers/solve.hpp"

namespace collo {
namespace detail {

inline const char* nlopt_result_name(nlopt::result r) {
  switch (r) {
    case nlopt::FAILURE:
      return "NLOPT_FAILURE";
    case nlopt::INVALID_ARGS:
      return "NLOPT_INVALID_ARGS";
    case nlopt::OUT_OF_MEMORY:
      return "NLOPT_OUT_OF_MEMORY";
    case nlopt::ROUNDOFF_LIMITED:
      return "NLOPT_ROUNDOFF_LIMITED";
    case nlopt::FORCED_STOP:
      return "NLOPT_FORCED_STOP";
    case nlopt::SUCCESS:
      return "NLOPT_SUCCESS";
    case nlopt::STOPVAL_REACHED:
      return "NLOPT_STOPVAL_REACHED";
    case nlopt::FTOL_REACHED:
      return "NLOPT_FTOL_REACHED";
    case nlopt::XTOL_REACHED:
      return "NLOPT_XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED:
      return "NLOPT_MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED:
      return "NLOPT_MAXTIME_REACHED";
    default:
      return "NLOPT_UNKNOWN";
  }
}

// Splits g_l <= g <= g_u into equalities (g_l == g_u) and "<= 0" inequalities, evaluating g and
// its sparse Jacobian once per point and scattering it into NLopt's dense row-major layout.
class NloptAdapter {
 public:
  explicit NloptAdapter(nlp::SparseNlp& nlp) : nlp_(nlp) {
    for (int i = 0; i < nlp.constraints(); ++i) {
      const double lo = nlp.constraint_lower()[i], hi = nlp.constraint_upper()[i];
      if (lo == hi) {
        equalities_.push_back({i, 1.0, -lo});
      } else {
        if (hi < nlp::SparseNlp::kInfinity) inequalities_.push_back({i, 1.0, -hi});
        if (lo > -nlp::SparseNlp::kInfinity) inequalities_.push_back({i, -1.0, lo});
      }
    }
    g_.resize(nlp.constraints());
    jac_.resize(nlp.jacobian_pattern().size());
    row_entries_.resize(nlp.constraints());
    for (int e = 0; e < nlp.jacobian_pattern().size(); ++e)
      row_entries_[nlp.jacobian_pattern().rows[e]].push_back(e);
  }

  struct Row {
    int index;
    double sign;
    double offset;  // value = sign * g + offset
  };

  static double objective(unsigned n, const double* x, double* grad, void* self) {
    auto& a = *static_cast<NloptAdapter*>(self);
    if (grad) a.nlp_.gradient(x, grad);
    (void)n;
    return a.nlp_.objective(x);
  }
  static void equality(unsigned m, double* out, unsigned n, const double* x, double* grad,
                       void* self) {
    static_cast<NloptAdapter*>(self)->rows(self_rows(self, true), m, out, n, x, grad);
  }
  static void inequality(unsigned m, double* out, unsigned n, const double* x, double* grad,
                         void* self) {
    static_cast<NloptAdapter*>(self)->rows(self_rows(self, false), m, out, n, x, grad);
  }

  const std::vector<Row>& equalities() const { return equalities_; }
  const std::vector<Row>& inequalities() const { return inequalities_; }

 private:
  static const std::vector<Row>& self_rows(void* self, bool eq) {
    auto& a = *static_cast<NloptAdapter*>(self);
    return eq ? a.equalities_ : a.inequalities_;
  }

  void update(unsigned n, const double* x, bool need_jacobian) {
    const bool same = have_ && std::equal(x, x + n, x_.begin());
    if (!same) {
      x_.assign(x, x + n);
      nlp_.constraint_values(x, g_.data());
      have_ = true;
      have_jacobian_ = false;
    }
    if (need_jacobian && !have_jacobian_) {
      nlp_.jacobian_values(x, jac_.data());
      have_jacobian_ = true;
    }
  }

  void rows(const std::vector<Row>& rows, unsigned m, double* out, unsigned n, const double* x,
            double* grad) {
    update(n, x, grad != nullptr);
    for (unsigned r = 0; r < m; ++r) out[r] = rows[r].sign * g_[rows[r].index] + rows[r].offset;
    if (!grad) return;
    std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
    const auto& cols = nlp_.jacobian_pattern().cols;
    for (unsigned r = 0; r < m; ++r)
      for (int e : row_entries_[rows[r].index])
        grad[static_cast<std::size_t>(r) * n + cols[e]] += rows[r].sign * jac_[e];
  }

  nlp::SparseNlp& nlp_;
  std::vector<Row> equalities_, inequalities_;
  std::vector<std::vector<int>> row_entries_;
  std::vector<double> x_, g_, jac_;
  bool have_ = false, have_jacobian_ = false;
};

}  // namespace detail

/// Solves a finalised SparseNlp with NLopt.
inline NlpResult solve_nlp(nlp::SparseNlp& nlp, const NloptOptions& options) {
  COLLO_CHECK(nlp.finalized(), "internal: solve_nlp needs a finalised NLP");
  options.check();
  const unsigned n = static_cast<unsigned>(nlp.variables());
  NlpResult result;
  const bool slsqp = options.algorithm == NloptOptions::Algorithm::slsqp;
  result.solver = slsqp ? "nlopt-slsqp" : "nlopt-auglag";

  detail::NloptAdapter adapter(nlp);
  nlopt::opt opt(slsqp ? nlopt::LD_SLSQP : nlopt::AUGLAG, n);
  if (!slsqp) {
    nlopt::opt local(nlopt::LD_LBFGS, n);
    local.set_ftol_rel(options.ftol_rel);
    local.set_xtol_rel(options.xtol_rel);
    opt.set_local_optimizer(local);
  }
  auto unbounded = [](double v) {
    return std::abs(v) >= nlp::SparseNlp::kInfinity ? std::copysign(HUGE_VAL, v) : v;
  };
  std::vector<double> lower(n), upper(n), x(n);
  for (unsigned i = 0; i < n; ++i) {
    lower[i] = unbounded(nlp.variable_lower()[i]);
    upper[i] = unbounded(nlp.variable_upper()[i]);
    x[i] = std::clamp(nlp.initial_guess()[i], lower[i], upper[i]);
  }
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(&detail::NloptAdapter::objective, &adapter);
  if (!adapter.equalities().empty())
    opt.add_equality_mconstraint(
        &detail::NloptAdapter::equality, &adapter,
        std::vector<double>(adapter.equalities().size(), options.constraint_tolerance));
  if (!adapter.inequalities().empty())
    opt.add_inequality_mconstraint(
        &detail::NloptAdapter::inequality, &adapter,
        std::vector<double>(adapter.inequalities().size(), options.constraint_tolerance));
  opt.set_ftol_rel(options.ftol_rel);
  opt.set_xtol_rel(options.xtol_rel);
  opt.set_maxeval(options.max_evaluations);
  if (options.max_seconds > 0) opt.set_maxtime(options.max_seconds);

  const auto start = std::chrono::steady_clock::now();
  double f = std::numeric_limits<double>::quiet_NaN();
  nlopt::result r = nlopt::FAILURE;
  try {
    r = opt.optimize(x, f);
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED;
  } catch (const nlopt::forced_stop&) {
    r = nlopt::FORCED_STOP;
  } catch (const std::invalid_argument& e) {
    r = nlopt::INVALID_ARGS;
    result.message = e.what();
  } catch (const std::bad_alloc&) {
    r = nlopt::OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    r = nlopt::FAILURE;
    result.message = e.what();
  }
  result.solve_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.solver_status = detail::nlopt_result_name(r);
  result.iterations = opt.get_numevals();
  result.primal = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  result.objective = nlp.objective(x.data());

  const double violation = constraint_violation(nlp, result.primal);
  switch (r) {
    case nlopt::SUCCESS:
    case nlopt::STOPVAL_REACHED:
    case nlopt::FTOL_REACHED:
    case nlopt::XTOL_REACHED:
      result.status = violation <= 10 * options.constraint_tolerance ? SolveStatus::success
                                                                     : SolveStatus::infeasible;
      if (result.status == SolveStatus::infeasible)
        result.message =
            "search converged but the constraint violation is " + std::to_string(violation);
      break;
    case nlopt::MAXEVAL_REACHED:
      result.status = SolveStatus::iteration_limit;
      break;
    case nlopt::MAXTIME_REACHED:
      result.status = SolveStatus::time_limit;
      break;
    case nlopt::ROUNDOFF_LIMITED:
      result.status = SolveStatus::numerical_error;
      break;
    case nlopt::INVALID_ARGS:
      result.status = SolveStatus::invalid_problem;
      break;
    default:
      result.status = SolveStatus::error;
      break;
  }
  return result;
}

}  // namespace collo
