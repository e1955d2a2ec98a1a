#!/usr/bin/env python3
"""Independent non-linear dynamic reference for the insect wing's main job:
CalculiX NLGEOM *DYNAMIC in vacuum, undamped (ccx's alpha method, its
default alpha = -0.05; increments of at most the library's step, cut back
where ccx's iteration does not converge), the wing's root driven through the
main job's rotation.

Model. The wing grid of data/wings/insect_wing.txt as one layer of C3D8I
bricks through the thickness (what ccx expands an S4 shell into), each cell
at its own section's thickness about the mid-surface z = 0. A node where
aluminium (0.508 mm) and Mylar (0.104 mm) cells meet has a node pair for
each thickness, the Mylar pair tied to the aluminium one by *EQUATION as
points of the same straight fibre, u(z) = (u_top + u_bot)/2 + z (u_top -
u_bot)/t_A (linear in the displacements and exact for any rigid rotation of
the fibre, so valid at large rotation). S4 shells are not used: in ccx 2.20
a shell cannot be clamped through a large rotation (a *RIGID BODY on shell
nodes does not converge). The root (every node at x = 0, both faces) is
driven: u = (R(t) - I) X, with R = R_Y(theta) R_X(beta), theta = s 30 deg
sin(2 pi f t), beta = s 30 deg cos(2 pi f t), s the library's quintic ramp
over two cycles (flapfe_kinematics_create_ramped), one *AMPLITUDE per
driven coordinate.

Output (CSV on stdout): t, the leading- and trailing-edge tip deflections in
the body frame (the mid-surface's w: the fibre's mean, R^T x - X), and the
root loads in body axes about the root, Fz and My, as the wing pushes on its
support (minus the support's reactions), every increment. The numbers cited
in tests and doc/validation.md came from it; it is not run in CI.

  python3 scripts/reference/insect_wing_dynamic_ccx.py f cycles inc_per_cycle [amp_deg] [refine]
  (defaults 11.6 4 400 30 1; refine r splits each cell r x r in-plane)
"""
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
WING = os.path.join(HERE, "..", "..", "data", "wings", "insect_wing.txt")


def read_wing(path):
    mats, nums = {}, []
    with open(path) as fp:
        lines = fp.read().splitlines()
    body = []
    for ln in lines:
        if ln.startswith("#! material"):
            s = ln.split()
            code = s[2]
            kv = dict(zip(s[4::2], s[5::2]))
            mats[code] = {k: float(v) for k, v in kv.items()}
        elif ln.startswith("#") or not ln.strip():
            continue
        else:
            body.append(ln.strip())
    nx, ny = map(int, body[0].split())
    xs = [float(v) for v in body[1:2 + nx]]
    ys = [float(v) for v in body[2 + nx:3 + nx + ny]]
    rows = body[3 + nx + ny:3 + nx + 2 * ny]
    cells = {}
    for j, row in enumerate(rows):
        for i, c in enumerate(row):
            if c != ".":
                cells[(i, j)] = c
    return mats, xs, ys, cells


def ramp(t, tr):
    if t <= 0.0:
        return 0.0
    if t >= tr:
        return 1.0
    u = t / tr
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


def rotation(t, f, amp):
    s = ramp(t, 2.0 / f)
    th = s * amp * math.sin(2 * math.pi * f * t)
    be = s * amp * math.sin(2 * math.pi * f * t + math.pi / 2)
    cy, sy, cx, sx = math.cos(th), math.sin(th), math.cos(be), math.sin(be)
    ry = [[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]]
    rx = [[1, 0, 0], [0, cx, -sx], [0, sx, cx]]
    return [[sum(ry[a][k] * rx[k][b] for k in range(3)) for b in range(3)] for a in range(3)]


def refine(xs, ys, cells, r):
    """Each cell split r x r (the grid lines divided evenly)."""
    if r == 1:
        return xs, ys, cells
    fx = [xs[i] + (xs[i + 1] - xs[i]) * k / r for i in range(len(xs) - 1) for k in range(r)] + [xs[-1]]
    fy = [ys[j] + (ys[j + 1] - ys[j]) * k / r for j in range(len(ys) - 1) for k in range(r)] + [ys[-1]]
    fc = {}
    for (i, j), c in cells.items():
        for a in range(r):
            for b in range(r):
                fc[(r * i + a, r * j + b)] = c
    return fx, fy, fc


