/*
 * The wing grid format (flapfe/wing.h): a tensor grid of cells, each absent
 * or of a material code, with directive lines for materials and the clamp.
 * The parser reads from memory (so it can be fuzzed) and reports the line of
 * any error.
 */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <ctype.h>
#include <stdarg.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/core.h"
#include "io.h"
#include "../assembly/assembly.h"
#include "flapfe/planform.h"
#include "flapfe/version.h"
#include "flapfe/wing.h"

#define MAX_CODES 16
#define MAX_CELLS_PER_SIDE 100000
#define MAX_FILE_CELLS 1000000u    /* cells a file may declare */
#define MAX_MESH_CELLS 4000000u    /* cells after refinement */

typedef flapfe_lexer parser;

typedef struct file_material {
  char code, name[FLAPFE_WING_NAME_MAX];
  double E, nu, rho, t;
  int have;
} file_material;

/* A directive line "#! ..." (p->s just after "#!") up to the end of line. */
static int directive(parser *p, file_material *fm, size_t *nfm, int *clamp) {
  char buf[256];
  size_t k = 0;
  while (p->s < p->end && *p->s != '\n') {
    if (k + 1 < sizeof buf) buf[k++] = *p->s;
    ++p->s;
  }
  buf[k] = '\0';
  char *save = NULL, *tok = strtok_r(buf, " \t\r", &save);
  if (!tok) return FLAPFE_OK;
  if (!strcmp(tok, "clamp")) {
    tok = strtok_r(NULL, " \t\r", &save);
    if (!tok || strcmp(tok, "x0"))
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: '#! clamp' takes 'x0'", p->fn, p->line);
    *clamp = 1;
    return FLAPFE_OK;
  }
  if (strcmp(tok, "material")) return FLAPFE_OK; /* unknown directives are comments */
  file_material m;
  memset(&m, 0, sizeof m);
  tok = strtok_r(NULL, " \t\r", &save);
  if (!tok || strlen(tok) != 1 || !isgraph((unsigned char)tok[0]) || tok[0] == '.' ||
      tok[0] == '#')
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: '#! material' needs a one-character code",
                       p->fn, p->line);
  m.code = tok[0];
  tok = strtok_r(NULL, " \t\r", &save);
  if (!tok) return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: material name missing", p->fn, p->line);
  if (strlen(tok) >= sizeof m.name) /* refused, not cut */
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: material name '%.40s...' is longer than %zu "
                        "characters", p->fn, p->line, tok, sizeof m.name - 1);
  snprintf(m.name, sizeof m.name, "%s", tok);
  int seen = 0;
  while ((tok = strtok_r(NULL, " \t\r", &save))) {
    const char *val = strtok_r(NULL, " \t\r", &save);
    double *dst = !strcmp(tok, "E") ? &m.E : !strcmp(tok, "nu") ? &m.nu
                : !strcmp(tok, "rho") ? &m.rho : !strcmp(tok, "t") ? &m.t : NULL;
    double v = 0.0;
    if (!dst || !val || !flapfe__parse_real(val, &v))
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: material '%c': bad '%s %s' (need E, nu, "
                         "rho, t and a number each)", p->fn, p->line, m.code, tok,
                         val ? val : "");
    *dst = v;
    seen |= dst == &m.E ? 1 : dst == &m.nu ? 2 : dst == &m.rho ? 4 : 8;
  }
  if (seen != 15)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: material '%c' needs E, nu, rho and t",
                       p->fn, p->line, m.code);
  /* the values as the material will take them, refused here with the line */
  flapfe_material *probe = NULL;
  const int stm = flapfe_material_create_isotropic(m.E, m.nu, m.rho, &probe);
  flapfe_material_free(probe);
  if (stm == FLAPFE_ENOMEM) return stm; /* out of memory is not a parse error */
  char why[256]; /* a copy: the detail below is written where the last one lives */
  snprintf(why, sizeof why, "%s", stm ? flapfe_last_error() : "t must be > 0");
  if (stm || !(m.t > 0.0))
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: material '%c': %s", p->fn, p->line, m.code,
                        why);
  for (size_t k2 = 0; k2 < *nfm; ++k2)
    if (fm[k2].code == m.code)
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: material '%c' defined twice", p->fn,
                         p->line, m.code);
  if (*nfm == MAX_CODES)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: more than %d materials", p->fn, p->line,
                       MAX_CODES);
  m.have = 1;
  fm[(*nfm)++] = m;
  return FLAPFE_OK;
}

