#!/usr/bin/env bash
# Hardening for CI (docs/reliability.md): run from anywhere, as any user.
#   1. the whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer (gcc, build-asan/)
#   2. the multithreaded code (campaigns) under ThreadSanitizer (gcc, build-tsan/)
#   3. the libFuzzer targets of fuzz/ (clang-14, build-fuzz/: scenarios, .plan, CSV and .waypoints missions,
#      tuning SPECs, field batteries, lock files), seeded with the shipped files, sharing
#      FUZZ_SECONDS (default 150)
#   4. the env-gated long tests (COXSWAIN_LONG_TESTS=1: 100,000 s on the circle) in a Release build
# Any test failure, sanitizer report, fuzzer crash, hang or leak fails the script. Every step is
# timed (docs/reliability.md, "Hardening in CI"). The three sanitizer builds are unity builds, as
# the Release one (tools/configure): half the compile time of a clean build.
# Environment: JOBS (default nproc), FUZZ_SECONDS, BUILD_ROOT (default the repository root),
# SKIP_ASAN=1 / SKIP_TSAN=1 / SKIP_FUZZ=1 / SKIP_LONG=1 to leave a step out.
set -euo pipefail
case "${1:-}" in
  -h | --help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;;
esac
cd "$(dirname "$0")/.."
root=$(pwd)
jobs=${JOBS:-$(nproc)}
fuzz_seconds=${FUZZ_SECONDS:-150}
build_root=${BUILD_ROOT:-$root}
asan_dir=$build_root/build-asan
tsan_dir=$build_root/build-tsan
fuzz_dir=$build_root/build-fuzz
rel_dir=$build_root/build
t_start=$(date +%s)

step() { printf '\n=== %s (%ds elapsed)\n' "$1" $(( $(date +%s) - t_start )); }

# Sanitizer runtime options: stop at the first report, with a stack trace; leaks are errors.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

if [ "${SKIP_ASAN:-0}" != 1 ]; then
  step "ASan+UBSan build (gcc) in $asan_dir"
  # -O1 -g1: sanitizer reports with line numbers at a usable speed; assertions stay on.
  cmake -S . -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
        -DCOXSWAIN_SANITIZE=address,undefined -DCOXSWAIN_BUILD_BENCH=OFF >/dev/null
  cmake --build "$asan_dir" -j"$jobs"
  step "ctest under ASan+UBSan"
  # Without report_browser: its work is in Python and Chromium, which the sanitizers do not see
  # (the Release suite runs it). Without docs_tables: it compares the CLI's text with the docs'
  # (the Release suite's check); the commands it runs are the CLI's tests' under the sanitizers.
  # The reduced field battery's three tests run 3 x 160 closed loops with sensors in Release
  # (tools/test); under the sanitizers the field code runs in its other tests (the cases, a
  # rerun, two whole runs with and without the noise filter).
  ctest --test-dir "$asan_dir" --output-on-failure -j"$jobs" --timeout 900 \
        -E '^(report_browser|docs_tables|FieldRun\.(ReducedBatteryRuns|AftcSucceeds).*)$'
fi

if [ "${SKIP_TSAN:-0}" != 1 ]; then
  step "TSan build (gcc) in $tsan_dir and the multithreaded tests (campaigns)"
  cmake -S . -B "$tsan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON \
        -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
        -DCOXSWAIN_SANITIZE=thread -DCOXSWAIN_BUILD_BENCH=OFF >/dev/null
  # The campaign tests' own binary (tests/CMakeLists.txt): the same tests as coxswain_tests'
  # Campaign* without building the other fifty test files.
  cmake --build "$tsan_dir" -j"$jobs" --target coxswain_campaign_tests coxswain_cli
  TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1} \
      "$tsan_dir/tests/coxswain_campaign_tests" --gtest_filter='Campaign*'
fi

if [ "${SKIP_FUZZ:-0}" != 1 ]; then
  step "libFuzzer build (clang++-14) in $fuzz_dir"
  cmake -S . -B "$fuzz_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON \
        -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
        -DCOXSWAIN_SANITIZE=address,undefined -DCOXSWAIN_BUILD_FUZZ=ON \
        -DCOXSWAIN_BUILD_TESTS=OFF -DCOXSWAIN_BUILD_BENCH=OFF -DCOXSWAIN_BUILD_CLI=OFF >/dev/null
  targets=(fuzz_scenario fuzz_plan fuzz_csv fuzz_waypoints fuzz_tune_spec fuzz_field fuzz_lock)
  cmake --build "$fuzz_dir" -j"$jobs" --target "${targets[@]}"
  findings=$fuzz_dir/findings
  mkdir -p "$findings"
  # FUZZ_SECONDS is the budget of all targets: a third to the scenario loader (the widest input),
  # the rest shared by the others.
  scenario_seconds=$(( fuzz_seconds / 3 ))
  other_seconds=$(( (fuzz_seconds - scenario_seconds) / (${#targets[@]} - 1) ))
  # Seeds: shipped files of each kind, copied into a corpus per target that grows across runs;
  # fuzz/regressions/<target>/ holds the inputs of earlier findings (read, never written).
  seed() {  # seed TARGET FILES...
    local t=$1; shift
    mkdir -p "$fuzz_dir/corpus/$t"
    cp "$@" "$fuzz_dir/corpus/$t/"
  }
  seed fuzz_scenario scenarios/paper/*.yaml fuzz/seeds/*.yaml
  seed fuzz_plan scenarios/missions/*.plan
  seed fuzz_csv scenarios/missions/*.csv
  seed fuzz_waypoints fuzz/seeds/*.waypoints
  seed fuzz_tune_spec examples/tune/*.tune.yaml
  seed fuzz_field scenarios/field/*.yaml
  seed fuzz_lock fuzz/seeds/*.lock.json
  for t in "${targets[@]}"; do
    case $t in
      fuzz_scenario) seconds=$scenario_seconds dict=fuzz/scenario.dict ;;
      fuzz_plan | fuzz_lock) seconds=$other_seconds dict=fuzz/json.dict ;;
      fuzz_csv) seconds=$other_seconds dict=fuzz/csv.dict ;;
      fuzz_waypoints) seconds=$other_seconds dict=fuzz/waypoints.dict ;;
      *) seconds=$other_seconds dict=fuzz/scenario.dict ;;
    esac
    step "fuzzing $t for ${seconds}s"
    regressions=fuzz/regressions/$t
    # Any crash, uncaught exception, sanitizer report, leak, timeout (-timeout s per input) or
    # out-of-memory is written to $findings/ and makes the fuzzer exit non-zero.
    "$fuzz_dir/fuzz/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len=16384 -dict="$dict" -artifact_prefix="$findings/$t-" \
        -print_final_stats=1 "$fuzz_dir/corpus/$t" "$regressions"
  done
fi

if [ "${SKIP_LONG:-0}" != 1 ]; then
  step "Release build in $rel_dir and the long tests"
  cmake -S . -B "$rel_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$rel_dir" -j"$jobs" --target coxswain_tests coxswain_cli
  COXSWAIN_LONG_TESTS=1 "$rel_dir/tests/coxswain_tests" --gtest_filter='ReliabilityLongRun.*'
fi

step "hardening passed"
