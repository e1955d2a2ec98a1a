/**
 * @file
 * flapfe/aero.h - aerodynamic load models coupled into the wing's equations
 * (doc/theory.md, section 10).
 *
 * Units: SI (kg/m^3, m/s, N, N m, W), radians.
 *
 * Three kinds, one handle:
 *  - the paper's linear quasi-steady thin-aerofoil model (forward flight):
 *    p = pi rho U V_n, U the free-stream speed and V_n the air velocity normal
 *    to the plate relative to it, linearised in q, q': an aerodynamic damping
 *    C_a, stiffness K_a and a rigid-motion load. It vanishes in hover, so a
 *    zero free stream is refused. Optionally lagged by Wagner's function
 *    (flapfe_aero_create_thin_aerofoil); its flutter and divergence speeds:
 *    flapfe/stability.h;
 *  - the blade-element quasi-steady model (hover and forward flight): spanwise
 *    strips with translational (coefficient fits, optionally lagged by
 *    Wagner's function), rotational (Sane & Dickinson 2002) and ideal-fluid
 *    added-mass (Sedov's section; minus the rate of change of the impulse)
 *    forces; those that depend on the deformation are iterated inside each
 *    step, the added mass's w'' part joins the mass matrix;
 *  - a host pressure law called at every quadrature point.
 *
 * A handle is made for one model (it precomputes strip integrals and its
 * constant matrices on the model's DOF numbering) and is borrowed by the
 * integrators that use it (flapfe_integrator_create): the model must outlive
 * it, it must outlive them. Each integrator keeps its own scratch, so one
 * handle may serve several integrators of the same model; the handle itself
 * is immutable after creation.
 *
 * Free stream: the velocity of the air far from the wing, in inertial axes
 * (the air moving past a wing that flies the other way). The wing's
 * geometric leading edge is its smallest-y edge (the body y axis runs from
 * leading to trailing edge), as in the paper's insect wing. The blade
 * element measures chordwise positions (centre of pressure, the rotational
 * force's three-quarter chord) from the flow's leading edge: the edge the
 * chordwise air velocity meets first, which is the trailing edge while the
 * wing moves trailing edge first (blended over the 15 degrees next to
 * alpha = 90 deg, so the loads stay continuous through stroke reversal).
 *
 * Pitch sign (flap/pitch kinematics, R = R_Y(theta) R_X(beta)): at beta = 0
 * the chord lies along the flap axis and the plate meets its stroke
 * broadside (alpha = 90 deg); a positive beta turns the leading edge towards
 * the way a positive flap rate moves the wing (inertial -Z at theta = 0), so
 * with theta' > 0 the wing moves leading edge first at alpha = 90 deg - beta,
 * and with theta' < 0 trailing edge first unless beta changes sign.
 *
 * Lift and thrust (flapfe_aero_loads.lift, .thrust): the inertial force
 * along the model's up direction and along its forward direction (default
 * against the free stream). The default up is the stroke plane's normal of
 * the flap/pitch convention, the flap axis Y, pointing to -Y: a wing pitched
 * leading edge first (beta with the sign of theta', as in the paper's insect
 * wing) carries its lift to the side of its leading edge, -Y, in both
 * half-strokes; that is the weight a hovering wing holds up.
 */
#ifndef FLAPFE_AERO_H
#define FLAPFE_AERO_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/integrator.h"
#include "flapfe/kinematics.h"
#include "flapfe/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Coefficient fits for the blade-element model. */
typedef enum flapfe_aero_fit {
  FLAPFE_FIT_DICKINSON = 0, /**< Dickinson, Lehmann & Sane 1999 (robofly) */
  FLAPFE_FIT_WANG = 1,      /**< Wang, Birch & Dickinson 2004 */
  FLAPFE_FIT_HOST = 2       /**< host callbacks cl, cd */
} flapfe_aero_fit;

