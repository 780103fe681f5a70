#!/usr/bin/env bash
# CPU time of the same commands under two builds of obsverify, interleaved (old, new, old, new,
# ...) so that both see the same machine, and whether their standard outputs are identical.
# For the gain per core of a change against an older main, e.g. one built in a worktree:
#
#   bench/compare_binaries.sh OLD/build/obsverify build/obsverify [REPEATS]
#
# Each command runs with --threads 1 where it takes it, so the ratio is per core. (verify is
# not among them: its claims grow from round to round, so two mains do not do the same work.) Prints, per
# command, the median user+system seconds of each build, their ratio (old over new) and
# "identical" or "differ" for stdout; a differing output is a finding, not a speed-up.
set -euo pipefail
old=$1
new=$2
repeats=${3:-3}
cd "$(dirname "$0")/.."
commands=(
  "study data/studies/table2_kv_sweep.toml --json --threads 1"
  "study data/studies/table1_l_sweep.toml --json --threads 1"
  "study examples/gain_sweep.toml --json --threads 1"
  "roundoff --scheme sta-bl --kp 1600 --kv 1100 --L 15 --dt 1e-3 --json --threads 1"
  "roundoff --scheme sta-sign --kp 6400 --kv 160 --L 40 --xh2-0 2 --prior 0.01,0.01 --dt 1e-3 --json --threads 1"
  "roundoff --scheme sta-bl --kp 1600 --kv 1100 --L 15 --dt 1e-4 --json --threads 1"
  "simulate --scheme ii --kp 1600 --kv 1100 --dt 1e-5 --json"
)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cpu() {  # user+system seconds of one run of binary $1 with the arguments $3; its stdout to $2
  # shellcheck disable=SC2086 # $3 is one of the fixed command lines above, split into words
  /usr/bin/time -f "%U %S" -o "$tmp/time" "$1" $3 >"$2" 2>/dev/null || true
  awk '{print $1 + $2}' "$tmp/time"
}
median() { sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}'; }
printf '%-100s %8s %8s %6s  %s\n' command old_s new_s ratio stdout
for c in "${commands[@]}"; do
  : >"$tmp/old.t"
  : >"$tmp/new.t"
  for ((k = 0; k < repeats; ++k)); do
    cpu "$old" "$tmp/old.out" "$c" >>"$tmp/old.t"
    cpu "$new" "$tmp/new.out" "$c" >>"$tmp/new.t"
  done
  o=$(median <"$tmp/old.t")
  n=$(median <"$tmp/new.t")
  same=differ
  cmp -s "$tmp/old.out" "$tmp/new.out" && same=identical
  printf '%-100s %8.2f %8.2f %6.2f  %s\n' "$c" "$o" "$n" "$(awk -v o="$o" -v n="$n" 'BEGIN {print o / n}')" "$same"
done
