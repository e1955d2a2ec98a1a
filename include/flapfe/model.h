/**
 * @file
 * flapfe/model.h - the assembled finite-element model of a wing.
 *
 * Units: SI (kg, m, s, N). DOFs per node, in this order: u, v (in-plane
 * displacements [m]), w (normal displacement [m]), w,x and w,y (slopes [-]),
 * w,xy (twist [1/m]). The BFS element interpolates u, v bilinearly and w by
 * bicubic Hermite polynomials (Bogner, Fox & Schmit 1965).
 *
 * A model takes its own copy of the mesh at creation (sections and clamps as
 * they are then), numbers the DOFs to keep the matrix bandwidth small and
 * sizes all storage. flapfe_model_assemble() fills the mass matrix M and the
 * elastic stiffness K (classical plate theory, A-B-D section, Gauss-Legendre
 * quadrature). Clamped nodes are enforced by the penalty method: each of
 * their DOFs gets penalty = penalty_factor * max_i K_ii (the largest diagonal
 * of the unconstrained K) added to its diagonal of K. The default factor 1e8
 * leaves the lowest frequencies within about 1e-8 relative of the exactly
 * constrained values while keeping K well within double precision.
 *
 * The assembled matrices are exported to hosts that bring their own solvers,
 * in LAPACK symmetric band storage or CSR.
 *
 * Threads: a model may be used by one thread at a time while assembling;
 * const calls on an assembled model may run concurrently.
 */
#ifndef FLAPFE_MODEL_H
#define FLAPFE_MODEL_H

#include <stddef.h>

#include "flapfe/export.h"
#include "flapfe/kinematics.h"
#include "flapfe/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque assembled model. */
typedef struct flapfe_model flapfe_model;

/** Number of DOFs per node. */
#define FLAPFE_DOFS_PER_NODE 6

/** The six nodal DOFs. */
typedef enum flapfe_dof {
  FLAPFE_DOF_U = 0,  /**< in-plane displacement along x [m] */
  FLAPFE_DOF_V = 1,  /**< in-plane displacement along y [m] */
  FLAPFE_DOF_W = 2,  /**< normal displacement [m] */
  FLAPFE_DOF_WX = 3, /**< slope dw/dx [-] */
  FLAPFE_DOF_WY = 4, /**< slope dw/dy [-] */
  FLAPFE_DOF_WXY = 5 /**< twist d2w/dxdy [1/m] */
} flapfe_dof;

/**
 * Which matrix. The first two exist once the model is assembled; the others
 * once flapfe_model_setup_rotation() has run, and hold their values for the
 * last state given to flapfe_model_set_state() (zero before the first).
 */
typedef enum flapfe_matrix {
  FLAPFE_MATRIX_MASS = 0,          /**< consistent mass matrix M [kg] */
  FLAPFE_MATRIX_STIFFNESS = 1,     /**< elastic stiffness K with penalty [N/m] */
  FLAPFE_MATRIX_GYROSCOPIC = 2,    /**< G = int rho h N^T 2[omega x] N, skew [kg/s] */
  FLAPFE_MATRIX_EULER = 3,         /**< K_wd = int rho h N^T [omega_dot x] N, skew */
  FLAPFE_MATRIX_SPIN_SOFTENING = 4,/**< K_ww = int rho h N^T [omega x]^2 N, sym., <= 0 */
  FLAPFE_MATRIX_GEOMETRIC = 5,     /**< K_G, dynamic stiffening (membrane prestress) */
  FLAPFE_MATRIX_ROTATING = 6       /**< K + K_G + K_ww, the rotating-modal stiffness */
} flapfe_matrix;

/** How the dynamic stiffening K_G obtains its membrane resultants. */
typedef enum flapfe_stiffening {
  FLAPFE_STIFFENING_NONE = 0,  /**< K_G = 0 (the linear model: softens, diverges) */
  FLAPFE_STIFFENING_STRIP = 1, /**< the paper's foreshortening: strip integrals */
  FLAPFE_STIFFENING_MEMBRANE = 2 /**< in-plane static solve of the clamped plate */
} flapfe_stiffening;

