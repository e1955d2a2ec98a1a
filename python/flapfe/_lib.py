"""The shared library, its structs and signatures (ctypes, ABI mode: no compiler).

Found, in order: the path given to :func:`flapfe.load`, the environment
variable ``FLAPFE_LIBRARY`` (a file), ``pkg-config --variable=libdir flapfe``,
then the system's search path.  Every struct mirrored here is checked against
``flapfe_struct_size`` of the library loaded: a layout that does not match
raises ImportError at load, never a silent overrun.
"""
import ctypes
import ctypes.util
import os
import subprocess

c_size_t, c_double, c_int, c_uint = ctypes.c_size_t, ctypes.c_double, ctypes.c_int, ctypes.c_uint
c_void_p, c_char_p = ctypes.c_void_p, ctypes.c_char_p
P = ctypes.POINTER
D3, D6, D9 = c_double * 3, c_double * 6, c_double * 9


class _Versioned(ctypes.Structure):
    """A struct whose first member is struct_size (set on construction)."""

    def __init__(self, **kw):
        super().__init__()
        self.struct_size = ctypes.sizeof(self)
        for k, v in kw.items():
            setattr(self, k, v)


class ModelOptions(_Versioned):
    _c_name = "flapfe_model_options"
    _fields_ = [("struct_size", c_size_t), ("quadrature_order", c_uint),
                ("penalty_factor", c_double), ("geometry", c_int)]


class ModalOptions(_Versioned):
    _c_name = "flapfe_modal_options"
    _fields_ = [("struct_size", c_size_t), ("n_modes", c_size_t), ("method", c_int),
                ("use_shift", c_int), ("shift", c_double), ("tol", c_double),
                ("max_iter", c_size_t), ("factor", c_int)]


class Harmonic(_Versioned):
    _c_name = "flapfe_harmonic"
    _fields_ = [("struct_size", c_size_t), ("frequency", c_double), ("theta_amp", c_double),
                ("theta_phase", c_double), ("theta_mean", c_double), ("beta_amp", c_double),
                ("beta_phase", c_double), ("beta_mean", c_double)]


class IntegratorOptions(_Versioned):
    _c_name = "flapfe_integrator_options"
    _fields_ = [("struct_size", c_size_t), ("scheme", c_int), ("gamma", c_double),
                ("beta", c_double), ("rho_inf", c_double), ("rayleigh_mass", c_double),
                ("rayleigh_stiff", c_double), ("linear_solve", c_int), ("tol", c_double),
                ("max_iter", c_size_t), ("gyroscopic", c_int), ("load_tol", c_double),
                ("max_load_iter", c_size_t), ("divergence_ratio", c_double),
                ("estimate_error", c_int), ("max_cut_backs", c_size_t)]


class PeriodicOptions(_Versioned):
    _c_name = "flapfe_periodic_options"
    _fields_ = [("struct_size", c_size_t), ("period", c_double), ("steps_per_cycle", c_size_t),
                ("tol", c_double), ("min_cycles", c_size_t), ("max_cycles", c_size_t),
                ("ref", P(c_double)), ("step_rtol", c_double), ("step_atol", c_double)]
    # FLAPFE_PERIODIC_OPTIONS_INIT (integrator.h): no _init function in C
    DEFAULTS = dict(period=0.0, steps_per_cycle=200, tol=0.01, min_cycles=2, max_cycles=40,
                    step_rtol=0.0, step_atol=1e-12)


class CyclePeaks(_Versioned):
    _c_name = "flapfe_cycle_peaks"
    _fields_ = [("struct_size", c_size_t), ("cycles", c_size_t), ("change", c_double),
                ("total", D6), ("inertial", D6), ("elastic", D6), ("aero", D6),
                ("external", D6), ("remaining", c_double), ("steps_per_cycle", c_size_t),
                ("max_error_ratio", c_double), ("mean_lift", c_double),
                ("mean_thrust", c_double), ("max_slope", c_double),
                ("max_deflection_ratio", c_double), ("max_panel_ratio", c_double),
                ("linear_range_exceeded", c_int), ("model_range_exceeded", c_int)]


class RootLoads(_Versioned):
    _c_name = "flapfe_root_loads"
    _fields_ = [("struct_size", c_size_t), ("total", D6), ("summed", D6), ("inertial", D6),
                ("elastic", D6), ("aero", D6), ("external", D6), ("max_slope", c_double),
                ("deflection_ratio", c_double), ("panel_ratio", c_double),
                ("linear_range_exceeded", c_int), ("model_range_exceeded", c_int)]


