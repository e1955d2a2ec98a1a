#!/usr/bin/env bash
# The examples' --csv output against the references (shared/reference/README.md):
#  plate_modes: Table 1 plate, modes 1-5 within 0.1 % of the thin-plate values;
#  rotating_plate: narrow nu = 0 plate (b/L = 0.05), gamma = 0, 5, 10, first
#  two bending modes within 0.5 % of the rotating-beam tables, about z
#  (flapwise) and y (chordwise), strip and membrane stiffening.
set -euo pipefail
bin=$1
fail=0
check() { # label value reference reltol
  awk -v l="$1" -v v="$2" -v r="$3" -v t="$4" 'BEGIN {
    e = v / r - 1; if (e < 0) e = -e;
    printf "%-34s %12.6f ref %12.6f rel %.2e %s\n", l, v, r, e, (e <= t ? "ok" : "FAIL");
    exit (e <= t ? 0 : 1) }' || fail=1
}
out=$("$bin/plate_modes" --csv)
[ "$(echo "$out" | head -n 1 | cut -d, -f1-2)" = "mode,freq_hz" ] || { echo "bad header"; exit 1; }
ref=(2.0003 8.6088 12.4659 28.0202 34.9831)
for i in 1 2 3 4 5; do
  check "plate_modes mode $i" "$(echo "$out" | awk -F, -v m=$i 'NR > 1 && $1 == m {print $2}')" "${ref[$((i-1))]}" 1e-3
done
# gamma = Omega * s with s = sqrt(12 rho / (E h^2)) L^2 = 0.358569 for the plate below
s=0.3585685828
plate=(--length 1 --width 0.05 --thickness 0.002 --nu 0 --E 70e9 --rho 3000 --nx 40 --ny 2 --modes 3)
omegas="0,$(awk -v s=$s 'BEGIN{printf "%.10g,%.10g", 5/s, 10/s}')"
declare -A REF=([z1]="3.5160 6.4495 11.2023" [z2]="22.0345 25.4461 33.6404"
                [y1]="3.5160 4.0739 5.0490" [y2]="22.0345 24.9500 32.1197")
for st in strip membrane; do
  for ax in z y; do
    csv=$("$bin/rotating_plate" "${plate[@]}" --axis $ax --stiffening $st --omega "$omegas" --csv)
    [ "$(echo "$csv" | head -n 1 | cut -d, -f1-3)" = "omega_rad_s,mode,freq_hz" ] || { echo "bad header"; exit 1; }
    for mode in 1 2; do
      read -r -a r <<< "${REF[$ax$mode]}"
      # modes 1 and 2 of this plate are its first two bending modes (the next is
      # torsion, far above), so rows are taken by mode number
      vals=$(echo "$csv" | awk -F, -v m=$mode 'NR > 1 && $2 == m {print $3}')
      k=0
      for f in $vals; do
        lam=$(awk -v f="$f" -v s=$s 'BEGIN{printf "%.10g", 2*3.14159265358979*f*s}')
        check "rotating $st axis $ax mode $mode g$((k*5))" "$lam" "${r[$k]}" 5e-3
        k=$((k+1))
      done
    done
  done
done
# spin_up --csv, Kane's stand-in (reference section 4), omega_s = 6 rad/s, T = 15 s,
# to 30 s: with stiffening the tip lag stays bounded (< 1 m; Kane: ~0.5 m) and after
# t_s + 1 s oscillates within 0.02 m of zero; without it the beam softens past its
# first frequency (3.80 rad/s, reached at t = 8.5 s) and grows until the library stops
# the run as diverged (deflection past the 10 m span): exit status 3, the rows before
# kept, the last one beyond 1 m and before t_s.
kane=(--length 10 --width 0.3 --thickness 0.02 --nu 0 --rho 200 --nx 20 --ny 2
      --omega-s 6 --t-s 15 --t-end 30 --dt 0.01)
