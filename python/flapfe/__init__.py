"""libflapfe from Python: the loads on flexible flapping wings.

A thin layer over the C library's ABI (ctypes; no compiler needed to install):
handles as classes freed deterministically (``with`` blocks, or ``close()``),
motion laws and host loads as Python callables, failures raised as
:class:`FlapfeError` carrying the library's message, options as keyword
arguments, enums as :class:`enum.IntEnum`, arrays as numpy arrays.  The C
headers (``include/flapfe``) are the reference for what each call does; the
names here are theirs without the ``flapfe_`` prefix.

The library is loaded at import, found through ``FLAPFE_LIBRARY``, pkg-config or
the system's search path (``flapfe._lib``); its struct layouts are checked against
the bindings' there, so a mismatch fails the import. ``flapfe.load(path)`` loads
another.
"""
import ctypes
import enum

import numpy as np

from . import _lib

__all__ = ["FlapfeError", "Geometry", "Stiffening", "Scheme", "Dof", "load", "version",
           "Material", "Mesh", "Model", "Modal", "Kinematics", "BladeElement", "Integrator",
           "rayleigh_from_ratios"]

_L = None


def load(path=None):
    """Loads the library (path: the shared object; None: the search) and returns
    its ctypes handle; the first use of any class loads it implicitly."""
    global _L
    _L = _lib.open_library(path)
    return _L


def _c():
    return _L if _L is not None else load()


load()  # at import: a library not found, or not matching these layouts, fails here


class FlapfeError(RuntimeError):
    """A failed call: ``status`` (the FLAPFE_E* code), ``reason`` (its text) and
    the library's detail message (``flapfe_last_error``) as the exception text."""

    def __init__(self, status, message):
        self.status = status
        self.reason = _c().flapfe_strerror(status).decode()
        super().__init__(f"{self.reason}: {message}")


def _check(st, cause=None):
    if st != 0:
        err = FlapfeError(st, _c().flapfe_last_error().decode(errors="replace"))
        if cause is not None:
            raise err from cause
        raise err


class Geometry(enum.IntEnum):
    LINEAR = 0
    VON_KARMAN = 1


class Stiffening(enum.IntEnum):
    NONE = 0
    STRIP = 1
    MEMBRANE = 2


class Scheme(enum.IntEnum):
    NEWMARK = 0
    GENERALIZED_ALPHA = 1


class Dof(enum.IntEnum):
    U = 0
    V = 1
    W = 2
    WX = 3
    WY = 4
    WXY = 5


def version():
    """The library's version string."""
    return _c().flapfe_version_string().decode()


def _options(cls, init, kw, what):
    o = cls()
    if init is not None:
        init(ctypes.byref(o), ctypes.sizeof(o))
    elif hasattr(cls, "DEFAULTS"):
        for k, v in cls.DEFAULTS.items():
            setattr(o, k, v)
    names = {f[0] for f in cls._fields_} - {"struct_size"}
    for k, v in kw.items():
        if k not in names:
            raise TypeError(f"{what}: unknown option {k!r} (one of {', '.join(sorted(names))})")
        field = getattr(o, k)
        if isinstance(field, ctypes.Array):
            if len(v) != len(field):
                raise ValueError(f"{what}: {k} takes {len(field)} values")
            for i, x in enumerate(v):
                field[i] = x
        else:
            setattr(o, k, v)
    return o


def _doubles(a, n=None, what="array"):
    a = np.ascontiguousarray(a, dtype=np.float64)
    if n is not None and a.size < n:
        raise ValueError(f"{what}: {a.size} values where {n} are needed")
    return a, a.ctypes.data_as(_lib.PD)


class _Handle:
    """An owned C handle: freed by close(), at the end of a with block, or (as a
    last resort) by the garbage collector. A handle another one borrows (a model
    under an integrator, a base motion under its ramp) is freed only when the
    last borrower is: close() on it marks it closed and defers the free."""
    _free = None

    def __init__(self, ptr, keep=()):
        self._ptr = ptr
        self._closed = False
        self._users = 0
        self._keep = [k for k in keep if k is not None]
        for k in self._keep:
            if isinstance(k, _Handle):
                k._users += 1

    @property
    def handle(self):
        if self._closed or not self._ptr:
            raise ValueError(f"{type(self).__name__} is closed")
        return self._ptr

    def close(self):
        """Frees the handle (deferred while another handle borrows it)."""
        self._closed = True
        if self._users > 0 or not self._ptr:
            return
        getattr(_c(), self._free)(self._ptr)
        self._ptr = None
        for k in self._keep:
            if isinstance(k, _Handle):
                k._users -= 1
                if k._closed and k._users == 0:
                    k.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()  # (a handle still borrowed is left: its borrowers hold it)
        except Exception:
            pass


