#!/usr/bin/env bash
# Instructions executed by `obsverify simulate` (whole process) against the plain hand-written
# loop of the same equations (build/obsverify-plain), counted by callgrind: repeatable on a
# shared, noisy machine where wall-clock ratios are not. Usage: scripts/instruction_ratio.sh [DT]
set -euo pipefail
dt=${1:-1e-4}
build=${BUILD:-build}
command -v valgrind >/dev/null || { echo "valgrind is needed" >&2; exit 2; }
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 >/dev/null |
          sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
printf '%-9s %14s %14s %7s\n' scheme simulate plain ratio
for scheme in ii sta-sign sta-bl; do
  extra=""; [ "$scheme" != ii ] && extra="--L 15"
  ours=$(count "$build/obsverify" simulate --scheme "$scheme" --kp 1600 --kv 1100 --dt "$dt" $extra --json)
  plain=$(count "$build/obsverify-plain" "$scheme" "$dt")
  printf '%-9s %14s %14s %7.3f\n' "$scheme" "$ours" "$plain" "$(awk -v a="$ours" -v b="$plain" 'BEGIN{print a/b}')"
done
