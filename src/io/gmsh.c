/*
 * Gmsh MSH 2.2 and 4.1 ASCII import (flapfe/gmsh.h). The reader is a
 * tokenizer with line numbers over text in memory (so it can be fuzzed);
 * every count in the file is checked against what follows and bounded
 * before anything is allocated for it.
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
#include "flapfe/gmsh.h"
#include "../assembly/assembly.h"

#define MAX_ITEMS 20000000u /* nodes or elements a file may declare */
#define MAX_GROUPS 4096u
#define MAX_NAME 128

typedef flapfe_lexer lexer;

typedef struct group {
  char name[MAX_NAME];
  int dim;
  long tag;
  size_t *items; /* surfaces: quad indices; else node tags, then compact node indices */
  size_t n, cap;
} group;

typedef struct entity {
  int dim;
  long tag;
  long *phys;
  size_t nphys;
} entity;

struct flapfe_gmsh {
  double version;
  /* nodes as read: tags and coordinates */
  size_t nnode;
  size_t *ntag;
  double *nxyz;
  /* quadrangles: tags, node tags (then compact indices), surface group */
  size_t *nline;   /* the line each node tag was read on */
  size_t nq, capq;
  size_t *qtag, *qnode, *qline;
  long *qgroup;
  /* compact nodes (those of quadrangles), ascending tag */
  size_t nc;
  size_t *ctag;
  double *cxy;
  group *groups;
  size_t ng;
  entity *ents;
  size_t nent;
};

/* ---- tokens ---- */


static int token(lexer *lx, char *buf, size_t cap, const char *what) {
  flapfe__lex_skip_space(lx);
  return flapfe__lex_word(lx, buf, cap, what);
}

static int integer(lexer *lx, long *v, long lo, long hi, const char *what) {
  char buf[32];
  int st = token(lx, buf, sizeof buf, what);
  if (st) return st;
  if (!flapfe__parse_long(buf, lo, hi, v))
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %s '%s' is not an integer in %ld..%ld",
                       lx->fn, lx->line, what, buf, lo, hi);
  return FLAPFE_OK;
}

static int real(lexer *lx, double *v, const char *what) {
  char buf[64];
  int st = token(lx, buf, sizeof buf, what);
  if (st) return st;
  if (!flapfe__parse_real(buf, v))
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %s '%s' is not a finite number", lx->fn,
                       lx->line, what, buf);
  return FLAPFE_OK;
}

static int expect(lexer *lx, const char *word) {
  char buf[64];
  int st = token(lx, buf, sizeof buf, word);
  if (st) return st;
  if (strcmp(buf, word))
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: '%s' expected, found '%s'", lx->fn, lx->line,
                       word, buf);
  return FLAPFE_OK;
}

/* A quoted name (may hold spaces). */
static int quoted(lexer *lx, char *name) {
  flapfe__lex_skip_space(lx);
  if (lx->s >= lx->end || *lx->s != '"')
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a quoted group name expected", lx->fn,
                       lx->line);
  ++lx->s;
  size_t k = 0;
  while (lx->s < lx->end && *lx->s != '"' && *lx->s != '\n') {
    if (k + 1 >= MAX_NAME)
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a group name longer than %d", lx->fn,
                         lx->line, MAX_NAME - 1);
    if (*lx->s == '\0')
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a NUL byte", lx->fn, lx->line);
    name[k++] = *lx->s++;
  }
  if (lx->s >= lx->end || *lx->s != '"')
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: unterminated group name", lx->fn, lx->line);
  ++lx->s;
  name[k] = '\0';
  return FLAPFE_OK;
}

/* Nodes of an element type (0: unknown); *kind: 2 quad, 1 line/point carrier,
 * -1 refused surface or volume element. */
static int type_nodes(long type, int *kind) {
  static const int nodes[32] = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1, 8, 20,
                                15, 13, 9, 10, 12, 15, 15, 21, 4, 5, 6, 20, 35, 56};
  if (type < 1 || type > 31) return 0;
  *kind = type == 3 ? 2 : (type == 1 || type == 15 || type == 8 || type == 26 || type == 27 ||
                           type == 28) ? 1 : -1;
  return nodes[type];
}

static const char *type_name(long type) {
  switch (type) {
  case 2: return "a 3-node triangle (incomplete recombination?)";
  case 9: return "a 6-node triangle";
  case 10: return "a 9-node quadrangle (use first order)";
  case 16: return "an 8-node quadrangle (use first order)";
  default: return "not a 4-node quadrangle";
  }
}

/* ---- storage ---- */

void flapfe_gmsh_free(flapfe_gmsh *g) {
  if (!g) return;
  flapfe__free(g->ntag), flapfe__free(g->nxyz), flapfe__free(g->qtag), flapfe__free(g->qnode), flapfe__free(g->qgroup);
  flapfe__free(g->nline), flapfe__free(g->qline);
  flapfe__free(g->ctag), flapfe__free(g->cxy);
  for (size_t k = 0; k < g->ng; ++k) flapfe__free(g->groups[k].items);
  flapfe__free(g->groups);
  for (size_t k = 0; k < g->nent; ++k) flapfe__free(g->ents[k].phys);
  flapfe__free(g->ents);
  flapfe__free(g);
}

static int grow(void **p, size_t *cap, size_t need, size_t elem) {
  if (need <= *cap) return 0;
  size_t nc = *cap ? *cap : 16;
  while (nc < need) nc *= 2;
  void *q = flapfe__calloc(nc, elem);
  if (!q) return -1;
  if (*p) memcpy(q, *p, *cap * elem);
  flapfe__free(*p);
  *p = q, *cap = nc;
  return 0;
}

