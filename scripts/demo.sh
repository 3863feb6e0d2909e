#!/usr/bin/env bash
# The main job: build, then run the daemon orbitmond on the built-in simulated sieve in real time
# (config/orbitmon.toml: a machine standing still for 10 s, then running the paper's 34/21.5 m/s²
# ellipse at 15.37 Hz) and show its live values frame by frame, then analyse a simulated recording
# offline with `orbitctl analyze`. The Modbus TCP server and a real PLC-style poll come with
# issue 5; until then the live values are read from the daemon's --features-out stream.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${DEMO_SECONDS:-20}
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target orbitmond orbitctl orbit-sim-csv
bin=build/release
work=$(mktemp -d)
trap 'kill "${daemon:-0}" 2>/dev/null || true; rm -rf "$work"' EXIT

echo "== orbitmond on the simulated sieve for ${seconds} s (config/orbitmon.toml) =="
"$bin/firmware/orbitmond/orbitmond" --config config/orbitmon.toml --duration "$seconds" \
  --features-out "$work/live.jsonl" 2>"$work/orbitmond.log" &
daemon=$!
/usr/bin/python3 scripts/watch_features.py "$work/live.jsonl" "$daemon" "$((seconds + 30))"
wait "$daemon" || { echo "orbitmond failed:"; cat "$work/orbitmond.log"; exit 1; }
echo "(daemon log: $(wc -l <"$work/orbitmond.log") lines; last: $(tail -n 1 "$work/orbitmond.log"))"

echo
echo "== orbitctl analyze on a simulated 3 s recording (${ORBIT:-elliptical} orbit, σ = 1.5 m/s²) =="
"$bin/hil_sim/orbit-sim-csv" --orbit "${ORBIT:-elliptical}" --seconds 3 --freq 15.37 --noise 1.5 \
  >"$work/example.csv"
"$bin/tools/orbitctl/orbitctl" analyze "$work/example.csv"
