/*
 * Assembly layer, private: the structures behind the material, mesh and
 * model handles, DOF numbering and band storage. Uses src/element only.
 */
#ifndef FLAPFE_ASSEMBLY_H
#define FLAPFE_ASSEMBLY_H

#include <stddef.h>

#include "flapfe/material.h"
#include "flapfe/mesh.h"
#include "flapfe/model.h"
#include "../element/element.h"

struct flapfe_material {
  double E1, E2, nu12, G12, rho;
  double q[9];
};

/* One section: a copy of the material plus the layer geometry and ABD. */
typedef struct flapfe_section {
  struct flapfe_material mat;
  double h, z0;
  double A[9], B[9], D[9];
  double rho_h;
} flapfe_section;

#define FLAPFE_NO_SECTION ((size_t)-1)

struct flapfe_mesh {
  size_t nn, ne;
  double *xy;             /* 2 nn */
  size_t *conn;           /* 4 ne, normalised corner order */
  size_t *sec;            /* ne, index into secs or FLAPFE_NO_SECTION */
  flapfe_section *secs;   /* distinct sections */
  size_t nsec, capsec;
  unsigned char *clamped; /* nn */
  size_t nclamped;
  double bbox[4];
};

/* Deep copy; NULL on allocation failure. */
flapfe_mesh *flapfe__mesh_clone(const flapfe_mesh *m);

/* Element size: a along x, b along y. */
static inline void flapfe__mesh_elem_size(const flapfe_mesh *m, size_t e,
                                         double *a, double *b) {
  const size_t *c = m->conn + 4 * e;
  *a = m->xy[2 * c[1]] - m->xy[2 * c[0]];
  *b = m->xy[2 * c[3] + 1] - m->xy[2 * c[0] + 1];
}

/* Node adjacency (nodes sharing an element, self included), CSR over node
 * positions in the chosen numbering, neighbours ascending. */
typedef struct flapfe_adjacency {
  size_t n;
  size_t *ptr; /* n + 1 */
  size_t *idx; /* ptr[n] */
} flapfe_adjacency;

/* Chooses a node numbering with a small bandwidth: the best of the two
 * coordinate-sorted orders and reverse Cuthill-McKee. pos[node] receives the
 * node's position. Returns a status; *node_bw gets max |pos a - pos b| over
 * node pairs sharing an element. */
int flapfe__number_nodes(const flapfe_mesh *m, size_t *pos, size_t *node_bw);

/* Builds the adjacency in position order. */
int flapfe__adjacency_build(const flapfe_mesh *m, const size_t *pos,
                           flapfe_adjacency *adj);
void flapfe__adjacency_free(flapfe_adjacency *adj);

/* Lower symmetric band matrix, LAPACK 'L' layout. */
typedef struct flapfe_band {
  size_t n, kd, ld; /* ld = kd + 1 */
  double *ab;       /* ld * n */
  void *raw;        /* the allocation ab lies in (flapfe__band_free frees it) */
} flapfe_band;

int flapfe__band_alloc(flapfe_band *b, size_t n, size_t kd);
void flapfe__band_free(flapfe_band *b);
void flapfe__band_zero(flapfe_band *b);
/* Adds the lower triangle of a dense symmetric 24x24 element matrix. */
void flapfe__band_add_element(flapfe_band *b, const size_t dof[24],
                             const double ke[576]);
static inline double *flapfe__band_at(const flapfe_band *b, size_t i, size_t j) {
  return b->ab + (i - j) + j * b->ld; /* requires j <= i <= j + kd */
}
/* y = A x */
void flapfe__band_matvec(const flapfe_band *b, const double *x, double *y);

/* Sparse symmetric matrix in CSR (both triangles) for fast products. */
typedef struct flapfe_csr {
  size_t n;
  size_t *ptr, *col;
  double *val;
} flapfe_csr;

void flapfe__csr_free(flapfe_csr *a);
/* y = alpha A x + beta y with A's values `val` on the pattern of a (beta 0:
 * y is only written). The library's one sparse product. */
void flapfe__csr_gemv(const flapfe_csr *a, const double *val, double alpha, const double *x,
                     double beta, double *y);
