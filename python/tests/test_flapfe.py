"""The Python layer over the C ABI: each test checks a value against the C
library's own (the same call made in C, a closed form, or the README's
figures), so a binding that passes the wrong field or array fails here."""
import ctypes
import math
import os

import numpy as np
import pytest

import flapfe
from flapfe import _lib

HERE = os.path.dirname(os.path.abspath(__file__))
WING = os.environ.get("FLAPFE_WING", os.path.join(HERE, "..", "..", "data", "wings",
                                                  "insect_wing.txt"))


def cantilever(geometry=flapfe.Geometry.LINEAR):
    """Aluminium 0.1 x 0.05 m, 0.5 mm, 4 x 2 elements, clamped at x = 0."""
    mat = flapfe.Material(70e9, 0.3, 2700)
    mesh = flapfe.Mesh.plate(np.linspace(0, 0.1, 5), np.linspace(0, 0.05, 3), mat, 0.5e-3,
                             clamp_x=0.0)
    return mesh, flapfe.Model(mesh, geometry=geometry)


def test_version_and_layouts():
    v = flapfe.version()
    assert v.count(".") == 2
    lib = flapfe.load(os.environ.get("FLAPFE_LIBRARY"))
    for S in _lib.STRUCTS:  # the import checked them; once more, by hand
        assert lib.flapfe_struct_size(S._c_name.encode()) == ctypes.sizeof(S)


def test_a_layout_that_does_not_match_fails_loudly(monkeypatch):
    class Short(ctypes.Structure):
        _c_name = "flapfe_step_stats"
        _fields_ = [("struct_size", ctypes.c_size_t)]
    monkeypatch.setattr(_lib, "STRUCTS", _lib.STRUCTS + [Short])
    with pytest.raises(ImportError, match="flapfe_step_stats is [0-9]+ bytes"):
        _lib.open_library(os.environ.get("FLAPFE_LIBRARY"))


def test_insect_wing_modes_and_bulk_arrays():
    with flapfe.Mesh.from_wing_file(WING) as mesh, flapfe.Model(mesh) as model:
        assert mesh.element_count == 311 and model.dof_count == 2094  # README
        xy = mesh.nodes_xy()
        assert xy.shape == (mesh.node_count, 2)
        assert xy[:, 0].max() == pytest.approx(0.1102)  # the grid's last x line (110 mm span)
        w = model.dof_indices(flapfe.Dof.W)
        assert sorted(w) == sorted(set(w)) and w.size == mesh.node_count
        assert np.all(w % 6 == 2)  # node-major numbering: u v w wx wy wxy
        mass, com, _ = model.mass_properties()
        assert mass == pytest.approx(1.9398e-3, rel=1e-4)
        with flapfe.Modal(model, n_modes=4) as md:
            f = md.frequencies()
            assert f == pytest.approx([22.926, 34.206, 67.836, 75.293], abs=1e-3)  # README
            phi = md.shapes()
            assert phi.shape == (4, model.dof_count)


def test_errors_are_exceptions_with_the_message():
    with pytest.raises(flapfe.FlapfeError, match="no_such_wing.txt") as e:
        flapfe.Mesh.from_wing_file("/nonexistent/no_such_wing.txt")
    assert e.value.status < 0 and e.value.reason
    mesh, model = cantilever()
    with pytest.raises(TypeError, match="unknown option 'rayleigh'"):
        flapfe.Integrator(model, rayleigh=0.1)
    with pytest.raises(flapfe.FlapfeError, match="dt"):
        flapfe.Integrator(model).step(-1.0)


def test_a_python_motion_law_equals_the_built_in_one():
    """The same harmonic flap as a Python callable and as the C law: the same
    root loads after 40 steps, to round-off."""
    f, A = 10.0, 0.3
    w = 2 * math.pi * f

    def law(t):
        return (A * math.sin(w * t), A * w * math.cos(w * t), -A * w * w * math.sin(w * t),
                0.0, 0.0, 0.0)

    out = []
    for kin in (flapfe.Kinematics.harmonic(f, A), flapfe.Kinematics.flap_pitch(law)):
        mesh, model = cantilever()
        model.setup_rotation(flapfe.Stiffening.MEMBRANE)
        it = flapfe.Integrator(model, kin)
        it.advance(40 / (200 * f), 1 / (200 * f))
        out.append(it.root_loads()["total"])
    assert np.abs(out[0]).max() > 0
    np.testing.assert_allclose(out[1], out[0], rtol=1e-12, atol=1e-15)


def test_an_exception_in_a_callback_comes_back():
    def law(t):
        if t > 0.003:
            raise ZeroDivisionError("host law failed")
        return (0.0,) * 6
    mesh, model = cantilever()
    model.setup_rotation(flapfe.Stiffening.MEMBRANE)
    it = flapfe.Integrator(model, flapfe.Kinematics.flap_pitch(law))
    with pytest.raises(flapfe.FlapfeError, match="callback") as e:
        it.advance(0.01, 1e-3)
    assert isinstance(e.value.__cause__, ZeroDivisionError)
    assert it.time == pytest.approx(0.003, abs=1e-3)  # the last good step stays


def test_a_host_load_and_its_resultant():
    """1 mN on every node's w: the external part of the root loads is its
    resultant, Fz = nodes x 1 mN, My = -sum x 1 mN (about the root)."""
    mesh, model = cantilever()
    w = model.dof_indices(flapfe.Dof.W)
    f = np.zeros(model.dof_count)
    f[w] = 1e-3
    it = flapfe.Integrator(model, rayleigh_mass=50.0)
    it.add_load(lambda t, q, v: f)
    it.step(1e-4)
    ext = it.root_loads()["external"]
    x = mesh.nodes_xy()[:, 0]
    assert ext[2] == pytest.approx(1e-3 * mesh.node_count, rel=1e-12)
    assert ext[4] == pytest.approx(-1e-3 * x.sum(), rel=1e-12)
    q, v, a = it.state()
    assert q[w].max() > 0  # the plate moves with the load


