// SPDX-License-Identifier: MIT
#pragma once
// Extra Ipopt settings (IpoptOptions' string_options, integer_options, numeric_options; the
// programs' --ipopt name=value) checked against the Ipopt that is linked, before any solve:
//
//   collo::IpoptValue v = collo::check_ipopt_setting("tol", collo::IpoptValue::of(1), "--ipopt
//   'tol=1'");
//   // v is the number 1.0: tol is a numeric option, and an integer is a number
//   collo::check_ipopt_setting("max_iter", collo::IpoptValue::of(1.5), "--ipopt 'max_iter=1.5'");
//   // throws: "--ipopt 'max_iter=1.5': max_iter is an integer option (expected a whole number
//   ...)"
//
// The name, the type, the range and the allowed strings are Ipopt's own: its RegisteredOptions
// (IpoptApplication::RegOptions(): every option with its type, lower and upper bound, strict or
// not, and valid strings). What only Ipopt's start can tell (a linear solver whose library is
// not there: linear_solver=ma57 without HSL) is found by check_ipopt_settings_start, which starts
// Ipopt with the settings on a problem of one variable for no iteration and returns Ipopt's own
// message. Without these checks such a setting ended the solve as Invalid_Option, after the
// program's other work.
//
// WARNINGS
// 1. Needs Ipopt (link collo::ipopt), like collo/solvers/ipopt.hpp.

#include <IpIpoptApplication.hpp>
#include <IpJournalist.hpp>
#include <IpRegOptions.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "collo/error.hpp"
#include "collo/solvers/ipopt_options.hpp"

namespace collo {

/// A setting's value as given: an integer, a number or a text.
struct IpoptValue {
  /// Which of integer, number and text holds the value.
  enum class Kind { integer, number, text };
  Kind kind = Kind::text;  ///< which of the three below holds the value
  int integer = 0;         ///< Kind::integer
  double number = 0;       ///< Kind::number
  std::string text;        ///< Kind::text

