// SPDX-License-Identifier: MIT
// baleka simulate --plan FILE (parse_plan in examples/baleka/simulation/baleka_sim_csv.hpp).
#include <baleka/simulation/baleka_sim_csv.hpp>
#include <sstream>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  collo_fuzz::refuse_only_with_collo_error(
      collo_fuzz::text_of(data, size), [](const std::string& t) {
        std::istringstream in(t);
        const baleka::sim::Plan p = baleka::sim::parse_plan(in, "fuzz.csv");
        collo_fuzz::require(p.rows() >= 2 && p.x.rows() == p.rows() && p.x.cols() == 24 &&
                            int(p.phase.size()) == p.rows() && p.x.allFinite());
        for (int r = 1; r < p.rows(); ++r) collo_fuzz::require(p.t[r] > p.t[r - 1]);
      });
  return 0;
}