class Material(_Handle):
    """An isotropic material: Young's modulus E [Pa], Poisson's ratio nu, density rho."""
    _free = "flapfe_material_free"

    def __init__(self, E, nu, rho):
        p = ctypes.c_void_p()
        _check(_c().flapfe_material_create_isotropic(E, nu, rho, ctypes.byref(p)))
        super().__init__(p)


class Mesh(_Handle):
    """A mesh of BFS rectangles with sections and clamps."""
    _free = "flapfe_mesh_free"

    @classmethod
    def from_wing_file(cls, path, refine=1):
        """A wing grid file (flapfe/wing.h), each cell split refine x refine."""
        p = ctypes.c_void_p()
        _check(_c().flapfe_wing_read(str(path).encode(), refine, None, 0, ctypes.byref(p), None))
        return cls(p)

    @classmethod
    def plate(cls, x, y, material, thickness, clamp_x=None):
        """A grid on the lines x, y [m], one section, clamped on x = clamp_x if given."""
        xa, xp = _doubles(x)
        ya, yp = _doubles(y)
        p = ctypes.c_void_p()
        _check(_c().flapfe_mesh_create_grid(xp, xa.size, yp, ya.size, None, 0, ctypes.byref(p)))
        m = cls(p)
        _check(_c().flapfe_mesh_set_section(m.handle, ctypes.c_size_t(-1).value,
                                            material.handle, thickness, 0.0))
        if clamp_x is not None:
            span = float(xa.max() - xa.min())
            _check(_c().flapfe_mesh_clamp_line(m.handle, 0, clamp_x, 1e-9 * span, None))
        return m

    @property
    def node_count(self):
        return _c().flapfe_mesh_node_count(self.handle)

    @property
    def element_count(self):
        return _c().flapfe_mesh_element_count(self.handle)

    def nodes_xy(self):
        """Node coordinates, an (n, 2) array [m]."""
        out = np.empty((self.node_count, 2))
        _check(_c().flapfe_mesh_nodes_xy(self.handle, out.ctypes.data_as(_lib.PD), out.size))
        return out


class Model(_Handle):
    """The finite-element model of a mesh (copied), assembled on creation.
    Options: quadrature_order, penalty_factor, geometry (a Geometry)."""
    _free = "flapfe_model_free"

    def __init__(self, mesh, **options):
        o = _options(_lib.ModelOptions, _c().flapfe_model_options_init, options, "Model")
        p = ctypes.c_void_p()
        _check(_c().flapfe_model_create(mesh.handle, ctypes.byref(o), ctypes.byref(p)))
        super().__init__(p)
        self._nodes = mesh.node_count
        _check(_c().flapfe_model_assemble(self.handle))

    @property
    def dof_count(self):
        return _c().flapfe_model_dof_count(self.handle)

    def dof_indices(self, dof):
        """The global index of `dof` (a Dof) of every node, an integer array."""
        out = np.empty(self._nodes, dtype=np.uintp)
        _check(_c().flapfe_model_dof_indices(self.handle, int(dof),
                                             out.ctypes.data_as(_lib.PS), self._nodes))
        return out.astype(np.int64)

    def setup_rotation(self, stiffening):
        """The rotating-frame bases, once before a moving wing is integrated."""
        _check(_c().flapfe_model_setup_rotation(self.handle, int(stiffening)))

    def mass_properties(self):
        """(mass [kg], centre of mass (3,) [m], inertia about it (3, 3) [kg m^2])."""
        mp = _lib.MassProperties()
        _check(_c().flapfe_model_mass_properties(self.handle, None, ctypes.byref(mp)))
        return mp.mass, np.array(mp.com[:]), np.array(mp.inertia[:]).reshape(3, 3, order="F")


class Modal(_Handle):
    """Natural modes of a model at rest, solved on creation. Options as
    flapfe_modal_options: n_modes, method, use_shift, shift, tol, max_iter, factor."""
    _free = "flapfe_modal_free"

    def __init__(self, model, **options):
        o = _options(_lib.ModalOptions, _c().flapfe_modal_options_init, options, "Modal")
        p = ctypes.c_void_p()
        _check(_c().flapfe_modal_create(model.handle, ctypes.byref(o), ctypes.byref(p)))
        super().__init__(p, keep=[model])
        self._n = model.dof_count
        _check(_c().flapfe_modal_solve(self.handle))

    def __len__(self):
        return _c().flapfe_modal_count(self.handle)

    def frequencies(self):
        """The modes' natural frequencies [Hz], an array."""
        out = np.empty(len(self))
        f = ctypes.c_double()
        for i in range(out.size):
            _check(_c().flapfe_modal_frequency(self.handle, i, ctypes.byref(f)))
            out[i] = f.value
        return out

    def shapes(self):
        """The mode shapes, a (modes, DOFs) array (mass-normalised)."""
        out = np.empty((len(self), self._n))
        for i in range(out.shape[0]):
            _check(_c().flapfe_modal_shape(self.handle, i, out[i].ctypes.data_as(_lib.PD),
                                           self._n))
        return out