/* Skips white space and comment lines (handling directives). */
static int skip(parser *p, file_material *fm, size_t *nfm, int *clamp) {
  while (p->s < p->end) {
    const char c = *p->s;
    if (c == '\n') {
      ++p->line, ++p->s;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++p->s;
    } else if (c == '#') {
      ++p->s;
      if (p->s < p->end && *p->s == '!') {
        ++p->s;
        const int st = directive(p, fm, nfm, clamp);
        if (st) return st;
      }
      while (p->s < p->end && *p->s != '\n') ++p->s;
    } else {
      break;
    }
  }
  return FLAPFE_OK;
}

/* The next white-space-delimited token into buf. */
static int token(parser *p, char *buf, size_t cap, file_material *fm, size_t *nfm, int *clamp,
                 const char *what) {
  const int st = skip(p, fm, nfm, clamp);
  return st ? st : flapfe__lex_word(p, buf, cap, what);
}

static int number(parser *p, double *v, file_material *fm, size_t *nfm, int *clamp,
                  const char *what) {
  char buf[64];
  int st = token(p, buf, sizeof buf, fm, nfm, clamp, what);
  if (st) return st;
  if (!flapfe__parse_real(buf, v))
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %s '%s' is not a finite number", p->fn,
                       p->line, what, buf);
  return FLAPFE_OK;
}

static int count(parser *p, size_t *n, file_material *fm, size_t *nfm, int *clamp,
                 const char *what) {
  double v;
  int st = number(p, &v, fm, nfm, clamp, what);
  if (st) return st;
  if (v < 1 || v > MAX_CELLS_PER_SIDE || v != floor(v))
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %s = %g is not a count in 1..%d", p->fn,
                       p->line, what, v, MAX_CELLS_PER_SIDE);
  *n = (size_t)v;
  return FLAPFE_OK;
}

/* Grid lines refined r-fold. */
static void refine_lines(const double *g, size_t n, unsigned r, double *out) {
  for (size_t i = 0; i < n; ++i)
    for (unsigned k = 0; k < r; ++k) out[i * r + k] = g[i] + (g[i + 1] - g[i]) * k / r;
  out[n * r] = g[n];
}

/* The mesh of a grid (cells refined r-fold), sections from bind (every code
 * used is bound: checked by the callers), the root clamped if asked. */
static int build_mesh(const double *x, const double *y, const char *cells, size_t nx, size_t ny,
                      unsigned refine, const flapfe_wing_material *bind, size_t nbind, int clamp,
                      const char *fn, flapfe_mesh **out) {
  const size_t NX = nx * refine, NY = ny * refine;
  double *xr = flapfe__calloc(NX + 1, sizeof *xr), *yr = flapfe__calloc(NY + 1, sizeof *yr);
  unsigned char *mask = flapfe__calloc(NX * NY, 1);
  flapfe_mesh *mesh = NULL;
  int st = FLAPFE_OK;
  if (!xr || !yr || !mask) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: a grid of %zu x %zu cells is too large", fn, NX, NY);
    goto done;
  }
  refine_lines(x, nx, refine, xr);
  refine_lines(y, ny, refine, yr);
  for (size_t J = 0; J < NY; ++J)
    for (size_t I = 0; I < NX; ++I) mask[I + NX * J] = cells[I / refine + nx * (J / refine)] != '.';
  if ((st = flapfe_mesh_create_grid(xr, NX + 1, yr, NY + 1, mask, NX * NY, &mesh))) goto done;
  /* elements are numbered by present cell, i fastest: their codes, then the
   * sections in one call */
  {
    char *ecode = flapfe__calloc(flapfe_mesh_element_count(mesh), 1);
    if (!ecode) {
      st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
      goto done;
    }
    size_t e = 0;
    for (size_t J = 0; J < NY; ++J)
      for (size_t I = 0; I < NX; ++I) {
        const char c = cells[I / refine + nx * (J / refine)];
        if (c != '.') ecode[e++] = c;
      }
    st = flapfe_mesh_set_sections(mesh, ecode, e, bind, nbind);
    flapfe__free(ecode);
  }
  if (!st && clamp) {
    int rooted = 0; /* a cell of the first column touches the root line */
    for (size_t j = 0; j < ny; ++j) rooted |= cells[nx * j] != '.';
    if (!rooted)
      st = flapfe__fail(FLAPFE_EMESH, "%s: the root is to be clamped but no cell touches the "
                        "root line x = %g (the grid's first column is empty: a wing's root "
                        "cells are in it)", fn, x[0]);
    else
      st = flapfe_mesh_clamp_line(mesh, FLAPFE_AXIS_X, x[0], 1e-9 * (x[nx] - x[0]), NULL);
  }