static group *find_group(flapfe_gmsh *g, int dim, long tag) {
  for (size_t k = 0; k < g->ng; ++k)
    if (g->groups[k].dim == dim && g->groups[k].tag == tag) return &g->groups[k];
  return NULL;
}

static int add_group(flapfe_gmsh *g, int dim, long tag, const char *name, lexer *lx) {
  if (find_group(g, dim, tag))
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: physical group %d:%ld named twice", lx->fn,
                       lx->line, dim, tag);
  if (g->ng == MAX_GROUPS)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: more than %u physical groups", lx->fn,
                       lx->line, MAX_GROUPS);
  group *ng = flapfe__calloc(g->ng + 1, sizeof *ng);
  if (!ng) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", lx->fn);
  if (g->ng) memcpy(ng, g->groups, g->ng * sizeof *ng);
  flapfe__free(g->groups);
  g->groups = ng;
  group *gr = &g->groups[g->ng++];
  gr->dim = dim, gr->tag = tag;
  if (name) snprintf(gr->name, sizeof gr->name, "%s", name);
  else snprintf(gr->name, sizeof gr->name, "#%ld", tag);
  return FLAPFE_OK;
}

/* The group an element of dimension dim with physical tag ptag joins. */
static int join(flapfe_gmsh *g, int dim, long ptag, size_t item, lexer *lx) {
  group *gr = find_group(g, dim, ptag);
  if (!gr) {
    int st = add_group(g, dim, ptag, NULL, lx);
    if (st) return st;
    gr = &g->groups[g->ng - 1];
  }
  if (grow((void **)&gr->items, &gr->cap, gr->n + 1, sizeof(size_t)))
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", lx->fn);
  gr->items[gr->n++] = item;
  return FLAPFE_OK;
}

/* ---- sections ---- */

static int sec_names(lexer *lx, flapfe_gmsh *g) {
  long n;
  int st = integer(lx, &n, 0, MAX_GROUPS, "the number of physical names");
  for (long k = 0; !st && k < n; ++k) {
    long dim, tag;
    char name[MAX_NAME];
    if ((st = integer(lx, &dim, 0, 3, "a physical name's dimension")) ||
        (st = integer(lx, &tag, 1, 2147483647L, "a physical tag")) || (st = quoted(lx, name)))
      break;
    st = add_group(g, (int)dim, tag, name, lx);
  }
  return st ? st : expect(lx, "$EndPhysicalNames");
}

static int sec_entities(lexer *lx, flapfe_gmsh *g) {
  long cnt[4];
  int st = FLAPFE_OK;
  if (g->ents)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a second $Entities", lx->fn, lx->line);
  for (int d = 0; d < 4 && !st; ++d) st = integer(lx, &cnt[d], 0, MAX_ITEMS, "an entity count");
  if (st) return st;
  const size_t total = (size_t)(cnt[0] + cnt[1] + cnt[2] + cnt[3]);
  if (total > MAX_ITEMS)
    return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %zu entities is too many", lx->fn, lx->line,
                       total);
  g->ents = flapfe__calloc(total ? total : 1, sizeof *g->ents);
  if (!g->ents) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", lx->fn);
  for (int d = 0; d < 4 && !st; ++d)
    for (long k = 0; k < cnt[d] && !st; ++k) {
      entity *e = &g->ents[g->nent++];
      e->dim = d;
      double v;
      long np;
      if ((st = integer(lx, &e->tag, 1, 2147483647L, "an entity tag"))) break;
      for (int c = 0; c < (d == 0 ? 3 : 6) && !st; ++c) st = real(lx, &v, "an entity coordinate");
      if (!st) st = integer(lx, &np, 0, MAX_GROUPS, "an entity's number of physical tags");
      if (st) break;
      e->nphys = (size_t)np;
      e->phys = flapfe__calloc(np ? (size_t)np : 1, sizeof(long));
      if (!e->phys) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", lx->fn);
      for (long p = 0; p < np && !st; ++p)
        st = integer(lx, &e->phys[p], -2147483647L, 2147483647L, "a physical tag");
      for (long p = 0; p < np && !st; ++p) e->phys[p] = labs(e->phys[p]);
      if (!st && d > 0) {
        long nb, b;
        st = integer(lx, &nb, 0, MAX_ITEMS, "an entity's number of bounding entities");
        for (long q = 0; q < nb && !st; ++q)
          st = integer(lx, &b, -2147483647L, 2147483647L, "a bounding entity");
      }
    }
  return st ? st : expect(lx, "$EndEntities");
}

