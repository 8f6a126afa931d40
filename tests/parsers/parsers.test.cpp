// SPDX-License-Identifier: MIT
// The programs' text parsers (the fuzz targets' functions, fuzz/): what they accept, and the
// inputs that broke them, each kept here as a regression test. A finding of the fuzzer is marked
// "fuzz:" with the input it wrote; the others were found reading the parsers for the fuzzer.

#include <catch2/catch.hpp>
#include <collo/integrators/integrator.hpp>
#include <limits>
#include <sstream>
#include <string>

#include "../../examples/baleka/report/baleka_selection.hpp"
#include "../../examples/baleka/simulation/baleka_sim_csv.hpp"
#include "../../examples/common/ipopt_settings.hpp"
#include "../../examples/common/parse_text.hpp"

using Catch::Contains;
using examples::IpoptSetting;
using examples::parse_ipopt_setting;

TEST_CASE("strict numbers: the whole text or nothing", "[parsers]") {
  CHECK(examples::parse_int("42") == 42);
  CHECK(examples::parse_int("+7") == 7);
  CHECK(examples::parse_int("-2147483648") == std::numeric_limits<int>::min());
  CHECK_FALSE(examples::parse_int("2147483648"));  // one past INT_MAX
  CHECK_FALSE(examples::parse_int("3abc"));
  CHECK_FALSE(examples::parse_int(" 3"));
  CHECK_FALSE(examples::parse_int("+-3"));
  CHECK_FALSE(examples::parse_int("-"));
  CHECK_FALSE(examples::parse_int(""));
  CHECK(examples::parse_double("2.5e-3") == 2.5e-3);
  CHECK(examples::parse_double(".5") == 0.5);
  CHECK(examples::parse_double("-1") == -1.0);
  CHECK(examples::parse_double("+1E2") == 100.0);
  for (const char* bad :
       {"1e999", "inf", "-inf", "nan", "0x10", " 1", "1 ", "1,5", "1e", "+-1", "--1", ".", "-", ""})
    CHECK_FALSE(examples::parse_double(bad));
}

TEST_CASE("Ipopt settings name=value: integer, number or string, else an error", "[parsers]") {
  IpoptSetting s = parse_ipopt_setting("max_iter=300");
  CHECK(s.name == "max_iter");
  CHECK(s.kind == IpoptSetting::Kind::integer);
  CHECK(s.integer == 300);
  s = parse_ipopt_setting("tol=1e-6");
  CHECK(s.kind == IpoptSetting::Kind::number);
  CHECK(s.number == 1e-6);
  s = parse_ipopt_setting("hessian_approximation=limited-memory");
  CHECK(s.kind == IpoptSetting::Kind::text);
  CHECK(s.text == "limited-memory");
  CHECK(parse_ipopt_setting("output_file=run/ipopt.out").text == "run/ipopt.out");

  CHECK_THROWS_WITH(parse_ipopt_setting("tol"), Contains("'tol' (expected name=value)"));
  CHECK_THROWS_WITH(parse_ipopt_setting("=3"), Contains("a name before '='"));
  CHECK_THROWS_WITH(parse_ipopt_setting("tol="), Contains("a value after '='"));
  CHECK_THROWS_WITH(parse_ipopt_setting("Max Iter=3"), Contains("an Ipopt option name"));
  CHECK_THROWS_WITH(parse_ipopt_setting("max_iter=3abc"), Contains("integer value"));
  CHECK_THROWS_WITH(parse_ipopt_setting("tol=1e999"), Contains("a finite number"));
  CHECK_THROWS_WITH(parse_ipopt_setting("tol=0x1p3"), Contains("integer value"));
  CHECK_THROWS_WITH(parse_ipopt_setting("mu_strategy=ad aptive"), Contains("without spaces"));
  CHECK_THROWS_WITH(parse_ipopt_setting("x", "--ipopt2"), Contains("--ipopt2 'x' (expected"));
  // Ipopt's integer options are ints: past INT_MAX was a silent wrap (see the fuzz finding).
  CHECK_THROWS_WITH(parse_ipopt_setting("max_iter=3000000000"), Contains("int's range"));
}

