#!/usr/bin/env bash
# Runs the libFuzzer harnesses of tests/fuzz (docs/reliability.md).
#
#   scripts/fuzz.sh                       build the `fuzz` preset, run every harness 60 s
#   scripts/fuzz.sh --parallel 2          the same, two harnesses at a time (CI: one per core)
#   scripts/fuzz.sh --seconds 14400 --jobs 2 modbus_request    a long campaign, two workers
#   scripts/fuzz.sh --merge ...           afterwards, add inputs with new coverage to the
#                                         committed corpus (tests/fuzz/corpus/<harness>)
#
# Each harness runs on a scratch copy of its corpus under <build dir>/fuzz-runs/<harness>/ (the
# committed corpus changes only with --merge), with its regression inputs loaded too. A crash,
# timeout, leak or out-of-memory makes the script exit non-zero and print where the input is and
# how to replay it. One summary line per harness: executions, exec/s, coverage (libFuzzer's
# `cov:` edges and `ft:` features from its last status line) and corpus size.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
all_harnesses=(modbus_request csv_reader config_loader state_file)

# Longest input per harness: a few dozen Modbus frames; CSV, TOML and state files of a few KB.
declare -A max_len=([modbus_request]=2048 [csv_reader]=4096 [config_loader]=4096 [state_file]=8192)
# A single input taking this long is a hang (the slowest seeds take milliseconds).
timeout_s=10

usage() {
  cat <<EOF
usage: scripts/fuzz.sh [--seconds N] [--jobs N] [--parallel N] [--merge] [--build-dir DIR]
                       [--no-build] [HARNESS...]

Builds the libFuzzer harnesses (cmake --preset fuzz) and runs each HARNESS for N seconds.
  --seconds N      fuzzing time per harness, in seconds (default 60; hours: 14400)
  --jobs N         N parallel libFuzzer workers per harness (-jobs=N -workers=N; default 1)
  --parallel N     run up to N harnesses at the same time (default 1); each still gets its
                   full N seconds, so give it at most one harness per core
  --merge          then merge inputs with new coverage into tests/fuzz/corpus/<harness>
  --build-dir DIR  use an already configured build dir with ORBITMON_FUZZ=ON instead of the
                   preset's build/fuzz (it is built, not configured)
  --no-build       do not configure or build; run what is in the build dir
HARNESS: ${all_harnesses[*]} (default: all)
EOF
}

die() {
  echo "fuzz.sh: $*" >&2
  echo "run 'scripts/fuzz.sh --help' for the options" >&2
  exit 2
}

