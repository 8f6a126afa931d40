// SPDX-License-Identifier: MIT
#pragma once
// How a family of policies provides its own dynamics rows, so that the transcription stays
// generic: if
//
//   dynamics_rows(const Policy&, const VariableLayout&) -> std::unique_ptr<nlp::Component>
//
// is found by argument-dependent lookup (declared in the policy's namespace, next to the policy,
// as mechanics::LagrangianSystem does), the transcription uses the component it
// returns for the rows r = 0 of points 1..N K, one row per entry of r, starting at each point's
// first row; otherwise it differentiates the policy's whole residual at each point with AD. The
// component must give the same values as the policy's residual. It serves the lifted
// formulation (formulation.hpp): a first-order policy transcribed in the differential one has no
// dynamics rows, its f is differentiated inside the defects (differential_defects.hpp).

#include <concepts>
#include <memory>

#include "collo/nlp/component.hpp"
#include "collo/transcription/layout.hpp"

namespace collo {

template <class Policy>
concept ProvidesDynamicsRows = requires(const Policy& policy, const VariableLayout& layout) {
  { dynamics_rows(policy, layout) } -> std::same_as<std::unique_ptr<nlp::Component>>;
};

}  // namespace collo