/* y = A x */
static inline void flapfe__csr_matvec(const flapfe_csr *a, const double *x, double *y) {
  flapfe__csr_gemv(a, a->val, 1.0, x, 0.0, y);
}

/* The six prestress patterns of K_G (prestress.c): per unit coefficient and
 * unit rho h, b_x = bx[0] + bx[1] x + bx[2] y, b_y = by[0] + by[1] x + by[2] y. */
enum { FLAPFE_NPRESTRESS = 6 };
typedef struct flapfe_prestress_pattern {
  double bx[3], by[3];
} flapfe_prestress_pattern;
extern const flapfe_prestress_pattern flapfe_prestress[FLAPFE_NPRESTRESS];
/* The six coefficients c_k of a rigid state: K_G = sum_k c_k K_G^(k). */
void flapfe__prestress_coefficients(const flapfe_rigid_state *s, double c[FLAPFE_NPRESTRESS]);

/* Rotating-frame bases (doc/theory.md, section 4), all on the full node-pair
 * pattern (6 x 6 DOF blocks of every adjacent node pair, CSR, both
 * triangles) so that combining them is an axpy over value arrays. */
enum {
  FLAPFE_S_XX, FLAPFE_S_YY, FLAPFE_S_ZZ, /* symmetric component mass blocks */
  FLAPFE_S_XY, FLAPFE_S_XZ, FLAPFE_S_YZ, /* rectangular: rows a, columns b */
  FLAPFE_KG_P1, FLAPFE_KG_P2, FLAPFE_KG_P3, FLAPFE_KG_P4, FLAPFE_KG_P5, FLAPFE_KG_P6,
  FLAPFE_NBASIS
};
enum { FLAPFE_NLOAD = 9 }; /* int rho h N_a^T {1, x, y}, a = x, y, z */

/* The rotating-frame operators of one instant (one rigid state): the
 * combination of the model's bases. The model holds one for the host's
 * instant (flapfe_model_set_state, its exports and modal solves); each
 * integrator holds its own, so stepping never changes the model. */
typedef struct flapfe_rot_op {
  double *G, *Kwd, *Kww, *Kg; /* values on the pattern */
  double *F;                  /* ndof */
  flapfe_band Krot;           /* K + K_G + K_ww, lower band (only if allocated) */
  double w2;                  /* |omega|^2 of the state */
  int band_valid;             /* Krot matches the state */
} flapfe_rot_op;

typedef struct flapfe_rotating {
  int method;            /* flapfe_stiffening, -1 until set up */
  size_t nnz;
  double *basis[FLAPFE_NBASIS];
  double *load[FLAPFE_NLOAD]; /* ndof each */
  double bscale;              /* largest |entry| of the bases and loads */
  flapfe_rot_op op;           /* the host's instant */
} flapfe_rotating;

void flapfe__rotating_free(flapfe_rotating *r);

/* An operator state for the model's pattern (with the band if with_band);
 * -1 without memory (nothing held). */
int flapfe__rot_op_alloc(const struct flapfe_model *mo, flapfe_rot_op *op, int with_band);
void flapfe__rot_op_free(flapfe_rot_op *op);

/* Combines the rotating-frame terms for a state into op; the band
 * K + K_G + K_ww only if want_band (op must hold one). The model is only
 * read. fn names the public function for error details. */
int flapfe__rot_op_combine(const struct flapfe_model *mo, flapfe_rot_op *op,
                          const flapfe_rigid_state *s, int want_band, const char *fn);

/* The model's own instant: flapfe__rot_op_combine on mo->rot.op. */
int flapfe__model_combine(struct flapfe_model *mo, const flapfe_rigid_state *s,
                         int want_band, const char *fn);

/* F_in = sum_k coef[k] rot.load[k] for the state s. */
void flapfe__inertial_coefficients(const flapfe_rigid_state *s, double coef[FLAPFE_NLOAD]);

/* The combination as weights, for projected bases (the reduced-order
 * integrator): G = sum_k wG[k] B_k (zero unless gyroscopic) and
 * K_G + K_ww + K_wd = sum_k wK[k] B_k over the matrices B_k below (B_YX is
 * S_xy^T, and so on; the K_G patterns are basis[FLAPFE_KG_P1 + k]). */
