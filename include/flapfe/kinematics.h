/**
 * @file
 * flapfe/kinematics.h - the prescribed rigid motion that carries the wing.
 *
 * Units: SI and radians (rad, rad/s, rad/s^2, m/s^2), time in s.
 *
 * Frames: the body (wing) frame B has its origin at the root hinge, x
 * spanwise, y chordwise, z normal to the undeformed plate; the mesh lives in
 * B. The inertial frame I is fixed. The motion is R(t), the rotation taking
 * B components to I components (v_I = R v_B), and the origin's acceleration.
 * The solver needs, in body axes: the angular velocity omega, its rate
 * omega_dot (the derivative of the body components, which equals the body
 * components of the inertial angular acceleration) and a0 = R^T o''.
 *
 * A motion is a host callback in one of two forms:
 *  - flap/pitch angles (the paper's convention): flapping theta about the
 *    inertial Y axis (chordwise, through the root), then pitching beta about
 *    the flapped spanwise axis: R = R_Y(theta) R_X(beta), which gives
 *    omega = (beta', theta' cos beta, -theta' sin beta) and a0 = 0;
 *  - a general rigid motion: R (or a unit quaternion), omega, omega_dot, a0.
 * The built-in laws below are callbacks of the same types with library-owned
 * data. Callbacks take `void *user` last; an optional destructor is called on
 * `user` when the kinematics is freed (also when creation fails). A callback
 * that returns non-zero or writes a non-finite value makes the evaluation fail
 * (FLAPFE_ECALLBACK, FLAPFE_ENONFINITE); its output is never used.
 *
 * A kinematics object is immutable after creation; whether it may be shared
 * between threads depends on the host callback (the built-ins may).
 */
#ifndef FLAPFE_KINEMATICS_H
#define FLAPFE_KINEMATICS_H

#include <stddef.h>

#include "flapfe/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque motion law. */
typedef struct flapfe_kinematics flapfe_kinematics;

/** Flap and pitch angles and their first two time derivatives. */
typedef struct flapfe_flap_pitch {
  double theta;      /**< flap angle [rad] */
  double theta_dot;  /**< its rate [rad/s] */
  double theta_ddot; /**< its acceleration [rad/s^2] */
  double beta;       /**< pitch angle [rad] */
  double beta_dot;   /**< its rate [rad/s] */
  double beta_ddot;  /**< its acceleration [rad/s^2] */
} flapfe_flap_pitch;

/** Rigid state of the body frame at one instant. */
typedef struct flapfe_rigid_state {
  double R[9];         /**< rotation B -> I, column-major 3x3 */
  double quat[4];      /**< (w, x, y, z) unit quaternion of R, if use_quat */
  int use_quat;        /**< callback sets 1 to give quat instead of R */
  double omega[3];     /**< body-axis angular velocity [rad/s] */
  double omega_dot[3]; /**< body-axis angular acceleration [rad/s^2] */
  double a0[3];        /**< origin acceleration in body axes [m/s^2] */
  double v0[3];        /**< origin velocity in body axes [m/s]: the air meets the wing
                            with it (0 for an origin at rest; a mounted motion sets it) */
} flapfe_rigid_state;

/** Flap/pitch callback: fill *out for time t; return 0, or non-zero to fail. */
typedef int (*flapfe_flap_pitch_fn)(double t, flapfe_flap_pitch *out, void *user);
/** General callback: fill *out (R or quat, omega, omega_dot, a0). */
typedef int (*flapfe_rigid_fn)(double t, flapfe_rigid_state *out, void *user);
/** Destructor for a callback's user data. */
typedef void (*flapfe_destroy_fn)(void *user);

/** Motion from a flap/pitch callback. destroy may be NULL. */
FLAPFE_API int flapfe_kinematics_create_flap_pitch(flapfe_flap_pitch_fn fn, void *user,
                                                   flapfe_destroy_fn destroy,
                                                   flapfe_kinematics **out);
/** Motion from a general rigid-motion callback. destroy may be NULL. */
FLAPFE_API int flapfe_kinematics_create_rigid(flapfe_rigid_fn fn, void *user,
                                              flapfe_destroy_fn destroy,
                                              flapfe_kinematics **out);

