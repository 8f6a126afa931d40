// SPDX-License-Identifier: MIT
#pragma once
// One parser for every number the example programs read from a command line or a task file
// (docs/input-checks.md, "Numbers"). A number is what a person means by one, written one way:
//
//   integer   [+-]?(0|[1-9][0-9]*)                       within the type (int: +-2147483647..)
//   unsigned  the same without a minus ("-0" is 0)        0 .. 18446744073709551615
//   real      [+-]?(D+(.D*)?|.D+)([eE][+-]?D+)?           finite, normal or zero
//
// Refused, each with its own reason: '' and any white space, a leading zero ("010" is not
// octal 8, nor decimal 10: write 10), hex ("0x10", "0x1.8p0"), "nan", "inf", digit separators
// ("1_5", "1,5", "1'5"), "true", an integer written with a point or an exponent ("1.5", "1e3"),
// a minus for an unsigned (no wrap to 2^64 - 1), values past the type (an int past
// 2147483647, a double past 1.8e308: "1e309"), and the subnormal doubles and underflows
// ("1e-320", "1e-400": below 2.2e-308 in magnitude, where a double no longer holds ~16 digits).
// Accepted: "-0", "-0.0", "+0" as 0 (the text is rewritten to "0", so the run is the one of "0"),
// and a leading '+'.
//
// On the command line the parser is a CLI11 transform (it runs before the option's other
// checks, so a range never sees text it cannot read), installed on every numeric option of a
// program by strict_numbers(app), which reads each option's type from CLI11 (INT, UINT, FLOAT).

#include <CLI/CLI.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <collo/error.hpp>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "parse_text.hpp"