static int sec_nodes(lexer *lx, flapfe_gmsh *g) {
  int st;
  long nb = 1, nn, lo, hi;
  if (g->ntag) return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a second $Nodes", lx->fn, lx->line);
  if (g->version > 3) {
    if ((st = integer(lx, &nb, 0, MAX_ITEMS, "the number of node blocks")) ||
        (st = integer(lx, &nn, 0, MAX_ITEMS, "the number of nodes")) ||
        (st = integer(lx, &lo, 0, 2147483647L, "the smallest node tag")) ||
        (st = integer(lx, &hi, 0, 2147483647L, "the largest node tag")))
      return st;
  } else if ((st = integer(lx, &nn, 0, MAX_ITEMS, "the number of nodes"))) {
    return st;
  }
  g->ntag = flapfe__calloc(nn ? (size_t)nn : 1, sizeof(size_t));
  g->nline = flapfe__calloc(nn ? (size_t)nn : 1, sizeof(size_t));
  g->nxyz = flapfe__calloc(nn ? (size_t)nn : 1, 3 * sizeof(double));
  if (!g->ntag || !g->nxyz || !g->nline)
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", lx->fn);
  size_t w = 0;
  if (g->version < 3) {
    for (long k = 0; k < nn; ++k, ++w) {
      long tag;
      if ((st = integer(lx, &tag, 1, 2147483647L, "a node tag"))) return st;
      g->ntag[w] = (size_t)tag, g->nline[w] = lx->line;
      for (int c = 0; c < 3; ++c)
        if ((st = real(lx, &g->nxyz[3 * w + (size_t)c], "a node coordinate"))) return st;
    }
  } else {
    for (long b = 0; b < nb; ++b) {
      long dim, ent, par, n;
      if ((st = integer(lx, &dim, 0, 3, "a node block's dimension")) ||
          (st = integer(lx, &ent, 0, 2147483647L, "a node block's entity")) ||
          (st = integer(lx, &par, 0, 1, "a node block's parametric flag")) ||
          (st = integer(lx, &n, 0, MAX_ITEMS, "a node block's size")))
        return st;
      if ((size_t)n > (size_t)nn - w)
        return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: the node blocks hold more than the %ld "
                           "nodes declared", lx->fn, lx->line, nn);
      for (long k = 0; k < n; ++k) {
        long tag;
        if ((st = integer(lx, &tag, 1, 2147483647L, "a node tag"))) return st;
        g->ntag[w + (size_t)k] = (size_t)tag, g->nline[w + (size_t)k] = lx->line;
      }
      for (long k = 0; k < n; ++k) {
        for (int c = 0; c < 3; ++c)
          if ((st = real(lx, &g->nxyz[3 * (w + (size_t)k) + (size_t)c], "a node coordinate")))
            return st;
        double u;
        for (long c = 0; c < (par ? dim : 0); ++c)
          if ((st = real(lx, &u, "a parametric coordinate"))) return st;
      }
      w += (size_t)n;
    }
    if (w != (size_t)nn)
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %zu nodes in the blocks, %ld declared",
                         lx->fn, lx->line, w, nn);
  }
  g->nnode = w;
  return expect(lx, "$EndNodes");
}

/* Physical tags of an element block's entity (4.1). */
static const entity *entity_of(const flapfe_gmsh *g, int dim, long tag) {
  for (size_t k = 0; k < g->nent; ++k)
    if (g->ents[k].dim == dim && g->ents[k].tag == tag) return &g->ents[k];
  return NULL;
}

/* One element: its tag, type, node tags and physical tags. */
static int element(lexer *lx, flapfe_gmsh *g, long tag, long type, const long *nodes, int nnod,
                   const long *phys, size_t nphys) {
  int kind = 0;
  if (!type_nodes(type, &kind) || kind < 0)
    return flapfe__fail(FLAPFE_EMESH, "%s: line %zu: element %ld is %s (type %ld): only 4-node "
                       "quadrangles, lines and points are read", lx->fn, lx->line, tag,
                       type_name(type), type);
  if (kind == 2) {
    if (g->nq == g->capq) { /* the three quadrangle arrays grow together */
      const size_t nc = g->capq ? 2 * g->capq : 64;
      size_t *qt = flapfe__calloc(nc, sizeof(size_t)), *qn = flapfe__calloc(nc, 4 * sizeof(size_t));
      size_t *ql = flapfe__calloc(nc, sizeof(size_t));
      long *qg = flapfe__calloc(nc, sizeof(long));
      if (!qt || !qn || !qg || !ql) {
        flapfe__free(qt), flapfe__free(qn), flapfe__free(qg), flapfe__free(ql);
        goto nomem;
      }
      if (g->nq) {
        memcpy(qt, g->qtag, g->nq * sizeof(size_t));
        memcpy(qn, g->qnode, 4 * g->nq * sizeof(size_t));
        memcpy(qg, g->qgroup, g->nq * sizeof(long));
        memcpy(ql, g->qline, g->nq * sizeof(size_t));
      }
      flapfe__free(g->qtag), flapfe__free(g->qnode), flapfe__free(g->qgroup), flapfe__free(g->qline);
      g->qtag = qt, g->qnode = qn, g->qgroup = qg, g->qline = ql, g->capq = nc;
    }
    g->qtag[g->nq] = (size_t)tag, g->qline[g->nq] = lx->line;
    for (int k = 0; k < 4; ++k) g->qnode[4 * g->nq + (size_t)k] = (size_t)nodes[k];
    size_t nsurf = 0;
    g->qgroup[g->nq] = 0;
    for (size_t p = 0; p < nphys; ++p) {
      if (phys[p] <= 0) continue;
      if (nsurf++)
        return flapfe__fail(FLAPFE_EMESH, "%s: line %zu: element %ld is in two physical "
                           "surfaces (%ld and %ld)", lx->fn, lx->line, tag, g->qgroup[g->nq],
                           phys[p]);
      g->qgroup[g->nq] = phys[p];
      int st = join(g, 2, phys[p], g->nq, lx);
      if (st) return st;
    }
    ++g->nq;
    return FLAPFE_OK;
  }
  const int dim = type == 15 ? 0 : 1;
  for (size_t p = 0; p < nphys; ++p)
    for (int k = 0; k < nnod && phys[p] > 0; ++k) {
      int st = join(g, dim, phys[p], (size_t)nodes[k], lx);
      if (st) return st;
    }
  return FLAPFE_OK;
nomem:
  return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", lx->fn);
}