/** Constant rate `rate` [rad/s] about the body axis `axis` (any non-zero
 * vector, normalised) through the root: R = exp(rate t [axis x]). */
FLAPFE_API int flapfe_kinematics_create_constant_rate(const double axis[3], double rate,
                                                      flapfe_kinematics **out);

/**
 * Spin-up about `axis` (paper Eq. 36, corrected; Kane, Ryan & Banerjee 1987):
 * omega(t) = omega_s (t/t_s - sin(2 pi t/t_s)/(2 pi)) for 0 <= t <= t_s,
 * omega_s afterwards (and 0 for t < 0). omega and omega_dot are continuous.
 */
FLAPFE_API int flapfe_kinematics_create_spin_up(const double axis[3], double omega_s,
                                                double t_s, flapfe_kinematics **out);

/** Harmonic flap/pitch: angle(t) = mean + amp sin(2 pi f t + phase).
 * Initialise with FLAPFE_HARMONIC_INIT (or flapfe_harmonic_init) and set the
 * fields: the struct may grow at its end. */
typedef struct flapfe_harmonic {
  size_t struct_size;                           /**< sizeof(flapfe_harmonic) */
  double frequency;                             /**< f [Hz], > 0 */
  double theta_amp;                             /**< flap amplitude [rad] */
  double theta_phase;                           /**< flap phase [rad] */
  double theta_mean;                            /**< mean flap angle [rad] */
  double beta_amp;                              /**< pitch amplitude [rad] */
  double beta_phase;                            /**< pitch phase [rad] */
  double beta_mean;                             /**< mean pitch angle [rad] */
} flapfe_harmonic;

/** flapfe_harmonic with its defaults (the values in its fields' comments). */
#define FLAPFE_HARMONIC_INIT {sizeof(flapfe_harmonic), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}

/** Writes the defaults (all zero) into the first min(size, sizeof *h) bytes. */
FLAPFE_API void flapfe_harmonic_init(flapfe_harmonic *h, size_t size);

/** Creates the harmonic motion h (theta = theta_mean + theta_amp sin(2 pi f t +
 * theta_phase), beta likewise); every parameter finite, f > 0. */
FLAPFE_API int flapfe_kinematics_create_harmonic(const flapfe_harmonic *h,
                                                 flapfe_kinematics **out);

/**
 * Fourier-series flap/pitch with fundamental frequency f [Hz]:
 * theta(t) = theta_a[0] + sum_{k=1}^{n-1} theta_a[k] cos(k w t) + theta_b[k] sin(k w t),
 * w = 2 pi f, likewise beta. theta_b[0], beta_b[0] are ignored. The arrays
 * are copied.
 */
FLAPFE_API int flapfe_kinematics_create_fourier(double frequency, size_t n,
                                                const double *theta_a,
                                                const double *theta_b,
                                                const double *beta_a,
                                                const double *beta_b,
                                                flapfe_kinematics **out);

/**
 * Periodic table (measured kinematics): theta[i], beta[i] at t_i = i T / n,
 * i < n (n >= 4), interpolated by the periodic cubic spline, C2 with analytic
 * first and second derivatives. The arrays are copied.
 */
FLAPFE_API int flapfe_kinematics_create_table(double period, size_t n,
                                              const double *theta,
                                              const double *beta,
                                              flapfe_kinematics **out);

/** Ends of a measured-kinematics table (its C2 cubic spline). */
typedef enum flapfe_table_ends {
  FLAPFE_TABLE_PERIODIC = 0, /**< one period, the motion repeats (C2 across the seam) */
  FLAPFE_TABLE_NATURAL = 1,  /**< zero second derivative at both ends */
  FLAPFE_TABLE_REST = 2      /**< zero first derivative at both ends (from and to rest) */
} flapfe_table_ends;

