#!/usr/bin/env bash
# Runs every fuzz target of a SITUATE_FUZZ build for a bounded time on its seed corpus and
# fails if any of them finds a crash, a leak, undefined behaviour or a timeout.
#   tests/fuzz/run_fuzz.sh BUILD_DIR SECONDS_PER_TARGET [target...]
# New inputs go to BUILD_DIR/fuzz-corpus/<target> (the committed corpus, tests/fuzz/corpus/,
# is only read); a crashing input lands in BUILD_DIR/fuzz-crashes/ and is printed.
set -u
build=${1:?build dir}
seconds=${2:-20}
shift 2 || true
here=$(cd "$(dirname "$0")" && pwd)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(domain state task world term config http)
  [ -x "$build/bin/fuzz_interpretation" ] && targets+=(interpretation)
fi
mkdir -p "$build/fuzz-crashes"
failed=()
for t in "${targets[@]}"; do
  bin="$build/bin/fuzz_$t"
  work="$build/fuzz-corpus/$t"
  mkdir -p "$work"
  log="$build/fuzz-$t.log"
  # -timeout: one input slower than this is a hang; -rss_limit_mb: a runaway allocation.
  "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz-crashes/$t-" "$work" "$here/corpus/$t" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
  echo "fuzz_$t: exit $rc, ${execs:-?} executions in ${seconds}s, $cov, corpus $(ls "$work" | wc -l) new + $(ls "$here/corpus/$t" | wc -l) seed"
  if [ $rc -ne 0 ]; then
    failed+=("$t")
    grep -E 'ERROR|SUMMARY|fuzz:|Test unit written' "$log" | head -20
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (logs: $build/fuzz-<target>.log, inputs: $build/fuzz-crashes/)"
  exit 1
fi
echo "fuzz: all ${#targets[@]} targets clean"