class StepStats(_Versioned):
    _c_name = "flapfe_step_stats"
    _fields_ = [("struct_size", c_size_t), ("iterations", c_size_t), ("load_passes", c_size_t),
                ("refactored", c_int), ("steps", c_size_t), ("last_dt", c_double),
                ("max_slope", c_double), ("max_deflection_ratio", c_double),
                ("max_panel_ratio", c_double), ("linear_range_exceeded", c_int),
                ("error_estimate", c_double), ("rejected", c_size_t), ("min_dt", c_double),
                ("max_dt", c_double), ("error_sum", c_double), ("negative_pivots", c_size_t),
                ("indefinite_steps", c_size_t), ("cut_backs", c_size_t),
                ("model_range_exceeded", c_int)]


class MassProperties(ctypes.Structure):
    _c_name = "flapfe_mass_properties"
    _fields_ = [("mass", c_double), ("com", D3), ("inertia", D9)]


COEF_FN = ctypes.CFUNCTYPE(c_int, c_double, P(c_double), c_void_p)


class BladeElementOptions(_Versioned):
    _c_name = "flapfe_blade_element_options"
    _fields_ = [("struct_size", c_size_t), ("rho_air", c_double), ("free_stream", D3),
                ("pitch_axis", c_double), ("fit", c_int), ("terms", c_uint), ("cop", c_double),
                ("cl", COEF_FN), ("cd", COEF_FN), ("fit_user", c_void_p), ("n_edges", c_size_t),
                ("edges", P(c_double)), ("rotational_cop", c_double), ("up", D3),
                ("forward", D3), ("wagner", c_int)]


class FlapPitch(ctypes.Structure):
    _c_name = "flapfe_flap_pitch"
    _fields_ = [("theta", c_double), ("theta_dot", c_double), ("theta_ddot", c_double),
                ("beta", c_double), ("beta_dot", c_double), ("beta_ddot", c_double)]


STRUCTS = [ModelOptions, ModalOptions, Harmonic, IntegratorOptions, PeriodicOptions,
           CyclePeaks, RootLoads, StepStats, MassProperties, BladeElementOptions, FlapPitch]

FLAP_PITCH_FN = ctypes.CFUNCTYPE(c_int, c_double, P(FlapPitch), c_void_p)
LOAD_FN = ctypes.CFUNCTYPE(c_int, c_double, P(c_double), P(c_double), c_size_t, P(c_double),
                           c_void_p)
STEP_FN = ctypes.CFUNCTYPE(c_int, c_void_p, c_size_t, c_size_t, c_void_p)

H = c_void_p  # every handle is opaque
PH = P(c_void_p)
PD, PS = P(c_double), P(c_size_t)

