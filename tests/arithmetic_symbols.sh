#!/bin/sh
# The fused realisation shares no symbol with the pinned build (solvers/CMakeLists.txt): every
# global or weak symbol the fused objects define lives in obsverify_fused:: (or is the ABI entry
# obsverify_fused_abi::RunFusedEuler), none of them is defined by another object of the
# project's libraries, and outside the fused objects only solvers/realisations/fused_forwarders.cc defines
# obsverify_fused:: symbols, none of them weak.
# Usage: arithmetic_symbols.sh NM FUSED_OBJECTS LIB... with FUSED_OBJECTS the fused object
# files joined by ':', and the first LIB the library that holds them.
set -eu
export LC_ALL=C
nm_tool=$1
fused_objects=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# nm -A: "file:address type name" for an object, "archive:member:address type name" for an
# archive; keep weak (W, V) and global text and data definitions.
defined() { "$nm_tool" -A -C --defined-only "$@" 2>/dev/null | awk '$2 ~ /^[WVTDBR]$/'; }
status=0
: >"$tmp/fused"
members=""
old_ifs=$IFS
IFS=:
for obj in $fused_objects; do
  if [ ! -f "$obj" ]; then
    echo "fused object $obj not found" >&2
    exit 1
  fi
  defined "$obj" >>"$tmp/fused"
  members="$members ${obj##*/}"
done
IFS=$old_ifs
for lib in "$@"; do
  defined "$lib"
done >"$tmp/all"
# The copies of the fused objects inside the first library are not "another object".
first=$1
cp "$tmp/all" "$tmp/rest"
for m in $members; do
  if ! grep -q -F "$first:$m:" "$tmp/rest"; then
    echo "$m is not linked into $first" >&2
    status=1
  fi
  grep -v -F "$first:$m:" "$tmp/rest" >"$tmp/rest.new" || true
  mv "$tmp/rest.new" "$tmp/rest"
done
if [ ! -s "$tmp/fused" ]; then
  echo "the fused objects define no symbol" >&2
  exit 1
fi
strip() { sed -E 's/^[^ ]+ +[A-Za-z] +//' "$1" | sort -u; }
strip "$tmp/fused" >"$tmp/fused_names"
strip "$tmp/rest" >"$tmp/rest_names"
# The personality routine's reference is a standard, identical datum of every C++ object.
# (A function template's demangled name starts with its return type.)
bad_ns=$(grep -v -E -e '^([A-Za-z_][A-Za-z0-9_:]* )?obsverify_fused::' \
  -e '^obsverify_fused_abi::RunFusedEuler\(' \
  -e '^DW\.ref\.__gxx_personality_v0$' "$tmp/fused_names" || true)
shared=$(comm -12 "$tmp/fused_names" "$tmp/rest_names" | grep -v '^DW\.ref\.__gxx_personality_v0$' || true)
# obsverify_fused:: outside the fused objects: the forwarders' strong definitions only.
stray=$(grep -F 'obsverify_fused::' "$tmp/rest" |
  grep -v -E -e ':fused_forwarders\.cc\.o: *[0-9a-f]+ T ' || true)
if [ -n "$bad_ns" ]; then
  echo "symbols of the fused objects outside obsverify_fused::" >&2
  echo "$bad_ns" >&2
  status=1
fi
if [ -n "$shared" ]; then
  echo "symbols defined by the fused objects and by another object" >&2
  echo "$shared" >&2
  status=1
fi
if [ -n "$stray" ]; then
  echo "obsverify_fused:: symbols outside the fused objects and the forwarders" >&2
  echo "$stray" >&2
  status=1
fi
# The vector realisation's object (solvers/realisations/vector_math.cc, built with -mavx2) defines no weak
# symbol at all: no inline or template code compiled with AVX2 can reach the pinned build.
if ! grep -q 'vector_math\.cc\.o:' "$tmp/all"; then
  echo "vector_math.cc.o not found in $first" >&2
  status=1
fi
weak_vector=$(grep 'vector_math\.cc\.o:' "$tmp/all" | awk '$2 ~ /^[WV]$/' || true)
if [ -n "$weak_vector" ]; then
  echo "weak symbols in the vector object" >&2
  echo "$weak_vector" >&2
  status=1
fi
echo "fused objects:$members, $(wc -l <"$tmp/fused_names") global or weak symbols, none shared"
exit $status
