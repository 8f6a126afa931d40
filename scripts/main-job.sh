#!/usr/bin/env bash
# The main job: build the examples and solve the cart-pole swing-up, writing out/cartpole.csv.
# This becomes the Baleka II biped pipeline once that example lands; for now it runs the
# cart-pole (examples/cartpole).
#   COLLO_JOBS   parallel build jobs (default 2)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

jobs="${COLLO_JOBS:-2}"

bash scripts/install-deps.sh

echo "+ cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_EXAMPLES=ON"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCOLLO_BUILD_EXAMPLES=ON
echo "+ cmake --build build --target cartpole -j${jobs}"
cmake --build build --target cartpole -j"${jobs}"

mkdir -p out
echo "+ build/examples/cartpole/cartpole --integrator radau3 --nodes 30 --out out/cartpole.csv"
build/examples/cartpole/cartpole --integrator radau3 --nodes 30 --out out/cartpole.csv
if [[ ! -s out/cartpole.csv ]]; then
  echo "main-job: cartpole did not write out/cartpole.csv" >&2
  exit 1
fi
echo "main-job: wrote out/cartpole.csv"