static int sec_elements(lexer *lx, flapfe_gmsh *g) {
  int st;
  long nb = 1, ne, lo, hi;
  long nodes[64], phys[64];
  if (g->version > 3) {
    if ((st = integer(lx, &nb, 0, MAX_ITEMS, "the number of element blocks")) ||
        (st = integer(lx, &ne, 0, MAX_ITEMS, "the number of elements")) ||
        (st = integer(lx, &lo, 0, 2147483647L, "the smallest element tag")) ||
        (st = integer(lx, &hi, 0, 2147483647L, "the largest element tag")))
      return st;
    long seen = 0;
    for (long b = 0; b < nb; ++b) {
      long dim, ent, type, n;
      if ((st = integer(lx, &dim, 0, 3, "an element block's dimension")) ||
          (st = integer(lx, &ent, 0, 2147483647L, "an element block's entity")) ||
          (st = integer(lx, &type, 1, 1000, "an element type")) ||
          (st = integer(lx, &n, 0, MAX_ITEMS, "an element block's size")))
        return st;
      int kind = 0;
      const int nn = type_nodes(type, &kind);
      if (!nn)
        return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: unknown element type %ld", lx->fn,
                           lx->line, type);
      const entity *e = entity_of(g, (int)dim, ent);
      if (!e && g->nent)
        return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: element block of unknown entity %ld:%ld",
                           lx->fn, lx->line, dim, ent);
      if (n > ne - seen)
        return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: the element blocks hold more than the %ld "
                           "elements declared", lx->fn, lx->line, ne);
      for (long k = 0; k < n; ++k) {
        long tag;
        if ((st = integer(lx, &tag, 1, 2147483647L, "an element tag"))) return st;
        for (int c = 0; c < nn; ++c)
          if ((st = integer(lx, &nodes[c], 1, 2147483647L, "an element's node tag"))) return st;
        if ((st = element(lx, g, tag, type, nodes, nn, e ? e->phys : NULL, e ? e->nphys : 0)))
          return st;
      }
      seen += n;
    }
    if (seen != ne)
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: %ld elements in the blocks, %ld declared",
                         lx->fn, lx->line, seen, ne);
  } else {
    if ((st = integer(lx, &ne, 0, MAX_ITEMS, "the number of elements"))) return st;
    for (long k = 0; k < ne; ++k) {
      long tag, type, nt;
      if ((st = integer(lx, &tag, 1, 2147483647L, "an element tag")) ||
          (st = integer(lx, &type, 1, 1000, "an element type")) ||
          (st = integer(lx, &nt, 0, 60, "an element's number of tags")))
        return st;
      int kind = 0;
      const int nn = type_nodes(type, &kind);
      if (!nn)
        return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: element %ld has the unknown type %ld",
                           lx->fn, lx->line, tag, type);
      long tags[64];
      for (long c = 0; c < nt; ++c)
        if ((st = integer(lx, &tags[c], -2147483647L, 2147483647L, "an element tag value")))
          return st;
      for (int c = 0; c < nn; ++c)
        if ((st = integer(lx, &nodes[c], 1, 2147483647L, "an element's node tag"))) return st;
      phys[0] = nt > 0 ? tags[0] : 0; /* the first tag is the physical group */
      if ((st = element(lx, g, tag, type, nodes, nn, phys, nt > 0 ? 1 : 0))) return st;
    }
  }
  return expect(lx, "$EndElements");
}

static int skip_section(lexer *lx, const char *name) {
  char end[96], buf[96];
  snprintf(end, sizeof end, "$End%s", name + 1);
  for (;;) {
    flapfe__lex_skip_space(lx);
    if (lx->s >= lx->end)
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: the file ends inside %s", lx->fn, lx->line,
                         name);
    size_t k = 0;
    while (lx->s < lx->end && !isspace((unsigned char)*lx->s)) {
      if (k + 1 < sizeof buf) buf[k++] = *lx->s;
      ++lx->s;
    }
    buf[k] = '\0';
    if (!strcmp(buf, end)) return FLAPFE_OK;
  }
}

/* ---- assembly of what was read ---- */

static int cmp_size(const void *a, const void *b) {
  const size_t u = *(const size_t *)a, v = *(const size_t *)b;
  return (u > v) - (u < v);
}

typedef struct tagpos {
  size_t tag, pos;
} tagpos;

static int cmp_tagpos(const void *a, const void *b) {
  const tagpos *u = a, *v = b;
  return (u->tag > v->tag) - (u->tag < v->tag);
}

/* Index of tag in the sorted array a[0..n-1], or (size_t)-1. */
static size_t lookup(const size_t *a, size_t n, size_t tag) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    if (a[mid] < tag) lo = mid + 1;
    else hi = mid;
  }
  return lo < n && a[lo] == tag ? lo : (size_t)-1;
}

static int cmp_double(const void *a, const void *b) {
  const double u = *(const double *)a, v = *(const double *)b;
  return (u > v) - (u < v);
}

/* Coordinates within tol of each other become their cluster's smallest value. */
static int snap(double *v, size_t stride, size_t n, double tol) {
  double *s = flapfe__calloc(n ? n : 1, sizeof(double));
  if (!s) return -1;
  for (size_t k = 0; k < n; ++k) s[k] = v[k * stride];
  qsort(s, n, sizeof *s, cmp_double);
  size_t m = 0;
  for (size_t k = 0; k < n; ++k)
    if (m == 0 || s[k] - s[m - 1] > tol) s[m++] = s[k];
  for (size_t k = 0; k < n; ++k) {
    size_t lo = 0, hi = m;
    const double x = v[k * stride];
    while (hi - lo > 1) {
      const size_t mid = (lo + hi) / 2;
      if (s[mid] <= x) lo = mid;
      else hi = mid;
    }
    v[k * stride] = s[lo];
  }
  flapfe__free(s);
  return 0;
}