enum {
  FLAPFE_RB_XX, FLAPFE_RB_YY, FLAPFE_RB_ZZ, FLAPFE_RB_XY, FLAPFE_RB_YX, FLAPFE_RB_XZ,
  FLAPFE_RB_ZX, FLAPFE_RB_YZ, FLAPFE_RB_ZY, FLAPFE_RB_KG1, FLAPFE_NRB = FLAPFE_RB_KG1 + 6
};
void flapfe__rotating_weights(const flapfe_rigid_state *s, int gyroscopic,
                             double wG[FLAPFE_NRB], double wK[FLAPFE_NRB]);

/* Assembles the six K_G prestress-pattern bases (stiffening.c). */
int flapfe__stiffening_assemble(struct flapfe_model *mo, int method);

/* Edge-supported panels (deflection_measures.c): panel p has the nodes
 * nodes[ptr[p] .. ptr[p+1]-1], the support nodes snodes[sptr[p] ..], the
 * thickness h[p]. */
typedef struct flapfe_panels {
  size_t n;
  size_t *ptr, *nodes, *sptr, *snodes;
  double *h;
} flapfe_panels;

int flapfe__panels_build(const flapfe_mesh *m, flapfe_panels *out); /* 0, or -1 without memory */
void flapfe__panels_free(flapfe_panels *p);

struct flapfe_model {
  flapfe_mesh *mesh; /* own copy */
  flapfe_model_options opts;
  flapfe_gauss rule;
  size_t ndof, kd;
  size_t *pos;            /* node -> position */
  size_t *elem_order;     /* elements sorted by (a, b, section) */
  unsigned char *dof_clamped; /* ndof */
  flapfe_adjacency adj;
  flapfe_csr Ms; /* the mass matrix M on its structural nonzeros */
  flapfe_csr pat; /* full node-pair pattern (values unused) */
  double *Kv;     /* the free elastic stiffness K (no penalty) on pat; K and M
                   * are held sparse, a band is made only where one is
                   * factorised (flapfe__model_band_scatter) */
  size_t *pat_row; /* row of each pattern entry */
  size_t *pat_tr;  /* position of each entry's transpose */
  size_t *emap;   /* 16 per element: offset of node l's block in node k's
                   * adjacency row, at [16 e + k + 4 l] (pattern.c) */
  flapfe_rotating rot;
  double penalty;       /* added to each clamped DOF's diagonal of K */
  double size_unit;    /* element sizes equal to this resolution share matrices */
  double lambda_scale; /* D/(rho h L^4) of the most flexible section [1/s^2] */
  flapfe_panels panels; /* for the deflection measures */
  int assembled;
};

/* The deflection measures of q (no checks; NaN fields if q is not finite). */
void flapfe__deflection_measures(const struct flapfe_model *mo, const double *q,
                                 flapfe_deflection_measures *r);
/* Its parts, for a reduced state measured piecewise: over the node
 * positions [p0, p1) of q, out = the largest |u|, |v|, |w|; the largest |w|;
 * the largest slope (a non-finite entry makes them NaN); panel p's bulge
 * over its thickness, and each of its nodes' signed bulge over it (out: one
 * a node, in panel order, linear in q); r from the maxima (deflection over
 * span, the range flag). */
void flapfe__node_measures(const double *q, size_t p0, size_t p1, double out[3]);
double flapfe__panel_ratio(const struct flapfe_model *mo, size_t p, const double *q);
void flapfe__panel_bulges(const struct flapfe_model *mo, size_t p, const double *q, double *out);
void flapfe__deflection_finish(const struct flapfe_model *mo, double wmax, double slope,
                               double pr, flapfe_deflection_measures *r);

/* pattern.c: the node-pair pattern. build_base makes mo->pat and the
 * element map (at model creation); build_full adds each entry's row and
 * transpose position (0, or -1 without memory); build_mass makes mo->Ms;
 * mass_at: position in mo->Ms of element e's entry (i, j), which M couples. find: position of entry (i, j), or (size_t)-1 (a search: for set-up
 * only). at: position of element e's entry (i, j), element DOFs 0..23. */
