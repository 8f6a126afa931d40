// SPDX-License-Identifier: MIT
// baleka simulate --commands FILE (parse_commands in
// examples/baleka/simulation/baleka_sim_csv.hpp).
#include <baleka/simulation/baleka_sim_csv.hpp>
#include <sstream>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  collo_fuzz::refuse_only_with_collo_error(
      collo_fuzz::text_of(data, size), [](const std::string& t) {
        std::istringstream in(t);
        const baleka::sim::Commands c = baleka::sim::parse_commands(in, "fuzz.csv");
        // Accepted: >= 2 rows, every table the same length, finite numbers, time increasing.
        collo_fuzz::require(c.rows() >= 2 && c.position.rows() == c.rows() &&
                            c.torque.rows() == c.rows() && int(c.phase.size()) == c.rows());
        collo_fuzz::require(c.position.allFinite() && c.velocity.allFinite() &&
                            c.torque.allFinite() && c.t.allFinite());
        for (int r = 1; r < c.rows(); ++r) collo_fuzz::require(c.t[r] > c.t[r - 1]);
      });
  return 0;
}