done:
  flapfe__free(xr), flapfe__free(yr), flapfe__free(mask);
  if (st) {
    flapfe_mesh_free(mesh);
    mesh = NULL;
  }
  *out = mesh;
  return st;
}

int flapfe_wing_parse(const char *text, size_t len, unsigned refine,
                      const flapfe_wing_material *map, size_t n_map, flapfe_mesh **out,
                      flapfe_wing_info *info) {
  static const char fn[] = "flapfe_wing_parse";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(text, "text");
  if (refine < 1 || refine > 64)
    return flapfe__fail(FLAPFE_EINVAL, "%s: refine = %u outside 1..64", fn, refine);
  if (n_map && !map) return flapfe__fail(FLAPFE_EINVAL, "%s: map is NULL with n_map = %zu", fn, n_map);
  for (size_t k = 0; k < n_map; ++k)
    if (!map[k].material || !(map[k].thickness > 0) || !isfinite(map[k].thickness))
      return flapfe__fail(FLAPFE_EINVAL, "%s: map[%zu] (code '%c') needs a material and a "
                         "thickness > 0", fn, k, map[k].code);
  parser p = {text, text + len, 1, fn};
  file_material fm[MAX_CODES];
  size_t nfm = 0, nx = 0, ny = 0;
  int clamp = 0, st;
  double *x = NULL, *y = NULL;
  char *cells = NULL;
  flapfe_material *mats[MAX_CODES] = {NULL};
  flapfe_mesh *mesh = NULL;
  flapfe_wing_info inf;
  memset(&inf, 0, sizeof inf);
  if ((st = count(&p, &nx, fm, &nfm, &clamp, "nx")) || (st = count(&p, &ny, fm, &nfm, &clamp, "ny")))
    goto done;
  /* bound the grid before allocating for it: the counts come from the file */
  if (nx * ny > MAX_FILE_CELLS) {
    st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a grid of %zu x %zu cells is more than the %u "
                     "a wing file may declare", fn, p.line, nx, ny, MAX_FILE_CELLS);
    goto done;
  }
  if (nx * ny * refine * refine > MAX_MESH_CELLS) {
    st = flapfe__fail(FLAPFE_EINVAL, "%s: refine = %u makes %zu x %zu cells into more than %u", fn,
                     refine, nx, ny, MAX_MESH_CELLS);
    goto done;
  }
  x = flapfe__calloc(nx + 1, sizeof *x), y = flapfe__calloc(ny + 1, sizeof *y);
  cells = flapfe__calloc(nx * ny, 1);
  if (!x || !y || !cells) {
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: a grid of %zu x %zu cells is too large", fn, nx, ny);
    goto done;
  }
  for (size_t i = 0; i <= nx && !st; ++i) {
    st = number(&p, &x[i], fm, &nfm, &clamp, "an x grid line");
    if (!st && i && !(x[i] > x[i - 1]))
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: x lines must increase (x_%zu = %g after %g)",
                       fn, p.line, i, x[i], x[i - 1]);
  }
  for (size_t j = 0; j <= ny && !st; ++j) {
    st = number(&p, &y[j], fm, &nfm, &clamp, "a y grid line");
    if (!st && j && !(y[j] > y[j - 1]))
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: y lines must increase (y_%zu = %g after %g)",
                       fn, p.line, j, y[j], y[j - 1]);
  }
  char *row = st ? NULL : flapfe__calloc(nx + 2, 1);
  if (!st && !row) st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  for (size_t j = 0; j < ny && !st; ++j) {
    if ((st = token(&p, row, nx + 2, fm, &nfm, &clamp, "a row of cells"))) break;
    if (strlen(row) != nx) {
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: row %zu has %zu cells, expected %zu", fn,
                       p.line, j + 1, strlen(row), nx);
      break;
    }
    for (size_t i = 0; i < nx && !st; ++i) {
      const char c = row[i];
      cells[i + nx * j] = c;
      if (c == '.') continue;
      if (!isgraph((unsigned char)c) || c == '#') {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: cell %zu of row %zu has the code 0x%02x "
                          "(not a printable character)", fn, p.line, i + 1, j + 1,
                          (unsigned)(unsigned char)c);
        break;
      }
      ++inf.cells;
      size_t k = 0;
      while (k < inf.n_codes && inf.codes[k] != c) ++k;
      if (k == inf.n_codes) {
        if (k == MAX_CODES) {
          st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: more than %d material codes", fn,
                           p.line, MAX_CODES);
          break;
        }
        inf.codes[inf.n_codes++] = c;
      }
      ++inf.code_cells[k];
    }
  }
  flapfe__free(row);
  if (!st && (st = skip(&p, fm, &nfm, &clamp)) == FLAPFE_OK && p.s < p.end)
    st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: unexpected text after the last row", fn, p.line);
  if (!st && inf.cells == 0) st = flapfe__fail(FLAPFE_EPARSE, "%s: the grid has no cell", fn);
  if (st) goto done;
  /* one material and thickness per code: the host's, else the file's */
  double thick[MAX_CODES] = {0};
  const flapfe_material *use[MAX_CODES] = {NULL};
  for (size_t k = 0; k < inf.n_codes && !st; ++k) {
    const char c = inf.codes[k];
    use[k] = NULL;
    for (size_t m = 0; m < n_map && !use[k]; ++m)
      if (map[m].code == c) use[k] = map[m].material, thick[k] = map[m].thickness;
    for (size_t m = 0; m < nfm; ++m)
      if (fm[m].code == c) {
        snprintf(inf.names[k], FLAPFE_WING_NAME_MAX, "%s", fm[m].name);
        if (!use[k]) {
          if ((st = flapfe_material_create_isotropic(fm[m].E, fm[m].nu, fm[m].rho, &mats[k]))) break;
          use[k] = mats[k], thick[k] = fm[m].t;
        }
      }
    if (!st && !use[k])
      st = n_map ? flapfe__fail(FLAPFE_EINVAL, "%s: material code '%c' is used but bound neither "
                                "by the host map nor by a '#! material' line", fn, c)
                 : flapfe__fail(FLAPFE_EINVAL, "%s: material code '%c' is used but has no '#! "
                                "material' line (and no host map was given)", fn, c);
  }
  if (st) goto done;
  {
    flapfe_wing_material bind[MAX_CODES];
    for (size_t k = 0; k < inf.n_codes; ++k)
      bind[k].code = inf.codes[k], bind[k].material = use[k], bind[k].thickness = thick[k];
    st = build_mesh(x, y, cells, nx, ny, refine, bind, inf.n_codes, clamp, fn, &mesh);
    if (st) goto done;
  }
  inf.nx = nx, inf.ny = ny, inf.clamped = clamp;
