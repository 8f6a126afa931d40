// SPDX-License-Identifier: MIT
// --integrator bwe|radauK (collo::integrator_from_name).
#include <collo/integrators/integrator.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  collo_fuzz::refuse_only_with_collo_error(
      collo_fuzz::text_of(data, size), [](const std::string& t) {
        const collo::ButcherTableau tableau = collo::integrator_from_name(t);
        collo_fuzz::require(t == "bwe" || t.rfind("radau", 0) == 0);
        (void)tableau;
      });
  return 0;
}
