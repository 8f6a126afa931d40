// SPDX-License-Identifier: MIT
// The one number parser of the programs' command lines and task files
// (examples/common/strict_number.hpp; issue 32): issue 32's 16 hostile values per kind, the
// reasons given, "-0" as 0, and the parser installed on CLI11 options by their type.

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../../examples/common/strict_number.hpp"

using Catch::Contains;
using examples::NumberKind;

namespace {
std::string problem(std::string text, NumberKind kind) {
  return examples::strict_number_problem(text, kind);
}
const std::vector<std::string> kHostile = {"1e309",  "-1e309", "-0",      "nan", "inf", "-inf",
                                           "0x10",   "1.5 ",   " 1.5",    "",    "1_5", "010",
                                           "1e-320", "1,5",    "0x1.8p0", "true"};
}  // namespace

TEST_CASE("strict number: issue 32's hostile values are refused, -0 is 0", "[parsers]") {
  for (const NumberKind kind :
       {NumberKind::integer, NumberKind::unsigned_integer, NumberKind::real}) {
    for (const std::string& value : kHostile) {
      CAPTURE(value, static_cast<int>(kind));
      std::string text = value;
      const std::string why = examples::strict_number_problem(text, kind);
      if (value == "-0") {
        CHECK(why.empty());
        CHECK(text == "0");  // rewritten: the run is the one of "0"
      } else {
        CHECK_THAT(why, Contains("'" + value + "'") && Contains("(expected "));
        CHECK(text == value);
      }
    }
  }
}

TEST_CASE("strict number: each refusal says why, in words", "[parsers]") {
  using K = NumberKind;
  CHECK_THAT(problem("010", K::integer), Contains("has a leading zero"));
  CHECK_THAT(problem("010", K::real), Contains("has a leading zero"));
  CHECK_THAT(problem("1.5", K::integer), Contains("is not a whole number"));
  CHECK_THAT(problem("1e3", K::integer), Contains("is not a whole number"));
  CHECK_THAT(problem("-1", K::unsigned_integer), Contains("is negative"));
  CHECK_THAT(problem("2147483648", K::integer),
             Contains("out of range (expected a whole number from -2147483648 to 2147483647)"));
  CHECK_THAT(problem("1e309", K::real), Contains("too large for a double"));
  CHECK_THAT(problem("1e-320", K::real), Contains("too small for a double"));
  CHECK_THAT(problem("1e-400", K::real), Contains("too small for a double"));
  CHECK_THAT(problem("0x10", K::real), Contains("is hexadecimal"));
  CHECK_THAT(problem("nan", K::real), Contains("is not a finite number"));
  CHECK_THAT(problem("1,5", K::real), Contains("has a comma"));
  CHECK_THAT(problem("1_5", K::real), Contains("has a digit separator"));
  CHECK_THAT(problem(" 1.5", K::real), Contains("has white space"));
  CHECK_THAT(problem("", K::real), Contains("'' is empty"));
  CHECK_THAT(problem("true", K::real), Contains("is not a number"));
  CHECK_THAT(problem("1\x1b[2J", K::real), Contains("\\x1b"));  // no raw escape sequence
  // No 309-digit DBL_MAX anywhere.
  CHECK(problem("1e309", K::real).size() < 120);
}

TEST_CASE("strict number: what a person means by a number is accepted as written", "[parsers]") {
  for (const auto& [in, out] :
       std::vector<std::pair<std::string, std::string>>{{"1.5", "1.5"},
                                                        {"2e-3", "2e-3"},
                                                        {".5", ".5"},
                                                        {"5.", "5."},
                                                        {"+3", "3"},
                                                        {"-2.5", "-2.5"},
                                                        {"0", "0"},
                                                        {"-0.0", "0"},
                                                        {"0.0", "0"},
                                                        {"3e-308", "3e-308"}}) {
    std::string text = in;
    CAPTURE(in);
    CHECK(examples::strict_number_problem(text, NumberKind::real).empty());
    CHECK(text == out);
  }
  std::string text = "18446744073709551615";
  CHECK(examples::strict_number_problem(text, NumberKind::unsigned_integer, 0,
                                        18446744073709551615.0L)
            .empty());
  text = "-2147483648";
  CHECK(examples::strict_number_problem(text, NumberKind::integer).empty());
}