/** How to read a motion CSV. Initialise with FLAPFE_MOTION_CSV_OPTIONS_INIT. */
typedef struct flapfe_motion_csv_options {
  size_t struct_size; /**< sizeof(flapfe_motion_csv_options) */
  int ends;           /**< a flapfe_table_ends (NATURAL) */
  double period;      /**< PERIODIC: the period [s] (the rows cover [t_0, t_0 + period));
                           0: the last row closes the period, repeating the first
                           row's values at t_0 + period (0) */
} flapfe_motion_csv_options;

/** flapfe_motion_csv_options with its defaults (the values in its fields' comments). */
#define FLAPFE_MOTION_CSV_OPTIONS_INIT \
  {sizeof(flapfe_motion_csv_options), FLAPFE_TABLE_NATURAL, 0.0}

/** Writes the defaults into the first min(size, sizeof *opts) bytes. */
FLAPFE_API void flapfe_motion_csv_options_init(flapfe_motion_csv_options *opts, size_t size);

/**
 * Measured kinematics from CSV text (comma-separated; blank lines and lines
 * starting with '#' skipped). The first line is the header, naming the
 * columns with their units in brackets; the rows follow, times strictly
 * increasing (uniform or not):
 *  - flap/pitch: "t [s], theta [deg], beta [deg]" (angles in [deg] or [rad],
 *    the unit is required; t in [s] or [ms]);
 *  - a general motion: t, then a unit quaternion "qw, qx, qy, qz" (B -> I,
 *    norm 1 within 1e-6) or a rotation matrix "R11, R21, ..., R33" (Rij row
 *    i, column j; orthonormal within 1e-6, det > 0), optionally the origin's
 *    position "x [m], y [m], z [m]" in inertial axes ([m] or [mm]).
 * Every series is interpolated by a C2 cubic spline with the ends asked for;
 * derivatives are the spline's, analytic: the angles' for flap/pitch; for a
 * general motion omega_B = 2 vec(conj(q) q') / |q|^2 and its derivative from
 * the spline q(t) of the quaternion (continuous in sign), and a0 = R^T x''.
 * A non-periodic motion evaluated outside [t_0, t_last] fails
 * (FLAPFE_ECALLBACK). Errors: FLAPFE_EPARSE with the line and column.
 */
FLAPFE_API int flapfe_kinematics_parse_csv(const char *text, size_t len,
                                           const flapfe_motion_csv_options *opts,
                                           flapfe_kinematics **out);

/** As flapfe_kinematics_parse_csv, from the file `path` (FLAPFE_EIO if unreadable). */
FLAPFE_API int flapfe_kinematics_read_csv(const char *path,
                                          const flapfe_motion_csv_options *opts,
                                          flapfe_kinematics **out);

/**
 * Samples a motion at the n increasing times t into a CSV file the reader
 * takes back: a flap/pitch motion as "t [s],theta [rad],beta [rad]", any
 * other as its quaternion "t [s],qw,qx,qy,qz" (a motion knows its origin's
 * acceleration, not its position: write that column yourself if you have
 * it). 17 significant digits, radians: reading the file gives the same
 * samples, so a table written at its own sample times reads back the same
 * motion bit for bit.
 */
FLAPFE_API int flapfe_kinematics_write_csv(const flapfe_kinematics *k, const double *t,
                                           size_t n, const char *path);

/** Frees a motion (calling the user destructor, if any); NULL is accepted. */
FLAPFE_API void flapfe_kinematics_free(flapfe_kinematics *k);

/**
 * Evaluates the motion at t into *out, with R always filled (from the
 * quaternion if the callback gave one, which must have unit norm within 1e-6).
 * Fails with FLAPFE_ECALLBACK or FLAPFE_ENONFINITE; *out is then unspecified.
 */
FLAPFE_API int flapfe_kinematics_eval(const flapfe_kinematics *k, double t,
                                      flapfe_rigid_state *out);

/**
 * A smooth start for a flap/pitch motion: its angles blended from zero by the
 * quintic s(t/t_ramp) = 10 u^3 - 15 u^4 + 6 u^5 over the first t_ramp [s] (the
 * motion and its rates start from rest, continuous to the second derivative;
 * the base law unchanged afterwards), so that a run becomes periodic instead
 * of ringing. The base is borrowed: it must outlive the ramped motion.
 * FLAPFE_EUNSUPPORTED for a general rigid motion.
 */
