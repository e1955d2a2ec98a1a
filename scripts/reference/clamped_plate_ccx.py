#!/usr/bin/env python3
"""Independent reference for the clamped square plate under uniform pressure
at large deflection: CalculiX (Debian calculix-ccx), S8R shells, geometric
non-linearity (NLGEOM: full Green-Lagrange), every edge node fully clamped.

  python3 scripts/reference/clamped_plate_ccx.py [n] [pmax] [steps]

writes the deck to a scratch folder, runs ccx and prints `p,w_centre,u_x`
at the centre for every increment. The numbers cited in
tests/test_static.c came from `... 24 16000 16` (a = 0.1 m, h = 0.5 mm,
E = 70 GPa, nu = 0.3). Not run in CI.
"""
import os, subprocess, sys, tempfile

n = int(sys.argv[1]) if len(sys.argv) > 1 else 24       # elements per side (even)
pmax = float(sys.argv[2]) if len(sys.argv) > 2 else 16000.0
steps = int(sys.argv[3]) if len(sys.argv) > 3 else 16
a, h, E, nu = 0.1, 5e-4, 70e9, 0.3
m = 2 * n + 1

def nid(i, j):
    return 1 + i + m * j

d = tempfile.mkdtemp(prefix="ccx_plate_")
with open(os.path.join(d, "plate.inp"), "w") as f:
    f.write("*NODE, NSET=NALL\n")
    for j in range(m):
        for i in range(m):
            if i % 2 and j % 2:
                continue
            f.write("%d, %.12g, %.12g, 0\n" % (nid(i, j), a * i / (m - 1), a * j / (m - 1)))
    f.write("*ELEMENT, TYPE=S8R, ELSET=EALL\n")
    e = 1
    for ej in range(n):
        for ei in range(n):
            i0, j0 = 2 * ei, 2 * ej
            c = [nid(i0, j0), nid(i0 + 2, j0), nid(i0 + 2, j0 + 2), nid(i0, j0 + 2),
                 nid(i0 + 1, j0), nid(i0 + 2, j0 + 1), nid(i0 + 1, j0 + 2), nid(i0, j0 + 1)]
            f.write("%d, %s\n" % (e, ", ".join(str(x) for x in c)))
            e += 1
    f.write("*NSET, NSET=NEDGE\n")
    edge = [nid(i, j) for j in range(m) for i in range(m)
            if (i in (0, m - 1) or j in (0, m - 1)) and not (i % 2 and j % 2)]
    for k in range(0, len(edge), 8):
        f.write(", ".join(str(x) for x in edge[k:k + 8]) + "\n")
    f.write("*NSET, NSET=NC\n%d\n" % nid(n, n))
    f.write("*NSET, NSET=NQ\n%d\n" % nid(n // 2, n))
    f.write("*BOUNDARY\nNEDGE, 1, %d\n" % (6 if os.environ.get("CCX_ROT") else 3))
    f.write("*MATERIAL, NAME=AL\n*ELASTIC\n%g, %g\n" % (E, nu))
    f.write("*SHELL SECTION, ELSET=EALL, MATERIAL=AL\n%g\n" % h)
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
