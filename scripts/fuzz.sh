#!/usr/bin/env bash
# Builds the libFuzzer targets in fuzz/ (clang, ASan + UBSan + coverage) in
# build/fuzz and runs each for SECONDS (default 60). Fails on any crash, hang,
# leak, out-of-memory or sanitizer report, and says how to reproduce it.
#
#   bash scripts/fuzz.sh               # every target, 60 s each
#   bash scripts/fuzz.sh 30 track      # one target, 30 s
#
# Before fuzzing, every input in fuzz/regressions/<target>/ (once a crash,
# now fixed) and fuzz/corpus/<target>/ (seeds) is replayed once. New inputs
# libFuzzer finds go to build/fuzz/corpus/<target>/ (kept between runs, not
# committed); a crashing input goes to build/fuzz/artifacts/. To keep one as
# a regression, copy it into fuzz/regressions/<target>/ with a name saying
# what it broke.
#
# SMEAR_BUILD_LOCK=/tmp/smear-build.lock serialises the build step with other
# builds on a shared machine.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene_loader obj track gltf)

build=build/fuzz
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSMEAR_BUILD_FUZZERS=ON -DSMEAR_BUILD_TESTS=OFF -DSMEAR_BUILD_BENCHMARKS=OFF >/dev/null
fi
lock=()
[ -n "${SMEAR_BUILD_LOCK:-}" ] && lock=(flock "$SMEAR_BUILD_LOCK")
"${lock[@]}" cmake --build "$build" --target "${targets[@]/%/_fuzzer}"

# Leaks count as failures; stop at the first report of any kind.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

failed=()
for target in "${targets[@]}"; do
  binary="$build/fuzz/${target}_fuzzer"
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts"
  mkdir -p "$corpus" "$artifacts"
  dict=()
  [ -f "fuzz/$target.dict" ] && dict=(-dict="fuzz/$target.dict")
  log="$build/$target.log"

  replay=()
  for folder in "fuzz/regressions/$target" "fuzz/corpus/$target"; do
    [ -d "$folder" ] && while IFS= read -r -d '' f; do replay+=("$f"); done \
      < <(find "$folder" -type f -print0 | sort -z)
  done
  echo "fuzz: $target: replaying ${#replay[@]} regression and seed inputs"
  if [ ${#replay[@]} -gt 0 ] && ! "$binary" -timeout=10 -rss_limit_mb=2048 "${replay[@]}" \
      >"$log" 2>&1; then
    echo "fuzz: $target: a regression or seed input fails; see $log" >&2
    tail -n 40 "$log" >&2
    failed+=("$target")
    continue
  fi

  echo "fuzz: $target: fuzzing for $seconds s"
  # -timeout: an input taking 10 s is a hang (the slowest seed takes well
  # under 0.1 s). -rss_limit_mb: a scene that makes the loader allocate
  # 2 GB has found a missing resource limit.
  if ! "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/$target-" "${dict[@]}" \
      "$corpus" "fuzz/corpus/$target" >"$log" 2>&1; then
    echo "fuzz: $target: FAILED; see $log" >&2
    grep -E "ERROR|runtime error|invariant|SUMMARY" "$log" | head -n 20 >&2 || true
    grep -E "Test unit written to" "$log" >&2 || true
    echo "fuzz: reproduce with: $binary <that file>" >&2
    failed+=("$target")
    continue
  fi
  runs=$(grep -Eo "stat::number_of_executed_units: [0-9]+" "$log" | grep -Eo "[0-9]+$" || echo "?")
  echo "fuzz: $target: ok, $runs inputs, corpus $(find "$corpus" -type f | wc -l) files"
done

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: all ${#targets[@]} targets ran ${seconds} s without a finding"
