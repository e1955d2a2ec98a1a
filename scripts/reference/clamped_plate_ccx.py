#!/usr/bin/env python3
"""Independent reference for the clamped square plate under uniform pressure
at large deflection: CalculiX (Debian calculix-ccx), S8R shells, geometric
non-linearity (NLGEOM: full Green-Lagrange), every edge node fully clamped.

  python3 scripts/reference/clamped_plate_ccx.py [n] [pmax] [steps]

writes the deck to a scratch folder, runs ccx and prints
`p,w_centre,u_quarter_x` (the centre's deflection, the x-displacement at
(a/4, a/2)) for every increment. The numbers cited in tests/test_static.c
came from n = 24, 40 and 56 (`... 56 16000 16`; a = 0.1 m, h = 0.5 mm,
E = 70 GPa, nu = 0.3), extrapolated to zero element size linearly in 1/n:
the differences between the three fall by 2.33, the ratio of the 1/n steps
(first order, from the shells' rotation constraint on the edges). About 3
minutes for n = 56. Not run in CI.
"""
import os, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ccx_plate import write_plate

n = int(sys.argv[1]) if len(sys.argv) > 1 else 24       # elements per side (even)
pmax = float(sys.argv[2]) if len(sys.argv) > 2 else 16000.0
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 16
a, h, E, nu = 0.1, 5e-4, 70e9, 0.3
m = 2 * n + 1

d = tempfile.mkdtemp(prefix="ccx_plate_")
with open(os.path.join(d, "plate.inp"), "w") as f:
    write_plate(f, n, a, E, nu, h)
    f.write("*STEP, NLGEOM, INC=1000\n*STATIC, DIRECT\n%g, 1.0\n" % (1.0 / steps))
    f.write("*DLOAD\nEALL, P, %g\n" % (-pmax))
    f.write("*NODE PRINT, NSET=NC\nU\n*NODE PRINT, NSET=NQ\nU\n*END STEP\n")
subprocess.run(["ccx", "plate"], cwd=d, check=True, stdout=subprocess.DEVNULL)
rows, t, block = [], None, None
with open(os.path.join(d, "plate.dat")) as f:
    for line in f:
        s = line.split()
        if "displacements" in line and "time" in line:
            t = float(s[-1]); block = "NC" if "NC" in line.upper() else "NQ"
            continue
        if t is not None and len(s) == 4:
            try:
                vals = [float(x) for x in s]
            except ValueError:
                continue
            rows.append((t, block, vals[1], vals[3]))
print("p,w_centre,u_quarter_x")
byt = {}
for t, b, ux, uz in rows:
    byt.setdefault(t, {})[b] = (ux, uz)
for t in sorted(byt):
    c = byt[t].get("NC", (0, 0)); q = byt[t].get("NQ", (0, 0))
    print("%.6g,%.8g,%.8g" % (t * pmax, abs(c[1]), q[0]))
