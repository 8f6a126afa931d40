// SPDX-License-Identifier: MIT
#pragma once

// collo::Integrator: what collo's collocation code needs from an integrator type.
//
// An integrator is a type with a compile-time stage count and a Butcher tableau:
//
//     struct MyScheme {
//       static constexpr int stages = 2;                    // compile-time, >= 1
//       static const collo::ButcherTableau& tableau();      // valid for the whole program
//     };
//
// collo::RadauIIA<K> and collo::BackwardEuler model it. The transcription code is written once
// against the tableau (x at stage p = x at interval start + h * sum_j A(p, j) * xdot_j), so any
// type that models the concept can be used; the stage count sizes the per-interval variables at
// compile time. When the scheme is picked at run time (a command-line option, a config file) use
// integrator_from_name("radau3") instead, which returns the tableau itself.
//
// Example
// -------
//     template <collo::Integrator I>
//     void print_nodes() {
//       const collo::ButcherTableau& t = collo::tableau_of<I>();
//       for (int i = 0; i < I::stages; ++i) std::printf("%g\n", t.c(i));
//     }
//     print_nodes<collo::RadauIIA<3>>();
//     collo::ButcherTableau t = collo::integrator_from_name(argv[1]);  // "bwe", "radau2", ...
//
// WARNINGs
// --------
// 1. The concept checks that I::stages is a constant expression >= 1 and that I::tableau()
//    returns const ButcherTableau&; it cannot check at compile time that tableau().stages equals
//    I::stages. Types written by hand must keep the two in step.
// 2. integrator_from_name() accepts lower-case names only, without spaces or leading zeros
//    ("radau3", not "Radau3", "radau 3" or "radau03"); "radau1" and "bwe" are the same tableau.
// Tutorial: docs/tutorial.md, step 3.

#include "collo/error.hpp"
#include "collo/integrators/butcher_tableau.hpp"
#include "collo/integrators/radau_iia.hpp"

#include <charconv>
#include <concepts>
#include <source_location>
#include <string>
#include <string_view>
#include <type_traits>

namespace collo {

/// @brief A compile-time integrator: `I::stages` (constant int >= 1) and
/// `I::tableau()` returning `const ButcherTableau&`.
template <class I>
concept Integrator = requires {
  // A static constant, not a data member (ButcherTableau::stages must not match: GCC reports a
  // hard error rather than a substitution failure for the integral_constant check below).
  requires std::is_same_v<decltype(I::stages), const int>;
  typename std::integral_constant<int, I::stages>;
  requires I::stages >= 1;
  { I::tableau() } -> std::same_as<const ButcherTableau&>;
};

/// The tableau of integrator type I (same as I::tableau()).
template <Integrator I>
[[nodiscard]] inline const ButcherTableau& tableau_of() {
  return I::tableau();
}

/// The tableau of an integrator object's type, for code that holds an instance.
template <Integrator I>
[[nodiscard]] inline const ButcherTableau& tableau_of(const I&) {
  return I::tableau();
}

/// @brief The tableau named by a string: "bwe" or "radauK" with K = 1..radau_max_stages.
/// @throws collo::Error naming the string, the accepted names and the caller's line.
[[nodiscard]] inline ButcherTableau integrator_from_name(
    std::string_view name, std::source_location where = std::source_location::current()) {
  if (name == "bwe") return radau_iia(1);
  constexpr std::string_view prefix = "radau";
  if (name.starts_with(prefix)) {
    const std::string_view digits = name.substr(prefix.size());
    int K = 0;
    const char* first = digits.data();
    const char* last = digits.data() + digits.size();
    const auto [ptr, ec] = std::from_chars(first, last, K);
    const bool ok = !digits.empty() && digits.front() != '0' && ec == std::errc{} && ptr == last &&
                    K >= 1 && K <= radau_max_stages;
    if (ok) return radau_iia(K);
  }
  detail::throw_error("unknown integrator '" + std::string(name) +
                          "' (expected bwe or radauK with K = 1.." +
                          std::to_string(radau_max_stages) + ")",
                      where);
}

static_assert(Integrator<BackwardEuler>);
static_assert(Integrator<RadauIIA<radau_max_stages>>);

}  // namespace collo