# name: (restype, argtypes)
SIGNATURES = {
    "flapfe_version_string": (c_char_p, []),
    "flapfe_version_number": (c_int, []),
    "flapfe_last_error": (c_char_p, []),
    "flapfe_strerror": (c_char_p, [c_int]),
    "flapfe_struct_size": (c_size_t, [c_char_p]),
    "flapfe_material_create_isotropic": (c_int, [c_double, c_double, c_double, PH]),
    "flapfe_material_free": (None, [H]),
    "flapfe_mesh_create_grid": (c_int, [PD, c_size_t, PD, c_size_t, c_void_p, c_size_t, PH]),
    "flapfe_mesh_set_section": (c_int, [H, c_size_t, H, c_double, c_double]),
    "flapfe_mesh_clamp_line": (c_int, [H, c_int, c_double, c_double, PS]),
    "flapfe_mesh_free": (None, [H]),
    "flapfe_mesh_node_count": (c_size_t, [H]),
    "flapfe_mesh_element_count": (c_size_t, [H]),
    "flapfe_mesh_nodes_xy": (c_int, [H, PD, c_size_t]),
    "flapfe_wing_read": (c_int, [c_char_p, c_uint, c_void_p, c_size_t, PH, c_void_p]),
    "flapfe_model_options_init": (None, [P(ModelOptions), c_size_t]),
    "flapfe_model_create": (c_int, [H, P(ModelOptions), PH]),
    "flapfe_model_assemble": (c_int, [H]),
    "flapfe_model_free": (None, [H]),
    "flapfe_model_dof_count": (c_size_t, [H]),
    "flapfe_model_dof_indices": (c_int, [H, c_int, PS, c_size_t]),
    "flapfe_model_setup_rotation": (c_int, [H, c_int]),
    "flapfe_model_mass_properties": (c_int, [H, PD, P(MassProperties)]),
    "flapfe_modal_options_init": (None, [P(ModalOptions), c_size_t]),
    "flapfe_modal_create": (c_int, [H, P(ModalOptions), PH]),
    "flapfe_modal_solve": (c_int, [H]),
    "flapfe_modal_count": (c_size_t, [H]),
    "flapfe_modal_frequency": (c_int, [H, c_size_t, PD]),
    "flapfe_modal_shape": (c_int, [H, c_size_t, PD, c_size_t]),
    "flapfe_modal_free": (None, [H]),
    "flapfe_harmonic_init": (None, [P(Harmonic), c_size_t]),
    "flapfe_kinematics_create_harmonic": (c_int, [P(Harmonic), PH]),
    "flapfe_kinematics_create_ramped": (c_int, [H, c_double, PH]),
    "flapfe_kinematics_create_flap_pitch": (c_int, [FLAP_PITCH_FN, c_void_p, c_void_p, PH]),
    "flapfe_kinematics_free": (None, [H]),
    "flapfe_blade_element_options_init": (None, [P(BladeElementOptions), c_size_t]),
    "flapfe_aero_create_blade_element": (c_int, [H, P(BladeElementOptions), PH]),
    "flapfe_aero_free": (None, [H]),
    "flapfe_rayleigh_from_ratios": (c_int, [c_double, c_double, c_double, c_double, PD, PD]),
    "flapfe_integrator_options_init": (None, [P(IntegratorOptions), c_size_t]),
    "flapfe_integrator_create": (c_int, [H, H, H, P(IntegratorOptions), PH]),
    "flapfe_integrator_free": (None, [H]),
    "flapfe_integrator_step": (c_int, [H, c_double]),
    "flapfe_integrator_advance": (c_int, [H, c_double, c_double, P(StepStats)]),
    "flapfe_integrator_time": (c_double, [H]),
    "flapfe_integrator_state": (c_int, [H, PD, PD, PD, c_size_t]),
    "flapfe_integrator_root_loads": (c_int, [H, PD, P(RootLoads)]),
    "flapfe_integrator_step_stats": (c_int, [H, P(StepStats)]),
    "flapfe_integrator_run_periodic": (c_int, [H, P(PeriodicOptions), STEP_FN, c_void_p,
                                               P(CyclePeaks)]),
    "flapfe_integrator_add_load": (c_int, [H, LOAD_FN, c_int, c_void_p, c_void_p]),
}


def _candidates(path):
    if path:
        yield path
        return
    env = os.environ.get("FLAPFE_LIBRARY")
    if env:
        yield env
        return
    try:
        libdir = subprocess.run(["pkg-config", "--variable=libdir", "flapfe"], check=True,
                                capture_output=True, text=True).stdout.strip()
        if libdir:
            for name in sorted(os.listdir(libdir)):
                if name.startswith("libflapfe.so"):
                    yield os.path.join(libdir, name)
                    break
    except (OSError, subprocess.CalledProcessError):
        pass
    found = ctypes.util.find_library("flapfe")
    if found:
        yield found


def open_library(path=None):
    """The loaded library with its signatures set, its structs checked."""
    errors = []
    for cand in _candidates(path):
        try:
            lib = ctypes.CDLL(cand)
            break
        except OSError as e:
            errors.append(f"{cand}: {e}")
    else:
        raise ImportError("flapfe: the shared library libflapfe was not found (set "
                          "FLAPFE_LIBRARY to its path, or install it where pkg-config finds "
                          "flapfe.pc)" + ("; tried " + "; ".join(errors) if errors else ""))
    for name, (res, args) in SIGNATURES.items():
        try:
            f = getattr(lib, name)
        except AttributeError:
            raise ImportError(f"flapfe: {lib._name} has no {name}: a library older than "
                              "these bindings (0.9)") from None
        f.restype, f.argtypes = res, args
    for S in STRUCTS:
        c = lib.flapfe_struct_size(S._c_name.encode())
        if c != ctypes.sizeof(S):
            raise ImportError(f"flapfe: {S._c_name} is {c} bytes in {lib._name} and "
                              f"{ctypes.sizeof(S)} in these bindings: versions do not match")
    return lib
