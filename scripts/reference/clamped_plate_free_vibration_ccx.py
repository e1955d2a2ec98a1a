#!/usr/bin/env python3
"""Independent reference for the large-amplitude free vibration of the
clamped square plate: CalculiX (S8R, NLGEOM), step 1 the static deflection
under p (16 kPa: w / h = 1.8), step 2 the load removed and the plate left
to vibrate (*DYNAMIC, ccx's alpha method, default alpha = -0.05, fixed
increments). Prints `t,w_centre` of step 2; the period of the centre's
oscillation is read from its downward zero crossings.

  python3 scripts/reference/clamped_plate_free_vibration_ccx.py [n] [p] [periods] [inc_per_period]

Not run in CI; the numbers cited in tests/test_vk_dynamics.c came from it.
"""
import os, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ccx_plate import write_plate

n = int(sys.argv[1]) if len(sys.argv) > 1 else 16
p = float(sys.argv[2]) if len(sys.argv) > 2 else 16000.0
periods = float(sys.argv[3]) if len(sys.argv) > 3 else 6.0
ipp = int(sys.argv[4]) if len(sys.argv) > 4 else 100
a, h, E, nu, rho = 0.1, 5e-4, 70e9, 0.3, 2700.0
T_lin = 1.0 / 441.0
m = 2 * n + 1
d = tempfile.mkdtemp(prefix="ccx_free_")
with open(os.path.join(d, "plate.inp"), "w") as f:
    write_plate(f, n, a, E, nu, h, rho)
    f.write("*STEP, NLGEOM, INC=1000\n*STATIC\n0.1, 1.0\n*DLOAD\nEALL, P, %g\n*EL FILE\nENER\n*END STEP\n" % (-p))
    dt = T_lin / ipp
    f.write("*STEP, NLGEOM, INC=100000\n*DYNAMIC, DIRECT\n%g, %g\n" % (dt, periods * T_lin))
    f.write("*DLOAD, OP=NEW\n*NODE PRINT, NSET=NC\nU\n*END STEP\n")
subprocess.run(["ccx", "plate"], cwd=d, check=True, stdout=subprocess.DEVNULL)
t0, rows = None, []
with open(os.path.join(d, "plate.dat")) as f:
    t = None
    for line in f:
        s = line.split()
        if "displacements" in line and "time" in line:
            t = float(s[-1])
            continue
        if t is not None and len(s) == 4:
            try:
                rows.append((t, float(s[3])))
            except ValueError:
                pass
# step 2's times continue from step 1's total time (1.0)
rows = [(t - 1.0, w) for t, w in rows if t > 1.0 + 1e-12]
print("t,w_centre")
for t, w in rows:
    print("%.9g,%.9g" % (t, w))
cr = []
for (t1, w1), (t2, w2) in zip(rows, rows[1:]):
    if (w1 > 0) != (w2 > 0) and (w1 - w2) * (1 if rows[0][1] > 0 else -1) > 0:
        cr.append(t1 + (t2 - t1) * w1 / (w1 - w2))
if len(cr) > 1:
    per = (cr[-1] - cr[0]) / (len(cr) - 1)
    print("# period %.6g s = %.4f of the linear 1/441 s, from %d crossings" % (per, per / T_lin, len(cr)),
          file=sys.stderr)
