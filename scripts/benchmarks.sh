#!/usr/bin/env bash
# The benchmark suite (docs/benchmarks.md): builds the benchmarks (Release, in build/), runs them
# with JSON output into build/bench-results/, runs each Baleka II gait solve on its own under
# /usr/bin/time -v (peak memory), times a fresh configure, build and ctest and the compile of each
# example and of the tests, then regenerates the generated tables of docs/benchmarks.md
# (scripts/benchmarks_report.py; the hand-written text stays). Takes one to two hours on 2 cores;
# run it on an otherwise idle machine.
#
#   bash scripts/benchmarks.sh
#
#   COLLO_JOBS             parallel build jobs (default 2)
#   COLLO_BUILD_DIR        build directory (default build)
#   COLLO_BENCH_OUT        results directory (default <build dir>/bench-results)
#   COLLO_BENCH_STEPS      steps to run, any of: eval solve baleka compile (default: all four);
#                          the report always runs and rewrites only the sections it has data for
#   COLLO_BENCH_MIN_TIME   --benchmark_min_time of the evaluation and cart solve runs (default 0.5)
#   COLLO_BENCH_SOLVE_FILTER  --benchmark_filter of the cart solves (default: all of them)
#   COLLO_BENCH_ARGS       extra arguments for every benchmark program (e.g.
#                          --collo_lbfgs_max_seconds=30)
#   COLLO_BENCH_GAITS      the Baleka gait solves, each one process (default: bwe/N:100/ipopt
#                          radau2/N:50/ipopt radau2/N:50/ipopt-lbfgs; the last can take 15 min)
#   COLLO_BENCH_DOCS       the file to regenerate (default docs/benchmarks.md)
#
# Exit status: 0 when every step ran and every benchmark succeeded; 1 when a benchmark reported a
# failure (a solver that did not succeed: listed at the end and in the tables) or a step failed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs="${COLLO_JOBS:-2}"
build_dir="${COLLO_BUILD_DIR:-build}"
out="${COLLO_BENCH_OUT:-${build_dir}/bench-results}"
steps="${COLLO_BENCH_STEPS:-eval solve baleka compile}"
min_time="${COLLO_BENCH_MIN_TIME:-0.5}"
docs="${COLLO_BENCH_DOCS:-docs/benchmarks.md}"
# shellcheck disable=SC2206
extra_args=(${COLLO_BENCH_ARGS:-})
bin="${build_dir}/benchmarks"

for step in ${steps}; do
  case "${step}" in
    eval | solve | baleka | compile) ;;
    *)
      echo "benchmarks: unknown step '${step}' in COLLO_BENCH_STEPS (expected eval solve baleka compile)" >&2
      exit 2
      ;;
  esac
done
wants() { [[ " ${steps} " == *" $1 "* ]]; }

bash scripts/install-deps.sh

# /usr/bin/time (Debian package 'time') for peak memory; installed like install-deps.sh does.
if wants baleka && [[ ! -x /usr/bin/time ]]; then
  sudo=()
  [[ "$(id -u)" -eq 0 ]] || sudo=(sudo)
  echo "benchmarks: installing the Debian package 'time' (/usr/bin/time)"
  if ! DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y --no-install-recommends time; then
    echo "benchmarks: could not install 'time'; peak memory from getrusage (python3) instead" >&2
  fi
fi

mkdir -p "${out}"
status_file="${out}/status.tsv"
touch "${status_file}"
failed=()

# note_status STEP PROGRAM EXIT_CODE: the last exit code of each program, for the report.
note_status() {
  awk -F'\t' -v step="$1" -v program="$2" '!($1 == step && $2 == program)' "${status_file}" \
    >"${status_file}.tmp"
  printf '%s\t%s\t%s\n' "$1" "$2" "$3" >>"${status_file}.tmp"
  mv "${status_file}.tmp" "${status_file}"
  if [[ "$3" -ne 0 ]]; then failed+=("$1/$2 (exit $3)"); fi
}

# environment STEP: the machine and versions the step ran with, and the command of the run.
environment() {
  local blas
  blas="$(update-alternatives --query libblas.so.3-x86_64-linux-gnu 2>/dev/null |
    sed -n 's/^Value: //p' || true)"
  COLLO_ENV_STEP="$1" COLLO_ENV_BLAS="${blas}" COLLO_ENV_JOBS="${jobs}" \
    COLLO_ENV_MIN_TIME="${min_time}" COLLO_ENV_STEPS="${steps}" \
    python3 - "${out}/$1.environment.json" <<'EOF'
import json, os, platform, subprocess, sys, time

