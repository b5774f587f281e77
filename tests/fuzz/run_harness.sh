#!/usr/bin/env bash
# run_harness.sh BINARY HARNESS_DIR WORK_DIR [libFuzzer flags...]: one libFuzzer run of a harness
# over its committed corpus (HARNESS_DIR/corpus, read only) with its dictionary (HARNESS_DIR/*.dict).
# New inputs go to WORK_DIR/corpus (fresh each run), crash/leak/timeout inputs to WORK_DIR/.
# Exit status: libFuzzer's, non-zero on a crash, a leak, undefined behaviour (fatal in the fuzz
# build) or an input slower than -timeout.
set -euo pipefail
bin=$1 dir=$2 work=$3
shift 3
rm -rf "$work/corpus"
mkdir -p "$work/corpus"
args=(-timeout=30 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 "-artifact_prefix=$work/")
for d in "$dir"/*.dict; do [ -e "$d" ] && args+=("-dict=$d"); done
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
exec "$bin" "${args[@]}" "$@" "$work/corpus" "$dir/corpus"