/**
 * The plate's kinematics (doc/theory.md, "Large deflections").
 *
 * LINEAR is classical small-deflection plate theory, the paper's: good to
 * about 1 % while slopes stay below ~0.1 rad and a panel's deflection is a
 * fraction of its thickness.
 *
 * VON_KARMAN adds the membrane strains of the deflection, total Lagrangian in
 * the wing's floating frame:
 *   eps_x = u_x + w_x^2/2, eps_y = v_y + w_y^2/2, gamma_xy = u_y + v_x + w_x w_y,
 * bending as in LINEAR, so that a thin panel carries load by membrane tension
 * and a spinning wing gets its centrifugal stiffening from its own in-plane
 * field. Each quadratic part is projected element by element on the space of
 * the bilinear u, v strains (an assumed membrane strain: without it
 * bending-stretching locks). Range (doc/theory.md, section 16): slopes up to
 * about 0.3 rad (an end-loaded cantilever is 0.5 % off the elastica at a tip
 * slope of 0.1 rad, 1.8 % at 0.2, 4 % at 0.3); it adds nothing to a free
 * cantilever's own foreshortening. Used by the static solver
 * (flapfe/static.h) and the full-order integrator (Newton in every step, with
 * FLAPFE_STIFFENING_NONE and the iterative solve); the reduced-order
 * integrator refuses it; modal solves use the tangent at rest (= LINEAR).
 */
typedef enum flapfe_geometry {
  FLAPFE_GEOMETRY_LINEAR = 0,    /**< small deflections (the default) */
  FLAPFE_GEOMETRY_VON_KARMAN = 1 /**< moderate rotations, membrane action */
} flapfe_geometry;

/** Model options. Initialise with FLAPFE_MODEL_OPTIONS_INIT or _init(). */
typedef struct flapfe_model_options {
  size_t struct_size;        /**< sizeof(flapfe_model_options) */
  unsigned quadrature_order; /**< Gauss points per direction, 3..16 (5, the paper) */
  double penalty_factor;     /**< penalty / max diag of K, > 0 (1e8) */
  flapfe_geometry geometry;  /**< since 0.5: LINEAR (default) or VON_KARMAN */
} flapfe_model_options;

/** flapfe_model_options with its defaults (the values in its fields' comments). */
#define FLAPFE_MODEL_OPTIONS_INIT {sizeof(flapfe_model_options), 5u, 1e8, FLAPFE_GEOMETRY_LINEAR}

/**
 * Writes the defaults into the first min(size, sizeof *opts) bytes of *opts
 * and sets struct_size to that (pass sizeof the host's struct).
 */
FLAPFE_API void flapfe_model_options_init(flapfe_model_options *opts, size_t size);

/**
 * Creates a model from a mesh whose every element has a section. opts may be
 * NULL for the defaults. The mesh is copied: it may be changed or freed
 * afterwards without affecting the model.
 */
FLAPFE_API int flapfe_model_create(const flapfe_mesh *mesh,
                                   const flapfe_model_options *opts,
                                   flapfe_model **out);

/** Frees a model; NULL is accepted. */
FLAPFE_API void flapfe_model_free(flapfe_model *model);

/** Assembles M and K (with the clamp penalty). Allocates nothing. */
FLAPFE_API int flapfe_model_assemble(flapfe_model *model);

/** The model's geometry option (FLAPFE_GEOMETRY_LINEAR for NULL). */
FLAPFE_API flapfe_geometry flapfe_model_geometry(const flapfe_model *model);

/**
 * The plate's elastic internal force f(q) = dU/dq [N] (free: without the
 * clamp penalty) at the displacement q (length n) into f (len >= n), and
 * the strain energy U [J] into *energy (may be NULL), for the model's
 * geometry: LINEAR gives f = K q, U = q.K q / 2. Needs assembly.
 */
FLAPFE_API int flapfe_model_internal_force(const flapfe_model *model, const double *q,
                                           double *f, size_t len, double *energy);

/**
 * The structural damping force of the integrator's Rayleigh damping
 * (flapfe_integrator_options rayleigh_mass a, rayleigh_stiff b) at the
 * displacement q and velocity v (length n) into f (len >= n):
 * f = a M v + b K v for the LINEAR geometry; for VON_KARMAN the
 * stiffness-proportional part acts on the rate of the plate's own strains,
 * f = a M v + b K_mat(q) v, K_mat the material tangent (the tangent less its
 * geometric part), whose power v.f = a v.M v + b int eps'.C eps' dA >= 0 is
 * what the integrator dissipates (doc/theory.md, section 16, "Damping"). It
 * vanishes for motions without strain rate (the in-plane relief of a bending
 * plate, a rigid translation). a, b finite and >= 0. Needs assembly. Since 0.8.
 */
FLAPFE_API int flapfe_model_damping_force(const flapfe_model *model, double rayleigh_mass,
                                          double rayleigh_stiff, const double *q,
                                          const double *v, double *f, size_t len);