static int finish(flapfe_gmsh *g, const char *fn) {
  if (!g->nq) return flapfe__fail(FLAPFE_EMESH, "%s: the file has no 4-node quadrangle", fn);
  /* node tags unique */
  tagpos *tp = flapfe__calloc(g->nnode ? g->nnode : 1, sizeof *tp);
  if (!tp) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  for (size_t k = 0; k < g->nnode; ++k) tp[k].tag = g->ntag[k], tp[k].pos = k;
  qsort(tp, g->nnode, sizeof *tp, cmp_tagpos);
  for (size_t k = 1; k < g->nnode; ++k)
    if (tp[k].tag == tp[k - 1].tag) {
      const size_t t = tp[k].tag, l0 = g->nline[tp[k - 1].pos], l1 = g->nline[tp[k].pos];
      flapfe__free(tp);
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: node tag %zu appears twice (also on line "
                          "%zu)", fn, l0 > l1 ? l0 : l1, t, l0 > l1 ? l1 : l0);
    }
  /* quadrangle tags unique */
  tagpos *qt = flapfe__calloc(g->nq, sizeof *qt);
  if (!qt) {
    flapfe__free(tp);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  for (size_t k = 0; k < g->nq; ++k) qt[k].tag = g->qtag[k], qt[k].pos = k;
  qsort(qt, g->nq, sizeof *qt, cmp_tagpos);
  for (size_t k = 1; k < g->nq; ++k)
    if (qt[k].tag == qt[k - 1].tag) {
      const size_t t = qt[k].tag, l0 = g->qline[qt[k - 1].pos], l1 = g->qline[qt[k].pos];
      flapfe__free(tp), flapfe__free(qt);
      return flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: element tag %zu appears twice (also on "
                          "line %zu)", fn, l0 > l1 ? l0 : l1, t, l0 > l1 ? l1 : l0);
    }
  flapfe__free(qt);
  /* the quadrangles' nodes, ascending tag */
  size_t *used = flapfe__calloc(4 * g->nq, sizeof(size_t));
  if (!used) {
    flapfe__free(tp);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  memcpy(used, g->qnode, 4 * g->nq * sizeof(size_t));
  qsort(used, 4 * g->nq, sizeof *used, cmp_size);
  size_t nc = 0;
  for (size_t k = 0; k < 4 * g->nq; ++k)
    if (!nc || used[k] != used[nc - 1]) used[nc++] = used[k];
  g->ctag = used, g->nc = nc;
  g->cxy = flapfe__calloc(nc, 2 * sizeof(double));
  double *z = flapfe__calloc(nc, sizeof(double));
  size_t *sorted = flapfe__calloc(g->nnode ? g->nnode : 1, sizeof(size_t));
  if (!g->cxy || !z || !sorted) {
    flapfe__free(tp), flapfe__free(z), flapfe__free(sorted);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  for (size_t k = 0; k < g->nnode; ++k) sorted[k] = tp[k].tag;
  double box[4] = {INFINITY, -INFINITY, INFINITY, -INFINITY};
  int st = FLAPFE_OK;
  for (size_t c = 0; c < nc && !st; ++c) {
    const size_t at = lookup(sorted, g->nnode, used[c]);
    if (at == (size_t)-1) { /* name the first quadrangle that uses it */
      size_t q = 0;
      while (q + 1 < g->nq && g->qnode[4 * q] != used[c] && g->qnode[4 * q + 1] != used[c] &&
             g->qnode[4 * q + 2] != used[c] && g->qnode[4 * q + 3] != used[c])
        ++q;
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: element %zu uses node %zu, which $Nodes "
                        "lacks", fn, g->qline[q], g->qtag[q], used[c]);
      break;
    }
    const double *p = g->nxyz + 3 * tp[at].pos;
    g->cxy[2 * c] = p[0], g->cxy[2 * c + 1] = p[1], z[c] = p[2];
    box[0] = fmin(box[0], p[0]), box[1] = fmax(box[1], p[0]);
    box[2] = fmin(box[2], p[1]), box[3] = fmax(box[3], p[1]);
  }
  flapfe__free(tp), flapfe__free(sorted);
  const double ext = fmax(box[1] - box[0], box[3] - box[2]), tol = 1e-9 * ext;
  for (size_t c = 0; c < nc && !st; ++c)
    if (fabs(z[c]) > tol)
      st = flapfe__fail(FLAPFE_EMESH, "%s: node %zu is off the plane z = 0 (z = %g)", fn,
                       g->ctag[c], z[c]);
  flapfe__free(z);
  if (!st && (snap(g->cxy, 2, nc, tol) || snap(g->cxy + 1, 2, nc, tol)))
    st = flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  /* quadrangle node tags to compact indices; axis-aligned rectangles */
  for (size_t q = 0; q < g->nq && !st; ++q) {
    size_t *n4 = g->qnode + 4 * q;
    double xs[4], ys[4];
    for (int k = 0; k < 4; ++k) {
      n4[k] = lookup(g->ctag, nc, n4[k]);
      xs[k] = g->cxy[2 * n4[k]], ys[k] = g->cxy[2 * n4[k] + 1];
    }
    const double x0 = fmin(fmin(xs[0], xs[1]), fmin(xs[2], xs[3])), x1 = fmax(fmax(xs[0], xs[1]), fmax(xs[2], xs[3]));
    const double y0 = fmin(fmin(ys[0], ys[1]), fmin(ys[2], ys[3])), y1 = fmax(fmax(ys[0], ys[1]), fmax(ys[2], ys[3]));
    int corners = 0, ok = x1 > x0 && y1 > y0;
    for (int k = 0; k < 4 && ok; ++k) {
      ok = (xs[k] == x0 || xs[k] == x1) && (ys[k] == y0 || ys[k] == y1);
      corners |= 1 << ((xs[k] == x1) + 2 * (ys[k] == y1));
    }
    if (!ok || corners != 15)
      st = flapfe__fail(FLAPFE_EMESH, "%s: element %zu is not an axis-aligned rectangle (BFS "
                       "elements need one)", fn, g->qtag[q]);
  }
  /* node groups: tags to compact indices */
  for (size_t k = 0; k < g->ng && !st; ++k) {
    group *gr = &g->groups[k];
    if (gr->dim == 2 || gr->n == 0) continue; /* a named group may have no element */
    qsort(gr->items, gr->n, sizeof(size_t), cmp_size);
    size_t m = 0, prev = 0;
    for (size_t i = 0; i < gr->n && !st; ++i) {
      const size_t tag = gr->items[i];
      if (i && tag == prev) continue; /* sorted: repeats are adjacent */
      prev = tag;
      const size_t c = lookup(g->ctag, nc, tag);
      if (c == (size_t)-1)
        st = flapfe__fail(FLAPFE_EMESH, "%s: node %zu of group '%s' is on no quadrangle", fn,
                         tag, gr->name);
      else gr->items[m++] = c;
    }
    gr->n = m;
  }
  return st;
}

int flapfe_gmsh_parse(const char *text, size_t len, flapfe_gmsh **out) {
  static const char fn[] = "flapfe_gmsh_parse";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(text, "text");
  flapfe_gmsh *g = flapfe__calloc(1, sizeof *g);
  if (!g) return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  lexer lx = {text, text + len, 1, fn};
  int st = FLAPFE_OK, have_format = 0, have_nodes = 0, have_elems = 0;
  char sec[80];
  for (;;) {
    flapfe__lex_skip_space(&lx);
    if (lx.s >= lx.end) break;
    if ((st = token(&lx, sec, sizeof sec, "a section"))) break;
    if (sec[0] != '$') {
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a section ($Name) expected, found '%s'", fn,
                       lx.line, sec);
      break;
    }
    if (!strcmp(sec, "$MeshFormat")) {
      double v;
      if (have_format) {
        st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a second $MeshFormat", fn, lx.line);
        break;
      }
      long type, size;
      if ((st = real(&lx, &v, "the format version")) ||
          (st = integer(&lx, &type, 0, 1, "the file type")) ||
          (st = integer(&lx, &size, 1, 16, "the data size")))
        break;
      if (type == 1) {
        st = flapfe__fail(FLAPFE_EUNSUPPORTED, "%s: line %zu: binary MSH files are not read (save "
                         "as ASCII)", fn, lx.line);
        break;
      }
      if (v != 2.2 && v != 4.1) {
        st = flapfe__fail(FLAPFE_EUNSUPPORTED, "%s: line %zu: MSH version %g: only 2.2 and 4.1", fn,
                         lx.line, v);
        break;
      }
      g->version = v, have_format = 1;
      if ((st = expect(&lx, "$EndMeshFormat"))) break;
      continue;
    }
    if (!have_format) {
      st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: the file must start with $MeshFormat", fn,
                       lx.line);
      break;
    }
    if (!strcmp(sec, "$PhysicalNames")) st = sec_names(&lx, g);
    else if (!strcmp(sec, "$Entities") && g->version > 3) st = sec_entities(&lx, g);
    else if (!strcmp(sec, "$Nodes")) st = sec_nodes(&lx, g), have_nodes = 1;
    else if (!strcmp(sec, "$Elements")) {
      if (have_elems) st = flapfe__fail(FLAPFE_EPARSE, "%s: line %zu: a second $Elements", fn, lx.line);
      else st = sec_elements(&lx, g), have_elems = 1;
    } else st = skip_section(&lx, sec);
    if (st) break;
  }
  if (!st && (!have_nodes || !have_elems))
    st = flapfe__fail(FLAPFE_EPARSE, "%s: the file has no %s section", fn,
                     !have_format ? "$MeshFormat" : !have_nodes ? "$Nodes" : "$Elements");
  if (!st) st = finish(g, fn);
  if (st) {
    flapfe_gmsh_free(g);
    return st;
  }
  *out = g;
  return FLAPFE_OK;
}

