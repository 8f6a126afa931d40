#!/usr/bin/env bash
# Build the libFuzzer targets (fuzz/) with Debian's clang and run each for a fixed time from a
# copy of its seed corpus fuzz/corpus/<target> (the repository is never written).
# Any crash, sanitizer report or escaped exception fails the script and prints the input.
#   COLLO_JOBS          parallel build jobs (default 2)
#   COLLO_FUZZ_DIR      build directory (default build-fuzz)
#   COLLO_FUZZ_SECONDS  seconds per target (default 5: 7 targets, the phase under 90 s with its build)
#   COLLO_FUZZ_TARGETS  targets to run (default: all of fuzz/*.fuzz.cpp)
# docs/reliability.md, "Fuzzed parsers".
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs="${COLLO_JOBS:-2}"
build_dir="${COLLO_FUZZ_DIR:-build-fuzz}"
seconds="${COLLO_FUZZ_SECONDS:-5}"
# clang 14 (Debian 12's default clang) cannot compile std::source_location from libstdc++ 12
# (it lacks __builtin_source_location, clang >= 15 has it): clang 16 is Debian 12's newest.
cxx="${COLLO_FUZZ_CXX:-clang++-16}"
if [[ -n "${COLLO_FUZZ_TARGETS:-}" ]]; then
  read -r -a targets <<<"${COLLO_FUZZ_TARGETS}"
else
  targets=()
  for f in fuzz/*.fuzz.cpp; do targets+=("$(basename "$f" .fuzz.cpp)"); done
fi

bash scripts/install-deps.sh

echo "+ cmake -S . -B ${build_dir} -DCMAKE_CXX_COMPILER=${cxx} -DCOLLO_BUILD_FUZZERS=ON (tests, examples, benchmarks off)"
cmake -S . -B "${build_dir}" -DCMAKE_CXX_COMPILER="${cxx}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCOLLO_BUILD_FUZZERS=ON -DCOLLO_BUILD_TESTS=OFF -DCOLLO_BUILD_EXAMPLES=OFF \
  -DCOLLO_BUILD_BENCHMARKS=OFF >/dev/null
echo "+ cmake --build ${build_dir} -j${jobs}"
cmake --build "${build_dir}" -j"${jobs}"

work="$(mktemp -d)"
trap 'rm -rf "${work}"' EXIT
# A UBSan report must stop the run as a crash, and print where.
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export ASAN_OPTIONS="detect_leaks=1"
status=0
for t in "${targets[@]}"; do
  [[ -d "fuzz/corpus/${t}" ]] || { echo "fuzz: no seed corpus fuzz/corpus/${t}" >&2; exit 1; }
  cp -r "fuzz/corpus/${t}" "${work}/${t}"
  mkdir -p "${work}/${t}-artifacts"
  echo "+ fuzz_${t} -max_total_time=${seconds} (corpus: a copy of fuzz/corpus/${t})"
  rc=0
  "${build_dir}/fuzz/fuzz_${t}" -max_total_time="${seconds}" -print_final_stats=1 \
    -artifact_prefix="${work}/${t}-artifacts/" "${work}/${t}" >"${work}/${t}.log" 2>&1 || rc=$?
  runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "${work}/${t}.log")"
  grown="$(find "${work}/${t}" -type f | wc -l)"
  if [[ ${rc} -ne 0 ]]; then
    status=1
    echo "fuzz: ${t} FAILED (exit ${rc}); its log:" >&2
    grep -v -E '^#[0-9]+' "${work}/${t}.log" | tail -n 60 >&2 || true
    mkdir -p "${build_dir}/findings/${t}"
    for a in "${work}/${t}-artifacts/"*; do
      [[ -f "$a" ]] || continue
      cp "$a" "${build_dir}/findings/${t}/"
      echo "fuzz: ${t} input ${build_dir}/findings/${t}/$(basename "$a") (replay: ${build_dir}/fuzz/fuzz_${t} FILE; make it a test in tests/parsers/parsers.test.cpp):" >&2
      od -A d -c "$a" | head -n 20 >&2 || true
    done
  else
    echo "fuzz: ${t} ok: ${runs:-?} executions in ${seconds} s, corpus $(find "fuzz/corpus/${t}" -type f | wc -l) -> ${grown} inputs"
  fi
done
exit "${status}"
