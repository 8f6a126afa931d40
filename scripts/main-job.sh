#!/usr/bin/env bash
# The main job: build the Baleka II example and run its whole locomotion pipeline at 1.5 m/s
# (contact-order search, Radau-2 transfer, seeded restarts, best-solution selection,
# acceleration, deceleration, stitching, 1 kHz controller export), writing out/.
#   COLLO_JOBS      parallel build jobs (default 2)
#   COLLO_OUT       output directory (default out; replaced if it exists)
#   COLLO_PIPELINE  extra options for `baleka pipeline` (see build/examples/baleka/baleka pipeline --help)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs="${COLLO_JOBS:-2}"
out="${COLLO_OUT:-out}"

bash scripts/install-deps.sh

echo "+ cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_EXAMPLES=ON"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_EXAMPLES=ON
echo "+ cmake --build build --target baleka -j${jobs}"
cmake --build build --target baleka -j"${jobs}"

# shellcheck disable=SC2086
echo "+ build/examples/baleka/baleka pipeline --speed 1.5 --out ${out} --overwrite ${COLLO_PIPELINE:-}"
# shellcheck disable=SC2086
build/examples/baleka/baleka pipeline --speed 1.5 --out "${out}" --overwrite ${COLLO_PIPELINE:-}
for f in gait.csv acceleration.csv deceleration.csv stitched.csv commands.csv summary.json; do
  if [[ ! -s "${out}/${f}" ]]; then
    echo "main-job: the pipeline did not write ${out}/${f}" >&2
    exit 1
  fi
done
echo "main-job: outputs in ${out}/ (commands.csv is the 1 kHz controller trajectory)"
if [[ -f "${out}/animation.html" ]]; then
  echo "main-job: plots in ${out}/plots/, the animation in ${out}/animation.html (open it in a browser)"
fi