/**
 * How far a state is from the linear plate's range: an output struct (set
 * struct_size, FLAPFE_DEFLECTION_MEASURES_INIT).
 *
 * A panel is a connected region of one section whose support - its clamped
 * nodes and its nodes on a stiffer section (bending stiffness D11 larger by
 * half: its frame) - does not lie on one line: a plate clamped all round, a
 * membrane cell between the veins of a wing; a wing of one section clamped
 * at its root has none. Its bulge is the largest deflection of its nodes from
 * the least-squares plane through its supports' deflections.
 *
 * Linear plate theory is within about 1 % while max_slope <= 0.1 rad (the
 * end-loaded cantilever against the elastica: 0.46 % at a tip slope of
 * 0.1 rad, 1.8 % at 0.2) and panel_ratio <= 0.15 (the clamped plate under
 * pressure: the linear deflection is 4.6 % high at w / h = 0.3, the error
 * growing as (w / h)^2); linear_range_exceeded says when either is passed.
 *
 * The von Karman plate (since 0.8, model_range_exceeded) carries the membrane
 * action, so a panel's bulge is within its range, but not the rotations of
 * a free plate's own bending beyond moderate slopes: its end-loaded
 * cantilever deflects as the linear one and departs from the elastica as
 * the slope squared (0.46 % at 0.1 rad, 1.8 % at 0.2), 1 % at 0.15 rad:
 * FLAPFE_VONKARMAN_SLOPE. model_range_exceeded applies the model's own
 * geometry's range: the linear one's for LINEAR, that slope for VON_KARMAN.
 */
typedef struct flapfe_deflection_measures {
  size_t struct_size;         /**< sizeof(flapfe_deflection_measures) as the host was built */
  double max_slope;           /**< largest |grad w| at a node [rad] */
  double max_deflection;      /**< largest |w| at a node [m] */
  double deflection_ratio;    /**< max_deflection over the span (the larger side of the
                                   mesh's bounding box) */
  double panel_ratio;         /**< largest panel bulge over the panel's thickness */
  int linear_range_exceeded;  /**< 1 if max_slope > FLAPFE_LINEAR_SLOPE or panel_ratio >
                                   FLAPFE_LINEAR_PANEL */
  /* since 0.8 */
  int model_range_exceeded;   /**< 1 if the state is beyond the range of the model's own
                                   geometry: linear_range_exceeded for LINEAR, max_slope >
                                   FLAPFE_VONKARMAN_SLOPE for VON_KARMAN */
} flapfe_deflection_measures;

/** flapfe_deflection_measures with its defaults (the values in its fields' comments). */
#define FLAPFE_DEFLECTION_MEASURES_INIT {sizeof(flapfe_deflection_measures), 0.0, 0.0, 0.0, 0.0, 0, 0}
/** The linear range's slope [rad] (about 1 % error). */
#define FLAPFE_LINEAR_SLOPE 0.1
/** The linear range's panel bulge over thickness (about 1 % error). */
#define FLAPFE_LINEAR_PANEL 0.15
/** The von Karman plate's range: its slope [rad] (about 1 % from the elastica). */
#define FLAPFE_VONKARMAN_SLOPE 0.15

/** The deflection measures of the displacement q (length n) into *out. */
FLAPFE_API int flapfe_model_deflection_measures(const flapfe_model *model, const double *q,
                                                flapfe_deflection_measures *out);

/** Whether flapfe_model_assemble() has succeeded (0 or 1). */
FLAPFE_API int flapfe_model_is_assembled(const flapfe_model *model);

/** The model's own copy of the mesh (valid while the model lives). */
FLAPFE_API const flapfe_mesh *flapfe_model_mesh(const flapfe_model *model);

/** Total number of DOFs, 6 per node (0 for NULL). */
FLAPFE_API size_t flapfe_model_dof_count(const flapfe_model *model);

/** Half-bandwidth kd: A(i,j) = 0 whenever |i - j| > kd (0 for NULL). */
FLAPFE_API size_t flapfe_model_bandwidth(const flapfe_model *model);

/** Global index of DOF `dof` of node `node`. */
FLAPFE_API int flapfe_model_dof_index(const flapfe_model *model, size_t node,
                                      flapfe_dof dof, size_t *index);

/** Whether global DOF `index` belongs to a clamped node (0 or 1). */
FLAPFE_API int flapfe_model_dof_clamped(const flapfe_model *model,
                                        size_t index, int *clamped);

/** Penalty stiffness added to each clamped DOF [N/m]; needs assembly. */
FLAPFE_API int flapfe_model_penalty(const flapfe_model *model, double *penalty);

/**
 * Copies symmetric matrix `which` (not G or K_wd: use CSR for those) in LAPACK
 * lower symmetric band storage ('L'):
 * ab[(i - j) + j*ldab] = A(i, j) for j <= i <= min(n-1, j + kd), with
 * ldab >= kd + 1 and ab holding ldab * n doubles (n = dof count).
 */
FLAPFE_API int flapfe_model_export_band(const flapfe_model *model,
                                        flapfe_matrix which, double *ab,
                                        size_t ldab);

