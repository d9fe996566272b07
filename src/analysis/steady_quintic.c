/* steady_quintic.c: the quintic of (34) -> the paper's steady states and
 * their branches over sigma1: its coefficients, a Sturm count of its roots,
 * the states of its roots (polished on (35)-(36)), and the branches traced
 * by following the roots in sigma1 through the folds (steady.h). */
#include "steady.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "linalg.h"

/* ---- the quintic of (34) ---- */

/* P(b) = p0 + p2 b^2, Q(b) = q0 + q2 b^2, and the constant C (see steady.h) */
typedef struct {
  double p0, p2, q0, q2, C, k2;  /* k2: alpha mu (c2 - K^2 c1) / (2 D) */
} quint_parts;

static void quint_parts_of(const sf_params *P, quint_parts *q) {
  double K2 = P->K * P->K, D = K2 - 1.0, m2a = P->mu * P->mu * P->alpha;
  q->p0 = 2.0 * P->sigma1 + P->c1 * P->c1 / 4.0 + m2a / D;
  q->p2 = m2a * K2 / (2.0 * D);
  q->q2 = m2a * K2 * K2 / (8.0 * D);
  q->q0 = 4.0 * q->q2 - P->c2 * P->c2 / 8.0 - (P->sigma1 + P->sigma2);
  q->k2 = P->alpha * P->mu * (P->c2 - K2 * P->c1) / (2.0 * D);
  q->C = q->k2 * P->f;
}

void st_quintic(const sf_params *P, int s, double c[6]) {
  quint_parts q;
  quint_parts_of(P, &q);
  c[0] = s * q.C;
  c[1] = q.q0 * q.p0;
  c[2] = 0.0;
  c[3] = q.q0 * q.p2 + q.q2 * q.p0;
  c[4] = 0.0;
  c[5] = q.q2 * q.p2;
}

static double poly_eval(int deg, const double *c, double x) {
  double v = c[deg];
  for (int i = deg - 1; i >= 0; i--) v = v * x + c[i];
  return v;
}

/* ---- Sturm sequence ---- */

static int trim(int deg, const double *c, double scale) {
  while (deg > 0 && fabs(c[deg]) <= 1e-13 * scale) deg--;
  return deg;
}

static double maxabs(int deg, const double *c) {
  double m = 0.0;
  for (int i = 0; i <= deg; i++)
    if (fabs(c[i]) > m) m = fabs(c[i]);
  return m;
}

/* sign changes of the sequence at x (x may be +-INFINITY) */
static int sign_changes(int ns, const int *deg, double seq[][12], double x) {
  int changes = 0, last = 0;
  for (int k = 0; k < ns; k++) {
    double v;
    if (isinf(x))
      v = seq[k][deg[k]] * ((x < 0 && (deg[k] % 2)) ? -1.0 : 1.0);
    else
      v = poly_eval(deg[k], seq[k], x);
    int sg = (v > 0) - (v < 0);
    if (sg == 0) continue;
    if (last != 0 && sg != last) changes++;
    last = sg;
  }
  return changes;
}

int st_sturm_count(int deg, const double *c, double lo, double hi) {
  double seq[12][12];
  int dg[12], ns = 0;
  if (deg < 1 || deg > 10) return -1;
  double sc = maxabs(deg, c);
  if (sc == 0.0) return -1;
  deg = trim(deg, c, sc);
  if (deg < 1) return 0;
  /* p0 = p / scale, p1 = p' normalised */
  for (int i = 0; i <= deg; i++) seq[0][i] = c[i] / sc;
  dg[0] = deg;
  for (int i = 1; i <= deg; i++) seq[1][i - 1] = i * seq[0][i];
  dg[1] = deg - 1;
  double m1 = maxabs(dg[1], seq[1]);
  for (int i = 0; i <= dg[1]; i++) seq[1][i] /= m1;
  ns = 2;
  /* p_{k+1} = -rem(p_{k-1}, p_k) until a constant or zero remainder */
  while (dg[ns - 1] > 0 && ns < 12) {
    double r[12];
    int dr = dg[ns - 2];
    memcpy(r, seq[ns - 2], sizeof(double) * (size_t)(dr + 1));
    double sref = maxabs(dr, r);
    const double *dv = seq[ns - 1];
    int dd = dg[ns - 1];
    for (int k = dr; k >= dd; k--) {
      double q = r[k] / dv[dd];
      for (int j = 0; j <= dd; j++) r[k - dd + j] -= q * dv[j];
      r[k] = 0.0;
    }
    int drr = dd - 1;
    while (drr >= 0 && fabs(r[drr]) <= 1e-12 * sref) drr--;
    if (drr < 0) break; /* exact divisor: gcd reached (multiple roots) */
    double mr = maxabs(drr, r);
    for (int i = 0; i <= drr; i++) seq[ns][i] = -r[i] / mr;
    dg[ns] = drr;
    ns++;
  }
  return sign_changes(ns, dg, seq, lo) - sign_changes(ns, dg, seq, hi);
}