int flapfe__pattern_build_base(struct flapfe_model *mo);
int flapfe__pattern_build_full(struct flapfe_model *mo);
size_t flapfe__pattern_mass_at(const struct flapfe_model *mo, size_t e, int i, int j);
int flapfe__pattern_build_mass(struct flapfe_model *mo);
void flapfe__pattern_free(struct flapfe_model *mo);
size_t flapfe__pattern_find(const struct flapfe_model *mo, size_t i, size_t j);
size_t flapfe__pattern_at(const struct flapfe_model *mo, size_t e, int i, int j);
/* dst += the element's 16 x 16 w-block (column-major). */
void flapfe__pattern_add_wblock(const struct flapfe_model *mo, size_t e, double *dst,
                               const double kw[256]);

/* Global DOF of DOF d of node `node`. */
static inline size_t flapfe__model_gdof(const struct flapfe_model *mo,
                                       size_t node, int d) {
  return 6 * mo->pos[node] + (size_t)d;
}

/* Global DOF indices of element e's 24 DOFs. */
static inline void flapfe__model_elem_dofs(const struct flapfe_model *mo, size_t e,
                                          size_t dof[24]) {
  const size_t *c = mo->mesh->conn + 4 * e;
  for (int k = 0; k < 4; ++k)
    for (int d = 0; d < 6; ++d) dof[6 * k + d] = flapfe__model_gdof(mo, c[k], d);
}

/* The six rigid-body modes about r0 as DOF vectors, column k at rig + k n:
 * unit translations along x, y, z, then small rotations about x, y, z (which
 * move the slope DOFs too). Resultants of a nodal load f are rig_k . f. */
void flapfe__model_rigid_modes(const struct flapfe_model *mo, const double r0[3], double *rig);

/* internal_force.c: the elastic internal force f(q) (free, no penalty),
 * the tangent's values on mo->pat into kt, the strain energy; any of f, kt,
 * energy may be NULL. LINEAR: K q, K, q.K q / 2. */
int flapfe__model_internal(const struct flapfe_model *mo, const double *q, double *f,
                           double *kt, double *energy);
/* The part of it beyond K: f - K q, K_t - K, U - q.K q / 2 (LINEAR: zeros),
 * from the element kernels directly (no difference of large terms). */
int flapfe__model_internal_nl(const struct flapfe_model *mo, const double *q, double *f,
                              double *kt, double *energy);
/* The same with the von Karman plate's consistent stiffness-proportional
 * damping (bfs_vonkarman_viscous.c): f gets b (K_mat(q) - K) v besides
 * (v NULL or b = 0: none), kt the tangent with its material part scaled by
 * mscale (1 + c1 b for a step's, 1 for the elastic tangent alone). */
/* The viscous part alone, per unit b: (K_mat(q) - K) v (LINEAR: zero). */
int flapfe__model_viscous_nl(const struct flapfe_model *mo, const double *q, const double *v,
                             double *f);
int flapfe__model_internal_nlv(const struct flapfe_model *mo, const double *q, const double *v,
                               double b, double mscale, double *f, double *kt, double *energy);

/* y = (K + P) x, the stiffness with the clamp penalty P (K is kept free). */
void flapfe__model_stiffness_mv(const struct flapfe_model *mo, const double *x, double *y);
/* y = K x, the free elastic stiffness. */
static inline void flapfe__model_k_mv(const struct flapfe_model *mo, const double *x, double *y) {
  flapfe__csr_gemv(&mo->pat, mo->Kv, 1.0, x, 0.0, y);
}
/* out += ck K + cm M in lower band storage (the caller zeroes it), K the band
 * Kb or, if NULL, the model's free K; map (NULL: identity) sends each DOF to
 * its row in out, or (size_t)-1 to drop it. No penalty. */
void flapfe__model_band_scatter(const struct flapfe_model *mo, const flapfe_band *Kb, double ck,
                               double cm, const size_t *map, flapfe_band *out);
/* out += c A for A's values vals on mo->pat (lower part), map as above. */
void flapfe__model_band_add_values(const struct flapfe_model *mo, const double *vals, double c,
                                   const size_t *map, flapfe_band *out);

#endif /* FLAPFE_ASSEMBLY_H */
