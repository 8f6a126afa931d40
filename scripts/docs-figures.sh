#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates docs/figures/ (the 1.5 m/s run's main figures in docs/baleka.md) with the plotting
# script the program runs, at a small resolution.
#
#   bash scripts/docs-figures.sh              # runs the main job's pipeline into build/docs-run
#   bash scripts/docs-figures.sh RUN_DIR      # plots an existing 1.5 m/s pipeline directory
#   COLLO_PIPELINE="--no-search --seeds 0" bash scripts/docs-figures.sh   # a quicker pipeline
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

figures=states,torques,torque_speed,grf,contact_order,phase_plots
if [[ $# -ge 1 ]]; then
  run="$1"
else
  run=build/docs-run
  # shellcheck disable=SC2086
  build/examples/baleka/baleka pipeline --speed 1.5 --out "${run}" --overwrite \
    --no-plots --no-animation ${COLLO_PIPELINE:-}
fi
tmp="$(mktemp -d)"
trap 'rm -rf "${tmp}"' EXIT
echo "+ /usr/bin/python3 scripts/baleka_plots.py ${run} --out ${tmp}/figures --format png --dpi 75 --only ${figures} --no-animation"
/usr/bin/python3 scripts/baleka_plots.py "${run}" --out "${tmp}/figures" --format png --dpi 75 \
  --only "${figures}" --no-animation
mkdir -p docs/figures
cp "${tmp}"/figures/*.png docs/figures/
du -ch docs/figures/*.png | tail -1
