/*
 * Measured kinematics from CSV files (flapfe/kinematics.h): flap and pitch
 * angle histories, or a general motion (quaternion or rotation matrix, plus
 * the origin's position), interpolated by C2 cubic splines (spline.c) with
 * analytic derivatives; and the writer of flap/pitch and rotation histories.
 * The parser reads from memory (so it can be fuzzed) and names the line and
 * column of any error.
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "io.h"
#include "../kinematics/spline.h"
#include "flapfe/kinematics.h"

#define MAX_COLS 16
#define MAX_ROWS 10000000u
#define DEG (FLAPFE_PI / 180.0)

void flapfe_motion_csv_options_init(flapfe_motion_csv_options *o, size_t size) {
  const flapfe_motion_csv_options d = FLAPFE_MOTION_CSV_OPTIONS_INIT;
  flapfe__options_init(o, size, &d, sizeof d);
}

/* ---- the motions ---- */

typedef struct table_motion {
  flapfe_spline s;
  int have_pos;
} table_motion;

static void table_free(void *user) {
  table_motion *m = user;
  if (!m) return;
  flapfe__spline_free(&m->s);
  flapfe__free(m);
}

static int angles_fn(double t, flapfe_flap_pitch *o, void *user) {
  const table_motion *m = user;
  double v[2], d[2], dd[2];
  if (flapfe__spline_eval(&m->s, t, v, d, dd)) return 1; /* outside the table */
  o->theta = v[0], o->theta_dot = d[0], o->theta_ddot = dd[0];
  o->beta = v[1], o->beta_dot = d[1], o->beta_ddot = dd[1];
  return 0;
}

/* q (w, x, y, z) products */
static void qmul(const double a[4], const double b[4], double c[4]) {
  c[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  c[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  c[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  c[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
}

/* For the spline q(t) (not of unit norm between samples), p = q / |q|:
 * omega_B = 2 vec(conj(q) q') / |q|^2 and omega_dot_B = 2 vec(conj(q) q'') /
 * |q|^2 - omega 2 (q . q') / |q|^2 (doc/theory.md, section 12). */
static int rigid_fn(double t, flapfe_rigid_state *o, void *user) {
  const table_motion *m = user;
  double v[7], d[7], dd[7];
  if (flapfe__spline_eval(&m->s, t, v, d, dd)) return 1;
  const double n2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3];
  if (!(n2 > 0.0)) return 1;
  const double qc[4] = {v[0], -v[1], -v[2], -v[3]}, qd = v[0] * d[0] + v[1] * d[1] + v[2] * d[2] + v[3] * d[3];
  double a[4], b[4];
  qmul(qc, d, a);
  qmul(qc, dd, b);
  const double nn = sqrt(n2);
  memset(o, 0, sizeof *o);
  for (int k = 0; k < 4; ++k) o->quat[k] = v[k] / nn;
  o->use_quat = 1;
  for (int k = 0; k < 3; ++k) o->omega[k] = 2.0 * a[k + 1] / n2;
  for (int k = 0; k < 3; ++k) o->omega_dot[k] = 2.0 * b[k + 1] / n2 - o->omega[k] * 2.0 * qd / n2;
  if (m->have_pos) { /* a0 = R^T x'' */
    const double *q = o->quat, w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
                         2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
                         2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)};
    for (int i = 0; i < 3; ++i)
      o->a0[i] = R[3 * i] * dd[4] + R[3 * i + 1] * dd[5] + R[3 * i + 2] * dd[6];
  }
  return 0;
}

/* ---- the parser ---- */

typedef struct col {
  char name[16];
  double scale; /* to SI */
} col;

static const char *const KNOWN[] = {"t",   "theta", "beta", "qw",  "qx",  "qy",  "qz",  "x",
                                    "y",   "z",     "R11",  "R21", "R31", "R12", "R22", "R32",
                                    "R13", "R23",   "R33"};

/* One header field "name [unit]" into c; line/column for errors. */
static int header_field(const char *f, size_t len, col *c, size_t line, size_t column,
                        const char *fn) {
  while (len && isspace((unsigned char)*f)) ++f, --len;
  while (len && isspace((unsigned char)f[len - 1])) --len;
  const char *br = memchr(f, '[', len);
  size_t nl = br ? (size_t)(br - f) : len;
  while (nl && isspace((unsigned char)f[nl - 1])) --nl;
  if (nl == 0 || nl >= sizeof c->name)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: a header field needs a name",
                       fn, line, column);
  memcpy(c->name, f, nl);
  c->name[nl] = '\0';
  int known = 0;
  for (size_t k = 0; k < sizeof KNOWN / sizeof KNOWN[0]; ++k) known |= !strcmp(c->name, KNOWN[k]);
  if (!known)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: unknown column '%s' (t, theta, "
                       "beta; qw qx qy qz or R11 .. R33; x y z)", fn, line, column, c->name);
  char unit[16] = "";
  if (br) {
    const char *e = memchr(br, ']', len - (size_t)(br - f));
    const size_t ul = e ? (size_t)(e - br - 1) : 0;
    if (!e || ul == 0 || ul >= sizeof unit || (size_t)(e - f) + 1 != len)
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: malformed unit for '%s' (write "
                         "'%s [unit]')", fn, line, column, c->name, c->name);
    memcpy(unit, br + 1, ul);
    unit[ul] = '\0';
  }
  const int angle = !strcmp(c->name, "theta") || !strcmp(c->name, "beta");
  const int length = !strcmp(c->name, "x") || !strcmp(c->name, "y") || !strcmp(c->name, "z");
  const int time = !strcmp(c->name, "t");
  c->scale = 1.0;
  if (angle) {
    if (!strcmp(unit, "deg")) c->scale = DEG;
    else if (strcmp(unit, "rad"))
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: '%s' needs its unit in the "
                         "header, [deg] or [rad] (got '%s')", fn, line, column, c->name, unit);
  } else if (length) {
    if (!strcmp(unit, "mm")) c->scale = 1e-3;
    else if (unit[0] && strcmp(unit, "m"))
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: '%s' in [m] or [mm] (got "
                         "'%s')", fn, line, column, c->name, unit);
  } else if (time) {
    if (!strcmp(unit, "ms")) c->scale = 1e-3;
    else if (unit[0] && strcmp(unit, "s"))
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: 't' in [s] or [ms] (got '%s')",
                         fn, line, column, unit);
  } else if (unit[0]) {
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: '%s' takes no unit", fn, line,
                       column, c->name);
  }
  return FLAPFE_OK;
}

