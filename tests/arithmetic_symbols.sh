#!/bin/sh
# The fused realisation shares no symbol with the pinned build (solvers/simulate_fused.cc):
# every weak symbol its object defines lives in obsverify_fused::, and none of them is defined
# by another object of the project's libraries. Usage: arithmetic_symbols.sh NM LIB...
# (the first LIB holds simulate_fused.cc.o).
set -eu
export LC_ALL=C
nm_tool=$1
shift
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# nm -A: "archive:member:address type name" (undefined symbols have no address); keep weak
# (W, V) and global text and data definitions.
for lib in "$@"; do
  "$nm_tool" -A -C --defined-only "$lib" 2>/dev/null
done | awk '$2 ~ /^[WVTDBR]$/' >"$tmp/all"
grep 'simulate_fused\.cc\.o:' "$tmp/all" >"$tmp/fused" || true
grep -v 'simulate_fused\.cc\.o:' "$tmp/all" >"$tmp/rest" || true
if [ ! -s "$tmp/fused" ]; then
  echo "simulate_fused.cc.o not found in $1" >&2
  exit 1
fi
strip() { sed -E 's/^[^ ]+ +[A-Za-z] +//' "$1" | sort -u; }
strip "$tmp/fused" >"$tmp/fused_names"
strip "$tmp/rest" >"$tmp/rest_names"
# The personality routine's reference is a standard, identical datum of every C++ object.
# (A function template's demangled name starts with its return type.)
bad_ns=$(grep -v -E -e '^([A-Za-z_][A-Za-z0-9_:]* )?obsverify_fused::' \
  -e '^obsverify::fused_abi::RunFusedEuler\(' \
  -e '^DW\.ref\.__gxx_personality_v0$' "$tmp/fused_names" || true)
shared=$(comm -12 "$tmp/fused_names" "$tmp/rest_names" | grep -v '^DW\.ref\.__gxx_personality_v0$' || true)
status=0
if [ -n "$bad_ns" ]; then
  echo "symbols of the fused object outside obsverify_fused::" >&2
  echo "$bad_ns" >&2
  status=1
fi
if [ -n "$shared" ]; then
  echo "symbols defined by the fused object and by another object" >&2
  echo "$shared" >&2
  status=1
fi
# The vector realisation's object (solvers/vector_math.cc, built with -mavx2) defines no weak
# symbol at all: no inline or template code compiled with AVX2 can reach the pinned build.
if ! grep -q 'vector_math\.cc\.o:' "$tmp/all"; then
  echo "vector_math.cc.o not found in $1" >&2
  status=1
fi
weak_vector=$(grep 'vector_math\.cc\.o:' "$tmp/all" | awk '$2 ~ /^[WV]$/' || true)
if [ -n "$weak_vector" ]; then
  echo "weak symbols in the vector object" >&2
  echo "$weak_vector" >&2
  status=1
fi
echo "fused object: $(wc -l <"$tmp/fused_names") global or weak symbols, none shared"
exit $status