TEST_CASE("fuzz: the Ipopt setting '=33333333333\\0...' was a float-to-int overflow",
          "[parsers][fuzz]") {
  // libFuzzer's first finding on the old parser (baleka.cpp's apply_ipopt_settings, strtod then
  // static_cast<int>): UBSan "3.33333e+10 is outside the range of representable values of type
  // 'int'", after 6838 executions. The input also had no name, and a NUL byte that strtod
  // stopped at, so "1\0junk" was taken as 1.
  const std::string crash("=33333333333\0\0\0\0\0\0\0\0\0\0\0\0\0`0\0\1i\377r", 32);
  CHECK_THROWS_WITH(parse_ipopt_setting(crash), Contains("'=33333333333\\x00\\x00") &&
                                                    Contains("\\x01i\\xffr' (expected a name"));
  CHECK_THROWS_WITH(parse_ipopt_setting("a=33333333333"), Contains("int's range"));
  CHECK_THROWS_WITH(parse_ipopt_setting(std::string("a=1\0junk", 8)),
                    Contains("'a=1\\x00junk' (expected an integer value"));
  CHECK_THROWS_WITH(parse_ipopt_setting(std::string("a=yes\0", 6)), Contains("printable"));
  CHECK_THROWS_WITH(baleka::Selection::parse(std::string("\0", 1)),
                    Contains("unknown category '\\x00'"));
}

TEST_CASE("Ipopt settings apply in order, a later one of a name replaces any kind", "[parsers]") {
  collo::IpoptOptions o;
  examples::apply_ipopt_settings(o, {"mu_init=1", "mu_init=0.1", "mu_strategy=adaptive"});
  CHECK(o.integer_options.count("mu_init") == 0);
  CHECK(o.numeric_options.at("mu_init") == 0.1);
  CHECK(o.string_options.at("mu_strategy") == "adaptive");
  CHECK_THROWS_WITH(examples::apply_ipopt_settings(o, {"tol=1e-6", "oops"}, "--ipopt2"),
                    Contains("--ipopt2 'oops'"));
}

TEST_CASE("selection rules: a category or weighted ranks, garbage refused", "[parsers]") {
  using baleka::Selection;
  CHECK(Selection::parse("B").weights == std::vector<std::pair<char, double>>{{'B', 1.0}});
  const Selection w = Selection::parse("weighted:A=1,B=0.5,G=2e1");
  REQUIRE(w.weights.size() == 3);
  CHECK(w.weights[1] == std::pair<char, double>{'B', 0.5});
  CHECK(w.weights[2].second == 20.0);
  CHECK(Selection::standard().weights.size() == 4);
  CHECK_THROWS_WITH(Selection::parse("Z"), Contains("unknown category 'Z'"));
  CHECK_THROWS_WITH(Selection::parse("a"), Contains("unknown category 'a'"));
  CHECK_THROWS_WITH(Selection::parse("weighted:A=x"), Contains("weight 'x'"));
  CHECK_THROWS_WITH(Selection::parse("weighted:"), Contains("names no category"));
  CHECK_THROWS_WITH(Selection::parse("weighted:A=-1"), Contains("weight '-1'"));
  CHECK_THROWS_WITH(Selection::parse("weighted:A=nan"), Contains("weight 'nan'"));
  // strtod took these: a trailing ',' (getline dropped the empty item), a space, hex.
  CHECK_THROWS_WITH(Selection::parse("weighted:A=1,"), Contains("item ''"));
  CHECK_THROWS_WITH(Selection::parse("weighted:A= 1"), Contains("weight ' 1'"));
  CHECK_THROWS_WITH(Selection::parse("weighted:A=0x10"), Contains("weight '0x10'"));
  CHECK_THROWS_WITH(Selection::parse("weighted:A=1,A=2"), Contains("category A twice"));
}