int flapfe_gmsh_read(const char *path, flapfe_gmsh **out) {
  static const char fn[] = "flapfe_gmsh_read";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(path, "path");
  char *buf = NULL;
  size_t len = 0;
  int st = flapfe__read_file(path, fn, &buf, &len);
  if (!st) st = flapfe_gmsh_parse(buf, len, out);
  flapfe__free(buf);
  return st;
}

double flapfe_gmsh_version(const flapfe_gmsh *g) { return g ? g->version : 0.0; }
size_t flapfe_gmsh_element_count(const flapfe_gmsh *g) { return g ? g->nq : 0; }
size_t flapfe_gmsh_node_count(const flapfe_gmsh *g) { return g ? g->nc : 0; }
size_t flapfe_gmsh_group_count(const flapfe_gmsh *g) { return g ? g->ng : 0; }

int flapfe_gmsh_group(const flapfe_gmsh *g, size_t i, const char **name, int *dim, size_t *size) {
  FLAPFE_CHECK_NULL(g, "gmsh");
  if (i >= g->ng)
    return flapfe__fail(FLAPFE_ERANGE, "flapfe_gmsh_group: group %zu of %zu", i, g->ng);
  if (name) *name = g->groups[i].name;
  if (dim) *dim = g->groups[i].dim;
  if (size) *size = g->groups[i].n;
  return FLAPFE_OK;
}