FLAPFE_API int flapfe_kinematics_create_ramped(const flapfe_kinematics *base, double t_ramp,
                                               flapfe_kinematics **out);

/** Where the flap and pitch axes sit on the wing (the mesh's coordinates).
 * Initialise with FLAPFE_MOUNTING_INIT (or flapfe_mounting_init): an input
 * of flapfe_kinematics_create_mounted and an output of
 * flapfe_kinematics_mounting, which writes no more than struct_size. */
typedef struct flapfe_mounting {
  size_t struct_size;  /**< sizeof(flapfe_mounting) */
  double flap_axis[2]; /**< (x, y) where the flap axis (inertial Y, chordwise) meets
                            the wing's plane at zero angles: x < 0 puts the hinge
                            inboard of the mesh's root x = 0 (a root offset) [m] */
  double pitch_axis_y; /**< chordwise position y of the spanwise pitch axis [m] */
} flapfe_mounting;

/** flapfe_mounting with its defaults (the values in its fields' comments). */
#define FLAPFE_MOUNTING_INIT {sizeof(flapfe_mounting), {0.0, 0.0}, 0.0}

/** Writes the defaults (axes through the origin) into the first
 * min(size, sizeof *m) bytes. */
FLAPFE_API void flapfe_mounting_init(flapfe_mounting *m, size_t size);

/**
 * A flap/pitch motion about axes off the mesh's origin (at most 1000 m off:
 * farther is refused as a units mistake), without moving the
 * mesh: pitching beta about the spanwise line through (0, pitch_axis_y, 0),
 * then flapping theta about the inertial Y axis through the flap-axis point
 * F. A material point X goes to F + R_Y(theta) [P - F + R_X(beta) (X - P)],
 * so the body frame (the mesh's) rotates with R = R_Y R_X as before and its
 * origin moves: o = F + R_Y [(P - F) - R_X P]. The state then carries the
 * origin's velocity v0 = R^T o' and acceleration a0 = R^T o'' (analytic);
 * the air meets the wing with v0 too. The base (a flap/pitch motion, e.g.
 * ramped) is borrowed: it must outlive this one. A blade-element model used
 * with it must have its pitch_axis at pitch_axis_y (the integrator checks),
 * and root loads asked about NULL are taken about the flap hinge point
 * (flapfe_kinematics_hinge_point). flapfe_kinematics_angles gives the base's
 * angles.
 */
FLAPFE_API int flapfe_kinematics_create_mounted(const flapfe_kinematics *base,
                                                const flapfe_mounting *mounting,
                                                flapfe_kinematics **out);

/**
 * The flap hinge point F in body axes at time t (it moves on the wing when
 * the pitch axis does not pass through it), for root loads about the flap
 * axis: the body origin (0, 0, 0) for a motion that is not mounted.
 */
FLAPFE_API int flapfe_kinematics_hinge_point(const flapfe_kinematics *k, double t,
                                             double point[3]);

/** The mounting of a mounted motion into *m (FLAPFE_ESTATE for any other);
 * m->struct_size set by the host (FLAPFE_MOUNTING_INIT) and kept. */
FLAPFE_API int flapfe_kinematics_mounting(const flapfe_kinematics *k, flapfe_mounting *m);

/** Flap/pitch angles at t, for flap/pitch motions (FLAPFE_ESTATE otherwise). */
FLAPFE_API int flapfe_kinematics_angles(const flapfe_kinematics *k, double t,
                                        flapfe_flap_pitch *out);

/**
 * Checks a motion's derivatives by central differences of step h > 0 at t:
 * omega against vee(R^T dR/dt) and omega_dot against d(omega)/dt. Writes the
 * largest mismatch of each, relative to max(|omega|, 1e-12) and
 * max(|omega_dot|, 1e-12) respectively (either output may be NULL). The
 * origin acceleration a0 cannot be checked from the state and is not.
 */
FLAPFE_API int flapfe_kinematics_check(const flapfe_kinematics *k, double t, double h,
                                       double *omega_err, double *omega_dot_err);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_KINEMATICS_H */