static int find(const col *c, size_t nc, const char *name) {
  for (size_t k = 0; k < nc; ++k)
    if (!strcmp(c[k].name, name)) return (int)k;
  return -1;
}

/* Shepperd: the unit quaternion of a rotation matrix (column-major). */
static void matrix_to_quat(const double R[9], double q[4]) {
  const double tr = R[0] + R[4] + R[8];
  if (tr > 0) {
    const double s = 2.0 * sqrt(1.0 + tr);
    q[0] = 0.25 * s, q[1] = (R[5] - R[7]) / s, q[2] = (R[6] - R[2]) / s, q[3] = (R[1] - R[3]) / s;
  } else if (R[0] > R[4] && R[0] > R[8]) {
    const double s = 2.0 * sqrt(1.0 + R[0] - R[4] - R[8]);
    q[0] = (R[5] - R[7]) / s, q[1] = 0.25 * s, q[2] = (R[3] + R[1]) / s, q[3] = (R[6] + R[2]) / s;
  } else if (R[4] > R[8]) {
    const double s = 2.0 * sqrt(1.0 + R[4] - R[0] - R[8]);
    q[0] = (R[6] - R[2]) / s, q[1] = (R[3] + R[1]) / s, q[2] = 0.25 * s, q[3] = (R[7] + R[5]) / s;
  } else {
    const double s = 2.0 * sqrt(1.0 + R[8] - R[0] - R[4]);
    q[0] = (R[1] - R[3]) / s, q[1] = (R[6] + R[2]) / s, q[2] = (R[7] + R[5]) / s, q[3] = 0.25 * s;
  }
}