namespace examples {

enum class NumberKind { integer, unsigned_integer, real };

/// What a number of this kind looks like, for the messages.
inline const char* expected_number(NumberKind kind) {
  switch (kind) {
    case NumberKind::integer:
      return "a whole number in decimal, e.g. 30";
    case NumberKind::unsigned_integer:
      return "a whole number >= 0 in decimal, e.g. 30";
    case NumberKind::real:
      return "a decimal number, e.g. 1.5 or 2e-3";
  }
  return "";
}

/// Checks `text` as a number of `kind`, the whole text. Returns "" when it is one (and then
/// rewrites a negative zero to "0" and drops a leading '+'), else the reason, beginning with
/// the text quoted: "'010' has a leading zero (expected ...)". `lo`, `hi`: an integer's range
/// (the type's).
inline std::string strict_number_problem(std::string& text, NumberKind kind,
                                         long double lo = std::numeric_limits<int>::min(),
                                         long double hi = std::numeric_limits<int>::max()) {
  const std::string quoted = "'" + printable(text) + "'";
  const auto refuse = [&](const std::string& why, const std::string& expected = "") {
    return quoted + " " + why + " (expected " +
           (expected.empty() ? std::string(expected_number(kind)) : expected) + ")";
  };
  if (text.empty()) return refuse("is empty");
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isspace(c)) return refuse("has white space");
    if (c < ' ' || c > '~') return refuse("has a character that is not printable ASCII");
  }
  std::string_view body = text;
  const bool minus = body.front() == '-';
  if (body.front() == '+' || body.front() == '-') body.remove_prefix(1);
  std::string lower;
  for (const char ch : body)
    lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (lower == "nan" || lower.rfind("nan(", 0) == 0 || lower == "inf" || lower == "infinity")
    return refuse("is not a finite number");
  if (lower.rfind("0x", 0) == 0) return refuse("is hexadecimal");
  if (body.find(',') != std::string_view::npos)
    return refuse("has a comma, which is not a decimal point ('.')");
  if (body.find_first_of("_'") != std::string_view::npos) return refuse("has a digit separator");
  // The grammar: digits, at most one point (reals), an exponent (reals).
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < body.size() && std::isdigit(static_cast<unsigned char>(body[i]))) ++i;
    return i - from;
  };
  const std::size_t int_digits = digits();
  std::size_t frac_digits = 0;
  bool point = false, exponent = false;
  if (i < body.size() && body[i] == '.') {
    point = true;
    ++i;
    frac_digits = digits();
  }
  if (int_digits + frac_digits > 0 && i < body.size() && (body[i] == 'e' || body[i] == 'E')) {
    exponent = true;
    ++i;
    if (i < body.size() && (body[i] == '+' || body[i] == '-')) ++i;
    if (digits() == 0) return refuse("is not a number");
  }
  if (int_digits + frac_digits == 0 || i != body.size()) return refuse("is not a number");
  if (int_digits > 1 && body.front() == '0')
    return refuse("has a leading zero, read neither as octal nor as decimal",
                  std::string(expected_number(kind)) + ", without leading zeros");
  if (kind != NumberKind::real) {
    if (point || exponent) return refuse("is not a whole number");
    bool zero = body.find_first_not_of('0') == std::string_view::npos;
    if (kind == NumberKind::unsigned_integer && minus && !zero) return refuse("is negative");
    // Past the range: compared as long double, exact for 64-bit integers' decimal digits up to
    // 2^64 (long double holds 64 bits of mantissa on x86-64), and any longer text is past it.
    long double value = 0;
    const bool long_text = body.size() > 20;
    if (!long_text) {
      std::uint64_t u = 0;
      const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), u);
      value = ec == std::errc{} ? static_cast<long double>(u) : 1e30L;
      if (minus) value = -value;
    }
    if (long_text || value < lo || value > hi) {
      std::ostringstream range;
      range << "a whole number from " << static_cast<long long>(lo) << " to ";
      if (hi > static_cast<long double>(std::numeric_limits<long long>::max()))
        range << std::numeric_limits<std::uint64_t>::max();
      else
        range << static_cast<long long>(hi);
      return refuse("is out of range", range.str());
    }
    text = zero ? "0" : std::string(minus ? "-" : "") + std::string(body);
    return {};
  }
  double value = 0;
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), value);
  // The decimal magnitude, for an out-of-range result: where the first nonzero digit stands.
  const auto too_large = [&] {
    const std::string_view mantissa = body.substr(0, body.find_first_of("eE"));
    long long magnitude = 0;
    const std::size_t first = mantissa.find_first_not_of("0.");
    const std::size_t dot = std::min(mantissa.find('.'), mantissa.size());
    if (first != std::string_view::npos)
      magnitude = first < dot ? static_cast<long long>(dot - first)
                              : -static_cast<long long>(first - dot - 1);
    if (exponent) {
      const std::string_view e = body.substr(body.find_first_of("eE") + 1);
      long long ev = 0;
      const bool neg = !e.empty() && e.front() == '-';
      const std::string_view ed =
          (!e.empty() && (e.front() == '-' || e.front() == '+')) ? e.substr(1) : e;
      const auto r = std::from_chars(ed.data(), ed.data() + ed.size(), ev);
      if (r.ec != std::errc{}) ev = 100000;  // a huge exponent
      magnitude += neg ? -ev : ev;
    }
    return magnitude > 0;
  };
  const bool nonzero_digit =
      body.substr(0, body.find_first_of("eE")).find_first_of("123456789") != std::string_view::npos;
  if ((ec == std::errc::result_out_of_range && too_large()) || !std::isfinite(value))
    return refuse("is too large for a double", "a finite number, of magnitude below 1.7e308");
  if (ec == std::errc::result_out_of_range || (nonzero_digit && value == 0) ||
      (value != 0 && std::fabs(value) < std::numeric_limits<double>::min()))
    return refuse("is too small for a double: subnormal or underflow",
                  "0, or a magnitude above 2.3e-308");
  if (ec != std::errc{} || end != body.data() + body.size()) return refuse("is not a number");
  text = value == 0 ? "0" : std::string(minus ? "-" : "") + std::string(body);
  return {};
}

/// The CLI11 transform of a number of `kind` within [lo, hi] (integers: the type's range).
inline CLI::Validator strict_number(NumberKind kind,
                                    long double lo = std::numeric_limits<int>::min(),
                                    long double hi = std::numeric_limits<int>::max()) {
  return CLI::Validator(
      [kind, lo, hi](std::string& text) { return strict_number_problem(text, kind, lo, hi); }, "");
}

