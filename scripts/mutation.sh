#!/usr/bin/env bash
# Mutation testing: applies each deliberate bug of scripts/mutants.txt in turn to a
# scratch copy of the committed tree, rebuilds, runs the test suite and reports
# which mutants the suite kills and which survive. Not part of CI (it takes about
# half a minute per mutant on two cores).
#   bash scripts/mutation.sh [mutants-file]        (default scripts/mutants.txt)
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
list=${1:-$top/scripts/mutants.txt}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
git -C "$top" archive HEAD | tar -x -C "$work"
[ -d "$top/../shared" ] && ln -s "$(cd "$top/../shared" && pwd)" "$(dirname "$work")/shared" 2>/dev/null || true
export OPENBLAS_NUM_THREADS=1
cmake -S "$work" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DFLAPFE_BUILD_BENCH=OFF >/dev/null
cmake --build "$work/build" -j2 >/dev/null
ctest --test-dir "$work/build" -j2 >/dev/null || { echo "the unmutated suite fails: stop"; exit 1; }
killed=0 survived=0 total=0
printf '%-8s %-36s %s\n' result file mutant
while IFS=$'\t' read -r file search replace what; do
  [ -z "$file" ] && continue
  case "$file" in \#*) continue ;; esac
  total=$((total + 1))
  cp "$work/$file" "$work/$file.orig"
  if ! python3 - "$work/$file" "$search" "$replace" <<'PY'
import sys
p, a, b = sys.argv[1], sys.argv[2], sys.argv[3]
s = open(p).read()
if s.count(a) != 1:
    sys.exit(1)
open(p, 'w').write(s.replace(a, b))
PY
  then
    printf '%-8s %-36s %s\n' "STALE" "$file" "$what (text not found once)"
    total=$((total - 1))
    continue
  fi
  # (no command in the loop may read the list on stdin)
  if ! cmake --build "$work/build" -j2 </dev/null >/dev/null 2>&1; then
    result=killed # does not even compile
  elif ctest --test-dir "$work/build" -j2 --timeout 300 </dev/null >/dev/null 2>&1; then
    result=SURVIVED
  else
    result=killed
  fi
  mv "$work/$file.orig" "$work/$file"
  touch "$work/$file"
  if [ "$result" = killed ]; then killed=$((killed + 1)); else survived=$((survived + 1)); fi
  printf '%-8s %-36s %s\n' "$result" "$file" "$what"
done < "$list"
cmake --build "$work/build" -j2 >/dev/null
echo "mutation score: $killed of $total killed ($survived survived), $(date -u +%Y-%m-%d)"