class Kinematics(_Handle):
    """A prescribed flapping and pitching motion of the wing's root."""
    _free = "flapfe_kinematics_free"

    @classmethod
    def harmonic(cls, frequency, theta_amp, beta_amp=0.0, beta_phase=0.0, ramp_cycles=0.0,
                 **extra):
        """theta = theta_amp sin(2 pi f t + theta_phase) + theta_mean, beta likewise [rad];
        ramp_cycles > 0 eases it in over that many cycles (flapfe_kinematics_create_ramped)."""
        h = _options(_lib.Harmonic, _c().flapfe_harmonic_init,
                     dict(frequency=frequency, theta_amp=theta_amp, beta_amp=beta_amp,
                          beta_phase=beta_phase, **extra), "Kinematics.harmonic")
        p = ctypes.c_void_p()
        _check(_c().flapfe_kinematics_create_harmonic(ctypes.byref(h), ctypes.byref(p)))
        k = cls(p)
        return k.ramped(ramp_cycles / frequency) if ramp_cycles > 0 else k

    @classmethod
    def flap_pitch(cls, law):
        """A host motion law: law(t) returns (theta, theta_dot, theta_ddot, beta,
        beta_dot, beta_ddot) [rad, rad/s, rad/s^2]; an exception in it fails the call
        that evaluated it, re-raised from there."""
        holder = {}

        def cb(t, out, user):
            try:
                v = [float(x) for x in law(t)]
                if len(v) != 6:
                    raise ValueError(f"the motion law gave {len(v)} values, not 6")
                o = out.contents
                (o.theta, o.theta_dot, o.theta_ddot, o.beta, o.beta_dot, o.beta_ddot) = v
                return 0
            except Exception as e:  # kept for the call that evaluated the law
                holder["error"] = e
                return 1

        fn = _lib.FLAP_PITCH_FN(cb)
        p = ctypes.c_void_p()
        _check(_c().flapfe_kinematics_create_flap_pitch(fn, None, None, ctypes.byref(p)))
        k = cls(p, keep=[fn])
        k._errors = holder
        return k

    def ramped(self, t_ramp):
        """This motion eased in over t_ramp [s] (a new handle; this one stays valid)."""
        p = ctypes.c_void_p()
        _check(_c().flapfe_kinematics_create_ramped(self.handle, t_ramp, ctypes.byref(p)))
        k = Kinematics(p, keep=[self])  # the ramp borrows its base
        k._errors = getattr(self, "_errors", None)
        return k


class BladeElement(_Handle):
    """Quasi-steady blade-element air on a model (flapfe_blade_element_options as
    keyword arguments: rho_air, free_stream, pitch_axis, fit, cop, wagner, ...)."""
    _free = "flapfe_aero_free"

    def __init__(self, model, **options):
        for k in ("cl", "cd", "fit_user", "edges", "n_edges"):
            if k in options:
                raise TypeError(f"BladeElement: option {k!r} is not offered in Python")
        o = _options(_lib.BladeElementOptions, _c().flapfe_blade_element_options_init, options,
                     "BladeElement")
        p = ctypes.c_void_p()
        _check(_c().flapfe_aero_create_blade_element(model.handle, ctypes.byref(o),
                                                     ctypes.byref(p)))
        super().__init__(p, keep=[model])


def rayleigh_from_ratios(f1, zeta1, f2, zeta2):
    """Rayleigh coefficients (a, b) giving damping ratios zeta1, zeta2 at f1, f2 [Hz]."""
    a, b = ctypes.c_double(), ctypes.c_double()
    _check(_c().flapfe_rayleigh_from_ratios(f1, zeta1, f2, zeta2, ctypes.byref(a),
                                            ctypes.byref(b)))
    return a.value, b.value


def _struct_dict(s):
    out = {}
    for name, _ in s._fields_:
        if name == "struct_size":
            continue
        v = getattr(s, name)
        out[name] = np.array(v[:]) if isinstance(v, ctypes.Array) else v
    return out