/** Terms of the blade-element model (bit flags). */
enum {
  FLAPFE_AERO_TRANSLATIONAL = 1,
  FLAPFE_AERO_ROTATIONAL = 2,
  FLAPFE_AERO_ADDED_MASS = 4,
  FLAPFE_AERO_ALL = 7
};

/** Host coefficient callback: C(alpha) for alpha in [0, pi/2] [rad]. */
typedef int (*flapfe_coef_fn)(double alpha, double *c, void *user);

/** Lift and drag coefficients of a fit at alpha [rad]; FLAPFE_EINVAL for FLAPFE_FIT_HOST. */
FLAPFE_API int flapfe_aero_fit_coefficients(flapfe_aero_fit fit, double alpha, double *cl,
                                            double *cd);

/** Blade-element options. Initialise with FLAPFE_BLADE_ELEMENT_OPTIONS_INIT. */
typedef struct flapfe_blade_element_options {
  size_t struct_size;     /**< sizeof(flapfe_blade_element_options) */
  double rho_air;         /**< air density [kg/m^3] (1.225) */
  double free_stream[3];  /**< air velocity in inertial axes [m/s] (0: hover) */
  double pitch_axis;      /**< chordwise position y_a of the pitch axis [m] (0) */
  int fit;                /**< flapfe_aero_fit (DICKINSON) */
  unsigned terms;         /**< FLAPFE_AERO_* flags (ALL) */
  double cop;             /**< centre of pressure as a fraction of chord behind the
                               leading edge; < 0: d_cp = 0.82 alpha/pi + 0.05
                               (Dickson et al. 2006) (-1) */
  flapfe_coef_fn cl; /**< host coefficients for FLAPFE_FIT_HOST */
  flapfe_coef_fn cd; /**< host coefficients for FLAPFE_FIT_HOST */
  void *fit_user;         /**< user pointer of cl and cd */
  size_t n_edges;         /**< host strip edges (0: one strip per distinct element
                               x-interval, i.e. per grid column) */
  const double *edges;    /**< n_edges ascending x [m]; elements are assigned to
                               the strip holding their centroid */
  /* since 0.7 */
  double rotational_cop;  /**< where the rotational force acts, as a fraction of the
                               chord behind the flow's leading edge: 0.5 mid-chord
                               (a uniform chordwise load; the library's choice before
                               0.7), 0.25 the quarter chord, where thin-aerofoil theory
                               puts all circulatory lift, the pitch rate's included
                               (Theodorsen 1935) (0.5) */
  double up[3];           /**< inertial direction of flapfe_aero_loads.lift, any non-zero
                               vector: the stroke plane's normal, which for the flap/pitch
                               convention is the flap axis, inertial Y, taken towards -Y:
                               the side a wing pitched leading edge first (beta with the
                               sign of theta') lifts to ({0, -1, 0}) */
  double forward[3];      /**< inertial direction of flapfe_aero_loads.thrust; zero:
                               against the free stream (the direction of flight), and
                               no thrust in hover ({0, 0, 0}) */
  int wagner;             /**< 1: the translational force builds up as Wagner's
                               circulation (R. T. Jones' two-exponential approximation,
                               over the semichords each strip's air has travelled, from
                               its local |U|: held through stroke reversal), carried as
                               two lag states per strip point by the full-order
                               integrator; 0: quasi-steady (0). The Dickinson and Wang
                               fits were measured on wings whose leading-edge vortex
                               forms within a chord, so 0 is the recommended setting
                               for them (doc/main_job.md) */
} flapfe_blade_element_options;

/** flapfe_blade_element_options with its defaults (the values in its fields' comments). */
#define FLAPFE_BLADE_ELEMENT_OPTIONS_INIT                                        \
  {sizeof(flapfe_blade_element_options), 1.225, {0.0, 0.0, 0.0}, 0.0,           \
   FLAPFE_FIT_DICKINSON, FLAPFE_AERO_ALL, -1.0, NULL, NULL, NULL, 0u, NULL, 0.5,  \
   {0.0, -1.0, 0.0}, {0.0, 0.0, 0.0}, 0}