def run(*cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""

def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"

def mem_gib():
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal:"):
                return round(int(line.split()[1]) / 1024 / 1024, 1)
    except OSError:
        pass
    return None

def os_name():
    try:
        for line in open("/etc/os-release"):
            if line.startswith("PRETTY_NAME="):
                return line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    return platform.platform()

def deb(package):
    return run("dpkg-query", "-W", "-f=${Version}", package)

env = {
    "step": os.environ["COLLO_ENV_STEP"],
    "date": time.strftime("%Y-%m-%d %H:%M %Z"),
    "command": "bash scripts/benchmarks.sh",
    "steps": os.environ["COLLO_ENV_STEPS"],
    "jobs": os.environ["COLLO_ENV_JOBS"],
    "min_time": os.environ["COLLO_ENV_MIN_TIME"],
    "nproc": run("nproc"),
    "cpu": cpu_model(),
    "memory_gib": mem_gib(),
    "os": os_name(),
    "load_average": open("/proc/loadavg").read().split()[:3] if os.path.exists("/proc/loadavg") else [],
    "gxx": run("g++", "-dumpfullversion"),
    "cmake": (run("cmake", "--version").splitlines() or [""])[0].replace("cmake version ", ""),
    "eigen": run("pkg-config", "--modversion", "eigen3"),
    "ipopt": run("pkg-config", "--modversion", "ipopt"),
    "mumps": deb("libmumps-seq-5.5"),
    "nlopt": run("pkg-config", "--modversion", "nlopt"),
    "benchmark": deb("libbenchmark-dev"),
    "blas": os.environ["COLLO_ENV_BLAS"],
    "commit": run("git", "rev-parse", "--short", "HEAD"),
    "dirty": bool(run("git", "status", "--porcelain", "--untracked-files=no")),
}
json.dump(env, open(sys.argv[1], "w"), indent=2)
EOF
}

# peak_memory OUT_FILE COMMAND...: runs COMMAND, writing /usr/bin/time -v's report to OUT_FILE.
peak_memory() {
  local file="$1"
  shift
  if [[ -x /usr/bin/time ]]; then
    /usr/bin/time -v -o "${file}" "$@"
  else
    python3 - "${file}" "$@" <<'EOF'
import resource, subprocess, sys, time
start = time.monotonic()
code = subprocess.run(sys.argv[2:]).returncode
wall = time.monotonic() - start
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
with open(sys.argv[1], "w") as f:
    f.write(f"\tCommand being timed: \"{' '.join(sys.argv[2:])}\"\n")
    f.write(f"\tElapsed (wall clock) time (h:mm:ss or m:ss): {int(wall // 60)}:{wall % 60:05.2f}\n")
    f.write(f"\tMaximum resident set size (kbytes): {peak}\n")
    f.write(f"\tExit status: {code}\n")
sys.exit(code)
EOF
  fi
}

# run_benchmark STEP PROGRAM JSON ARGS...: one benchmark program, its JSON into OUT/JSON.
run_benchmark() {
  local step="$1" program="$2" json="$3"
  shift 3
  local cmd=("${bin}/${program}" "--benchmark_out=${out}/${json}" --benchmark_out_format=json
    "$@" "${extra_args[@]}")
  echo "+ ${cmd[*]}"
  echo "${cmd[*]}" >>"${out}/${step}.commands.txt"
  local rc=0
  rm -f "${out}/${json}"
  "${cmd[@]}" || rc=$?
  note_status "${step}" "${json}" "${rc}"
}

if wants eval || wants solve || wants baleka; then
  echo "+ cmake -S . -B ${build_dir} -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_BENCHMARKS=ON"
  cmake -S . -B "${build_dir}" -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_BENCHMARKS=ON
  targets=()
  if wants eval; then targets+=(bench_eval bench_baleka); fi
  if wants solve; then targets+=(bench_solve); fi
  if wants baleka && ! wants eval; then targets+=(bench_baleka); fi
  echo "+ cmake --build ${build_dir} --target ${targets[*]} -j${jobs}"
  cmake --build "${build_dir}" --target "${targets[@]}" -j"${jobs}"
fi

if wants eval; then
  : >"${out}/eval.commands.txt"
  environment eval
  run_benchmark eval bench_eval eval.json --benchmark_min_time="${min_time}"
  run_benchmark eval bench_baleka baleka_eval.json --benchmark_min_time="${min_time}" \
    '--benchmark_filter=^eval/'
fi

if wants solve; then
  : >"${out}/solve.commands.txt"
  environment solve
  run_benchmark solve bench_solve solve.json --benchmark_min_time="${min_time}" \
    "--benchmark_filter=${COLLO_BENCH_SOLVE_FILTER:-^solve/}"
