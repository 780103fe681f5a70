#!/usr/bin/env bash
# Races against the report folder `obsverify reproduce --out DIR` replaces (docs/cli.md §20),
# on a small study so that each run takes a fraction of a second:
#   swap   - while a report is replaced, DIR/plots is swapped again and again (renameat2
#            RENAME_EXCHANGE) with a symbolic link to a folder outside DIR: no file outside DIR
#            may be touched;
#   three  - three runs into one --out at once: every run that exits 0 leaves a complete report
#            (the final marker, every file it lists, nothing else);
#   mount  - DIR is a tmpfs mount point (root only; skipped otherwise): an empty one is written,
#            then replaced, each time completely.
# Usage: scripts/stress/report_races.sh BUILD_DIR [ROUNDS] [swap|three|mount|all]
# Exit status 0 when every check held, 1 otherwise.
set -euo pipefail

build=$(cd "${1:?usage: report_races.sh BUILD_DIR [ROUNDS] [swap|three|mount|all]}" && pwd)
rounds=${2:-100}
which=${3:-all}
bin="$build/obsverify"
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/report_races.XXXXXX")
mounted=""
cleanup() {
  if [[ -n "$mounted" ]]; then umount -l "$mounted" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

cc -O2 -o "$work/swap_loop" "$src/scripts/stress/swap_loop.c"

# A study with one short run and a figure: tables, a plot, a claim.
data="$work/data"
mkdir -p "$data/studies"
cat >"$data/studies/tiny.toml" <<'TOML'
[study]
id = "tiny"
title = "A small study for the report races"
[[run]]
id = "r"
scheme = "ii"
T = 0.2
[[trace]]
id = "t"
run = "r"
[[figure]]
id = "f"
traces = ["t"]
signal = "u"
TOML
cp "$src/data/studies/section3_poles.toml" "$data/studies/"
cat >"$data/claims.toml" <<'TOML'
[[claim]]
id = "p1"
where = "Section 3"
quantity = "slow pole"
published = "-1.455"
ref = "poles/p1"
TOML

reproduce() { "$bin" reproduce --data "$data" --out "$1" >/dev/null 2>>"$work/stderr.log"; }

# Whether $1 holds a complete report: the final marker, every listed file and folder, and
# nothing else. Prints why not.
complete() {
  python3 - "$1" <<'PY'
import json, os, sys
d = sys.argv[1]
try:
    m = json.load(open(os.path.join(d, "obsverify-report.json")))
except Exception as e:
    print(f"no marker: {e}"); sys.exit(1)
if m.get("partial") or not m.get("files"):
    print("partial marker"); sys.exit(1)
listed = set(m["files"]) | set(m["folders"]) | {"obsverify-report.json"}
missing = [f for f in m["files"] if not os.path.isfile(os.path.join(d, f))]
present = set()
for root, dirs, files in os.walk(d):
    for n in dirs + files:
        present.add(os.path.relpath(os.path.join(root, n), d))
extra = sorted(present - listed)
if missing or extra:
    print(f"missing {missing[:3]} ({len(missing)}), extra {extra[:3]}"); sys.exit(1)
PY
}

tree_sum() { (cd "$1" && find . -printf '%p %y %s\n' | sort && find . -type f -exec sha256sum {} + | sort); }

swap_harness() {
  local out="$work/swap/report" outside="$work/swap/outside" link="$work/swap/link"
  local touched=0 ok=0 failed=0 swaps=0
  mkdir -p "$work/swap"
  for ((i = 1; i <= rounds; i++)); do
    rm -rf "$out" "$out".partial-* "$outside" "$link"
    reproduce "$out" || { echo "swap: setup run $i failed"; return 1; }
    [[ -n "$(ls "$out/plots")" ]] || { echo "swap: the report has no plots"; return 1; }
    cp -r "$out" "$outside"  # what must stay: a copy of the report outside DIR
    ln -s "$outside/plots" "$link"
    local before
    before=$(tree_sum "$outside")
    "$work/swap_loop" "$out/plots" "$link" >"$work/swaps" &
    local swapper=$!
    if reproduce "$out"; then ok=$((ok + 1)); else failed=$((failed + 1)); fi
    kill -TERM "$swapper"
    wait "$swapper" || true
    swaps=$((swaps + $(cat "$work/swaps")))
    if [[ "$(tree_sum "$outside")" != "$before" ]]; then
      touched=$((touched + 1))
      echo "swap: run $i touched files outside DIR"
    fi
  done
  echo "swap: $rounds runs, $swaps swaps, exit 0: $ok, exit 1: $failed, runs that touched files outside DIR: $touched"
  [[ $touched -eq 0 ]]
}

three_harness() {
  local out="$work/three/report" bad=0 ok=0 refused=0
  mkdir -p "$work/three"
  for ((i = 1; i <= rounds; i++)); do
    local pids=()
    for _ in 1 2 3; do
      reproduce "$out" &
      pids+=($!)
    done
    for p in "${pids[@]}"; do
      if wait "$p"; then
        ok=$((ok + 1))
        # The folder is complete whenever a run has exited 0 (another may be replacing it,
        # which is one step).
        if ! why=$(complete "$out"); then
          bad=$((bad + 1))
          ((bad > 5)) || echo "three: round $i: an exit-0 run left an incomplete report: $why"
        fi
      else
        refused=$((refused + 1))
      fi
    done
    if ! why=$(complete "$out"); then
      bad=$((bad + 1))
      ((bad > 5)) || echo "three: round $i ends with an incomplete report: $why"
    fi
    if compgen -G "$out.partial-*" >/dev/null; then
      bad=$((bad + 1))
      ((bad > 5)) || echo "three: round $i left a staging folder"
    fi
  done
  echo "three: $rounds rounds, runs exit 0: $ok, other: $refused, problems: $bad (the first five shown)"
  [[ $bad -eq 0 && $refused -eq 0 ]]
}

mount_harness() {
  local out="$work/mnt" bad=0
  mkdir -p "$out"
  if [[ $(id -u) -ne 0 ]] || ! mount -t tmpfs -o size=32m tmpfs "$out" 2>/dev/null; then
    echo "mount: skipped (needs root and tmpfs)"
    return 0
  fi
  mounted="$out"
  for ((i = 1; i <= 3; i++)); do
    if ! reproduce "$out"; then
      bad=$((bad + 1))
      echo "mount: run $i failed: $(tail -1 "$work/stderr.log")"
    elif ! why=$(complete "$out"); then
      bad=$((bad + 1))
      echo "mount: run $i left an incomplete report: $why"
    fi
  done
  mountpoint -q "$out" || { bad=$((bad + 1)); echo "mount: no longer a mount point"; }
  umount "$out" && mounted=""
  echo "mount: an empty tmpfs mount point written and replaced twice, failures: $bad"
  [[ $bad -eq 0 ]]
}

status=0
case "$which" in
  swap) swap_harness || status=1 ;;
  three) three_harness || status=1 ;;
  mount) mount_harness || status=1 ;;
  all)
    swap_harness || status=1
    three_harness || status=1
    mount_harness || status=1
    ;;
  *) echo "unknown harness '$which'" >&2; exit 2 ;;
esac
exit $status
