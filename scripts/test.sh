#!/usr/bin/env bash
# Configure, build and run every collo test (Catch2 unit tests + downstream consumer tests).
#   COLLO_JOBS   parallel build jobs (default 2)
#   COLLO_BUILD_DIR  build directory (default build)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs="${COLLO_JOBS:-2}"
build_dir="${COLLO_BUILD_DIR:-build}"

bash scripts/install-deps.sh

echo "+ cmake -S . -B ${build_dir} -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_TESTS=ON"
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_TESTS=ON
echo "+ cmake --build ${build_dir} -j${jobs}"
cmake --build "${build_dir}" -j"${jobs}"

echo "+ ctest --test-dir ${build_dir} --output-on-failure -j2"
status=0
ctest --test-dir "${build_dir}" --output-on-failure --no-tests=error -j2 || status=$?
exit "${status}"