TEST_CASE("integrator names: bwe and radau1.. only", "[parsers]") {
  CHECK(collo::integrator_from_name("bwe").stages == 1);
  CHECK(collo::integrator_from_name("radau3").stages == 3);
  for (const char* bad :
       {"radau0", "radau03", "radau+3", "radau", "radau3 ", "radau99999999999", "BWE", ""})
    CHECK_THROWS_WITH(collo::integrator_from_name(bad), Contains("unknown integrator"));
}

namespace {

const std::string kCommandsHeader =
    "t,phase,pos_ULA,vel_ULA,pos_URA,vel_URA,pos_ULB,vel_ULB,pos_URB,vel_URB,torque_ULA,"
    "torque_URA,torque_ULB,torque_URB";

baleka::sim::Commands commands(const std::string& text) {
  std::istringstream in(text);
  return baleka::sim::parse_commands(in, "c.csv");
}

baleka::sim::Plan plan(const std::string& text) {
  std::istringstream in(text);
  return baleka::sim::parse_plan(in, "p.csv");
}

std::string plan_header() {
  std::string h = "t,phase";
  for (const std::string& c : baleka::sim::state_columns()) h += "," + c;
  return h;
}

std::string plan_row(const std::string& t) {
  std::string r = t + ",gait";
  for (int i = 0; i < 24; ++i) {
    r += ',';  // not "," + std::to_string(i): GCC 12 warns falsely on it (-Wrestrict)
    r += std::to_string(i);
  }
  return r;
}

}  // namespace

TEST_CASE("commands.csv from text: numbers strictly, lines named", "[parsers][sim]") {
  const std::string row0 = "0,gait,1,2,3,4,5,6,7,8,9,10,11,12";
  const std::string row1 = "0.001,gait,1,2,3,4,5,6,7,8,9,10,11,-1.5e1\r";
  const baleka::sim::Commands c = commands(kCommandsHeader + "\n" + row0 + "\n" + row1 + "\n");
  REQUIRE(c.rows() == 2);
  CHECK(c.t[1] == 0.001);
  CHECK(c.position(0, 1) == 3);
  CHECK(c.torque(1, 3) == -15);
  CHECK(c.phase[1] == "gait");
  CHECK_THROWS_WITH(commands(""), Contains("'c.csv' is empty"));
  CHECK_THROWS_WITH(commands("\n" + row0), Contains("line 1 is empty"));
  CHECK_THROWS_WITH(commands(kCommandsHeader + "\n" + row0), Contains("1 data rows"));
  CHECK_THROWS_WITH(commands(kCommandsHeader + ",extra\n" + row0 + ",1\n" + row1 + ",1"),
                    Contains("column 15 is 'extra' (expected '(none)')"));
  CHECK_THROWS_WITH(commands(kCommandsHeader + "\n" + row0 + "\n" + row0),
                    Contains("line 3: time 0 does not increase"));
  // strtod took these as numbers: a leading space, hex, a trailing 'e'.
  for (const char* bad : {" 0.001", "0x1", "1e", "inf"})
    CHECK_THROWS_WITH(
        commands(kCommandsHeader + "\n" + row0 + "\n" + bad + ",gait,1,2,3,4,5,6,7,8,9,10,11,12"),
        Contains("line 3 column 't' is '" + std::string(bad) + "'"));
}

TEST_CASE("stitched.csv from text: the state columns each once", "[parsers][sim]") {
  const std::string h = plan_header();
  const baleka::sim::Plan p = plan(h + "\n" + plan_row("0") + "\n" + plan_row("0.5") + "\n");
  REQUIRE(p.rows() == 2);
  CHECK(p.x(1, 23) == 23);
  CHECK_THROWS_WITH(plan("t,phase\n0,a\n1,b\n"), Contains("has no column 'x_b'"));
  // A second column of a name was ignored: which one the replay used was an accident.
  CHECK_THROWS_WITH(plan(h + ",x_b\n" + plan_row("0") + ",9\n" + plan_row("1") + ",9\n"),
                    Contains("column 'x_b' twice"));
}