for st in strip none; do
  rc=0
  csv=$("$bin/spin_up" "${kane[@]}" --stiffening $st --csv) || rc=$?
  [ "$(echo "$csv" | head -n 1 | cut -d, -f1-4)" = "t,tip_w,root_Fz,root_My" ] || { echo "bad header"; exit 1; }
  echo "$csv" | awk -F, -v st=$st -v rc=$rc 'NR > 1 { a = $2 < 0 ? -$2 : $2; if (a > peak) peak = a;
      if ($1 > 16 && a > late) late = a; last = $1 }
    END { if (st == "strip") ok = peak < 1 && peak > 0.2 && late < 0.02 && last >= 29.99 && rc == 0;
      else ok = rc == 3 && peak > 1 && peak <= 10 && last > 8.5 && last < 15;
      printf "spin_up %-8s to t = %g (exit %d): peak %.4g m, late %.4g m %s\n", st, last, rc, peak, late, ok ? "ok" : "FAIL";
      exit !ok }' || fail=1
done
if [ -z "${FLAPFE_TEST_SANITIZED:-}${FLAPFE_TEST_QUICK:-}" ]; then # long runs: the gcc release build checks them
# The same spin-up with the von Karman plate and no prestress stiffening: the
# stiffening comes from the plate's own in-plane field. Kane, Ryan & Banerjee's
# peak tip deflection for omega_s = 6 rad/s is 0.574 m (issue 18: within 2 %).
csv=$("$bin/spin_up" "${kane[@]}" --stiffening none --geometry von-karman --csv)
echo "$csv" | awk -F, 'NR > 1 { a = $2 < 0 ? -$2 : $2; if (a > peak) peak = a; last = $1 }
  END { e = peak / 0.574 - 1; if (e < 0) e = -e;
    printf "spin_up von-karman none: peak %.4f m, Kane 0.574 m, rel %.2e %s\n", peak, e, e <= 0.02 ? "ok" : "FAIL";
    exit !(e <= 0.02 && last >= 29.99) }' || fail=1
# large_deflection --csv. Clamped plate (defaults): the centre deflection
# against CalculiX S8R NLGEOM extrapolated to zero element size
# (tests/test_static.c), within 0.2 %.
csv=$("$bin/large_deflection" --case clamped --loads 1000,4000,16000 --csv)
[ "$(echo "$csv" | head -n 1)" = "load,w,u" ] || { echo "large_deflection: bad header"; exit 1; }
ccx=(1.5075e-4 4.4380e-4 8.9718e-4)
k=0
for w in $(echo "$csv" | awk -F, 'NR > 1 {print $2}'); do
  check "large_deflection clamped p$k" "$w" "${ccx[$k]}" 2e-3
  k=$((k+1))
done
fi
# The Sze, Liu & Lo cantilever strip (L 10, b 1, h 0.1, E 1.2e6, nu 0; EI = 100):
# von Karman's own closed form, W = P L^3 / 3 EI and u = -(P / EI)^2 L^5 / 15.
csv=$("$bin/large_deflection" --case cantilever --L 10 --B 1 --h 0.1 --E 1.2e6 --nu 0 \
      --nx 8 --ny 2 --loads 0.2,0.4,1.2 --csv)
for P in 0.2 0.4 1.2; do
  row=$(echo "$csv" | awk -F, -v p=$P 'NR > 1 && $1 == p')
  check "large_deflection cantilever W P=$P" "$(echo "$row" | cut -d, -f2)" \
        "$(awk -v p=$P 'BEGIN{printf "%.10g", p * 1000 / 300}')" 1e-7
  check "large_deflection cantilever U P=$P" "$(echo "$row" | cut -d, -f3)" \
        "$(awk -v p=$P 'BEGIN{printf "%.10g", -p * p * 1e5 / 1e4 / 15}')" 1e-7
done
"$bin/large_deflection" --help | grep -q -- "--loads" || { echo "large_deflection --help"; fail=1; }
"$bin/large_deflection" --case clamped --loads x 2>/dev/null && { echo "large_deflection bad load accepted"; fail=1; }
exit $fail