done:
  for (size_t k = 0; k < MAX_CODES; ++k) flapfe_material_free(mats[k]);
  flapfe__free(x), flapfe__free(y), flapfe__free(cells);
  if (st) {
    flapfe_mesh_free(mesh);
    return st;
  }
  if (info) *info = inf;
  *out = mesh;
  return FLAPFE_OK;
}

int flapfe_wing_read(const char *path, unsigned refine, const flapfe_wing_material *map,
                     size_t n_map, flapfe_mesh **out, flapfe_wing_info *info) {
  static const char fn[] = "flapfe_wing_read";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(path, "path");
  char *buf = NULL;
  size_t len = 0;
  int st = flapfe__read_file(path, fn, &buf, &len);
  if (!st) st = flapfe_wing_parse(buf, len, refine, map, n_map, out, info);
  flapfe__free(buf);
  return st;
}

int flapfe_mesh_set_sections(flapfe_mesh *mesh, const char *codes, size_t n_codes,
                             const flapfe_wing_material *map, size_t n_map) {
  static const char fn[] = "flapfe_mesh_set_sections";
  FLAPFE_CHECK_NULL(mesh, "mesh");
  FLAPFE_CHECK_NULL(codes, "codes");
  FLAPFE_CHECK_NULL(map, "map");
  if (n_codes != flapfe_mesh_element_count(mesh))
    return flapfe__fail(FLAPFE_EINVAL, "%s: %zu codes for %zu elements", fn, n_codes,
                       flapfe_mesh_element_count(mesh));
  for (size_t k = 0; k < n_map; ++k) {
    if (!map[k].material || !(map[k].thickness > 0) || !isfinite(map[k].thickness))
      return flapfe__fail(FLAPFE_EINVAL, "%s: map[%zu] (code '%c') needs a material and a "
                         "thickness > 0", fn, k, map[k].code);
    for (size_t j = 0; j < k; ++j)
      if (map[j].code == map[k].code)
        return flapfe__fail(FLAPFE_EINVAL, "%s: code '%c' is bound twice (map[%zu] and map[%zu])",
                            fn, map[k].code, j, k);
  }
  for (size_t e = 0; e < n_codes; ++e) { /* all checked before anything is set */
    size_t k = 0;
    while (k < n_map && map[k].code != codes[e]) ++k;
    if (k == n_map)
      return flapfe__fail(FLAPFE_EINVAL, "%s: element %zu has code '%c', which the map does not "
                         "bind", fn, e, codes[e]);
  }
  for (size_t e = 0; e < n_codes; ++e) {
    size_t k = 0;
    while (map[k].code != codes[e]) ++k;
    const int st = flapfe_mesh_set_section(mesh, e, map[k].material, map[k].thickness, 0.0);
    if (st) return st; /* only allocation can fail here */
  }
  return FLAPFE_OK;
}

