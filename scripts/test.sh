#!/usr/bin/env bash
# Builds and runs every test (called by .ci/run). Steps, in order:
#   main   the `ci` preset (release, warnings as errors) and its whole ctest suite
#   asan   the whole suite again under AddressSanitizer + UBSan (`asan` preset)
#   tsan   the threaded tests (label `threaded`) under ThreadSanitizer (`tsan` preset)
#   fuzz   each libFuzzer harness for a bounded time (scripts/fuzz.sh, clang 14)
#   armhf  the 32-bit ARM cross build and its tests under qemu-arm (scripts/test_armhf.sh --ci)
# `scripts/test.sh STEP...` runs only the steps named. Prints how long each step took.
# docs/reliability.md says what each step proves and how to run the long campaigns.
set -euo pipefail
cd "$(dirname "$0")/.."

all_steps=(main asan tsan fuzz armhf)
default_steps=(main asan fuzz tsan armhf)
steps=("$@")
[[ ${#steps[@]} -eq 0 ]] && steps=("${default_steps[@]}")
for s in "${steps[@]}"; do
  if [[ ! " ${all_steps[*]} " =~ " $s " ]]; then
    echo "test.sh: unknown step '$s'; allowed: ${all_steps[*]}" >&2
    exit 2
  fi
done

jobs=$(nproc)
timings=()

run_step() {
  local name=$1 start=$SECONDS
  echo "== test.sh: step $name"
  "step_$name"
  timings+=("$name $((SECONDS - start)) s")
  echo "== test.sh: step $name passed in $((SECONDS - start)) s"
}

step_main() {
  cmake --preset ci >/dev/null
  cmake --build --preset ci -j "$jobs"
  ctest --preset ci -j "$jobs"
}

step_asan() {
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --preset asan -j "$jobs"
}

step_tsan() {
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan -j "$jobs" --target threaded_tests
  TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" ctest --preset tsan -j "$jobs"
}

step_fuzz() {
  bash scripts/fuzz.sh --parallel "$jobs"
}

step_armhf() {
  bash scripts/test_armhf.sh --ci --jobs "$jobs"
}

for s in "${steps[@]}"; do
  run_step "$s"
done
echo "test.sh: all passed: ${timings[*]}"
