#!/usr/bin/env bash
# Re-solves every Baleka II result that docs/baleka.md reports (validation tasks, the low drop's
# impact against N, gaits, transitions and full-rotation stitches at 0.5, 1.5 and 4.0 m/s, eq. 8's
# printed rotor for comparison, the touchdown limits), writing one log per run into
# ${COLLO_RESULTS:-build/baleka-results}/. Needs a built build/examples/baleka/baleka.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bk=build/examples/baleka/baleka
out="${COLLO_RESULTS:-build/baleka-results}"
mkdir -p "${out}"
run() {  # run NAME ARGS...: the command, its output and its wall time into NAME.log
  local name=$1
  shift
  local start=$SECONDS
  echo "+ baleka $*" | tee "${out}/${name}.log"
  "${bk}" "$@" >>"${out}/${name}.log" 2>&1 || echo "(exit $?)" >>"${out}/${name}.log"
  echo "wall ${name}: $((SECONDS - start)) s" | tee -a "${out}/${name}.log"
}
for task in high-drop low-drop leg-rotation; do
  run "${task}" "${task}" --no-plots --no-animation
  run "${task}-bwe" "${task}" --integrator bwe --nodes 40 --no-plots --no-animation
done
for n in 10 30 40 50; do run "low-drop-N${n}" low-drop --nodes "${n}" --no-plots --no-animation; done
run low-drop-bwe-N20 low-drop --integrator bwe --nodes 20 --no-plots --no-animation
for v in 0.5 1.5 4; do
  run "stitch-${v}" stitch --speed "${v}" --out "${out}/stitch-${v}" --overwrite
  run "gait-printed-${v}" gait --speed "${v}" --schedule dissertation --rotor-inertia printed
  for limit in "--touchdown-speed 0.5" "--touchdown-speed 0.3" "--grf-rate 40000" "--grf-rate 20000"; do
    # shellcheck disable=SC2086
    run "gait-${v}${limit// /}" gait --speed "${v}" --schedule dissertation ${limit}
  done
done
