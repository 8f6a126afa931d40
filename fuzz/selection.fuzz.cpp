// SPDX-License-Identifier: MIT
// baleka pipeline --select (examples/baleka/report/baleka_selection.hpp).
#include <baleka/report/baleka_selection.hpp>
#include <cmath>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  collo_fuzz::refuse_only_with_collo_error(
      collo_fuzz::text_of(data, size), [](const std::string& t) {
        const baleka::Selection s = baleka::Selection::parse(t);
        // Accepted: at least one category, each A-H, with a finite weight >= 0.
        collo_fuzz::require(!s.weights.empty());
        for (const auto& [category, weight] : s.weights)
          collo_fuzz::require(category >= 'A' && category <= 'H' && std::isfinite(weight) &&
                              weight >= 0);
        (void)s.describe();
      });
  return 0;
}