def test_close_is_deferred_while_borrowed():
    mesh, model = cantilever()
    with model:
        it = flapfe.Integrator(model)
    with pytest.raises(ValueError, match="closed"):
        model.handle
    it.step(1e-3)  # the model is still there for its borrower
    it.close()
    assert model._ptr is None  # freed with its last borrower


def test_run_periodic_returns_the_cycle():
    mesh, model = cantilever()
    model.setup_rotation(flapfe.Stiffening.MEMBRANE)
    a, b = flapfe.rayleigh_from_ratios(40.0, 0.05, 200.0, 0.05)
    kin = flapfe.Kinematics.harmonic(5.0, 0.3, ramp_cycles=1)
    it = flapfe.Integrator(model, kin, rayleigh_mass=a, rayleigh_stiff=b)
    seen = []
    pk = it.run_periodic(0.2, on_step=lambda c, s: seen.append(s), steps_per_cycle=100,
                         tol=1e-3)
    assert pk["cycles"] >= 2 and pk["total"].shape == (6,)
    assert len(seen) >= 100
    # the peak of the total Fz is what root_loads sees over the last cycle
    assert pk["total"][2] > 0 and pk["change"] <= 1e-3


def test_the_mirrors_read_the_c_defaults_in_their_fields():
    """Each options struct filled by the library's own _init reads, through the
    Python mirror, the defaults the headers document, field by field: a field
    out of order or of the wrong type reads another's value."""
    from flapfe import _options
    c = flapfe._c()
    m = _options(_lib.ModelOptions, c.flapfe_model_options_init, {}, "t")
    assert (m.quadrature_order, m.penalty_factor, m.geometry) == (5, 1e8, 0)
    o = _options(_lib.ModalOptions, c.flapfe_modal_options_init, {}, "t")
    assert (o.n_modes, o.use_shift, o.shift, o.tol, o.max_iter) == (10, 0, 0.0, 1e-12, 300)
    i = _options(_lib.IntegratorOptions, c.flapfe_integrator_options_init, {}, "t")
    assert (i.scheme, i.gamma, i.beta, i.rho_inf, i.rayleigh_mass, i.rayleigh_stiff,
            i.linear_solve, i.tol, i.max_iter, i.gyroscopic, i.load_tol, i.max_load_iter,
            i.divergence_ratio, i.estimate_error, i.max_cut_backs) == \
        (0, 0.5, 0.25, 0.8, 0.0, 0.0, 0, 1e-12, 30, 1, 1e-10, 50, 1.0, 0, 6)
    b = _options(_lib.BladeElementOptions, c.flapfe_blade_element_options_init, {}, "t")
    assert (b.fit, b.terms, o.method, o.factor) == (0, 7, 0, 0)
    assert (b.rho_air, list(b.free_stream), b.pitch_axis, b.cop, b.n_edges, b.rotational_cop,
            list(b.up), list(b.forward), b.wagner) == \
        (1.225, [0.0] * 3, 0.0, -1.0, 0, 0.5, [0.0, -1.0, 0.0], [0.0] * 3, 0)


def test_the_integrator_stays_usable_after_a_callback_exception():
    calls = {"n": 0}

    def law(t):
        calls["n"] += 1
        if t > 0.003:
            raise RuntimeError("host law failed")
        return (0.01 * t,) + (0.0,) * 5
    mesh, model = cantilever()
    model.setup_rotation(flapfe.Stiffening.MEMBRANE)
    it = flapfe.Integrator(model, flapfe.Kinematics.flap_pitch(law))
    with pytest.raises(flapfe.FlapfeError):
        it.advance(0.01, 1e-3)
    t = it.time
    q, v, a = it.state()  # the last good state, readable
    assert np.all(np.isfinite(q)) and it.root_loads()["total"].shape == (6,)
    with pytest.raises(flapfe.FlapfeError) as e:  # again: the same, cleanly
        it.step(1e-3)
    assert isinstance(e.value.__cause__, RuntimeError) and it.time == t


@pytest.mark.skipif(not os.environ.get("FLAPFE_EXAMPLES") or os.environ.get("FLAPFE_TEST_QUICK"),
                    reason="the C examples' folder (FLAPFE_EXAMPLES) is not given, or a quick run")
def test_the_python_main_job_reproduces_the_c_one(tmp_path):
    """python/examples/insect_wing.py against examples/insect_wing --freqs 11.6: the same
    peaks to the digits the Python example prints."""
    import re
    import subprocess
    import sys
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    c = subprocess.run([os.path.join(os.environ["FLAPFE_EXAMPLES"], "insect_wing"), "--freqs",
                        "11.6", "--out", str(tmp_path / "c_main_job")],
                       capture_output=True, text=True, env=env, check=True).stdout
    row = next(l for l in c.splitlines() if l.strip().startswith("11.60 "))
    cols = row.replace("|", " ").split()
    fz_c, my_c = float(cols[2]), float(cols[6])  # Fz [mN], My [mN m]
    py = subprocess.run([sys.executable, os.path.join(HERE, "..", "examples", "insect_wing.py"),
                         WING, str(tmp_path / "py_main_job.png")],
                        capture_output=True, text=True, env=env, check=True).stdout
    m = re.search(r"peak Fz ([0-9.]+) mN, My ([0-9.]+) mN m", py)
    assert m, py
    assert m.group(1) == f"{fz_c:.1f}" and m.group(2) == f"{my_c:.2f}"
