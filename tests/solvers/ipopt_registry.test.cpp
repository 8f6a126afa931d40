// SPDX-License-Identifier: MIT
// Extra Ipopt settings checked against the linked Ipopt's registered options before any solve
// (collo/solvers/ipopt_registry.hpp, and the programs' --ipopt:
// examples/common/ipopt_registered.hpp).

#include <catch2/catch.hpp>
#include <collo/solvers/ipopt_registry.hpp>
#include <string>
#include <vector>

#include "../../examples/common/ipopt_registered.hpp"

namespace {

struct RegistryCase {
  std::string setting;
  std::vector<std::string> reason;  ///< empty: accepted; else every part must be in the message
};

}  // namespace

TEST_CASE("ipopt settings are checked against Ipopt's registered options",
          "[solvers][ipopt][input]") {
  const std::vector<RegistryCase> cases = {
      // accepted
      {"max_iter=300", {}},
      {"tol=1e-6", {}},
      {"tol=1", {}},  // an integer for a numeric option is that number
      {"mu_strategy=monotone", {}},
      {"mu_strategy=ADAPTIVE", {}},  // Ipopt's strings are case-blind
      {"bound_frac=0.5", {}},        // at its upper bound, which is not strict
      {"acceptable_iter=0", {}},
      {"output_file=ipopt.out", {}},  // a string option that takes any text
      {"linear_solver=mumps", {}},
      // the name
      {"bogus_option=5",
       {"--ipopt 'bogus_option=5'", "has no option 'bogus_option'", "registered options)"}},
      {"max_itr=5", {"has no option 'max_itr'", "close names: max_iter"}},
      // the type
      {"max_iter=1.5",
       {"max_iter is an integer option, given the number 1.5",
        "expected a whole number: max_iter >= 0"}},
      {"max_iter=yes", {"max_iter is an integer option, given the text 'yes'"}},
      {"tol=abc", {"tol is a numeric option, given the text 'abc'", "expected a number: tol > 0"}},
      {"mu_strategy=1",
       {"mu_strategy is a string option, given the integer 1",
        "expected one of: monotone, adaptive"}},
      // the range, strict and not
      {"tol=-1", {"tol is -1, out of Ipopt's range (expected tol > 0)"}},
      {"tol=0", {"tol is 0, out of Ipopt's range (expected tol > 0)"}},
      {"bound_frac=0.7",
       {"bound_frac is 0.7, out of Ipopt's range", "expected 0 < bound_frac <= 0.5"}},
      {"max_iter=-3", {"max_iter is -3, out of Ipopt's range (expected max_iter >= 0)"}},
      {"mumps_scaling=78", {"mumps_scaling is 78, out of Ipopt's range"}},
      // the allowed strings
      {"linear_solver=foo",
       {"linear_solver is a string option, given the text 'foo'", "ma57", "mumps"}},
      {"hessian_approximation=bfgs", {"expected one of: exact, limited-memory"}},
  };
  for (const RegistryCase& c : cases) {
    INFO("--ipopt " << c.setting);
    collo::IpoptOptions options;
    if (c.reason.empty()) {
      CHECK_NOTHROW(examples::apply_checked_ipopt_settings(options, {c.setting}));
      continue;
    }
    std::string message;
    try {
      examples::apply_checked_ipopt_settings(options, {c.setting});
    } catch (const collo::Error& e) {
      message = e.what();
    }
    INFO("message: " << message);
    REQUIRE_FALSE(message.empty());
    CHECK_THAT(message, Catch::StartsWith("--ipopt '" + c.setting + "': "));
    for (const std::string& part : c.reason) CHECK_THAT(message, Catch::Contains(part));
  }
}

TEST_CASE("ipopt settings take the option's type", "[solvers][ipopt][input]") {
  collo::IpoptOptions options;
  examples::apply_checked_ipopt_settings(options, {"tol=1", "max_iter=30", "mu_strategy=monotone"},
                                         "--ipopt2");
  CHECK(options.numeric_options.at("tol") == 1.0);  // not an integer option, which Ipopt refuses
  CHECK(options.integer_options.count("tol") == 0);
  CHECK(options.integer_options.at("max_iter") == 30);
  CHECK(options.string_options.at("mu_strategy") == "monotone");
  CHECK_THROWS_WITH(examples::apply_checked_ipopt_settings(options, {"tol=x"}, "--ipopt2"),
                    Catch::StartsWith("--ipopt2 'tol=x': tol is a numeric option"));
  // The text parser's refusals come first, as before.
  CHECK_THROWS_WITH(examples::apply_checked_ipopt_settings(options, {"tol"}),
                    Catch::Contains("'tol' (expected name=value)"));
}

TEST_CASE("an ipopt setting Ipopt cannot start with is refused with Ipopt's message",
          "[solvers][ipopt][input]") {
  // Debian's Ipopt registers ma57 but loads it from HSL's libhsl.so at its start, which is not
  // installed: before, such a setting ended the solve as Invalid_Option.
  collo::IpoptOptions options;
  CHECK_THROWS_WITH(examples::apply_checked_ipopt_settings(options, {"linear_solver=ma57"}),
                    Catch::StartsWith("--ipopt 'linear_solver=ma57': Ipopt does not start with "
                                      "it (") &&
                        Catch::Contains("MA57 not available"));
  CHECK(collo::check_ipopt_settings_start(collo::ipopt_settings_of(collo::IpoptOptions{})).empty());
  collo::IpoptOptions library;
  library.string_options["linear_solver"] = "ma57";
  CHECK_THROWS_WITH(
      collo::check_ipopt_options(library),
      Catch::Contains("Ipopt does not start with these IpoptOptions") && Catch::Contains("MA57"));
  collo::IpoptOptions wrong_type;
  wrong_type.integer_options["tol"] = 1;  // an integer for a numeric option: taken as 1.0
  CHECK_NOTHROW(collo::check_ipopt_options(wrong_type));
  wrong_type.string_options["max_iter"] = "many";
  CHECK_THROWS_WITH(collo::check_ipopt_options(wrong_type),
                    Catch::StartsWith("IpoptOptions::string_options[max_iter]: max_iter is an "
                                      "integer option"));
}
