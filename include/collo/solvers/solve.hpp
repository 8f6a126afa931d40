// SPDX-License-Identifier: MIT
#pragma once
// collo::solve: transcribe, solve the NLP with the back-end the options name, decode. Written
// once for every back-end: a back-end is a solve_nlp(nlp::SparseNlp&, const Options&) overload
// returning an NlpResult (solvers/ipopt.hpp, solvers/nlopt.hpp).
// Tutorial: docs/tutorial.md, step 1.

#include <concepts>
#include <source_location>

#include "collo/solution.hpp"
#include "collo/transcription/transcription.hpp"

namespace collo {

/// Options that name an NLP back-end: solve_nlp(nlp, options) exists for them.
template <class Options>
concept NlpBackendOptions = requires(nlp::SparseNlp& nlp, const Options& options) {
  { solve_nlp(nlp, options) } -> std::same_as<NlpResult>;
};

/// Transcribes and solves an optimal control problem with the back-end of `options`.
template <class Problem, NlpBackendOptions Options>
Solution solve(const Problem& problem, const Options& options,
               std::source_location where = std::source_location::current()) {
  // The options before the (possibly long) transcription, at the caller's line.
  if constexpr (requires { options.check(where); }) options.check(where);
  Transcription<Problem> transcription(problem);
  const NlpResult result = solve_nlp(transcription.nlp(), options);
  return transcription.decode(result);
}

}  // namespace collo