/** Writes the defaults into the first min(size, sizeof *opts) bytes of *opts
 * and sets struct_size to that (pass sizeof of the host's struct). */
FLAPFE_API void flapfe_blade_element_options_init(flapfe_blade_element_options *opts,
                                                  size_t size);

/** Opaque aerodynamic model (declared in flapfe/integrator.h). */

/**
 * The paper's quasi-steady model for the assembled `model`: air density
 * rho_air > 0 and a free stream of at least 1e-6 m/s [inertial axes]. The model's
 * node-pair pattern is built if needed (the model is modified, not its
 * results). The same as flapfe_aero_create_thin_aerofoil with the default
 * options and these two.
 */
FLAPFE_API int flapfe_aero_create_quasi_steady(flapfe_model *model, double rho_air,
                                               const double free_stream[3],
                                               flapfe_aero **out);

/** Options of the paper's thin-aerofoil model. Initialise with
 * FLAPFE_THIN_AEROFOIL_OPTIONS_INIT (or flapfe_thin_aerofoil_options_init). */
typedef struct flapfe_thin_aerofoil_options {
  size_t struct_size;    /**< sizeof(flapfe_thin_aerofoil_options) */
  double rho_air;        /**< air density [kg/m^3] (1.225) */
  double free_stream[3]; /**< air velocity, inertial axes, |U| >= 1e-6 m/s [m/s] (must be set) */
  int wagner;            /**< 1: the load builds up as Wagner's circulation (R. T. Jones'
                              two-exponential approximation, s = U t / b), two lag states per
                              DOF carried by the full-order integrator; 0: quasi-steady, the
                              paper's model (0) */
  double semichord;      /**< b of the lag [m]; 0: half the mean chord, the mesh's area
                              over its spanwise extent (0) */
  double up[3];          /**< direction of flapfe_aero_loads.lift ({0, -1, 0}) */
  double forward[3];     /**< direction of flapfe_aero_loads.thrust; zero: against the
                              free stream ({0, 0, 0}) */
} flapfe_thin_aerofoil_options;

/** flapfe_thin_aerofoil_options with its defaults (the values in its fields' comments). */
#define FLAPFE_THIN_AEROFOIL_OPTIONS_INIT                                          \
  {sizeof(flapfe_thin_aerofoil_options), 1.225, {0.0, 0.0, 0.0}, 0, 0.0,          \
   {0.0, -1.0, 0.0}, {0.0, 0.0, 0.0}}

/** Writes the defaults into the first min(size, sizeof *opts) bytes of *opts
 * and sets struct_size to that. */
FLAPFE_API void flapfe_thin_aerofoil_options_init(flapfe_thin_aerofoil_options *opts,
                                                  size_t size);

/**
 * The paper's thin-aerofoil model with options (flapfe_aero_create_quasi_steady
 * is this with wagner = 0). With wagner = 1 the load p = pi rho U V_n of
 * every DOF is filtered by Wagner's function over the semichords travelled
 * (doc/theory.md, section 10.4); flapfe_aero_evaluate, which has no states,
 * reports the developed (quasi-steady) load, flapfe_integrator_aero_loads
 * the lagged one.
 */
FLAPFE_API int flapfe_aero_create_thin_aerofoil(flapfe_model *model,
                                                const flapfe_thin_aerofoil_options *opts,
                                                flapfe_aero **out);

/** The blade-element model for the assembled `model`; opts may be NULL. */
FLAPFE_API int flapfe_aero_create_blade_element(flapfe_model *model,
                                                const flapfe_blade_element_options *opts,
                                                flapfe_aero **out);

/** What a host pressure law sees at one quadrature point. */
typedef struct flapfe_pressure_point {
  double t;            /**< time [s] */
  double x; /**< body position of the point [m] */
  double y; /**< body position of the point [m] */
  double normal[3];    /**< unit normal of the deformed plate, body axes */
  double air[3];       /**< air velocity relative to the point, body axes [m/s] */
  double alpha;        /**< angle of attack of that velocity, [0, pi/2] [rad] */
} flapfe_pressure_point;

