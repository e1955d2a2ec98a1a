#!/usr/bin/env bash
# The public ABI of the shared library against its committed baseline
# (abi/libflapfe.abi, libabigail's abidw format; Debian abigail-tools).
#   bash scripts/abi_check.sh BUILD            check BUILD/libflapfe.so (built with -g)
#   bash scripts/abi_check.sh BUILD --update   write the baseline from BUILD
# The check fails when
#  - the library's ABI differs from the baseline in any way abidiff reports
#    (a changed, removed or added public function, variable or type): the
#    change must come with a new baseline, written by --update;
#  - the baseline itself was changed, against its previous committed version,
#    by more than additions (a removed or changed function, variable or type)
#    without a new SOVERSION (the soname recorded in the baseline): so an
#    incompatible change cannot land under the old soname.
# Only the types of the public headers (include/flapfe) count.
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
build=${1:?usage: abi_check.sh BUILD [--update]}
base="$top/abi/libflapfe.abi"
# the library the build's link name points to (a reused build folder may
# still hold an older version's file)
lib=$(readlink -f "$build/libflapfe.so" 2>/dev/null || true)
[ -f "$lib" ] || lib=""
[ -n "$lib" ] || { echo "abi_check: no shared libflapfe in $build"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
dump() { # library -> abi file
  abidw --headers-dir "$top/include/flapfe" --headers-dir "$build/include/flapfe" \
    --drop-private-types --no-corpus-path --no-elf-needed --no-show-locs --out-file "$2" "$1"
}
soname() { sed -n "s/.*soname='\([^']*\)'.*/\1/p" "$1" | head -n 1; }
dump "$lib" "$tmp/cur.abi"
if [ "${2:-}" = --update ]; then
  mkdir -p "$(dirname "$base")"
  cp "$tmp/cur.abi" "$base"
  echo "abi_check: baseline written for $(soname "$base")"
  exit 0
fi
[ -f "$base" ] || { echo "abi_check: no baseline $base (scripts/abi_check.sh BUILD --update)"; exit 1; }
rc=0
abidiff --no-show-locs --added-fns --added-vars "$base" "$tmp/cur.abi" > "$tmp/diff" || rc=$?
# abidiff: 0 none; bit 1 error, bit 2 usage, bit 4 an ABI change, bit 8 an incompatible one;
# added functions alone exit 0, so they are looked for in the report
if [ $rc -ne 0 ] || grep -qE "[1-9][0-9]* Added (function|variable)" "$tmp/diff"; then
  cat "$tmp/diff"
  echo "abi_check: the ABI of $(basename "$lib") differs from abi/libflapfe.abi (abidiff $rc)."
  echo "  If intended: raise SOVERSION (CMakeLists.txt's version) for any change but additions,"
  echo "  say so in CHANGELOG.md, and run: bash scripts/abi_check.sh $build --update"
  exit 1
fi
# the baseline's own history: a baseline that changed (not by additions only)
# against its previous committed version must carry a new soname
if git -C "$top" rev-parse --git-dir >/dev/null 2>&1; then
  prev=$(git -C "$top" log --format=%H -n 1 --skip=1 -- abi/libflapfe.abi || true)
  if [ -n "$prev" ]; then
    git -C "$top" show "$prev:abi/libflapfe.abi" > "$tmp/prev.abi"
    prc=0
    abidiff --no-show-locs "$tmp/prev.abi" "$base" > "$tmp/hist" || prc=$?
    # additions alone (abidiff reports them as a change, 4) keep the soname
    additions_only=0
    if grep -q "Functions changes summary: 0 Removed, 0 Changed" "$tmp/hist" &&
       grep -q "Variables changes summary: 0 Removed, 0 Changed" "$tmp/hist" &&
       ! grep -q "type changes summary\|sub-type change" "$tmp/hist"; then additions_only=1; fi
    if [ $prc -ne 0 ] && [ $additions_only = 0 ] && [ "$(soname "$tmp/prev.abi")" = "$(soname "$base")" ]; then
      cat "$tmp/hist"
      echo "abi_check: the baseline changed the ABI of $(soname "$base") (against commit"
      echo "  ${prev:0:12}) without a new SOVERSION"
      exit 1
    fi
  fi
fi
echo "abi_check: $(basename "$lib") matches the baseline ($(soname "$base"))"
