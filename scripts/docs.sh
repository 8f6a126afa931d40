#!/usr/bin/env bash
# Build the API reference of include/collo/ with Doxygen (docs/Doxyfile.in) into
# ${COLLO_BUILD_DIR:-build}/docs/html. Fails when a public symbol is undocumented or a doc
# comment is broken: Doxygen's warnings are errors (WARN_AS_ERROR).
#   COLLO_BUILD_DIR  build directory (default build; configured if it is not yet)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${COLLO_BUILD_DIR:-build}"

bash scripts/install-deps.sh

echo "+ cmake -S . -B ${build_dir} -DCMAKE_BUILD_TYPE=Release"
cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release >/dev/null
echo "+ cmake --build ${build_dir} --target docs"
cmake --build "${build_dir}" --target docs
echo "docs: API reference in ${build_dir}/docs/html/index.html"