int flapfe_kinematics_parse_csv(const char *text, size_t len,
                                const flapfe_motion_csv_options *opts,
                                flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_parse_csv";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(text, "text");
  flapfe_motion_csv_options o = FLAPFE_MOTION_CSV_OPTIONS_INIT;
  int st0 = flapfe__options_take(&o, sizeof o, opts, 2 * sizeof(size_t), fn, "opts");
  if (st0) return st0;
  if (o.ends != FLAPFE_TABLE_PERIODIC && o.ends != FLAPFE_TABLE_NATURAL &&
      o.ends != FLAPFE_TABLE_REST)
    return flapfe__fail(FLAPFE_EINVAL, "%s: unknown ends %d", fn, o.ends);
  if (!(o.period >= 0.0) || !isfinite(o.period))
    return flapfe__fail(FLAPFE_EINVAL, "%s: period = %g must be finite and >= 0", fn, o.period);
  const char *s = text, *end = text + len;
  size_t line = 0, nc = 0, nrow = 0, cap = 0;
  int tcol = -1; /* the time column, from the header */
  col c[MAX_COLS];
  double *val = NULL; /* nrow x nc, row-major */
  int st = FLAPFE_OK;
  while (s < end && !st) {
    const char *eol = memchr(s, '\n', (size_t)(end - s));
    if (!eol) eol = end;
    ++line;
    const char *p = s;
    s = eol < end ? eol + 1 : end;
    while (p < eol && isspace((unsigned char)*p)) ++p;
    if (p == eol || *p == '#') continue; /* blank or comment */
    const char *q = eol;
    while (q > p && isspace((unsigned char)q[-1])) --q;
    if (memchr(p, '\0', (size_t)(q - p))) {
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a NUL byte", fn, line);
      break;
    }
    size_t column = 0;
    if (nc == 0) { /* the header */
      while (p <= q && !st) {
        const char *comma = memchr(p, ',', (size_t)(q - p));
        const char *fe = comma ? comma : q;
        if (nc == MAX_COLS) {
          st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: more than %d columns", fn, line, MAX_COLS);
          break;
        }
        st = header_field(p, (size_t)(fe - p), &c[nc], line, ++column, fn);
        if (!st && find(c, nc, c[nc].name) >= 0)
          st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: column '%s' twice", fn, line,
                           column, c[nc].name);
        ++nc;
        if (!comma) break;
        p = comma + 1;
      }
      if (!st && (tcol = find(c, nc, "t")) < 0)
        st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: the header has no 't' column", fn, line);
      continue;
    }
    if (nrow == MAX_ROWS) {
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: more than %u rows", fn, line, MAX_ROWS);
      break;
    }
    if (nrow == cap) {
      const size_t nk = cap ? 2 * cap : 64;
      double *nv = flapfe__calloc(nk, nc * sizeof(double));
      if (!nv) {
        st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
        break;
      }
      if (val) memcpy(nv, val, nrow * nc * sizeof(double));
      flapfe__free(val);
      val = nv, cap = nk;
    }
    for (column = 0; column < nc && !st; ++column) {
      char buf[64];
      const char *comma = memchr(p, ',', (size_t)(q - p));
      const char *fe = comma ? comma : q;
      while (p < fe && isspace((unsigned char)*p)) ++p;
      const char *fq = fe;
      while (fq > p && isspace((unsigned char)fq[-1])) --fq;
      const size_t fl = (size_t)(fq - p);
      if (!fl || fl >= sizeof buf) {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu ('%s'): %s", fn, line,
                         column + 1, c[column].name, fl ? "a number that is too long" : "empty");
        break;
      }
      memcpy(buf, p, fl);
      buf[fl] = '\0';
      double v = 0.0;
      if (!flapfe__parse_real(buf, &v)) {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu ('%s'): '%s' is not a finite "
                         "number", fn, line, column + 1, c[column].name, buf);
        break;
      }
      val[nrow * nc + column] = v * c[column].scale;
      if (column + 1 < nc && !comma) {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %zu of %zu columns", fn, line, column + 1,
                         nc);
        break;
      }
      if (column + 1 == nc && comma) {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: more fields than the header's "
                         "%zu", fn, line, nc + 1, nc);
        break;
      }
      p = comma ? comma + 1 : fe;
    }
    const size_t tc = (size_t)tcol;
    if (!st && nrow && !(val[nrow * nc + tc] > val[(nrow - 1) * nc + tc]))
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu, column %zu: time does not increase", fn,
                       line, tc + 1);
    ++nrow;
  }
  /* which motion */
  int kind = -1; /* 0 angles, 1 quaternion, 2 matrix */
  int idx[16] = {0};
  if (!st) {
    static const char *const ang[] = {"theta", "beta"}, *const qn[] = {"qw", "qx", "qy", "qz"};
    static const char *const rn[] = {"R11", "R21", "R31", "R12", "R22", "R32", "R13", "R23", "R33"};
    if (nc == 0) st = flapfe__fail(FLAPFE_EPARSE, "%s: no header (t, theta [deg], beta [deg] ...)", fn);
    else if (find(c, nc, "theta") >= 0 || find(c, nc, "beta") >= 0) {
      kind = 0;
      for (int k = 0; k < 2 && !st; ++k)
        if ((idx[k] = find(c, nc, ang[k])) < 0)
          st = flapfe__fail(FLAPFE_EPARSE, "%s: the header has '%s' but no '%s'", fn, ang[1 - k], ang[k]);
      if (!st && nc != 3)
        st = flapfe__fail(FLAPFE_EPARSE, "%s: a flap/pitch table has the columns t, theta, beta "
                         "only (has %zu)", fn, nc);
    } else if (find(c, nc, "qw") >= 0) {
      kind = 1;
      for (int k = 0; k < 4 && !st; ++k)
        if ((idx[k] = find(c, nc, qn[k])) < 0)
          st = flapfe__fail(FLAPFE_EPARSE, "%s: the quaternion needs qw, qx, qy, qz ('%s' missing)",
                           fn, qn[k]);
    } else if (find(c, nc, "R11") >= 0) {
      kind = 2;
      for (int k = 0; k < 9 && !st; ++k)
        if ((idx[k] = find(c, nc, rn[k])) < 0)
          st = flapfe__fail(FLAPFE_EPARSE, "%s: the rotation needs R11 .. R33 ('%s' missing)", fn,
                           rn[k]);
    } else {
      st = flapfe__fail(FLAPFE_EPARSE, "%s: the header names no motion (theta and beta, a "
                       "quaternion or R11 .. R33)", fn);
    }
  }
  int pos[3] = {find(c, nc, "x"), find(c, nc, "y"), find(c, nc, "z")};
  const int have_pos = pos[0] >= 0 || pos[1] >= 0 || pos[2] >= 0;
  if (!st && have_pos && (pos[0] < 0 || pos[1] < 0 || pos[2] < 0))
    st = flapfe__fail(FLAPFE_EPARSE, "%s: the origin needs all of x, y, z", fn);
  /* a rotation is given one way: quaternion and matrix columns do not mix
   * (every column of the header is used) */
  if (!st && kind > 0 && nc != 1 + (kind == 1 ? 4u : 9u) + (have_pos ? 3u : 0u))
    st = flapfe__fail(FLAPFE_EPARSE, "%s: line 1: %zu columns for a %s%s (t, %s%s): a column "
                      "of another kind of motion?", fn, nc, kind == 1 ? "quaternion" : "matrix",
                      have_pos ? " and origin" : "", kind == 1 ? "qw .. qz" : "R11 .. R33",
                      have_pos ? ", x, y, z" : "");
  if (!st && nrow == 0)
    st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: the header has no rows after it", fn, line);
  const size_t ns = kind == 0 ? 2 : have_pos ? 7 : 4;
  /* columns to series (series-major), quaternions made continuous in sign */
  double *t = NULL, *y = NULL;
  size_t n = nrow;
  if (!st) {
    t = flapfe__calloc(n ? n : 1, sizeof(double));
    y = flapfe__calloc(n ? n : 1, ns * sizeof(double));
    if (!t || !y) st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  for (size_t r = 0; !st && r < n; ++r) {
    const double *row = val + r * nc;
    t[r] = row[tcol];
    if (kind == 0) {
      y[r] = row[idx[0]], y[n + r] = row[idx[1]];
      continue;
    }
    double q[4];
    if (kind == 1) {
      for (int k = 0; k < 4; ++k) q[k] = row[idx[k]];
      const double nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
      if (!(fabs(nq - 1.0) <= 1e-6)) {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: row %zu: the quaternion's norm is %.9g, not 1", fn,
                         r + 1, nq);
        break;
      }
    } else {
      double R[9], err, det;
      for (int k = 0; k < 9; ++k) R[k] = row[idx[k]];
      flapfe__rotation_check(R, &err, &det);
      if (!(err <= 1e-6) || !(det > 0.0)) {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: row %zu: R is not a rotation (|R^T R - I| = %.3g, "
                         "det %.6g)", fn, r + 1, err, det);
        break;
      }
      matrix_to_quat(R, q);
    }
    if (r) { /* the same rotation, the sign nearest the previous sample */
      double dp = 0.0;
      for (int k = 0; k < 4; ++k) dp += q[k] * y[k * n + r - 1];
      if (dp < 0.0)
        for (int k = 0; k < 4; ++k) q[k] = -q[k];
    }
    for (int k = 0; k < 4; ++k) y[k * n + r] = q[k];
    for (int k = 0; have_pos && k < 3; ++k) y[(4 + (size_t)k) * n + r] = row[pos[k]];
  }
  flapfe__free(val);
  /* periodic: the period given, or the last row closing it */
  double period = o.period;
  if (!st && o.ends == FLAPFE_TABLE_PERIODIC && n >= 2) {
    if (period == 0.0) {
      int closes = 1;
      for (size_t k = 0; k < ns; ++k) closes &= y[k * n + n - 1] == y[k * n];
      if (!closes)
        st = flapfe__fail(FLAPFE_EPARSE, "%s: periodic with period 0: the last row (t = %.17g) must "
                         "repeat the first to close the period", fn, t[n - 1]);
      period = t[n - 1] - t[0];
      --n; /* the closing row is the first one again */
      for (size_t k = 1; !st && k < ns; ++k) memmove(y + k * n, y + k * (n + 1), n * sizeof(double));
    }
    if (!st && kind > 0) {
      double dp = 0.0;
      for (int k = 0; k < 4; ++k) dp += y[k * n] * y[k * n + n - 1];
      if (dp < 0.0)
        st = flapfe__fail(FLAPFE_EPARSE, "%s: the quaternion changes sign over the period (a full "
                         "turn): not periodic as a table", fn);
    }
  }
  table_motion *m = NULL;
  if (!st) {
    m = flapfe__calloc(1, sizeof *m);
    if (!m) st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  if (!st) st = flapfe__spline_build(&m->s, n, t, ns, y, o.ends, period, fn);
  flapfe__free(t), flapfe__free(y);
  if (st) {
    flapfe__free(m);
    return st;
  }
  m->have_pos = have_pos;
  return kind > 0 ? flapfe_kinematics_create_rigid(rigid_fn, m, table_free, out)
                    : flapfe_kinematics_create_flap_pitch(angles_fn, m, table_free, out);
}