/* ---- wing grids held in memory (flapfe/planform.h) ---- */

void flapfe_wing_grid_free(flapfe_wing_grid *g) {
  if (!g) return;
  flapfe__free(g->x), flapfe__free(g->y), flapfe__free(g->cells);
  flapfe__free(g);
}

/* A grid's lines increase, its sizes are bounded and its codes are valid;
 * codes[] receives the distinct codes used (at most MAX_CODES). */
static int check_grid(const flapfe_wing_grid *g, const char *fn, char *codes, size_t *ncodes) {
  FLAPFE_CHECK_NULL(g, "grid");
  if (!g->x || !g->y || !g->cells)
    return flapfe__fail(FLAPFE_EINVAL, "%s: the grid's x, y or cells is NULL", fn);
  if (g->nx < 1 || g->ny < 1 || g->nx > MAX_CELLS_PER_SIDE || g->ny > MAX_CELLS_PER_SIDE ||
      g->nx * g->ny > MAX_MESH_CELLS)
    return flapfe__fail(FLAPFE_EINVAL, "%s: a grid of %zu x %zu cells is out of range", fn, g->nx,
                       g->ny);
  for (size_t i = 0; i <= g->nx; ++i)
    if (!isfinite(g->x[i]) || (i && !(g->x[i] > g->x[i - 1])))
      return flapfe__fail(FLAPFE_EINVAL, "%s: x lines must be finite and increase (x_%zu = %g)",
                         fn, i, g->x[i]);
  for (size_t j = 0; j <= g->ny; ++j)
    if (!isfinite(g->y[j]) || (j && !(g->y[j] > g->y[j - 1])))
      return flapfe__fail(FLAPFE_EINVAL, "%s: y lines must be finite and increase (y_%zu = %g)",
                         fn, j, g->y[j]);
  size_t n = 0, present = 0;
  for (size_t k = 0; k < g->nx * g->ny; ++k) {
    const char c = g->cells[k];
    if (c == '.') continue;
    if (!isgraph((unsigned char)c) || c == '#')
      return flapfe__fail(FLAPFE_EINVAL, "%s: cell %zu has the code 0x%02x (need a printable "
                         "character other than '#', or '.')", fn, k, (unsigned)(unsigned char)c);
    ++present;
    size_t m = 0;
    while (m < n && codes[m] != c) ++m;
    if (m == n) {
      if (n == MAX_CODES)
        return flapfe__fail(FLAPFE_EINVAL, "%s: more than %d codes", fn, MAX_CODES);
      codes[n++] = c;
    }
  }
  if (!present) return flapfe__fail(FLAPFE_EINVAL, "%s: the grid has no cell", fn);
  *ncodes = n;
  return FLAPFE_OK;
}