def build(f, cycles, ipc, amp_deg, out, r=1):
    mats, xs, ys, cells = read_wing(WING)
    xs, ys, cells = refine(xs, ys, cells, r)
    amp = math.radians(amp_deg)
    # node stacks: (i, j, code) -> (bottom id, top id)
    codes_at = {}
    for (i, j), c in cells.items():
        for di in (0, 1):
            for dj in (0, 1):
                codes_at.setdefault((i + di, j + dj), set()).add(c)
    thick = {c: m["t"] for c, m in mats.items()}
    nid, stacks, coords = 0, {}, {}
    for key in sorted(codes_at):
        for c in sorted(codes_at[key], key=lambda c: -thick[c]):
            ids = []
            for z in (-0.5 * thick[c], 0.5 * thick[c]):
                nid += 1
                coords[nid] = (xs[key[0]], ys[key[1]], z)
                ids.append(nid)
            stacks[(key[0], key[1], c)] = tuple(ids)
    w = out.write
    w("*HEADING\nInsect wing, bricks, main-job rotation at the root\n*NODE\n")
    for n in sorted(coords):
        w("%d, %.9g, %.9g, %.9g\n" % ((n,) + coords[n]))
    eid = 0
    for c in sorted(mats):
        w("*ELEMENT, TYPE=C3D8I, ELSET=E%s\n" % c)
        for (i, j), cc in sorted(cells.items()):
            if cc != c:
                continue
            eid += 1
            corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]
            bot = [stacks[(a, b, c)][0] for a, b in corners]
            top = [stacks[(a, b, c)][1] for a, b in corners]
            w("%d, %s\n" % (eid, ", ".join(str(v) for v in bot + top)))
    # ties: every thinner stack to the thickest one at its grid node
    w("*EQUATION\n")
    for key, cs in sorted(codes_at.items()):
        cs = sorted(cs, key=lambda c: -thick[c])
        if len(cs) < 2:
            continue
        ab, at = stacks[(key[0], key[1], cs[0])]
        ta = thick[cs[0]]
        for c in cs[1:]:
            mb, mt = stacks[(key[0], key[1], c)]
            r = thick[c] / ta
            for node, ct, cb in ((mt, 0.5 * (1 + r), 0.5 * (1 - r)), (mb, 0.5 * (1 - r), 0.5 * (1 + r))):
                for d in (1, 2, 3):
                    w("3\n%d, %d, 1.0, %d, %d, %.12g, %d, %d, %.12g\n" % (node, d, at, d, -ct, ab, d, -cb))
    for c, m in sorted(mats.items()):
        w("*MATERIAL, NAME=M%s\n*ELASTIC\n%.9g, %.9g\n*DENSITY\n%.9g\n" % (c, m["E"], m["nu"], m["rho"]))
        w("*SOLID SECTION, ELSET=E%s, MATERIAL=M%s\n" % (c, c))
    root = sorted(n for n, (x, y, z) in coords.items() if abs(x) < 1e-12)
    xmax = max(x for x, y, z in coords.values())
    tipkeys = sorted(k for k in codes_at if abs(xs[k[0]] - xmax) < 1e-12)
    le, te = min(tipkeys, key=lambda k: ys[k[1]]), max(tipkeys, key=lambda k: ys[k[1]])
    tip = {}
    for name, key in (("LE", le), ("TE", te)):
        c = sorted(codes_at[key], key=lambda c: -thick[c])[0]
        tip[name] = stacks[(key[0], key[1], c)]
    w("*NSET, NSET=ROOT\n%s\n" % "\n".join(str(n) for n in root))
    w("*NSET, NSET=TIP\n%s\n" % "\n".join(str(n) for n in tip["LE"] + tip["TE"]))
    T = 1.0 / f
    dt = T / ipc
    nsteps = int(round(cycles * ipc))
    times = [k * dt for k in range(nsteps + 1)]
    Rs = [rotation(t, f, amp) for t in times]
    for n in root:
        X = coords[n]
        for d in range(3):
            w("*AMPLITUDE, NAME=A%d_%d\n" % (n, d + 1))
            vals = []
            for t, R in zip(times, Rs):
                vals.append("%.10g, %.10g" % (t, sum(R[d][k] * X[k] for k in range(3)) - X[d]))
            for k in range(0, len(vals), 4):
                w(", ".join(vals[k:k + 4]) + "\n")
    # automatic increments of at most dt: ccx cuts an increment back when its
    # iteration does not converge (fixed increments stopped the refined
    # model at t = 0.128 s at 11.6 Hz)
    w("*STEP, NLGEOM, INC=1000000\n*DYNAMIC\n%.10g, %.10g, %.10g, %.10g\n" % (dt, nsteps * dt, dt * 1e-4, dt))
    for n in root:
        for d in range(3):
            w("*BOUNDARY, AMPLITUDE=A%d_%d\n%d, %d, %d, 1.0\n" % (n, d + 1, n, d + 1, d + 1))
    w("*NODE PRINT, NSET=TIP\nU\n*NODE PRINT, NSET=ROOT\nU, RF\n*END STEP\n")
    return coords, root, tip


