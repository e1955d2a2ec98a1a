"""The square plate [0, a]^2 as a CalculiX deck: n x n S8R shells, node set
NEDGE (every edge node), NC (the centre), NQ (the point (a/4, a/2)), every
edge node fixed in all six DOFs (clamped). Shared by the reference scripts
of this folder."""


def write_plate(f, n, a, E, nu, h, rho=None):
    m = 2 * n + 1
    nid = lambda i, j: 1 + i + m * j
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
    # clamped: translations and rotations (fixing the translations of the
    # shell nodes alone leaves the edges simply supported in CalculiX)
    f.write("*BOUNDARY\nNEDGE, 1, 6\n")
    f.write("*MATERIAL, NAME=AL\n*ELASTIC\n%g, %g\n" % (E, nu))
    if rho is not None:
        f.write("*DENSITY\n%g\n" % rho)
    f.write("*SHELL SECTION, ELSET=EALL, MATERIAL=AL\n%g\n" % h)
