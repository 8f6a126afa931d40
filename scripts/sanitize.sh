#!/usr/bin/env bash
# Build the tests and examples under AddressSanitizer + UndefinedBehaviorSanitizer in a second
# build folder and run the test suite there; any report fails (docs/reliability.md, "Sanitizers and valgrind").
#   COLLO_JOBS           parallel build jobs (default 2)
#   COLLO_SANITIZE_DIR   build directory (default build-asan)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs="${COLLO_JOBS:-2}"
build_dir="${COLLO_SANITIZE_DIR:-build-asan}"

bash scripts/install-deps.sh

# Two test executables are not built here, to keep CI within 30 minutes (their compile is 420 s
# of the pass's CPU): `mechanics`, whose derivative code every Baleka test runs (the Baleka model
# is written with collo/mechanics), and `examples`, whose cart-pole and cart-pendulum solves the
# programs' cli: tests run under the sanitizers too. docs/reliability.md, "Which tests run twice".
skipped_executables="mechanics;examples"
# The tutorial's eight programs (examples/tutorial, COLLO_BUILD_TUTORIAL) are not built here
# either: 150 s of compile for small solves whose library code (the Ipopt adapter, mechanics,
# contact, restarts, stitch) the Baleka and cli: tests run sanitized; they run in the Release
# pass. Their NLopt solve (step 8) is sanitized nowhere, as the skipped `examples` one was not.

# -O1: ASan's own advice, and a shorter build than -O2; -g1 (line tables) for the reports' stack
# traces. No NDEBUG: Eigen's index asserts stay on. No benchmarks: their smoke run is in the
# Release pass. UBSan without its null and alignment checks: they instrument every reference
# binding and member access of the dual-number code and double the compile (cartpole.cpp: 76 s
# with them, 38 s without, 36 s under ASan alone); a load through a null pointer still stops the
# run as ASan's SEGV report, and Eigen's own asserts check its fixed-size types' alignment.
# docs/reliability.md, "The sanitizer build".
echo "+ cmake -S . -B ${build_dir} -DCOLLO_SANITIZE=address,undefined -DCOLLO_NO_SANITIZE=alignment,null (-O1 -g1, no benchmarks)"
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DCOLLO_SANITIZE=address,undefined \
  -DCOLLO_NO_SANITIZE=alignment,null \
  -DCOLLO_BUILD_TESTS=ON -DCOLLO_BUILD_EXAMPLES=ON -DCOLLO_BUILD_BENCHMARKS=OFF \
  "-DCOLLO_SKIP_TEST_EXECUTABLES=${skipped_executables}" -DCOLLO_BUILD_TUTORIAL=OFF >/dev/null
echo "+ cmake --build ${build_dir} -j${jobs}"
cmake --build "${build_dir}" -j"${jobs}"

# Every report ends the process with exit code 86: never 1 or 2, which the command-line tests
# expect from a solver failure or bad input, so a report cannot pass as one.
supp="$(pwd)/tests/sanitizers/lsan.supp"
export ASAN_OPTIONS="halt_on_error=1:exitcode=86:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:exitcode=86:print_stacktrace=1"
export LSAN_OPTIONS="exitcode=86:suppressions=${supp}:print_suppressions=0"

# Run once only, in the Release pass (scripts/test.sh); why each: docs/reliability.md, "Sanitizers and valgrind".
excluded=(
  # Python and Chromium only: no collo code runs in them.
  '^visuals:(plots|bad_input|browser)$'
  # Five high drops and a stitch of the program, then the plots in Python: 463 s under ASan
  # (12 s in Release). The same solves run under ASan in baleka_tests and the cli: tests.
  '^visuals:program$'
  # The slowest solve under ASan (405 s on 2 shared cores; 8.6 s in Release). Its transition
  # and stitch code runs under ASan in "acceleration and deceleration stitch with the gait"
  # (1.5 m/s, 158 s), and its 4.0 m/s gait in "4.0 m/s half gait runs".
  '^baleka_tests:Baleka 4\.0 m/s: acceleration with two strides'
  # Forward dynamics' finite differences over a whole Baleka NLP: 11 s in Release, over 5 minutes
  # under ASan. The same component's derivatives run sanitized in transcription's
  # forward_dynamics tests (a two-link arm and the two-rod chain, every mesh kind).
  '^baleka_tests:Baleka NLP in the forward-dynamics form matches finite differences$'
  # Whole pipelines run 15 and 3 times (the kill and determinism tests): their solves run under
  # ASan in baleka_tests and the cli: tests; what these add is process and file handling.
  '^reliability:'
  # Consumers build collo without sanitizers (never put on them): packaging, not memory.
  '^downstream:'
  # baleka sweep's runs (docs/sweep.md): about 30 small study tasks and mpirun; their solves run under
  # ASan in baleka_tests, their input checks in the cli:baleka-sweep-* tests; what they add is
  # process, MPI and file handling, and their 15 s task timeout is sized for Release.
  '^sweep:'
  # 2,600 launches of the program under --check-only (issue 32's hostile-number table): over 300 s
  # under ASan, 45 s in Release (test.sh runs it). The parser it drives runs sanitized in
  # parsers:strict*, and every option's check in the cli: tests.
  '^cli:hostile-numbers$'
  # Six real solves to read their stdout as JSON (80 s under ASan): what it adds is where text
  # goes; the solves run sanitized in baleka_tests.
  '^cli:json-stdout$'
  # Runs under an address-space limit (ulimit -v, --memory-limit; docs/reliability.md, "Bounded
  # resources"): AddressSanitizer maps terabytes of shadow memory at its start, and its
  # documentation says it does not support ulimit -v, so these can only run unsanitized.
  '^cli:(baleka-gait-ulimit-v|baleka-gait-memory-limit|cartpole-limits-with-room|cartpole-memory-limit-.*)$'
)
exclude="$(IFS='|'; echo "${excluded[*]}")"
echo "+ ctest --test-dir ${build_dir} --output-on-failure -j2 --timeout 900 -E '${exclude}'"
ctest --test-dir "${build_dir}" --output-on-failure --no-tests=error -j2 --timeout 900 \
  -E "${exclude}"
