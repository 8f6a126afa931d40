#!/usr/bin/env bash
# Install the Debian 12 packages collo needs to build, test and run its examples.
# Idempotent: does nothing when every package is already installed.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev coinor-libipopt-dev libnlopt-cxx-dev
  # ipopt.pc links -llapack -lblas, but coinor-libipopt-dev does not depend on their -dev
  # packages (only on the runtime libraries), so a fresh machine would fail to link.
  liblapack-dev libblas-dev
  # OpenBLAS (single-threaded build) takes over libblas.so.3/liblapack.so.3 through Debian's
  # alternatives: MUMPS's dense kernels run 3-4x faster than on the reference BLAS
  # (docs/benchmarks.md). Serial, because collo runs parallel restarts as processes.
  libopenblas0-serial
  catch2 libbenchmark-dev libcli11-dev nlohmann-json3-dev
  clang-format
  # Reliability (docs/reliability-*.md): the fuzz targets' compiler and libFuzzer/sanitizer
  # runtimes (clang 16: Debian 12's clang 14 cannot compile libstdc++ 12's std::source_location),
  # and memcheck for scripts/valgrind.sh.
  clang-16 libclang-rt-16-dev valgrind
  # MuJoCo 2.2.2: the physical simulation of the Baleka example (optional CMake dependency).
  libmujoco-dev
  # Open MPI: `baleka sweep` under mpirun (optional CMake dependency, docs/sweep.md).
  openmpi-bin libopenmpi-dev
  # Plots of every run (scripts/baleka_plots.py) and the headless-browser test of the animation.
  python3-matplotlib chromium
  # The API reference (cmake --build build --target docs; docs/Doxyfile.in).
  doxygen
)

missing=()
for pkg in "${packages[@]}"; do
  status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
  if [[ "$status" != "install ok installed" ]]; then
    missing+=("$pkg")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

if [[ "$(id -u)" -eq 0 ]]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: missing ${missing[*]}, and not root and no sudo available" >&2
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
echo "+ ${sudo[*]:+${sudo[*]} }apt-get update"
"${sudo[@]}" apt-get update
echo "+ ${sudo[*]:+${sudo[*]} }apt-get install -y --no-install-recommends ${missing[*]}"
"${sudo[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
echo "install-deps: done"
