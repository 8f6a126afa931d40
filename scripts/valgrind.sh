#!/usr/bin/env bash
# One small Ipopt solve (the cart-pole, Radau-2, 10 nodes) under valgrind's memcheck: any
# invalid read or write, use of uninitialised memory or leak (definite or indirect) fails it.
# About 30 s; CI runs it after the tests (docs/reliability.md, "Sanitizers and valgrind").
#   COLLO_BUILD_DIR  the Release build with the cart-pole (default build; built here if missing)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

build_dir="${COLLO_BUILD_DIR:-build}"
program="${build_dir}/examples/cartpole/cartpole"

bash scripts/install-deps.sh
if [[ ! -x "${program}" ]]; then
  echo "+ cmake -S . -B ${build_dir} -DCMAKE_BUILD_TYPE=Release && cmake --build ${build_dir} --target cartpole"
  cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "${build_dir}" --target cartpole -j"${COLLO_JOBS:-2}"
fi

log="$(mktemp)"
trap 'rm -f "${log}"' EXIT
cmd=(valgrind --tool=memcheck --error-exitcode=86 --leak-check=full
  --show-leak-kinds=definite,indirect --errors-for-leak-kinds=definite,indirect
  "${program}" --integrator radau2 --nodes 10 --json)
echo "+ ${cmd[*]}"
rc=0
"${cmd[@]}" >"${log}" 2>&1 || rc=$?
# The program's JSON line, then memcheck's summary.
grep -E '^\{' "${log}" || true
grep -E '==[0-9]+== +(in use at exit|total heap usage|definitely lost|indirectly lost|All heap blocks|ERROR SUMMARY)' "${log}" || true
if [[ ${rc} -ne 0 ]]; then
  echo "valgrind: exit ${rc} (86: memcheck found errors); the whole log:" >&2
  cat "${log}" >&2
  exit "${rc}"
fi
grep -q '"status":"Solve_Succeeded"' "${log}" || { echo "valgrind: the solve did not succeed" >&2; exit 1; }
echo "valgrind: no errors"