/* ---- (34): states from the quintic ---- */

/* Newton on the 2x2 system (35)-(36) in (a, b) with fixed signs s1, s2.
 * Returns the final relative residual. */
static double polish2(const quint_parts *q, double f, int s1, int s2, double *a, double *b) {
  double A = *a, B = *b, res = INFINITY;
  for (int it = 0; it < 12; it++) {
    double Pb = q->p0 + q->p2 * B * B, Qb = q->q0 + q->q2 * B * B;
    double R1 = f * s1 + A * Pb, R2 = q->k2 * A * s2 - B * Qb;
    double sc1 = fabs(f) + fabs(A) * (fabs(q->p0) + fabs(q->p2) * B * B);
    double sc2 = fabs(q->k2 * A) + fabs(B) * (fabs(q->q0) + fabs(q->q2) * B * B);
    res = fmax(fabs(R1) / sc1, fabs(R2) / sc2);
    if (res < 1e-15) break;
    double j11 = Pb, j12 = 2.0 * A * q->p2 * B, j21 = q->k2 * s2, j22 = -(Qb + 2.0 * q->q2 * B * B);
    double det = j11 * j22 - j12 * j21;
    if (det == 0.0 || !isfinite(det)) break;
    double da = (R1 * j22 - R2 * j12) / det, db = (j11 * R2 - j21 * R1) / det;
    A -= da;
    B -= db;
    if (fabs(da) <= 1e-16 * fabs(A) && fabs(db) <= 1e-16 * fabs(B)) {
      res = 0.0;
      break;
    }
  }
  *a = A;
  *b = B;
  return res;
}

/* the (a, theta1, theta2) that go with a b > 0 root for sign s */
static int state_of_root(const quint_parts *q, double f, int s, double b, double u[4], double *res) {
  double Pb = q->p0 + q->p2 * b * b;
  if (Pb == 0.0 || f == 0.0) return -1;
  int s1 = (f * Pb < 0) ? 1 : -1;  /* a = -f s1 / P(b) > 0 */
  int s2 = s * s1;
  double a = -f * s1 / Pb;
  *res = polish2(q, f, s1, s2, &a, &b);
  if (!(a > 0) || !(b > 0)) return -1;
  u[0] = a;
  u[1] = b;
  u[2] = s1 > 0 ? 0.0 : M_PI;
  u[3] = s2 > 0 ? M_PI / 2 : -M_PI / 2;
  return 0;
}