  /// An integer value.
  static IpoptValue of(int v) { return {Kind::integer, v, 0.0, {}}; }
  /// A numeric value.
  static IpoptValue of(double v) { return {Kind::number, 0, v, {}}; }
  /// A text value.
  static IpoptValue of(std::string v) { return {Kind::text, 0, 0.0, std::move(v)}; }
};

namespace detail {

/// The linked Ipopt's registered options, made once (an IpoptApplication registers them all).
inline const Ipopt::RegisteredOptions& ipopt_registry() {
  static const Ipopt::SmartPtr<Ipopt::RegisteredOptions> registry = [] {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false, false);
    return app->RegOptions();
  }();
  return *registry;
}

/// Levenshtein distance, for "did you mean".
inline std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// Up to three registered names close to `name` (edit distance <= 2, or one contains the
/// other), closest first.
inline std::vector<std::string> close_ipopt_names(const std::string& name) {
  std::vector<std::pair<std::size_t, std::string>> found;
  for (const auto& [other, option] : ipopt_registry().RegisteredOptionsList()) {
    (void)option;
    const std::size_t d = edit_distance(name, other);
    const bool contains = name.size() >= 4 && (other.find(name) != std::string::npos ||
                                               name.find(other) != std::string::npos);
    if (d <= 2 || contains) found.emplace_back(contains && d > 2 ? 3 : d, other);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (std::size_t i = 0; i < found.size() && i < 3; ++i) names.push_back(found[i].second);
  return names;
}

inline std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// "0 < tol <= 1", "max_iter >= 0": an option's registered range in words.
inline std::string ipopt_range(const Ipopt::RegisteredOption& o, bool integer) {
  const std::string& name = o.Name();
  const std::string lower =
      !o.HasLower() ? ""
                    : (integer ? std::to_string(o.LowerInteger()) : number_text(o.LowerNumber()));
  const std::string upper =
      !o.HasUpper() ? ""
                    : (integer ? std::to_string(o.UpperInteger()) : number_text(o.UpperNumber()));
  // Ipopt sets a side's strictness only with its bound: read unbounded, it is uninitialised
  // (UBSan: "load of value 190, which is not a valid value for type 'bool'").
  const bool lower_strict = !integer && o.HasLower() && o.LowerStrict();
  const bool upper_strict = !integer && o.HasUpper() && o.UpperStrict();
  if (o.HasLower() && o.HasUpper())
    return lower + (lower_strict ? " < " : " <= ") + name + (upper_strict ? " < " : " <= ") + upper;
  if (o.HasLower()) return name + (lower_strict ? " > " : " >= ") + lower;
  if (o.HasUpper()) return name + (upper_strict ? " < " : " <= ") + upper;
  return "any " + std::string(integer ? "whole number" : "finite number");
}

inline std::string ipopt_valid_strings(const Ipopt::RegisteredOption& o) {
  std::string list;
  for (const auto& s : o.GetValidStrings())
    list += (list.empty() ? "" : ", ") + (s.value_ == "*" ? std::string("any text") : s.value_);
  return list;
}

}  // namespace detail

/// Checks one setting against the linked Ipopt's registered options: the name exists, the value
/// has the option's type (an integer is accepted for a numeric option, as that number; a number
/// or a text is not an integer, a number or text not a string option's value unless listed),
/// lies in the option's range, is one of its strings. Returns the value as Ipopt takes it, or
/// throws collo::Error: `label` (e.g. "--ipopt 'tol=abc'"), then the reason in words.
inline IpoptValue check_ipopt_setting(const std::string& name, IpoptValue value,
                                      const std::string& label) {
  using K = IpoptValue::Kind;
  const Ipopt::SmartPtr<const Ipopt::RegisteredOption> option =
      const_cast<Ipopt::RegisteredOptions&>(detail::ipopt_registry()).GetOption(name);
  if (Ipopt::IsNull(option)) {
    const std::vector<std::string> close = detail::close_ipopt_names(name);
    std::string hint;
    for (const std::string& c : close) hint += (hint.empty() ? "" : ", ") + c;
    COLLO_CHECK(false, label << ": Ipopt " << IPOPT_VERSION << " has no option '" << name
                             << "' (expected one of its "
                             << detail::ipopt_registry().RegisteredOptionsList().size()
                             << " registered options"
                             << (hint.empty() ? "" : "; close names: " + hint) << ")");
  }
  const Ipopt::RegisteredOption& o = *option;
  const auto given = [&] {
    switch (value.kind) {
      case K::integer:
        return "the integer " + std::to_string(value.integer);
      case K::number:
        return "the number " + detail::number_text(value.number);
      default:
        return "the text '" + value.text + "'";
    }
  };
  switch (o.Type()) {
    case Ipopt::OT_Integer:
      COLLO_CHECK(value.kind == K::integer,
                  label << ": " << name << " is an integer option, given " << given()
                        << " (expected a whole number: " << detail::ipopt_range(o, true) << ")");
      COLLO_CHECK(o.IsValidIntegerSetting(value.integer),
                  label << ": " << name << " is " << value.integer
                        << ", out of Ipopt's range (expected " << detail::ipopt_range(o, true)
                        << ")");
      return value;
    case Ipopt::OT_Number: {
      if (value.kind == K::integer) value = IpoptValue::of(static_cast<double>(value.integer));
      COLLO_CHECK(value.kind == K::number,
                  label << ": " << name << " is a numeric option, given " << given()
                        << " (expected a number: " << detail::ipopt_range(o, false) << ")");
      COLLO_CHECK(std::isfinite(value.number) && o.IsValidNumberSetting(value.number),
                  label << ": " << name << " is " << detail::number_text(value.number)
                        << ", out of Ipopt's range (expected " << detail::ipopt_range(o, false)
                        << ")");
      return value;
    }
    case Ipopt::OT_String:
      COLLO_CHECK(value.kind == K::text && o.IsValidStringSetting(value.text),
                  label << ": " << name << " is a string option, given " << given()
                        << " (expected one of: " << detail::ipopt_valid_strings(o) << ")");
      return value;
    default:
      COLLO_CHECK(false, label << ": Ipopt registers " << name << " without a type");
  }
  return value;
}

namespace detail {

/// min x^2 over -1 <= x <= 1: enough for Ipopt to build its algorithm from the settings.
class IpoptProbe : public Ipopt::TNLP {
 public:
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = 1;
    m = 0;
    nnz_jac = 0;
    nnz_h = 1;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index,
                       Ipopt::Number*, Ipopt::Number*) override {
    xl[0] = -1;
    xu[0] = 1;
    return true;
  }
  bool get_starting_point(Ipopt::Index, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    x[0] = 0.5;
    return true;
  }
  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = x[0] * x[0];
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    g[0] = 2 * x[0];
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Number*) override {
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index*, Ipopt::Index*, Ipopt::Number*) override {
    return true;
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    if (values) {
      values[0] = 2 * obj_factor;
    } else {
      rows[0] = 0;
      cols[0] = 0;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index, const Ipopt::Number*,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {}
};

/// Settings that only write output: left out of the start check (it must write nothing).
inline bool ipopt_output_setting(const std::string& name) {
  return name == "output_file" || name == "print_level" || name == "file_print_level" ||
         name == "print_user_options" || name == "print_options_documentation" ||
         name == "print_timing_statistics" || name == "print_info_string" ||
         name == "print_frequency_iter" || name == "print_frequency_time" ||
         name == "print_options_mode" || name == "derivative_test" ||
         name == "derivative_test_print_all";
}

/// Starts Ipopt with `settings` (each already checked by check_ipopt_setting) on IpoptProbe for
/// no iteration; empty when it started, else Ipopt's error message (or its status).
inline std::string ipopt_start_problem(const std::map<std::string, IpoptValue>& settings) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false, false);
  app->RethrowNonIpoptException(false);
  std::ostringstream errors;
  Ipopt::SmartPtr<Ipopt::StreamJournal> journal =
      new Ipopt::StreamJournal("collo-start-check", Ipopt::J_ERROR);
  journal->SetOutputStream(&errors);
  app->Jnlst()->AddJournal(Ipopt::GetRawPtr(journal));
  for (const auto& [name, v] : settings) {
    if (ipopt_output_setting(name)) continue;
    switch (v.kind) {
      case IpoptValue::Kind::integer:
        app->Options()->SetIntegerValue(name, v.integer);
        break;
      case IpoptValue::Kind::number:
        app->Options()->SetNumericValue(name, v.number);
        break;
      case IpoptValue::Kind::text:
        app->Options()->SetStringValue(name, v.text);
        break;
    }
  }
  app->Options()->SetIntegerValue("max_iter", 0);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  Ipopt::ApplicationReturnStatus status = app->Initialize();
  if (status == Ipopt::Solve_Succeeded)
    status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(new IpoptProbe()));
  if (status == Ipopt::Solve_Succeeded || status == Ipopt::Maximum_Iterations_Exceeded ||
      status == Ipopt::Solved_To_Acceptable_Level)
    return "";
  std::string message = errors.str();
  // Ipopt's message, on one line: "Exception of type: OPTION_INVALID in file ... line ...: ...".
  const std::size_t colon = message.rfind("line ");
  if (colon != std::string::npos && message.find(": ", colon) != std::string::npos)
    message = message.substr(message.find(": ", colon) + 2);
  for (char& c : message)
    if (c == '\n') c = ' ';
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message.empty() ? "Ipopt did not start (status " + std::to_string(int(status)) + ")"
                         : message;
}

}  // namespace detail

