// SPDX-License-Identifier: MIT
// A sweep's task file, `baleka sweep --tasks FILE` (read_task_json in
// examples/baleka/studies/baleka_sweep_grid.hpp), then the grid's checks and its tasks. The
// properties: fuzz/sweep_readers.cpp.
#include "fuzz_support.hpp"
#include "sweep_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  collo_fuzz::sweep_tasks(collo_fuzz::text_of(data, size));
  return 0;
}