def parse(dat):
    """{time: {'U': {node: (3)}, 'RF': {node: (3)}}} from ccx's .dat."""
    out, cur, kind = {}, None, None
    with open(dat) as fp:
        for ln in fp:
            s = ln.split()
            if "and time" in ln:
                t = float(s[-1])
                kind = "U" if ln.strip().startswith("displacements") else "RF" if ln.strip().startswith("forces") else None
                cur = out.setdefault(t, {"U": {}, "RF": {}})
                continue
            if cur is not None and kind and len(s) == 4:
                try:
                    cur[kind][int(s[0])] = tuple(float(v) for v in s[1:])
                except ValueError:
                    pass
    return out


def main():
    f = float(sys.argv[1]) if len(sys.argv) > 1 else 11.6
    cycles = float(sys.argv[2]) if len(sys.argv) > 2 else 4.0
    ipc = int(sys.argv[3]) if len(sys.argv) > 3 else 400
    amp_deg = float(sys.argv[4]) if len(sys.argv) > 4 else 30.0
    r = int(sys.argv[5]) if len(sys.argv) > 5 else 1
    d = tempfile.mkdtemp(prefix="ccx_wing_")
    with open(os.path.join(d, "wing.inp"), "w") as fp:
        coords, root, tip = build(f, cycles, ipc, amp_deg, fp, r)
    subprocess.run(["ccx", "wing"], cwd=d, check=True, stdout=subprocess.DEVNULL,
                   env=dict(os.environ, OMP_NUM_THREADS="1"))
    res = parse(os.path.join(d, "wing.dat"))
    amp = math.radians(amp_deg)
    print("t,w_le_tip,w_te_tip,Fz,My")
    for t in sorted(res):
        r = res[t]
        R = rotation(t, f, amp)
        RT = [[R[b][a] for b in range(3)] for a in range(3)]

        def body(v):
            return [sum(RT[a][k] * v[k] for k in range(3)) for a in range(3)]

        ws = []
        for name in ("LE", "TE"):
            pts = []
            for n in tip[name]:
                X, u = coords[n], r["U"].get(n)
                if u is None:
                    break
                pts.append([X[k] + u[k] for k in range(3)])
            if len(pts) < 2:
                break
            mid = [(pts[0][k] + pts[1][k]) / 2 for k in range(3)]
            X0 = coords[tip[name][0]]
            ws.append(body(mid)[2] - 0.0 * X0[2])
        if len(ws) < 2 or len(r["RF"]) < len(root):
            continue
        F, M = [0.0] * 3, [0.0] * 3
        for n in root:
            X, u, rf = coords[n], r["U"].get(n, (0, 0, 0)), r["RF"][n]
            x = [X[k] + u[k] for k in range(3)]
            for k in range(3):
                F[k] -= rf[k]
            M[0] -= x[1] * rf[2] - x[2] * rf[1]
            M[1] -= x[2] * rf[0] - x[0] * rf[2]
            M[2] -= x[0] * rf[1] - x[1] * rf[0]
        Fb, Mb = body(F), body(M)
        print("%.9g,%.9g,%.9g,%.9g,%.9g" % (t, ws[0], ws[1], Fb[2], Mb[1]))
    print("# ccx run in %s" % d, file=sys.stderr)


if __name__ == "__main__":
    main()