static int cmp_double(const void *x, const void *y) {
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

/* sorted b > 0 roots of the quintic for sign s whose states polish to a
 * relative residual below 1e-12; us (optional) receives the states */
static int roots_s(const sf_params *P, int s, double *bs, double (*us)[4]) {
  double c[6], r[5];
  quint_parts q;
  st_quintic(P, s, c);
  quint_parts_of(P, &q);
  int nr = la_poly_real_roots(5, c, 1e-7, r);
  if (nr < 0) return -1;
  qsort(r, (size_t)nr, sizeof r[0], cmp_double);
  int n = 0;
  double tmp[5][4];
  for (int i = 0; i < nr; i++) {
    if (!(r[i] > SF_AMP_MIN)) continue;
    double u[4], res;
    if (state_of_root(&q, P->f, s, r[i], u, &res) != 0 || !(res < 1e-12)) continue;
    /* a near-double root can polish onto its partner: keep one */
    if (n > 0 && fabs(u[1] - tmp[n - 1][1]) <= 1e-9 * (1.0 + u[1])) continue;
    memcpy(tmp[n], u, sizeof u);
    n++;
  }
  for (int i = 0; i < n; i++) {
    bs[i] = tmp[i][1];
    if (us) memcpy(us[i], tmp[i], sizeof tmp[i]);
  }
  return n;
}

int st_paper34_states(const sf_params *P, st_point *out, int *n, char *err, size_t errsz) {
  *n = 0;
  for (int s = 1; s >= -1; s -= 2) {
    double bs[5], us[5][4];
    int m = roots_s(P, s, bs, us);
    if (m < 0) {
      if (err) snprintf(err, errsz, "la_poly_real_roots: LAPACK failure at sigma1 = %g", P->sigma1);
      return -1;
    }
    for (int i = 0; i < m; i++) {
      st_point *pt = &out[*n];
      memset(pt, 0, sizeof *pt);
      pt->sigma1 = P->sigma1;
      memcpy(pt->u, us[i], sizeof us[i]);
      if (st_stability(SF_PAPER34, P, pt, err, errsz) != 0) return -1;
      (*n)++;
    }
  }
  return 0;
}

/* A segment of one sheet of roots (sign s), in sigma1 order, with the
 * segments it joins at a fold at either end. */
typedef struct {
  int n, cap;
  double *sg, *b;   /* sigma1, b */
  int fold_start, fold_end; /* 1 if that end is a fold point */
  int link[2];      /* [0] at start, [1] at end: 2*seg + (0 start, 1 end), or -1 */
  int used;
} seg;

typedef struct {
  int n, cap;
  seg *s;
  int fail;         /* out of memory */
} seglist;

static int seg_new(seglist *L) {
  if (buf_grow_int((void **)&L->s, &L->cap, L->n + 1, sizeof *L->s) != 0) {
    L->fail = 1;
    return -1;
  }
  seg *g = &L->s[L->n];
  memset(g, 0, sizeof *g);
  g->link[0] = g->link[1] = -1;
  return L->n++;
}

static void seg_push(seglist *L, int id, double sg, double b) {
  if (id < 0) return;
  seg *g = &L->s[id];
  int csg = g->cap, cb = g->cap; /* sg and b share the capacity */
  if (buf_grow_int((void **)&g->sg, &csg, g->n + 1, sizeof *g->sg) != 0 ||
      buf_grow_int((void **)&g->b, &cb, g->n + 1, sizeof *g->b) != 0) {
    L->fail = 1;
    return;
  }
  g->cap = csg;
  g->sg[g->n] = sg;
  g->b[g->n] = b;
  g->n++;
}

typedef struct {
  sf_params P;
  int s;
  seglist L;
  int active[5];    /* segment of each current root (sorted by b) */
  double fold_width;
} walker;

static int roots_at(walker *w, double sg, double *bs) {
  w->P.sigma1 = sg;
  int n = roots_s(&w->P, w->s, bs, NULL);
  return n < 0 ? 0 : n;
}

/* quintic F and its b-derivatives at (b, sigma1) */
static void quint_eval(const sf_params *P, int s, double sg, double b, double *F, double *Fb, double *Fbb) {
  sf_params Q = *P;
  Q.sigma1 = sg;
  double c[6], d1[5], d2[4];
  st_quintic(&Q, s, c);
  for (int i = 1; i <= 5; i++) d1[i - 1] = i * c[i];
  for (int i = 1; i <= 4; i++) d2[i - 1] = i * d1[i];
  *F = poly_eval(5, c, b);
  *Fb = poly_eval(4, d1, b);
  if (Fbb) *Fbb = poly_eval(3, d2, b);
}

/* polish a fold (F = F_b = 0) by Newton in (b, sigma1); the quintic's
 * coefficients are quadratic in sigma1, so a central difference with a
 * moderate step gives the sigma1-derivatives exactly up to rounding */
static void fold_polish(const sf_params *P, int s, double *sg, double *b) {
  double S = *sg, B = *b;
  for (int it = 0; it < 20; it++) {
    double F, Fb, Fbb, Fp, Fbp, Fm, Fbm, h = 1e-3;
    quint_eval(P, s, S, B, &F, &Fb, &Fbb);
    quint_eval(P, s, S + h, B, &Fp, &Fbp, NULL);
    quint_eval(P, s, S - h, B, &Fm, &Fbm, NULL);
    double Fs = (Fp - Fm) / (2 * h), Fbs = (Fbp - Fbm) / (2 * h);
    /* [Fb Fs; Fbb Fbs] [dB dS] = -[F Fb] */
    double det = Fb * Fbs - Fs * Fbb;
    if (det == 0.0 || !isfinite(det)) return;
    double dB = (-F * Fbs + Fs * Fb) / det, dS = (-Fb * Fb + Fbb * F) / det;
    if (!(fabs(dB) < 0.1 * (1 + fabs(B))) || !(fabs(dS) < 1e-3)) return; /* keep the bisection estimate */
    B += dB;
    S += dS;
    if (fabs(dB) < 1e-15 * (1 + fabs(B)) && fabs(dS) < 1e-16) break;
  }
  *sg = S;
  *b = B;
}

/* unambiguous index matching: every root moves less than half its gap */
static int continuous(int n, const double *ra, const double *rb) {
  for (int i = 0; i < n; i++) {
    double gap = INFINITY;
    if (i > 0) gap = fmin(gap, fmin(ra[i] - ra[i - 1], rb[i] - rb[i - 1]));
    if (i + 1 < n) gap = fmin(gap, fmin(ra[i + 1] - ra[i], rb[i + 1] - rb[i]));
    if (!(fabs(ra[i] - rb[i]) < 0.5 * gap)) return 0;
  }
  return 1;
}

/* pick the adjacent pairs with the smallest gaps in r (n roots) to remove
 * (n - m)/2 pairs; mark[i] = 1 for removed roots */
static void pick_pairs(int n, const double *r, int npairs, int *mark) {
  for (int i = 0; i < n; i++) mark[i] = 0;
  for (int p = 0; p < npairs; p++) {
    int best = -1;
    double bg = INFINITY;
    for (int i = 0; i + 1 < n; i++) {
      if (mark[i] || mark[i + 1]) continue;
      if (r[i + 1] - r[i] < bg) {
        bg = r[i + 1] - r[i];
        best = i;
      }
    }
    if (best < 0) return;
    mark[best] = mark[best + 1] = 1;
  }
}

static void walk(walker *w, double sa, const double *ra, int na, double sb, const double *rb, int nb, int depth) {
  if (na == nb && (na == 0 || depth > 6 || continuous(na, ra, rb))) {
    for (int i = 0; i < nb; i++) seg_push(&w->L, w->active[i], sb, rb[i]);
    return;
  }
  if (sb - sa > w->fold_width && depth < 80) {
    double sm = 0.5 * (sa + sb), rm[5];
    int nm = roots_at(w, sm, rm);
    walk(w, sa, ra, na, sm, rm, nm, depth + 1);
    walk(w, sm, rm, nm, sb, rb, nb, depth + 1);
    return;
  }
  /* a fold inside [sa, sb] (width <= fold_width): pairs die or are born */
  int mark[5], newact[5];
  double sm = 0.5 * (sa + sb);
  if (na > nb) {
    pick_pairs(na, ra, (na - nb + 1) / 2, mark);
    int j = 0;
    for (int i = 0; i < na; i++) {
      if (mark[i] && i + 1 < na && mark[i + 1]) {
        int A = w->active[i], B = w->active[i + 1];
        double fs = sm, fb = 0.5 * (ra[i] + ra[i + 1]);
        fold_polish(&w->P, w->s, &fs, &fb);
        seg_push(&w->L, A, fs, fb);
        seg_push(&w->L, B, fs, fb);
        if (A >= 0 && B >= 0) {
          w->L.s[A].fold_end = w->L.s[B].fold_end = 1;
          w->L.s[A].link[1] = 2 * B + 1;
          w->L.s[B].link[1] = 2 * A + 1;
        }
        i++;
      } else if (!mark[i] && j < nb) {
        seg_push(&w->L, w->active[i], sb, rb[j]);
        newact[j++] = w->active[i];
      }
    }
    for (; j < nb; j++) { /* unmatched survivor (odd change): open a new segment */
      newact[j] = seg_new(&w->L);
      seg_push(&w->L, newact[j], sb, rb[j]);
    }
  } else {
    pick_pairs(nb, rb, (nb - na + 1) / 2, mark);
    int j = 0;
    for (int i = 0; i < nb; i++) {
      if (mark[i] && i + 1 < nb && mark[i + 1]) {
        int A = seg_new(&w->L), B = seg_new(&w->L);
        double fs = sm, fb = 0.5 * (rb[i] + rb[i + 1]);
        fold_polish(&w->P, w->s, &fs, &fb);
        seg_push(&w->L, A, fs, fb);
        seg_push(&w->L, B, fs, fb);
        if (A >= 0 && B >= 0) {
          w->L.s[A].fold_start = w->L.s[B].fold_start = 1;
          w->L.s[A].link[0] = 2 * B;
          w->L.s[B].link[0] = 2 * A;
        }
        newact[i] = A;
        newact[i + 1] = B;
        i++;
      } else {
        int id = (j < na) ? w->active[j++] : seg_new(&w->L);
        seg_push(&w->L, id, sb, rb[i]);
        newact[i] = id;
      }
    }
  }
  memcpy(w->active, newact, sizeof(int) * (size_t)nb);
}

/* st_point for (sigma1, b) of sign s: polished state and stability; a fold
 * point is not polished by the 2x2 Newton (its Jacobian is singular there) */
static int make_point(const sf_params *P, int s, double sg, double b, int fold, st_point *pt, char *err,
                      size_t errsz) {
  sf_params Q = *P;
  Q.sigma1 = sg;
  quint_parts q;
  quint_parts_of(&Q, &q);
  memset(pt, 0, sizeof *pt);
  pt->sigma1 = sg;
  pt->fold = fold;
  double Pb = q.p0 + q.p2 * b * b;
  int s1 = (P->f * Pb < 0) ? 1 : -1, s2 = s * s1;
  double a = -P->f * s1 / Pb;
  if (!fold) {
    double a2 = a, b2 = b;
    double res = polish2(&q, P->f, s1, s2, &a2, &b2);
    if (res < 1e-12 && a2 > 0 && b2 > 0) {
      a = a2;
      b = b2;
    }
  }
  pt->u[0] = a;
  pt->u[1] = b;
  pt->u[2] = s1 > 0 ? 0.0 : M_PI;
  pt->u[3] = s2 > 0 ? M_PI / 2 : -M_PI / 2;
  return st_stability(SF_PAPER34, &Q, pt, err, errsz);
}

/* chain segments joined at folds into branches and append them to d */
static int chain(st_diagram *d, walker *w, char *err, size_t errsz) {
  seglist *L = &w->L;
  for (int pass = 0; pass < 2; pass++) {
    for (int s0 = 0; s0 < L->n; s0++) {
      seg *g0 = &L->s[s0];
      if (g0->used || g0->n == 0) continue;
      /* first pass: start only at free ends; second: closed loops */
      int start_end;
      if (g0->link[0] < 0)
        start_end = 0;
      else if (g0->link[1] < 0)
        start_end = 1;
      else if (pass == 1)
        start_end = 0;
      else
        continue;
      int ib = st_diagram_new_branch(d, w->s);
      if (ib < 0) goto oom;
      int cur = s0, from = start_end;
      double last_s = NAN, last_b = NAN;
      while (cur >= 0 && !L->s[cur].used) {
        seg *g = &L->s[cur];
        g->used = 1;
        for (int k = 0; k < g->n; k++) {
          int idx = from == 0 ? k : g->n - 1 - k;
          double sg = g->sg[idx], b = g->b[idx];
          if (sg == last_s && b == last_b) continue; /* the shared fold point */
          int fold = (idx == 0 && g->fold_start) || (idx == g->n - 1 && g->fold_end);
          st_point pt;
          if (make_point(&w->P, w->s, sg, b, fold, &pt, err, errsz) != 0) return -1;
          if (st_diagram_push(d, ib, &pt) != 0) goto oom;
          last_s = sg;
          last_b = b;
        }
        int lk = g->link[from == 0 ? 1 : 0];
        if (lk < 0) break;
        cur = lk / 2;
        from = lk % 2;
      }
    }
  }
  return 0;
oom:
  if (err) snprintf(err, errsz, "st_diagram_paper34: out of memory");
  return -1;
}

int st_diagram_paper34(const sf_params *P, double smin, double smax, int npts, st_diagram *d, char *err,
                       size_t errsz) {
  st_diagram_init(d, SF_PAPER34, P, smin, smax);
  if (npts < 2 || !(smax > smin)) {
    if (err) snprintf(err, errsz, "st_diagram_paper34: need npts >= 2 and smax > smin");
    return -1;
  }
  int rc = -1;
  for (int s = 1; s >= -1; s -= 2) {
    walker w;
    memset(&w, 0, sizeof w);
    w.P = *P;
    w.s = s;
    w.fold_width = 1e-12 * (1.0 + fabs(smax - smin));
    double ra[5], rb[5];
    double sa = smin;
    int na = roots_at(&w, sa, ra);
    for (int i = 0; i < na; i++) {
      w.active[i] = seg_new(&w.L);
      seg_push(&w.L, w.active[i], sa, ra[i]);
    }
    for (int k = 1; k < npts; k++) {
      double sb = smin + (smax - smin) * k / (npts - 1);
      int nb = roots_at(&w, sb, rb);
      walk(&w, sa, ra, na, sb, rb, nb, 0);
      memcpy(ra, rb, sizeof ra);
      na = nb;
      sa = sb;
    }
    int crc = w.L.fail ? -1 : chain(d, &w, err, errsz);
    if (w.L.fail && err) snprintf(err, errsz, "st_diagram_paper34: out of memory");
    for (int i = 0; i < w.L.n; i++) {
      free(w.L.s[i].sg);
      free(w.L.s[i].b);
    }
    free(w.L.s);
    if (crc != 0) goto done;
  }
  rc = st_diagram_analyse(d, err, errsz);
done:
  return rc;
}