int flapfe_wing_grid_mesh(const flapfe_wing_grid *g, unsigned refine,
                          const flapfe_wing_material *map, size_t n_map, int clamp_root,
                          flapfe_mesh **out) {
  static const char fn[] = "flapfe_wing_grid_mesh";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  if (clamp_root != 0 && clamp_root != 1)
    return flapfe__fail(FLAPFE_EINVAL, "%s: clamp_root = %d must be 0 or 1", fn, clamp_root);
  char codes[MAX_CODES];
  size_t nc = 0;
  int st = check_grid(g, fn, codes, &nc);
  if (st) return st;
  if (refine < 1 || refine > 64)
    return flapfe__fail(FLAPFE_EINVAL, "%s: refine = %u outside 1..64", fn, refine);
  if (g->nx * g->ny * refine * refine > MAX_MESH_CELLS)
    return flapfe__fail(FLAPFE_EINVAL, "%s: refine = %u makes more than %u cells", fn, refine,
                       MAX_MESH_CELLS);
  if (n_map && !map) return flapfe__fail(FLAPFE_EINVAL, "%s: map is NULL with n_map = %zu", fn, n_map);
  for (size_t k = 0; k < nc; ++k) {
    size_t m = 0;
    while (m < n_map && map[m].code != codes[k]) ++m;
    if (m == n_map)
      return flapfe__fail(FLAPFE_EINVAL, "%s: code '%c' is used but not bound by the map", fn,
                         codes[k]);
  }
  return build_mesh(g->x, g->y, g->cells, g->nx, g->ny, refine, map, n_map, clamp_root != 0, fn,
                    out);
}

/* Appends to a growing text; counts what it would write when it runs out. */
typedef struct sink {
  char *buf;
  size_t cap, len;
} sink;

static void put(sink *o, const char *fmt, ...) FLAPFE_PRINTF(2, 3);
static void put(sink *o, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  /* cap excludes the byte kept for the final NUL, which vsnprintf may use */
  const int fits = o->buf && o->len <= o->cap;
  const int k = vsnprintf(fits ? o->buf + o->len : NULL, fits ? o->cap - o->len + 1 : 0, fmt, ap);
  va_end(ap);
  if (k > 0) o->len += (size_t)k;
}

