"""The main job in Python: the insect wing (von Karman plate, 2 % Rayleigh damping at its
first two modes) flapped +-30 deg / +-30 deg at 11.6 Hz in air; its periodic cycle's root
loads, printed and plotted.  python3 insect_wing.py [WING_FILE] [OUT.png]"""
import math, os, sys; import numpy as np; import flapfe
wing = (sys.argv[1:2] or [""])[0] or os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                  "../../data/wings/insect_wing.txt")
f, rad = 11.6, math.pi / 6
mesh = flapfe.Mesh.from_wing_file(wing)
model = flapfe.Model(mesh, geometry=flapfe.Geometry.VON_KARMAN)
f1, f2 = flapfe.Modal(model, n_modes=2).frequencies()
a, b = flapfe.rayleigh_from_ratios(f1, 0.02, f2, 0.02)
model.setup_rotation(flapfe.Stiffening.NONE)  # von Karman: its own in-plane stiffening
kin = flapfe.Kinematics.harmonic(f, rad, beta_amp=rad, beta_phase=math.pi / 2, ramp_cycles=2)
it = flapfe.Integrator(model, kin, flapfe.BladeElement(model), rayleigh_mass=a, rayleigh_stiff=b)
cyc = []
pk = it.run_periodic(1 / f, steps_per_cycle=400, tol=0.005,
                     on_step=lambda c, s: cyc.append([it.time, *it.root_loads()["total"][[2, 4]]]))
t, fz, my = np.array(cyc[-400:]).T
print(f"{f} Hz, {pk['cycles']} cycles: peak Fz {1e3 * pk['total'][2]:.1f} mN, My "
      f"{1e3 * pk['total'][4]:.2f} mN m, slope {pk['max_slope']:.2f} rad")
try:
    import matplotlib; matplotlib.use("Agg"); import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)  # the numbers above are the result; the figure needs python3-matplotlib
fig, ax = plt.subplots(1, 2, figsize=(10, 4)); ph = (t - t[0]) * f
ax[0].plot(ph, fz); ax[0].set(xlabel="fraction of the cycle", ylabel="root Fz [N]")
ax[1].plot(ph, my); ax[1].set(xlabel="fraction of the cycle", ylabel="root My [N m]")
fig.suptitle(f"Insect wing at {f} Hz, von Karman plate: the periodic cycle's root loads")
fig.tight_layout(); fig.savefig(sys.argv[2] if len(sys.argv) > 2 else "insect_wing_cycle.png", dpi=100)