fi

if wants baleka; then
  : >"${out}/baleka.commands.txt"
  environment baleka
  # shellcheck disable=SC2206
  gaits=(${COLLO_BENCH_GAITS:-bwe/N:100/ipopt radau2/N:50/ipopt radau2/N:50/ipopt-lbfgs})
  for gait in "${gaits[@]}"; do
    slug="gait-${gait//[\/:]/-}"
    rm -f "${out}/${slug}.json" "${out}/${slug}.time"  # never report an earlier run's result
    cmd=("${bin}/bench_baleka" "--benchmark_filter=^baleka_gait/${gait}(/|\$)"
      "--benchmark_out=${out}/${slug}.json" --benchmark_out_format=json "${extra_args[@]}")
    echo "+ /usr/bin/time -v ${cmd[*]}"
    echo "/usr/bin/time -v ${cmd[*]}" >>"${out}/baleka.commands.txt"
    rc=0
    peak_memory "${out}/${slug}.time" "${cmd[@]}" || rc=$?
    note_status baleka "${slug}.json" "${rc}"
  done
fi

if wants compile; then
  # A fresh build directory, so that nothing is cached; the whole build first (what CI does),
  # then each program or the tests again alone after deleting their object files.
  environment compile
  compile_dir="${build_dir}-compile-times"
  timings="${out}/compile.tsv"
  : >"${timings}"
  printf 'configure + build + ctest in a fresh %s, -j%s\n' "${compile_dir}" "${jobs}" \
    >"${out}/compile.commands.txt"
  # timed NAME COMMAND...: appends NAME, wall milliseconds and exit code to compile.tsv.
  timed() {
    local name="$1"
    shift
    echo "+ $*"
    local start end rc=0
    start="$(date +%s%N)"
    "$@" || rc=$?
    end="$(date +%s%N)"
    printf '%s\t%s\t%s\n' "${name}" "$(((end - start) / 1000000))" "${rc}" >>"${timings}"
    return "${rc}"
  }
  rm -rf "${compile_dir}"
  rc=0
  timed configure cmake -S . -B "${compile_dir}" -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_TESTS=ON \
    -DCOLLO_BUILD_EXAMPLES=ON -DCOLLO_BUILD_BENCHMARKS=ON >/dev/null || rc=$?
  if [[ "${rc}" -eq 0 ]]; then
    timed build cmake --build "${compile_dir}" -j"${jobs}" || rc=$?
  fi
  if [[ "${rc}" -eq 0 ]]; then
    timed ctest ctest --test-dir "${compile_dir}" --output-on-failure --no-tests=error -j2 || rc=$?
    note_status compile ctest "${rc}"
    rc=0
    # One program at a time: its own object files and those of the project's libraries it links
    # (collo is header-only; the Baleka programs link the example's baleka_problem).
    for target in cartpole cartpendulum baleka bench_eval bench_solve bench_baleka; do
      dir="$(find "${compile_dir}" -type d -name "${target}.dir" | head -n 1)"
      [[ -n "${dir}" ]] || continue
      find "${dir}" -name '*.o' -delete
      if [[ "${target}" == baleka || "${target}" == bench_baleka ]]; then
        for library in baleka_problem baleka_cli; do
          find "${compile_dir}" -type d -name "${library}.dir" -exec find {} -name '*.o' -delete \;
        done
        find "${compile_dir}" -name libbaleka_problem.a -delete
      fi
      timed "target:${target}" cmake --build "${compile_dir}" --target "${target}" -j"${jobs}" \
        >/dev/null || rc=$?
    done
    # The tests: every object file under tests/, rebuilt by the whole build (nothing else is stale).
    find "${compile_dir}/tests" -name '*.o' -delete
    timed tests cmake --build "${compile_dir}" -j"${jobs}" >/dev/null || rc=$?
  fi
  note_status compile build "${rc}"
fi

echo "+ python3 scripts/benchmarks_report.py --results ${out} --docs ${docs}"
rc=0
python3 scripts/benchmarks_report.py --results "${out}" --docs "${docs}" || rc=$?
if [[ "${rc}" -ne 0 ]]; then failed+=("report (exit ${rc})"); fi

if [[ ${#failed[@]} -gt 0 ]]; then
  echo "benchmarks: results in ${out}/, ${docs} regenerated ($((SECONDS / 60)) min); FAILED:" >&2
  printf '  %s\n' "${failed[@]}" >&2
  echo "  (failed benchmarks are listed above each program's exit and in the tables)" >&2
  exit 1
fi
echo "benchmarks: results in ${out}/, ${docs} regenerated ($((SECONDS / 60)) min)"