/** Host pressure law: *p [Pa] along the normal; return 0, or non-zero to fail. */
typedef int (*flapfe_pressure_fn)(const flapfe_pressure_point *pt, double *p, void *user);

/**
 * A host pressure law on `model`: the load is int N_w^T p dA at the Gauss
 * points, re-evaluated for the deforming wing inside each step. free_stream
 * (may be NULL: still air) enters the point's relative air velocity. destroy
 * (may be NULL) is called on user when the handle is freed, or at once if
 * this call fails.
 */
FLAPFE_API int flapfe_aero_create_pressure(flapfe_model *model, const double free_stream[3],
                                           flapfe_pressure_fn fn, void *user,
                                           flapfe_destroy_fn destroy, flapfe_aero **out);

/** Frees a handle; NULL is accepted. */
FLAPFE_API void flapfe_aero_free(flapfe_aero *aero);

/** Number of strips (0 for models without strips). */
FLAPFE_API size_t flapfe_aero_strip_count(const flapfe_aero *aero);

/** Aerodynamic resultants of one evaluation. */
typedef struct flapfe_aero_loads {
  size_t struct_size;       /**< sizeof(flapfe_aero_loads) as the host was built
                                 (an output struct: FLAPFE_AERO_LOADS_INIT) */
  double force[3];          /**< total force on the wing, body axes [N] */
  double moment[3];         /**< its moment about the body origin [N m] */
  double force_inertial[3]; /**< the force in inertial axes [N] */
  double term_force[3][3];  /**< body force of the translational, rotational
                                 and added-mass terms [N] (the paper's model
                                 and pressure laws report in [0]) */
  double tangential[3];     /**< the chordwise (tangential) part included in
                                 force, not applied to the plate [N] */
  double power;             /**< rate of work of the air on the wing's motion
                                 relative to the air (free stream removed) [W]:
                                 negative when the wing works on the air */
  /* since 0.7 */
  double lift;              /**< force_inertial along the model's up direction [N]
                                 (blade element: options.up; the other kinds:
                                 inertial -Y, along the flap axis) */
  double thrust;            /**< force_inertial along the model's forward direction
                                 [N] (blade element: options.forward; the other
                                 kinds, and a zero forward: against the free stream;
                                 0 in hover) */
} flapfe_aero_loads;

/** flapfe_aero_loads with its defaults (the values in its fields' comments). */
#define FLAPFE_AERO_LOADS_INIT                                                  \
  {sizeof(flapfe_aero_loads), {0}, {0}, {0}, {{0}}, {0}, 0.0, 0.0, 0.0}

/**
 * Evaluates the aerodynamic loads without time stepping, for time t, rigid
 * state s (NULL: the wing at rest) and structural state q, v, a (each NULL:
 * zero, i.e. the rigid wing following its motion; a enters the added mass
 * only). f (may be NULL, else len >= dof count) receives the nodal load on
 * the plate including its matrix parts (f_a - M_a a - C_a v - K_a q). strips
 * (may be NULL, else 4 * strip count doubles) receives per strip
 * (x [m], alpha [rad], |U| [m/s], normal force per span [N/m]). Allocates two
 * DOF-length scratch vectors per call (integrator steps use the load terms
 * instead and allocate nothing).
 */
FLAPFE_API int flapfe_aero_evaluate(const flapfe_aero *aero, double t,
                                    const flapfe_rigid_state *s, const double *q,
                                    const double *v, const double *a, double *f, size_t len,
                                    double *strips, flapfe_aero_loads *out);

/**
 * The aerodynamic loads of an integrator's current state (its time, motion,
 * q, v, a): the same as flapfe_aero_evaluate with those arguments; f and
 * strips as there. FLAPFE_ESTATE if the integrator has no aero model.
 */
FLAPFE_API int flapfe_integrator_aero_loads(const flapfe_integrator *integ, double *f,
                                            size_t len, double *strips,
                                            flapfe_aero_loads *out);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_AERO_H */
