#!/usr/bin/env bash
# Runs each libFuzzer harness for SECONDS against its seed corpus (fuzz/corpus/<name>/, plus
# the data/ files named below) and fails on a finding: a crash, a sanitizer report, an input
# slower than 10 s or one that takes more than 2 GB. Usage: fuzz/run.sh BUILD SECONDS NAME...
# New inputs go to BUILD/corpus/<name>/ (kept between runs); findings to BUILD/artifacts/<name>/.
set -euo pipefail
cd "$(dirname "$0")/.."
build=$1
seconds=$2
shift 2
status=0
for name in "$@"; do
  work="$build/corpus/$name"
  artifacts="$build/artifacts/$name"
  log="$build/fuzz-$name.log"
  mkdir -p "$work" "$artifacts"
  seeds=("fuzz/corpus/$name")
  case "$name" in
    study_file) seeds+=(data/studies) ;;  # the real study files, read where they are
    model_file) seeds+=(tests/data/models) ;;
  esac
  start=$(date +%s)
  if "$build/${name}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$artifacts/" "$work" "${seeds[@]}" >"$log" 2>&1; then
    runs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
    echo "fuzz $name: ${runs:-?} executions in $(( $(date +%s) - start )) s, no finding"
  else
    echo "fuzz $name: FINDING, the reproducer is in $artifacts/ (log: $log):" >&2
    grep -E "ERROR|SUMMARY|Test unit written|==[0-9]+==" "$log" | head -20 >&2 || tail -20 "$log" >&2
    status=1
  fi
done
exit $status
