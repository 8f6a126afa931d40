// SPDX-License-Identifier: MIT
// A sweep's results file, OUT/results.jsonl (read_journal in
// examples/baleka/studies/baleka_sweep_journal.hpp): what `baleka sweep` resumes from after a kill.
// The properties: fuzz/sweep_readers.cpp.
#include "fuzz_support.hpp"
#include "sweep_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  collo_fuzz::sweep_journal(collo_fuzz::text_of(data, size));
  return 0;
}