TEST_CASE("strict_numbers: every numeric CLI11 option, by its type, lists item by item",
          "[parsers]") {
  const auto parse = [](std::vector<std::string> args) {
    CLI::App app;
    int n = 7;
    std::uint64_t seed = 0;
    double x = 1;
    std::vector<double> xs;
    std::string name;
    bool flag = false;
    app.add_option("--n", n)->check(examples::number_range(0, 29));
    app.add_option("--seed", seed);
    app.add_option("--x", x)->check(examples::positive());
    app.add_option("--xs", xs)->delimiter(',');
    app.add_option("--name", name);
    app.add_flag("--flag", flag);
    examples::strict_numbers(app);
    args.insert(args.begin(), "program");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    app.parse(static_cast<int>(argv.size()), argv.data());
    return std::tuple{n, seed, x, xs, name, flag};
  };
  const auto refused = [&](std::vector<std::string> args) {
    try {
      parse(args);
    } catch (const CLI::ValidationError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused({"--n", "010"}), Contains("--n: '010' has a leading zero"));
  CHECK_THAT(refused({"--n", "1.5"}), Contains("--n: '1.5' is not a whole number"));
  CHECK_THAT(refused({"--n", "40"}), Contains("--n: 40 is out of range (expected 0 .. 29)"));
  // The range check never sees text the parser refused: not "nan is out of range".
  CHECK_THAT(refused({"--n", "nan"}), Contains("'nan' is not a finite number"));
  CHECK_THAT(refused({"--seed", "-1"}), Contains("--seed: '-1' is negative"));
  CHECK_THAT(refused({"--x", ""}), Contains("--x: '' is empty"));
  CHECK_THAT(refused({"--x", "0"}), Contains("--x: 0 is out of range (expected > 0)"));
  CHECK_THAT(refused({"--xs", "1,0x10"}), Contains("--xs: '0x10' is hexadecimal"));
  const auto [n, seed, x, xs, name, flag] =
      parse({"--n", "-0", "--seed", "18446744073709551615", "--x", "2e-3", "--xs", "1,-0,2.5",
             "--name", "010", "--flag"});
  CHECK(n == 0);
  CHECK(seed == 18446744073709551615ULL);
  CHECK(x == 2e-3);
  REQUIRE(xs.size() == 3);
  CHECK_FALSE(std::signbit(xs[1]));  // "-0" is +0, as "0"
  CHECK(name == "010");              // text is not a number
  CHECK(flag);
}

TEST_CASE("json_number: a task file's numbers as strictly as the command line's", "[parsers]") {
  using nlohmann::json;
  const auto refused = [](const auto& f) {
    try {
      f();
    } catch (const collo::Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK(examples::json_number<int>(json(5), "k") == 5);
  CHECK(examples::json_number<double>(json(3), "k") == 3.0);
  CHECK(examples::json_number<std::uint64_t>(json(7), "k") == 7);
  CHECK_THAT(refused([] { return examples::json_number<int>(json(2.7), "'max_iter'"); }),
             Contains("'max_iter' is 2.7 (not a whole number)"));
  CHECK_THAT(refused([] { return examples::json_number<int>(json(20.0), "k"); }),
             Contains("not a whole number"));
  CHECK_THAT(refused([] { return examples::json_number<int>(json(true), "k"); }),
             Contains("k is true (not a whole number)"));
  CHECK_THAT(refused([] { return examples::json_number<double>(json("1.5"), "k"); }),
             Contains("(not a number)"));
  CHECK_THAT(refused([] { return examples::json_number<std::uint64_t>(json(-1), "k"); }),
             Contains("k is -1 (negative)"));
  CHECK_THAT(refused([] { return examples::json_number<int>(json(4294967296LL), "k"); }),
             Contains("(out of range)"));
  CHECK_THAT(refused([] { return examples::json_number<double>(json(1e-320), "k"); }),
             Contains("subnormal"));
}
