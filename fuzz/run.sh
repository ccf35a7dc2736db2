#!/usr/bin/env bash
# Builds the libFuzzer targets into build-fuzz/ (clang, GRAPHPROX_FUZZ=ON;
# idempotent) and runs each for SECONDS_PER_TARGET seconds (default 20) on
# its committed seeds (fuzz/corpus/<target>/, read only) plus a working
# corpus in build-fuzz/corpus/<target>/ that grows between runs. Prints the
# executions, exec/s and coverage of each target; exits 1 when any target
# found a crash, leak, timeout or out-of-memory (the input is saved as
# build-fuzz/findings/<target>/crash-* etc., see fuzz/README.md).
#
#   bash fuzz/run.sh [SECONDS_PER_TARGET]
#
#   GRAPHPROX_FUZZ_TARGETS  the targets to run (default: all built)
#   GRAPHPROX_JOBS          parallel build jobs (default: 2)
#   GRAPHPROX_WERROR        ON: warnings are errors (CI sets it)
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-20}"
build="$repo/build-fuzz"
jobs="${GRAPHPROX_JOBS:-2}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# Only when set, so a local run does not flip the cached value (a full rebuild).
werror=()
[[ -n "${GRAPHPROX_WERROR:-}" ]] && werror=(-DGRAPHPROX_WERROR="$GRAPHPROX_WERROR")

echo "fuzz: building into $build"
nice -n 10 cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
  -DGRAPHPROX_FUZZ=ON -DGRAPHPROX_BUILD_TESTS=OFF -DGRAPHPROX_WITH_TORCH=ON "${werror[@]}" >/dev/null
nice -n 10 cmake --build "$build" --target graphprox_fuzzers -j "$jobs"

targets=(${GRAPHPROX_FUZZ_TARGETS:-envelope chunk weights policy_file config map scen})
failed=()
printf '%-10s %12s %10s %8s %8s  %s\n' target runs exec/s cov ft result
for t in "${targets[@]}"; do
  bin="$build/bin/fuzz_$t"
  [[ -x "$bin" ]] || { echo "fuzz: $bin not built" >&2; exit 1; }
  work="$build/corpus/$t" findings="$build/findings/$t" log="$build/logs/$t.log"
  mkdir -p "$work" "$findings" "$(dirname "$log")"
  dict=()
  [[ -f "$repo/fuzz/dict/$t.dict" ]] && dict=(-dict="$repo/fuzz/dict/$t.dict")
  status=0
  # Leaks: LibTorch and Protobuf keep global state that LeakSanitizer would
  # report at exit, so only the targets without LibTorch check for leaks.
  leaks=1
  [[ "$t" == weights || "$t" == policy_file ]] && leaks=0
  (cd "$findings" && ASAN_OPTIONS="detect_leaks=$leaks:allocator_may_return_null=0" \
    UBSAN_OPTIONS=print_stacktrace=1 nice -n 10 "$bin" -max_total_time="$seconds" \
    -rss_limit_mb=2048 -timeout=10 -max_len=16384 -print_final_stats=1 \
    -artifact_prefix="$findings/" "${dict[@]}" "$work" "$repo/fuzz/corpus/$t") \
    >"$log" 2>&1 || status=$?
  runs="$(sed -n 's/^Done \([0-9]*\) runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)"
  secs="$(sed -n 's/^Done \([0-9]*\) runs in \([0-9]*\) second.*/\2/p' "$log" | tail -1)"
  cov="$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)"
  ft="$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)"
  rate="-"
  [[ -n "$runs" && -n "$secs" && "$secs" -gt 0 ]] && rate=$((runs / secs))
  result=ok
  if [[ $status -ne 0 || -z "$runs" ]]; then
    result="FAILED (exit $status), see $log"
    failed+=("$t")
  fi
  printf '%-10s %12s %10s %8s %8s  %s\n' "$t" "${runs:--}" "$rate" "${cov:--}" "${ft:--}" "$result"
done

if ((${#failed[@]})); then
  echo "fuzz: findings in ${failed[*]}:" >&2
  for t in "${failed[@]}"; do
    grep -m3 -E 'ERROR: |SUMMARY: |Test unit written' "$build/logs/$t.log" >&2 || true
  done
  exit 1
fi
echo "fuzz: no findings"
