#!/usr/bin/env bash
# Runs one libFuzzer target: run-target.sh BINARY SEED_CORPUS WORK_DIR SECONDS
# SECONDS = 0: every seed once (a regression run of the committed corpus and crash reproducers);
# otherwise fuzz for that long. New inputs go to WORK_DIR/corpus, never into the committed seed
# corpus; crash/timeout/oom inputs to WORK_DIR/artifacts. The limits below make a hang (one input
# over 10 s) and a runaway allocation (over 2 GB resident, or one malloc over 1 GB) findings.
set -euo pipefail
bin=$1 seeds=$2 work=$3 seconds=$4
mkdir -p "$work/corpus" "$work/artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(cd "$(dirname "$0")" && pwd)/lsan.supp}
# Readable stack traces: Debian's llvm-14 has the symbolizer outside PATH.
if [ -z "${ASAN_SYMBOLIZER_PATH:-}" ] && [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
limits=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -artifact_prefix="$work/artifacts/" -print_final_stats=1)
dict="$(dirname "$0")/dict/$(basename "$bin" | sed 's/^fuzz_//').dict"
[ -f "$dict" ] && limits+=(-dict="$dict")
if [ "$seconds" -eq 0 ]; then
  exec "$bin" "${limits[@]}" -runs=0 "$seeds"
fi
exec "$bin" "${limits[@]}" -max_total_time="$seconds" "$work/corpus" "$seeds"