/// Installs strict_number on every option of `app` and its subcommands whose CLI11 type is a
/// number: INT (an int: every signed integer option of these programs is one), UINT (a
/// std::uint64_t) or FLOAT (a double), also for lists (each item). Call it once every option is
/// added; flags are left alone.
inline void strict_numbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_size_max() == 0) continue;  // a flag
    const std::string type = option->get_type_name();
    const std::string base = type.substr(0, type.find(':'));
    if (base == "INT")
      option->transform(strict_number(NumberKind::integer));
    else if (base == "UINT")
      option->transform(
          strict_number(NumberKind::unsigned_integer, 0,
                        static_cast<long double>(std::numeric_limits<std::uint64_t>::max())));
    else if (base == "FLOAT")
      option->transform(strict_number(NumberKind::real));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) strict_numbers(*sub);
}

/// A number as the messages print it: %g's shortest form ("1e-06", "0.7", "29").
inline std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// A range check of a number the strict transform let through, in words: "40 is out of range
/// (expected 0 .. 29)", "0 is out of range (expected > 0)". `lo`, `hi` may be infinite (no bound);
/// `open_lo`: the bound itself is refused.
inline CLI::Validator number_range(double lo, double hi, bool open_lo = false,
                                   const std::string& unit = "") {
  std::string expected;
  const std::string u = unit.empty() ? "" : " " + unit;
  if (std::isinf(hi))
    expected = (open_lo ? "> " : ">= ") + number_text(lo) + u;
  else if (std::isinf(lo))
    expected = "<= " + number_text(hi) + u;
  else
    expected = number_text(lo) + " .. " + number_text(hi) + u +
               (open_lo ? ", not " + number_text(lo) : "");
  return CLI::Validator(
      [lo, hi, open_lo, expected](std::string& text) -> std::string {
        double v = 0;
        std::istringstream in(text);
        in >> v;
        if (!in || !(in >> std::ws).eof())
          return "'" + printable(text) + "' is not a number (expected " + expected + ")";
        if (v < lo || v > hi || (open_lo && v == lo))
          return text + " is out of range (expected " + expected + ")";
        return {};
      },
      expected);
}
/// > 0, finite (the strict transform refuses inf).
inline CLI::Validator positive() {
  return number_range(0, std::numeric_limits<double>::infinity(), true);
}
/// >= 0.
inline CLI::Validator non_negative() {
  return number_range(0, std::numeric_limits<double>::infinity());
}

// ------------------------------------------------------------------ JSON (task files)
/// The number `j` of a task file as a `T` (int, std::uint64_t or double), refused as the
/// command line refuses it: a JSON boolean, string or null is not a number, 2.7 is not an int
/// (never truncated to 2), -1 is not unsigned, and a double must be finite and normal.
/// Throws collo::Error with `what` ("--tasks 'f.json': 'max_iter'") and the value.
template <class T>
T json_number(const nlohmann::json& j, const std::string& what) {
  const auto refuse = [&](const std::string& why, NumberKind kind) {
    throw collo::Error(what + " is " + printable(j.dump()) + " " + why + " (expected " +
                       expected_number(kind) + ")");
  };
  if constexpr (std::is_same_v<T, double>) {
    if (!j.is_number()) refuse("(not a number)", NumberKind::real);
    const double v = j.get<double>();
    if (!std::isfinite(v)) refuse("(not finite)", NumberKind::real);
    if (v != 0 && std::fabs(v) < std::numeric_limits<double>::min())
      refuse("(subnormal: too small for a double)", NumberKind::real);
    return v == 0 ? 0.0 : v;
  } else {
    constexpr NumberKind kind =
        std::is_unsigned_v<T> ? NumberKind::unsigned_integer : NumberKind::integer;
    if (!j.is_number_integer()) refuse("(not a whole number)", kind);
    if (j.is_number_unsigned()) {
      const auto u = j.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
        refuse("(out of range)", kind);
      return static_cast<T>(u);
    }
    const auto s = j.get<std::int64_t>();
    if (s < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
        (s > 0 &&
         static_cast<std::uint64_t>(s) > static_cast<std::uint64_t>(std::numeric_limits<T>::max())))
      refuse(s < 0 && std::is_unsigned_v<T> ? "(negative)" : "(out of range)", kind);
    return static_cast<T>(s);
  }
}

}  // namespace examples