class Integrator(_Handle):
    """Time integration of a model carried by a motion (or None: at rest), with
    air (or None). Options as flapfe_integrator_options: scheme, rho_inf,
    rayleigh_mass, rayleigh_stiff, max_cut_backs, ..."""
    _free = "flapfe_integrator_free"

    def __init__(self, model, kinematics=None, aero=None, **options):
        o = _options(_lib.IntegratorOptions, _c().flapfe_integrator_options_init, options,
                     "Integrator")
        p = ctypes.c_void_p()
        self._kin = kinematics
        _check(_c().flapfe_integrator_create(model.handle,
                                             kinematics.handle if kinematics else None,
                                             aero.handle if aero else None, ctypes.byref(o),
                                             ctypes.byref(p)))
        super().__init__(p, keep=[model, kinematics, aero])
        self._n = model.dof_count
        self._loads = []

    def _run(self, st):
        errs = getattr(self._kin, "_errors", None) if self._kin else None
        cause = errs.pop("error", None) if errs else None
        for h in self._loads:
            cause = cause or h.pop("error", None)
        _check(st, cause)

    def step(self, dt):
        """One step of dt [s]."""
        self._run(_c().flapfe_integrator_step(self.handle, dt))

    def advance(self, t_out, dt_max):
        """Equal steps of at most dt_max to t_out [s]; the step statistics (a dict)."""
        s = _lib.StepStats()
        self._run(_c().flapfe_integrator_advance(self.handle, t_out, dt_max, ctypes.byref(s)))
        return _struct_dict(s)

    @property
    def time(self):
        return _c().flapfe_integrator_time(self.handle)

    def state(self):
        """(q, v, a): displacements, velocities, accelerations, arrays of the DOFs."""
        q, v, a = np.empty(self._n), np.empty(self._n), np.empty(self._n)
        _check(_c().flapfe_integrator_state(self.handle, q.ctypes.data_as(_lib.PD),
                                            v.ctypes.data_as(_lib.PD),
                                            a.ctypes.data_as(_lib.PD), self._n))
        return q, v, a

    def root_loads(self, ref=None):
        """The wing's loads on its root now (body axes, about the flap hinge or ref):
        a dict of 6-arrays (total, summed, inertial, elastic, aero, external:
        Fx, Fy, Fz, Mx, My, Mz) and the range measures."""
        L = _lib.RootLoads()
        rp = None
        if ref is not None:
            ra, rp = _doubles(ref, 3, "ref")
        _check(_c().flapfe_integrator_root_loads(self.handle, rp, ctypes.byref(L)))
        return _struct_dict(L)

    def stats(self):
        """The step statistics since creation (a dict)."""
        s = _lib.StepStats()
        _check(_c().flapfe_integrator_step_stats(self.handle, ctypes.byref(s)))
        return _struct_dict(s)

    def run_periodic(self, period, on_step=None, **options):
        """Whole cycles of `period` [s] until the peak root loads repeat
        (flapfe_periodic_options: steps_per_cycle, tol, min_cycles, max_cycles,
        step_rtol); on_step(cycle, step) is called after every step of the last
        cycle tried. Returns the cycle's peaks (a dict of arrays and numbers)."""
        o = _options(_lib.PeriodicOptions, None, dict(period=period, **options), "run_periodic")
        holder = {}
        if on_step is not None:
            def cb(integ, cycle, step, user):
                try:
                    on_step(cycle, step)
                    return 0
                except Exception as e:
                    holder["error"] = e
                    return 1
            fn = _lib.STEP_FN(cb)
        else:
            fn = _lib.STEP_FN()
        out = _lib.CyclePeaks()
        self._loads.append(holder)
        try:
            self._run(_c().flapfe_integrator_run_periodic(self.handle, ctypes.byref(o), fn, None,
                                                          ctypes.byref(out)))
        finally:
            self._loads.remove(holder)
        return _struct_dict(out)

    def add_load(self, load, state_dependent=False):
        """A host load: load(t, q, v) returns the nodal load (an array of the DOFs, N and
        N m); with state_dependent every step iterates on it."""
        holder = {}
        def cb(t, q, v, nn, f, user):
            try:
                qa = np.ctypeslib.as_array(q, (nn,)) if q else np.zeros(nn)
                va = np.ctypeslib.as_array(v, (nn,)) if v else np.zeros(nn)
                r = np.asarray(load(t, qa, va), dtype=np.float64)
                if r.shape != (nn,):
                    raise ValueError(f"the load gave shape {r.shape}, not ({nn},)")
                np.ctypeslib.as_array(f, (nn,))[:] = r
                return 0
            except Exception as e:
                holder["error"] = e
                return 1

        fn = _lib.LOAD_FN(cb)
        _check(_c().flapfe_integrator_add_load(self.handle, fn, 1 if state_dependent else 0,
                                               None, None))
        self._keep.append(fn)
        self._loads.append(holder)