int flapfe_kinematics_read_csv(const char *path, const flapfe_motion_csv_options *opts,
                               flapfe_kinematics **out) {
  static const char fn[] = "flapfe_kinematics_read_csv";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(path, "path");
  char *buf = NULL;
  size_t len = 0;
  int st = flapfe__read_file(path, fn, &buf, &len);
  if (!st) st = flapfe_kinematics_parse_csv(buf, len, opts, out);
  flapfe__free(buf);
  return st;
}

int flapfe_kinematics_write_csv(const flapfe_kinematics *k, const double *t, size_t n,
                                const char *path) {
  static const char fn[] = "flapfe_kinematics_write_csv";
  FLAPFE_CHECK_NULL(k, "kinematics");
  FLAPFE_CHECK_NULL(t, "t");
  FLAPFE_CHECK_NULL(path, "path");
  if (n < 1) return flapfe__fail(FLAPFE_EINVAL, "%s: no sample time", fn);
  for (size_t i = 0; i < n; ++i)
    if (!isfinite(t[i]) || (i && !(t[i] > t[i - 1])))
      return flapfe__fail(FLAPFE_EINVAL, "%s: sample times must be finite and increase (t_%zu)", fn,
                         i);
  flapfe_flap_pitch a;
  const int angles = flapfe_kinematics_angles(k, t[0], &a) == FLAPFE_OK;
  FILE *fp = fopen(path, "wb");
  if (!fp) return flapfe__fail(FLAPFE_EIO, "%s: cannot open '%s' for writing", fn, path);
  int st = FLAPFE_OK;
  fputs(angles ? "t [s],theta [rad],beta [rad]\n" : "t [s],qw,qx,qy,qz\n", fp);
  for (size_t i = 0; i < n && !st; ++i) {
    if (angles) {
      if (!(st = flapfe_kinematics_angles(k, t[i], &a)))
        fprintf(fp, "%.17g,%.17g,%.17g\n", t[i], a.theta, a.beta);
    } else {
      flapfe_rigid_state s;
      if (!(st = flapfe_kinematics_eval(k, t[i], &s))) {
        double q[4];
        matrix_to_quat(s.R, q);
        fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", t[i], q[0], q[1], q[2], q[3]);
      }
    }
  }
  const int bad = ferror(fp);
  if (fclose(fp) != 0 || (bad && !st)) st = flapfe__fail(FLAPFE_EIO, "%s: writing '%s' failed", fn, path);
  return st;
}