int flapfe_gmsh_element_tag(const flapfe_gmsh *g, size_t e, size_t *tag) {
  FLAPFE_CHECK_NULL(g, "gmsh");
  FLAPFE_CHECK_NULL(tag, "tag");
  if (e >= g->nq)
    return flapfe__fail(FLAPFE_ERANGE, "flapfe_gmsh_element_tag: element %zu of %zu", e, g->nq);
  *tag = g->qtag[e];
  return FLAPFE_OK;
}

int flapfe_gmsh_node_tag(const flapfe_gmsh *g, size_t k, size_t *tag) {
  FLAPFE_CHECK_NULL(g, "gmsh");
  FLAPFE_CHECK_NULL(tag, "tag");
  if (k >= g->nc) return flapfe__fail(FLAPFE_ERANGE, "flapfe_gmsh_node_tag: node %zu of %zu", k, g->nc);
  *tag = g->ctag[k];
  return FLAPFE_OK;
}

static const group *named(const flapfe_gmsh *g, const char *name) {
  for (size_t k = 0; k < g->ng; ++k)
    if (!strcmp(g->groups[k].name, name)) return &g->groups[k];
  return NULL;
}

int flapfe_gmsh_mesh(const flapfe_gmsh *g, const flapfe_gmsh_section *sec, size_t nsec,
                     const char *const *clamps, size_t nclamp, flapfe_mesh **out) {
  static const char fn[] = "flapfe_gmsh_mesh";
  FLAPFE_CHECK_NULL(out, "out");
  *out = NULL;
  FLAPFE_CHECK_NULL(g, "gmsh");
  if (nsec && !sec) return flapfe__fail(FLAPFE_EINVAL, "%s: sections is NULL with n = %zu", fn, nsec);
  if (nclamp && !clamps) return flapfe__fail(FLAPFE_EINVAL, "%s: clamps is NULL with n = %zu", fn, nclamp);
  /* each element's section, checked before anything is made */
  size_t *which = flapfe__calloc(g->nq, sizeof(size_t));
  long *stag = flapfe__calloc(nsec ? nsec : 1, sizeof(long)); /* each section's group tag */
  if (!which || !stag) {
    flapfe__free(which), flapfe__free(stag);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  int st = FLAPFE_OK;
  for (size_t k = 0; k < nsec && !st; ++k) {
    const group *gr = sec[k].group ? named(g, sec[k].group) : NULL;
    if (!sec[k].group)
      st = flapfe__fail(FLAPFE_EINVAL, "%s: sections[%zu].group is NULL (name a physical "
                        "surface of the file)", fn, k);
    else if (!gr || gr->dim != 2)
      st = flapfe__fail(FLAPFE_EINVAL, "%s: sections[%zu]: '%s' is not a physical surface of the "
                       "file", fn, k, sec[k].group);
    else if (!sec[k].material || !(sec[k].thickness > 0) || !isfinite(sec[k].thickness) ||
             !isfinite(sec[k].offset))
      st = flapfe__fail(FLAPFE_EINVAL, "%s: sections[%zu] ('%s') needs a material, a thickness > 0 "
                       "and a finite offset", fn, k, sec[k].group);
    else stag[k] = gr->tag;
    for (size_t j = 0; j < k && !st; ++j)
      if (stag[j] == stag[k])
        st = flapfe__fail(FLAPFE_EINVAL, "%s: sections[%zu] and sections[%zu] bind the same "
                          "surface '%s'", fn, j, k, sec[k].group);
  }
  for (size_t q = 0; q < g->nq && !st; ++q) {
    which[q] = (size_t)-1;
    for (size_t k = 0; k < nsec; ++k)
      if (stag[k] == g->qgroup[q]) which[q] = k;
    if (which[q] == (size_t)-1)
      st = flapfe__fail(FLAPFE_EINVAL, "%s: element %zu is in no bound physical surface%s", fn,
                       g->qtag[q], g->qgroup[q] ? "" : " (it is in none: add it to one)");
  }
  for (size_t k = 0; k < nclamp && !st; ++k) {
    const group *gr = clamps[k] ? named(g, clamps[k]) : NULL;
    if (!clamps[k])
      st = flapfe__fail(FLAPFE_EINVAL, "%s: clamps[%zu] is NULL (name a curve or point group of "
                        "the file)", fn, k);
    else if (!gr || gr->dim == 2)
      st = flapfe__fail(FLAPFE_EINVAL, "%s: clamps[%zu]: '%s' is not a curve or point group of the "
                       "file", fn, k, clamps[k]);
  }
  flapfe_mesh *m = NULL;
  if (!st) {
    st = flapfe_mesh_create(g->cxy, g->nc, g->qnode, g->nq, &m);
    if (st == FLAPFE_EMESH) { /* name the element by its Gmsh tag */
      char detail[512];
      snprintf(detail, sizeof detail, "%s", flapfe_last_error());
      const char *p = strstr(detail, "element ");
      size_t e = p ? (size_t)strtoul(p + 8, NULL, 10) : (size_t)-1;
      st = e < g->nq ? flapfe__fail(FLAPFE_EMESH, "%s: element %zu: %s", fn, g->qtag[e], detail)
                     : flapfe__fail(FLAPFE_EMESH, "%s: %s", fn, detail);
    }
  }
  for (size_t q = 0; q < g->nq && !st; ++q)
    st = flapfe_mesh_set_section(m, q, sec[which[q]].material, sec[which[q]].thickness,
                                 sec[which[q]].offset);
  for (size_t k = 0; k < nclamp && !st; ++k) {
    const group *gr = named(g, clamps[k]);
    st = flapfe_mesh_clamp_nodes(m, gr->items, gr->n);
  }
  flapfe__free(which), flapfe__free(stag);
  if (st) {
    flapfe_mesh_free(m);
    return st;
  }
  *out = m;
  return FLAPFE_OK;
}

/* ---- the writer ---- */

/* Section ids in order of first use by the elements: id[e], count. */
static int section_ids(const flapfe_mesh *m, size_t *id, size_t *count, size_t *first,
                       size_t cap) {
  size_t *map = flapfe__calloc(m->nsec ? m->nsec : 1, sizeof(size_t));
  if (!map) return -1;
  for (size_t k = 0; k < m->nsec; ++k) map[k] = (size_t)-1;
  size_t n = 0;
  for (size_t e = 0; e < m->ne; ++e) {
    const size_t s = m->sec[e];
    if (s == FLAPFE_NO_SECTION) {
      if (id) id[e] = (size_t)-1;
      continue;
    }
    if (map[s] == (size_t)-1) {
      if (first && n < cap) first[n] = e;
      map[s] = n++;
    }
    if (id) id[e] = map[s];
  }
  flapfe__free(map);
  *count = n;
  return 0;
}

int flapfe_gmsh_section_count(const flapfe_mesh *m, size_t *count, size_t *first, size_t cap) {
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(count, "count");
  if (section_ids(m, NULL, count, first, cap))
    return flapfe__fail(FLAPFE_ENOMEM, "flapfe_gmsh_section_count: allocation failed");
  return FLAPFE_OK;
}

int flapfe_gmsh_write(const flapfe_mesh *m, const char *const *names, size_t n_names,
                      const char *path) {
  static const char fn[] = "flapfe_gmsh_write";
  FLAPFE_CHECK_NULL(m, "mesh");
  FLAPFE_CHECK_NULL(path, "path");
  size_t *id = flapfe__calloc(m->ne ? m->ne : 1, sizeof(size_t)), ns = 0;
  if (!id || section_ids(m, id, &ns, NULL, 0)) {
    flapfe__free(id);
    return flapfe__fail(FLAPFE_ENOMEM, "%s: allocation failed", fn);
  }
  int st = FLAPFE_OK;
  for (size_t e = 0; e < m->ne && !st; ++e)
    if (id[e] == (size_t)-1)
      st = flapfe__fail(FLAPFE_ESTATE, "%s: element %zu has no section", fn, e);
  if (!st && names && n_names != ns)
    st = flapfe__fail(FLAPFE_EINVAL, "%s: %zu names for %zu sections", fn, n_names, ns);
  for (size_t k = 0; !st && names && k < ns; ++k) {
    if (!names[k] || !names[k][0] || strlen(names[k]) >= MAX_NAME || strchr(names[k], '"') ||
        strchr(names[k], '\n'))
      st = flapfe__fail(FLAPFE_EINVAL, "%s: names[%zu] must be 1..%d characters without quotes "
                       "or line breaks", fn, k, MAX_NAME - 1);
    for (size_t j = 0; !st && j < k; ++j)
      if (!strcmp(names[j], names[k]))
        st = flapfe__fail(FLAPFE_EINVAL, "%s: names[%zu] repeats names[%zu] ('%s')", fn, k, j,
                         names[k]);
    if (!st && !strcmp(names[k], "clamped"))
      st = flapfe__fail(FLAPFE_EINVAL, "%s: 'clamped' is the clamp group's name", fn);
  }
  FILE *fp = st ? NULL : fopen(path, "wb");
  if (!st && !fp) st = flapfe__fail(FLAPFE_EIO, "%s: cannot open '%s' for writing", fn, path);
  if (!st) {
    fprintf(fp, "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n%zu\n",
            ns + (m->nclamped ? 1 : 0));
    if (m->nclamped) fprintf(fp, "0 1 \"clamped\"\n");
    for (size_t k = 0; k < ns; ++k) {
      if (names) fprintf(fp, "2 %zu \"%s\"\n", k + 2, names[k]);
      else fprintf(fp, "2 %zu \"section_%zu\"\n", k + 2, k);
    }
    fprintf(fp, "$EndPhysicalNames\n$Nodes\n%zu\n", m->nn);
    for (size_t k = 0; k < m->nn; ++k)
      fprintf(fp, "%zu %.17g %.17g 0\n", k + 1, m->xy[2 * k], m->xy[2 * k + 1]);
    fprintf(fp, "$EndNodes\n$Elements\n%zu\n", m->ne + m->nclamped);
    size_t tag = 1;
    for (size_t e = 0; e < m->ne; ++e, ++tag) {
      const size_t *c = m->conn + 4 * e;
      fprintf(fp, "%zu 3 2 %zu %zu %zu %zu %zu %zu\n", tag, id[e] + 2, id[e] + 2, c[0] + 1,
              c[1] + 1, c[2] + 1, c[3] + 1);
    }
    for (size_t k = 0; k < m->nn; ++k)
      if (m->clamped[k]) fprintf(fp, "%zu 15 2 1 1 %zu\n", tag++, k + 1);
    fprintf(fp, "$EndElements\n");
    const int bad = ferror(fp);
    if (fclose(fp) != 0 || bad) st = flapfe__fail(FLAPFE_EIO, "%s: writing '%s' failed", fn, path);
  }
  flapfe__free(id);
  return st;
}
