#!/usr/bin/env bash
# The main job, for now (issue 2): build, simulate 3 s of an elliptical orbit on the paper's
# magnitudes and analyse it offline with `orbitctl analyze`. It grows into the daemon demo
# (orbitmond on the simulated sieve + a PLC-like poll) when the service exists.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target orbitctl orbit-sim-csv
bin=build/release
example=$(mktemp --suffix=.csv)
trap 'rm -f "$example"' EXIT
"$bin/hil_sim/orbit-sim-csv" --orbit "${ORBIT:-elliptical}" --seconds 3 --freq 15.37 --noise 1.5 >"$example"
echo "== orbitctl analyze (simulated ${ORBIT:-elliptical} orbit, 15.37 Hz, σ = 1.5 m/s²) =="
"$bin/tools/orbitctl/orbitctl" analyze "$example"
echo "== the same, as JSON lines =="
"$bin/tools/orbitctl/orbitctl" analyze "$example" --json