/// The settings together, as Ipopt starts with them (a linear solver whose library is missing,
/// an option that needs another): empty when Ipopt starts, else Ipopt's own message. Output
/// settings (output_file, print_level, ...) are left out, so that the check writes nothing.
inline std::string check_ipopt_settings_start(const std::map<std::string, IpoptValue>& settings) {
  return detail::ipopt_start_problem(settings);
}

/// Every setting solve_nlp gives Ipopt for `options`: collo's own fields (tol, max_iter, the
/// linear solver and MUMPS's settings, the barrier update, ...), then the three maps, each
/// through check_ipopt_setting (named "IpoptOptions::<map>[name]"); a later map's entry of the
/// same name wins, as in solve_nlp.
inline std::map<std::string, IpoptValue> ipopt_settings_of(const IpoptOptions& options) {
  std::map<std::string, IpoptValue> all;
  all["tol"] = IpoptValue::of(options.tol);
  all["max_iter"] = IpoptValue::of(options.max_iter);
  all["max_cpu_time"] = IpoptValue::of(options.max_cpu_time);
  all["linear_solver"] = IpoptValue::of(options.linear_solver);
  if (options.linear_solver == "mumps") {
    all["mumps_mem_percent"] = IpoptValue::of(options.mumps_mem_percent);
    all["mumps_scaling"] = IpoptValue::of(options.mumps_scaling);
    all["mumps_pivot_order"] = IpoptValue::of(options.mumps_pivot_order);
  }
  all["mu_strategy"] = IpoptValue::of(options.mu_strategy);
  if (options.mu_strategy == "adaptive")
    all["adaptive_mu_globalization"] = IpoptValue::of(options.adaptive_mu_globalization);
  all["bound_mult_init_method"] = IpoptValue::of(options.bound_mult_init_method);
  all["honor_original_bounds"] =
      IpoptValue::of(std::string(options.honor_original_bounds ? "yes" : "no"));
  all["hessian_approximation"] =
      IpoptValue::of(std::string(options.exact_hessian ? "exact" : "limited-memory"));
  for (const auto& [k, v] : options.string_options)
    all[k] = check_ipopt_setting(k, IpoptValue::of(v), "IpoptOptions::string_options[" + k + "]");
  for (const auto& [k, v] : options.integer_options)
    all[k] = check_ipopt_setting(k, IpoptValue::of(v), "IpoptOptions::integer_options[" + k + "]");
  for (const auto& [k, v] : options.numeric_options)
    all[k] = check_ipopt_setting(k, IpoptValue::of(v), "IpoptOptions::numeric_options[" + k + "]");
  return all;
}

/// `options` as Ipopt will take them: every extra setting against the registered options
/// (check_ipopt_setting), then Ipopt started with all of them (check_ipopt_settings_start);
/// throws collo::Error with the setting and the reason, or Ipopt's own message.
inline void check_ipopt_options(const IpoptOptions& options) {
  const std::string problem = check_ipopt_settings_start(ipopt_settings_of(options));
  COLLO_CHECK(problem.empty(), "Ipopt does not start with these IpoptOptions: " << problem);
}

}  // namespace collo
