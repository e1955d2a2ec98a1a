#!/usr/bin/env bash
# Sets up a fresh Debian machine, builds libflapfe and reproduces the paper's
# results into results/ (see README.md, "What the examples reproduce").
set -euo pipefail
cd "$(dirname "$0")/.."
pkgs="build-essential cmake pkg-config liblapacke-dev libopenblas-dev libcmocka-dev
  libarpack2-dev libsuitesparse-dev gnuplot-nox python3-numpy python3-pytest"
if command -v apt-get >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then SUDO=""
  elif command -v sudo >/dev/null 2>&1; then SUDO="sudo"
  else
    echo "reproduce: installing the Debian packages needs root: run this as root (su -c 'bash"
    echo "scripts/reproduce.sh'), or install sudo, or install them yourself and rerun:"
    echo "  apt-get install --no-install-recommends" $pkgs
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  # (gmsh, for the Gmsh file tests, and the CI tools are .ci/run's, not needed here)
  # shellcheck disable=SC2086
  $SUDO apt-get install -y -qq --no-install-recommends $pkgs >/dev/null
fi
# the build's output in a log; on failure its errors on the terminal
mkdir -p build
log=build/reproduce-build.log
# the README's test command configures build/ the same way, so it rebuilds nothing
if ! { cmake -S . -B build -DFLAPFE_WERROR=ON && cmake --build build -j2; } >"$log" 2>&1; then
  echo "reproduce: the build failed; its errors (the whole log: $log):"
  grep -iE -B2 -A3 "error|warning|not found|could not" "$log" | head -n 60
  exit 1
fi
mkdir -p results
# the examples run their cases on both cores (flapfe_sweep_run): OpenBLAS's own
# threads would spin against them (measured on 0.7: the von Karman job 2 min 44 s against 55 s)
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
echo "== First test case: Table 1 plate, modes (paper Table 2)"
build/examples/plate_modes --out results/plate_modes | tee results/plate_modes.txt
build/examples/plate_modes --csv > results/plate_modes.csv
echo
echo "== First test case: rotating plate, with and without dynamic stiffening (paper Figs. 4-5)"
build/examples/rotating_plate --out results/rotating_plate | tee results/rotating_plate.txt
echo
echo "== First test case: spin-up, with and without dynamic stiffening (paper Fig. 6; Kane 1987)"
build/examples/spin_up --out results/spin_up | tee results/spin_up.txt
echo
echo "== Second test case: the insect-like aluminium-Mylar wing, modes and root loads (paper Tables 3-4, Figs. 10-12),"
echo "   the von Karman plate (large deflections; damping on its own strain rates; about 1.5 min)"
build/examples/insect_wing --out results/insect_wing | tee results/insect_wing.txt
echo
echo "== The same wing with the linear plate beside it (small deflections: out of its range here)"
build/examples/insect_wing --geometry linear --out results/insect_wing_linear | tee results/insect_wing_linear.txt
echo
echo "== The insect wing from its outline (planform, regions, snapped grid, writer)"
build/examples/planform --out results/planform | tee results/planform.txt
echo
echo "== A host motion law (callback) and its root loads"
build/examples/custom_motion | tee results/custom_motion.txt
echo
echo "== Aerodynamics: a flapping plate with blade-element loads coupled into every step"
build/examples/flap_aero --out results/flap_aero | tee results/flap_aero.txt
echo
echo "== Unsteady circulation: Wagner's lag against Theodorsen's C(k) (a plunging rigid strip)"
build/examples/unsteady_strip | tee results/unsteady_strip.txt
echo
echo "== Aeroelastic stability in forward flight: a plate wing's flutter and divergence speeds"
build/examples/aeroelastic_stability | tee results/aeroelastic_stability.txt
build/examples/aeroelastic_stability --csv > results/aeroelastic_stability.csv
echo
echo "Results written to $(pwd)/results"
