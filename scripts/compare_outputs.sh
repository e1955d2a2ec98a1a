#!/usr/bin/env bash
# Every example's text output (stdout, CSV, VTK, wing and mesh files) for a
# refactoring that must not change behaviour: `run` writes them into a folder,
# `diff` compares two folders file by file, to the last digit (plots are
# skipped: they are pictures of the same CSV).
#
#   scripts/compare_outputs.sh run  BUILD_DIR OUT_DIR   # BUILD_DIR/examples/...
#   scripts/compare_outputs.sh diff OLD_DIR NEW_DIR     # exit 1 on any difference
#
# Typical use: build the last release in a worktree, run both, diff:
#   git worktree add /tmp/base v0.3.0 && cmake -S /tmp/base -B /tmp/base/build ...
#   scripts/compare_outputs.sh run /tmp/base/build /tmp/out-old
#   scripts/compare_outputs.sh run build /tmp/out-new
#   scripts/compare_outputs.sh diff /tmp/out-old /tmp/out-new
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

run() {
  local bin=$1/examples out=$2
  rm -rf "$out" && mkdir -p "$out"
  # each example: its name, then its arguments; --out folders go under $out
  "$bin/plate_mesh" > "$out/plate_mesh.txt"
  "$bin/plate_modes" --out "$out/plate_modes" > "$out/plate_modes.txt"
  "$bin/plate_modes" --csv > "$out/plate_modes.csv"
  "$bin/rotating_plate" --out "$out/rotating_plate" > "$out/rotating_plate.txt"
  "$bin/rotating_plate" --length 1 --width 0.05 --thickness 0.002 --nu 0 --E 70e9 --rho 3000 \
    --nx 40 --ny 2 --modes 3 --axis y --stiffening membrane --omega 0,13.94,27.89 --csv \
    > "$out/rotating_plate_y.csv"
  "$bin/spin_up" --out "$out/spin_up" > "$out/spin_up.txt"
  "$bin/custom_motion" > "$out/custom_motion.txt"
  "$bin/custom_motion" 20 > "$out/custom_motion_20.txt"
  "$bin/flap_aero" --out "$out/flap_aero" > "$out/flap_aero.txt"
  "$bin/flap_aero" --rigid --cycles 2 > "$out/flap_aero_rigid.txt"
  "$bin/flap_aero" --model quasi-steady --free-stream 3 --cycles 2 > "$out/flap_aero_paper.txt"
  "$bin/insect_wing" --csv --wing "$here/data/wings/insect_wing.txt" > "$out/insect_wing_modes.csv"
  "$bin/insect_wing" --wing "$here/data/wings/insect_wing.txt" --out "$out/insect_wing" \
    > "$out/insect_wing.txt"
  "$bin/insect_wing" --wing "$here/data/wings/insect_wing.txt" --reduced --freqs 5,11.6 \
    --out "$out/insect_wing_reduced" > "$out/insect_wing_reduced.txt"
  "$bin/planform" --out "$out/planform" > "$out/planform.txt"
  if [ -x "$bin/mpi_sweep" ]; then "$bin/mpi_sweep" --threads 2 > "$out/mpi_sweep.csv"; fi
  find "$out" -name '*.png' -delete
  # the folders the examples were given appear in their text: make them equal
  grep -rl -- "$out" "$out" | while read -r f; do sed -i "s#$out#OUT#g" "$f"; done
  echo "wrote $(find "$out" -type f | wc -l) files to $out"
}

compare() {
  local old=$1 new=$2 bad=0
  while read -r f; do
    if [ ! -f "$new/$f" ]; then echo "missing in $new: $f"; bad=1
    elif ! cmp -s "$old/$f" "$new/$f"; then
      echo "differs: $f ($(diff "$old/$f" "$new/$f" | grep -c '^<') lines)"; bad=1
    fi
  done < <(cd "$old" && find . -type f | sort)
  while read -r f; do
    [ -f "$old/$f" ] || { echo "new in $new: $f"; bad=1; }
  done < <(cd "$new" && find . -type f | sort)
  [ $bad = 0 ] && echo "identical: $(cd "$old" && find . -type f | wc -l) files"
  return $bad
}

case "${1:-}" in
  run) run "$2" "$3" ;;
  diff) compare "$2" "$3" ;;
  *) echo "usage: $0 run BUILD_DIR OUT_DIR | diff OLD_DIR NEW_DIR" >&2; exit 2 ;;
esac