/**
 * Copies matrix `which` in compressed sparse rows, both triangles, columns
 * ascending within a row, entries of the element-connectivity pattern only.
 * Call with row_ptr, col, val NULL (cap 0) to get *nnz; then row_ptr holds
 * n + 1 entries and col, val hold cap >= *nnz entries.
 */
FLAPFE_API int flapfe_model_export_csr(const flapfe_model *model,
                                       flapfe_matrix which, size_t *row_ptr,
                                       size_t *col, double *val, size_t cap,
                                       size_t *nnz);

/** y = A x for matrix `which` (x, y of length n, not overlapping). */
FLAPFE_API int flapfe_model_matvec(const flapfe_model *model,
                                   flapfe_matrix which, const double *x,
                                   double *y);

/**
 * Prepares the rotating-frame terms (doc/theory.md, section 4) for an assembled
 * model: assembles, once, the time-independent basis matrices (component
 * mass blocks S_ab and six prestress patterns of K_G) and load vectors, so
 * that any kinematic state is an affine combination of them. `method` picks
 * how K_G's membrane resultants N are found from the in-plane body force
 * b = -rho h (a0 + omega_dot x X + omega x (omega x X)):
 *  - STRIP: N_xx(x, y) = integral of b_x along the x strip from the point to
 *    its free end (N_yy likewise along y, N_xy = 0). A strip with both ends
 *    free integrates towards the end that each prestress pattern's force
 *    points to at the point (the strip picture is then approximate);
 *  - MEMBRANE: N = A eps(u, v) of the in-plane static problem of the clamped
 *    plate under b (consistent for any planform and Poisson ratio; needs a
 *    clamped node);
 *  - NONE: K_G = 0.
 * Allocates (about 13 sparse arrays of the mesh's node-pair pattern and one
 * band matrix); may be called again to change the method.
 */
FLAPFE_API int flapfe_model_setup_rotation(flapfe_model *model,
                                           flapfe_stiffening method);

/**
 * Combines the rotating-frame matrices and the inertial load for one rigid
 * state (flapfe/kinematics.h: body-axis omega, omega_dot, a0; R is not used):
 * G, K_wd, K_ww, K_G, K + K_G + K_ww and
 * F_in = -int rho h N^T (a0 + omega_dot x X + omega x (omega x X)) dA,
 * X = (x, y, 0) the body-frame position (the mesh coordinates). Allocates
 * nothing. FLAPFE_ESTATE before flapfe_model_setup_rotation().
 */
FLAPFE_API int flapfe_model_set_state(flapfe_model *model,
                                      const flapfe_rigid_state *state);

/**
 * Consistent nodal load of a uniform field over the whole wing, into
 * f[0 .. n-1] (len >= n): per_mass = 0, a traction p = (px, py, pz) [N/m^2]
 * (pz a pressure on the plate's normal): f = int N^T p dA; per_mass = 1, an
 * acceleration field p [m/s^2] such as gravity: f = int rho h N^T p dA. For
 * a host load (flapfe_integrator_add_load).
 */
FLAPFE_API int flapfe_model_uniform_load(const flapfe_model *model, const double p[3],
                                         int per_mass, double *f, size_t len);

/**
 * Consistent nodal load of a uniform line load p = (px, py, pz) [N/m] along
 * every element edge on the line x = value (axis FLAPFE_AXIS_X) or y = value
 * (FLAPFE_AXIS_Y), within tol as flapfe_mesh_find_nodes_on_line:
 * f = int N^T p ds over those edges, each counted once, into f[0 .. n-1]
 * (overwritten; len >= n). A total force P spread evenly over an edge of
 * length B is p = P / B. A line on which no element edge lies is refused.
 * Directions are fixed in the body frame (not follower loads).
 */
FLAPFE_API int flapfe_model_edge_load(const flapfe_model *model, flapfe_axis axis, double value,
                                      double tol, const double p[3], double *f, size_t len);

/**
 * Resultants of a nodal load vector f (length n) about ref (NULL: the body
 * origin), body axes: (Fx, Fy, Fz, Mx, My, Mz), the projections of f on the
 * mesh's six rigid-body modes (translations; small rotations, which move the
 * slope DOFs too), i.e. its virtual work. For the root loads of a host's own
 * loads, or the aerodynamic loads of flapfe_aero_evaluate.
 */
FLAPFE_API int flapfe_model_resultants(const flapfe_model *model, const double *f,
                                       const double ref[3], double out[6]);

/** Inertial load F_in of the last state [N] into f[0 .. n-1], len >= n. */
FLAPFE_API int flapfe_model_inertial_load(const flapfe_model *model, double *f,
                                          size_t len);

#ifdef __cplusplus
}
#endif

#endif /* FLAPFE_MODEL_H */