int flapfe_wing_grid_format(const flapfe_wing_grid *g, const flapfe_wing_material *map,
                            size_t n_map, const char *const *names, int clamp_root, char *buf,
                            size_t cap, size_t *len) {
  static const char fn[] = "flapfe_wing_grid_format";
  FLAPFE_CHECK_NULL(len, "len");
  if (clamp_root != 0 && clamp_root != 1)
    return flapfe__fail(FLAPFE_EINVAL, "%s: clamp_root = %d must be 0 or 1", fn, clamp_root);
  char codes[MAX_CODES];
  size_t nc = 0;
  int st = check_grid(g, fn, codes, &nc);
  if (st) return st;
  if (n_map && !map) return flapfe__fail(FLAPFE_EINVAL, "%s: map is NULL with n_map = %zu", fn, n_map);
  if (buf && !cap) return flapfe__fail(FLAPFE_EINVAL, "%s: cap = 0 with a buffer", fn);
  for (size_t k = 0; k < n_map; ++k) {
    const char c = map[k].code;
    if (!map[k].material || !(map[k].thickness > 0) || !isfinite(map[k].thickness) ||
        !isgraph((unsigned char)c) || c == '.' || c == '#')
      return flapfe__fail(FLAPFE_EINVAL, "%s: map[%zu] needs a code, a material and a thickness "
                         "> 0", fn, k);
    if (names && names[k] && (!names[k][0] || strlen(names[k]) >= FLAPFE_WING_NAME_MAX ||
                              strpbrk(names[k], " \t\r\n")))
      return flapfe__fail(FLAPFE_EINVAL, "%s: names[%zu] must be one word of 1..%d characters", fn,
                         k, FLAPFE_WING_NAME_MAX - 1);
  }
  sink o = {buf, buf ? cap - 1 : 0, 0}; /* room for the NUL */
  put(&o, "# wing grid written by libflapfe %s\n", flapfe_version_string());
  for (size_t k = 0; k < n_map; ++k) {
    const struct flapfe_material *m = map[k].material;
    const int iso = m->E1 == m->E2 && m->G12 == m->E1 / (2.0 * (1.0 + m->nu12));
    if (!iso) {
      put(&o, "# code '%c' is orthotropic: bind it by the host when reading\n", map[k].code);
      continue;
    }
    char nm[FLAPFE_WING_NAME_MAX + 2];
    if (names && names[k]) snprintf(nm, sizeof nm, "%s", names[k]);
    else snprintf(nm, sizeof nm, "m%c", map[k].code);
    put(&o, "#! material %c %s E %.17g nu %.17g rho %.17g t %.17g\n", map[k].code, nm, m->E1,
        m->nu12, m->rho, map[k].thickness);
  }
  if (clamp_root) put(&o, "#! clamp x0\n");
  put(&o, "%zu %zu\n", g->nx, g->ny);
  for (size_t i = 0; i <= g->nx; ++i) put(&o, "%.17g\n", g->x[i]);
  for (size_t j = 0; j <= g->ny; ++j) put(&o, "%.17g\n", g->y[j]);
  for (size_t j = 0; j < g->ny; ++j) {
    if (buf && o.len + g->nx <= o.cap) memcpy(buf + o.len, g->cells + j * g->nx, g->nx);
    o.len += g->nx;
    put(&o, "\n");
  }
  *len = o.len;
  if (!buf) return FLAPFE_OK;
  if (o.len > o.cap) {
    buf[0] = '\0';
    return flapfe__fail(FLAPFE_ERANGE, "%s: the text needs %zu bytes, cap is %zu", fn, o.len + 1,
                       cap);
  }
  buf[o.len] = '\0';
  return FLAPFE_OK;
}

int flapfe_wing_grid_write(const flapfe_wing_grid *g, const flapfe_wing_material *map,
                           size_t n_map, const char *const *names, int clamp_root,
                           const char *path) {
  static const char fn[] = "flapfe_wing_grid_write";
  FLAPFE_CHECK_NULL(path, "path");
  size_t len = 0;
  int st = flapfe_wing_grid_format(g, map, n_map, names, clamp_root, NULL, 0, &len);
  if (st) return st;
  char *text = flapfe__calloc(len + 1, 1);
  if (!text) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  st = flapfe_wing_grid_format(g, map, n_map, names, clamp_root, text, len + 1, &len);
  if (!st) {
    FILE *fp = fopen(path, "wb");
    if (!fp) {
      st = flapfe__fail(FLAPFE_EIO, "%s: cannot open '%s' for writing", fn, path);
    } else {
      const int bad = fwrite(text, 1, len, fp) != len;
      if (fclose(fp) != 0 || bad) st = flapfe__fail(FLAPFE_EIO, "%s: writing '%s' failed", fn, path);
    }
  }
  flapfe__free(text);
  return st;
}