positive_integer() {  # name value
  [[ "$2" =~ ^[0-9]+$ ]] && ((10#$2 > 0)) || die "$1 needs a positive whole number, got '$2'"
}

seconds=60
jobs=1
parallel=1
merge=0
build=1
build_dir=""
harnesses=()
while (($# > 0)); do
  case "$1" in
    --seconds | --jobs | --parallel | --build-dir)
      (($# >= 2)) || die "$1 needs a value"
      case "$1" in
        --seconds) positive_integer "$1" "$2" && seconds=$((10#$2)) ;;
        --jobs) positive_integer "$1" "$2" && jobs=$((10#$2)) ;;
        --parallel) positive_integer "$1" "$2" && parallel=$((10#$2)) ;;
        --build-dir) build_dir="$2" ;;
      esac
      shift 2
      ;;
    --merge) merge=1; shift ;;
    --no-build) build=0; shift ;;
    -h | --help) usage; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *)
      [[ -v "max_len[$1]" ]] || die "unknown harness '$1'; allowed: ${all_harnesses[*]}"
      # Once each: two runs of one harness would share its run directory.
      [[ " ${harnesses[*]} " == *" $1 "* ]] || harnesses+=("$1")
      shift
      ;;
  esac
done
((${#harnesses[@]} > 0)) || harnesses=("${all_harnesses[@]}")

# Only the harnesses (and the libraries they link): the rest of the tree is not fuzzed.
targets=()
for h in "${harnesses[@]}"; do targets+=("fuzz_$h"); done
cd "$root"
if [[ -z "$build_dir" ]]; then
  build_dir="$root/build/fuzz"
  if ((build)); then
    cmake --preset fuzz
    cmake --build --preset fuzz --target "${targets[@]}"
  fi
else
  build_dir="$(cd "$build_dir" && pwd)" || die "--build-dir '$build_dir' does not exist"
  ((build)) && cmake --build "$build_dir" --target "${targets[@]}"
fi

# The value after `key` in a libFuzzer status line ("cov: 1234" -> 1234).
field() {
  sed -n "s/.* $1: \([0-9a-zA-Z/]*\).*/\1/p" <<<"$2"
}
# Sum of `stat::name: N` over the logs given.
stat_sum() {
  local name="$1"
  shift
  cat "$@" | sed -n "s/^stat::$name: *\([0-9]*\)/\1/p" | awk '{s += $1} END {print s + 0}'
}

# Runs one harness; its summary line goes to $run/summary, failures to stderr; 1 if it failed.
run_harness() {
  local h=$1
  local binary="$build_dir/tests/fuzz/fuzz_$h"
  local seeds="$root/tests/fuzz/corpus/$h"
  local regressions="$root/tests/fuzz/regressions/$h"
  local run="$build_dir/fuzz-runs/$h"
  mkdir -p "$run/corpus" "$run/artifacts"
  cp -n "$seeds"/* "$run/corpus/" 2>/dev/null || true
  rm -f "$run"/fuzz-*.log "$run/fuzz.log" "$run/summary"
  touch "$run/.started"

  local args=(-max_total_time="$seconds" -max_len="${max_len[$h]}" -timeout="$timeout_s"
              -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$run/artifacts/")
  [[ -f "$root/tests/fuzz/$h.dict" ]] && args+=(-dict="$root/tests/fuzz/$h.dict")
  ((jobs > 1)) && args+=(-jobs="$jobs" -workers="$jobs")
  local corpora=("$run/corpus")
  [[ -n "$(ls -A "$regressions" 2>/dev/null)" ]] && corpora+=("$regressions")

  echo "== fuzz_$h: ${seconds} s, $jobs worker(s), log $run/fuzz.log"
  local status=0
  # -jobs writes one fuzz-<n>.log per job into the working directory.
  (cd "$run" && "$binary" "${args[@]}" "${corpora[@]}") >"$run/fuzz.log" 2>&1 || status=$?
  local logs=("$run/fuzz.log")
  ((jobs > 1)) && logs=("$run"/fuzz-*.log)
  [[ -e "${logs[0]}" ]] || logs=("$run/fuzz.log")  # no job logs: it failed before starting them

  local last execs rate files summary
  last="$(cat "${logs[@]}" | grep -E '^#[0-9]+' | tail -n 1 || true)"
  execs="$(stat_sum number_of_executed_units "${logs[@]}")"
  rate="$(stat_sum average_exec_per_sec "${logs[@]}")"
  files="$(find "$run/corpus" -type f | wc -l)"
  summary="$h: $execs execs, $rate exec/s, cov $(field cov "$last"), ft $(field ft "$last"), corpus $files files ($(field corp "$last")), ${seconds} s x $jobs"

  # Inputs this run left (an earlier run's stay where they are, for replaying).
  local found
  mapfile -t found < <(find "$run/artifacts" -type f -newer "$run/.started" \( -name 'crash-*' \
    -o -name 'timeout-*' -o -name 'leak-*' -o -name 'oom-*' -o -name 'slow-unit-*' \) | sort)
  local result=0
  if ((status != 0)) || ((${#found[@]} > 0)); then
    result=1
    summary="$summary  FAILED (exit $status)"
    {
      echo "fuzz_$h FAILED (exit $status); last lines of the log:"
      tail -n 30 "${logs[@]}"
      for f in "${found[@]}"; do
        echo "input: $f"
        echo "  replay: $binary $f"
        echo "  keep it: cp $f tests/fuzz/regressions/$h/<what-it-found>"
      done
    } >&2
  elif ((merge)); then
    "$binary" -merge=1 -max_len="${max_len[$h]}" "$seeds" "$run/corpus" >"$run/merge.log" 2>&1 || {
      echo "fuzz.sh: merging into $seeds failed: see $run/merge.log" >&2
      result=1
    }
    ((result)) || echo "merged: $seeds now has $(find "$seeds" -type f | wc -l) files"
  fi
  echo "$summary" >"$run/summary"
  return "$result"
}

for h in "${harnesses[@]}"; do
  [[ -x "$build_dir/tests/fuzz/fuzz_$h" ]] ||
    die "$build_dir/tests/fuzz/fuzz_$h is missing: build it first (without --no-build)"
done
failed=0
running=0
for h in "${harnesses[@]}"; do
  if ((running >= parallel)); then
    wait -n || failed=1
    running=$((running - 1))
  fi
  run_harness "$h" &
  running=$((running + 1))
done
while ((running > 0)); do
  wait -n || failed=1
  running=$((running - 1))
done

echo "== summary"
for h in "${harnesses[@]}"; do
  cat "$build_dir/fuzz-runs/$h/summary" 2>/dev/null || echo "$h: no summary (the run did not finish)"
done
exit "$failed"
