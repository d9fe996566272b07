/* steady.c: steady states of either slow flow: their stability (the
 * characteristic polynomial, Newton), the branch diagram they are kept in,
 * and what happens along a branch (folds, Hopf points, stability intervals).
 * The quintic of (34) that gives the paper's states and branches is in
 * steady_quintic.c. */
#include "steady.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "linalg.h"

const char *st_class_name(st_class c) {
  switch (c) {
    case ST_STABLE: return "asymptotically stable";
    case ST_NEUTRAL: return "neutrally stable";
    default: return "unstable";
  }
}

const char *st_event_name(st_event_kind k) {
  switch (k) {
    case ST_EV_FOLD: return "fold";
    case ST_EV_HOPF: return "hopf";
    default: return "collision";
  }
}

/* ---- characteristic polynomial and stability ---- */

void st_charpoly(const double J[16], double g[4]) {
  /* Faddeev-LeVerrier: M1 = I, c_{n-k} = -tr(J M_k)/k, M_{k+1} = J M_k + c_{n-k} I */
  double M[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, JM[16];
  for (int k = 1; k <= 4; k++) {
    double tr = 0.0;
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) {
        double s = 0.0;
        for (int l = 0; l < 4; l++) s += J[i * 4 + l] * M[l * 4 + j];
        JM[i * 4 + j] = s;
      }
    for (int i = 0; i < 4; i++) tr += JM[i * 4 + i];
    double ck = -tr / k;
    g[k - 1] = ck;
    memcpy(M, JM, sizeof M);
    for (int i = 0; i < 4; i++) M[i * 4 + i] += ck;
  }
}

/* magnitudes of the terms of each rate, for relative residuals */
static void rate_scales(sf_kind k, const sf_params *P, const double u[4], double sc[4]) {
  double a = fabs(u[0]), b = fabs(u[1]);
  double K = P->K, K2 = K * K, mu = P->mu, al = P->alpha, f = fabs(P->f);
  if (k == SF_PAPER34) {
    double D = fabs(K2 - 1.0), G = fabs(K2 * P->c1 - P->c2);
    sc[0] = f / 2.0;
    sc[1] = a * al * mu * G / (2.0 * K * D);
    sc[2] = fabs(P->sigma1) + P->c1 * P->c1 / 8.0 + mu * mu * al * (2.0 + K2 * b * b) / (4.0 * D) + f / (2.0 * a);
    sc[3] = fabs(P->sigma1 + P->sigma2) + sc[2] + P->c2 * P->c2 / 8.0 +
            al * mu / (2.0 * D) * (mu * K2 * K2 * (b * b / 4.0 + 1.0) + a * G / b);
  } else {
    double g = b * (1.0 + b * b / 4.0);
    sc[0] = P->c1 * a / 2.0 + mu * K2 * g / 2.0 + f / 2.0;
    sc[1] = P->c2 * b / 2.0 + al * mu * a / (2.0 * K) + al * f / (2.0 * K);
    sc[2] = fabs(P->sigma1) + (mu * K2 * g + f) / (2.0 * a);
    sc[3] = fabs(P->sigma1 + P->sigma2) + sc[2] + (al * mu * a + al * f) / (2.0 * K * b);
  }
}

static double rel_resid(sf_kind k, const sf_params *P, const double u[4]) {
  double du[4], sc[4], r = 0.0;
  if (sf_rhs(k, P, u, du) != 0) return INFINITY;
  rate_scales(k, P, u, sc);
  for (int i = 0; i < 4; i++) {
    double e = fabs(du[i]) / (sc[i] > 0 ? sc[i] : 1.0);
    if (e > r) r = e;
  }
  return r;
}

int st_stability(sf_kind k, const sf_params *P, st_point *pt, char *err, size_t errsz) {
  sf_params Q = *P;
  Q.sigma1 = pt->sigma1;
  double J[16];
  if (sf_jac(k, &Q, pt->u, J) != 0) {
    if (err) snprintf(err, errsz, "sf_jac: a = %g, b = %g: polar form singular", pt->u[0], pt->u[1]);
    return -1;
  }
  st_charpoly(J, pt->gamma);
  int info = la_eig(4, J, pt->eig_re, pt->eig_im);
  if (info != 0) {
    if (err) snprintf(err, errsz, "la_eig (dgeev): info %d at sigma1 = %g", info, pt->sigma1);
    return -1;
  }
  double g1 = pt->gamma[0], g2 = pt->gamma[1], g3 = pt->gamma[2], g4 = pt->gamma[3];
  pt->rh[0] = g1;
  pt->rh[1] = g1 * g2 - g3;
  pt->rh[2] = g3 * (g1 * g2 - g3) - g4 * g1 * g1;
  pt->rh[3] = g4;
  double nrm = 0.0;
  for (int i = 0; i < 16; i++) nrm += J[i] * J[i];
  double tol = ST_STAB_TOL * sqrt(nrm);
  double remax = -INFINITY;
  for (int i = 0; i < 4; i++)
    if (pt->eig_re[i] > remax) remax = pt->eig_re[i];
  pt->cls = remax > tol ? ST_UNSTABLE : (remax < -tol ? ST_STABLE : ST_NEUTRAL);
  pt->resid = rel_resid(k, &Q, pt->u);
  return 0;
}

int st_newton4(sf_kind k, const sf_params *P, double u[4], char *err, size_t errsz) {
  for (int it = 0; it < 40; it++) {
    double F[4], J[16];
    if (sf_rhs(k, P, u, F) != 0 || sf_jac(k, P, u, J) != 0) {
      if (err) snprintf(err, errsz, "st_newton4: a = %g, b = %g: polar form singular", u[0], u[1]);
      return -1;
    }
    int info = la_solve(4, J, F);
    if (info != 0) {
      if (err) snprintf(err, errsz, "la_solve (dgesv): singular Jacobian (info %d) at sigma1 = %g", info, P->sigma1);
      return -1;
    }
    double step = 0.0;
    for (int i = 0; i < 4; i++) {
      u[i] -= F[i];
      double r = fabs(F[i]) / (1.0 + fabs(u[i]));
      if (r > step) step = r;
    }
    if (!(step < 1e3)) break;
    if (step < 1e-14) return 0;
    if (it > 4 && step < 1e-12 && rel_resid(k, P, u) < 1e-13) return 0;
  }
  if (rel_resid(k, P, u) < 1e-11) return 0;
  if (err) snprintf(err, errsz, "st_newton4 (%s): no convergence at sigma1 = %g", sf_name(k), P->sigma1);
  return -1;
}

/* ---- diagrams ---- */

void st_diagram_init(st_diagram *d, sf_kind k, const sf_params *P, double smin, double smax) {
  memset(d, 0, sizeof *d);
  d->kind = k;
  d->P = *P;
  d->smin = smin;
  d->smax = smax;
}

void st_diagram_free(st_diagram *d) {
  if (!d) return;
  for (int i = 0; i < d->nbranch; i++) free(d->br[i].pt);
  free(d->br);
  free(d->ev);
  d->br = NULL;
  d->ev = NULL;
  d->nbranch = d->capb = d->nevent = d->cape = 0;
}

int st_diagram_new_branch(st_diagram *d, int sign) {
  if (buf_grow_int((void **)&d->br, &d->capb, d->nbranch + 1, sizeof *d->br) != 0) return -1;
  st_branch *b = &d->br[d->nbranch];
  memset(b, 0, sizeof *b);
  b->sign = sign;
  return d->nbranch++;
}

int st_diagram_push(st_diagram *d, int ib, const st_point *pt) {
  st_branch *b = &d->br[ib];
  if (buf_grow_int((void **)&b->pt, &b->cap, b->n + 1, sizeof *b->pt) != 0) return -1;
  b->pt[b->n++] = *pt;
  return 0;
}

static int push_event(st_diagram *d, const st_event *e) {
  if (buf_grow_int((void **)&d->ev, &d->cape, d->nevent + 1, sizeof *d->ev) != 0) return -1;
  d->ev[d->nevent++] = *e;
  return 0;
}

/* ---- events along branches ---- */

static double fro(sf_kind k, const sf_params *P, const double u[4]) {
  double J[16], s = 0.0;
  if (sf_jac(k, P, u, J) != 0) return 1.0;
  for (int i = 0; i < 16; i++) s += J[i] * J[i];
  return sqrt(s);
}

/* what crossed the imaginary axis at pt: a real eigenvalue (fold-type) or a pair */
static st_event_kind crossing_kind(const st_diagram *d, const st_point *pt) {
  sf_params Q = d->P;
  Q.sigma1 = pt->sigma1;
  double nrm = fro(d->kind, &Q, pt->u);
  int best = 0;
  for (int i = 1; i < 4; i++)
    if (fabs(pt->eig_re[i]) < fabs(pt->eig_re[best])) best = i;
  if (fabs(pt->eig_im[best]) <= 1e-6 * nrm) return ST_EV_FOLD;
  return d->kind == SF_PAPER34 ? ST_EV_COLLISION : ST_EV_HOPF;
}

static int is_reversal(const st_branch *b, int i) {
  if (i <= 0 || i >= b->n - 1) return 0;
  double d1 = b->pt[i].sigma1 - b->pt[i - 1].sigma1, d2 = b->pt[i + 1].sigma1 - b->pt[i].sigma1;
  return d1 * d2 < 0;
}

int st_diagram_analyse(st_diagram *d, char *err, size_t errsz) {
  d->nevent = 0;
  for (int ib = 0; ib < d->nbranch; ib++) {
    st_branch *b = &d->br[ib];
    for (int i = 0; i < b->n; i++)
      if (st_stability(d->kind, &d->P, &b->pt[i], err, errsz) != 0) return -1;
    for (int i = 0; i < b->n; i++) {
      st_point *p = &b->pt[i];
      if (p->fold || is_reversal(b, i)) {
        st_event e;
        memset(&e, 0, sizeof e);
        e.kind = ST_EV_FOLD;
        e.branch = ib;
        e.index = i;
        e.sigma1 = p->sigma1;
        memcpy(e.u, p->u, sizeof e.u);
        if (!p->fold && i > 0 && i + 1 < b->n) {
          /* vertex of the parabola sigma1(t) through the three points */
          double s0 = b->pt[i - 1].sigma1, s1 = p->sigma1, s2 = b->pt[i + 1].sigma1;
          double den = s0 - 2 * s1 + s2;
          if (den != 0.0) e.sigma1 = s1 - 0.125 * (s2 - s0) * (s2 - s0) / den;
        }
        e.before = i > 0 ? b->pt[i - 1].cls : p->cls;
        e.after = i + 1 < b->n ? b->pt[i + 1].cls : p->cls;
        if (push_event(d, &e) != 0) goto oom;
        continue;
      }
      if (i + 1 >= b->n || b->pt[i + 1].cls == p->cls || b->pt[i + 1].fold || is_reversal(b, i + 1)) continue;
      /* class changes between i and i+1 away from a fold: bisect */
      st_point lo = *p, hi = b->pt[i + 1];
      double tl = 0.0, th = 1.0;
      st_point mid = lo;
      for (int it = 0; it < 40; it++) {
        double t = 0.5 * (tl + th);
        st_point q;
        memset(&q, 0, sizeof q);
        q.sigma1 = p->sigma1 + t * (b->pt[i + 1].sigma1 - p->sigma1);
        for (int j = 0; j < 4; j++) q.u[j] = p->u[j] + t * (b->pt[i + 1].u[j] - p->u[j]);
        sf_params Q = d->P;
        Q.sigma1 = q.sigma1;
        if (st_newton4(d->kind, &Q, q.u, NULL, 0) != 0) break;
        if (st_stability(d->kind, &d->P, &q, NULL, 0) != 0) break;
        mid = q;
        if (q.cls == lo.cls)
          tl = t;
        else
          th = t;
      }
      (void)hi;
      st_event e;
      memset(&e, 0, sizeof e);
      e.kind = crossing_kind(d, &mid);
      e.branch = ib;
      e.index = i;
      e.sigma1 = mid.sigma1;
      memcpy(e.u, mid.u, sizeof e.u);
      e.before = p->cls;
      e.after = b->pt[i + 1].cls;
      if (push_event(d, &e) != 0) goto oom;
    }
  }
  return 0;
oom:
  if (err) snprintf(err, errsz, "st_diagram_analyse: out of memory");
  return -1;
}

size_t st_intervals_text(const st_diagram *d, char *buf, size_t n) {
  size_t len = 0;
#define OUT(...)                                                                  \
  do {                                                                            \
    int w_ = snprintf(buf + (len < n ? len : n), len < n ? n - len : 0, __VA_ARGS__); \
    if (w_ > 0) len += (size_t)w_;                                                \
  } while (0)
  if (n) buf[0] = '\0';
  OUT("%s: %d branch(es) for sigma1 in [%g, %g]\n", sf_name(d->kind), d->nbranch, d->smin, d->smax);
  for (int ib = 0; ib < d->nbranch; ib++) {
    const st_branch *b = &d->br[ib];
    if (b->n == 0) continue;
    if (b->sign)
      OUT("branch %d (s=%+d, %d points):", ib + 1, b->sign, b->n);
    else
      OUT("branch %d (%d points):", ib + 1, b->n);
    double start = b->pt[0].sigma1;
    st_class cur = b->pt[0].cls;
    for (int i = 0; i + 1 < b->n; i++) {
      /* the class boundary: an event at this index, else the next point */
      if (b->pt[i + 1].cls == cur) continue;
      double at = b->pt[i + 1].sigma1;
      for (int e = 0; e < d->nevent; e++)
        if (d->ev[e].branch == ib && (d->ev[e].index == i || d->ev[e].index == i + 1)) at = d->ev[e].sigma1;
      /* intervals in increasing sigma1; a part traversed backwards (past a fold) says so */
      OUT(" %s [%.6g, %.6g]%s;", st_class_name(cur), fmin(start, at), fmax(start, at), start > at ? " (folded back)" : "");
      start = at;
      cur = b->pt[i + 1].cls;
    }
    double last = b->pt[b->n - 1].sigma1;
    OUT(" %s [%.6g, %.6g]%s\n", st_class_name(cur), fmin(start, last), fmax(start, last),
        start > last ? " (folded back)" : "");
  }
  for (int e = 0; e < d->nevent; e++) {
    const st_event *v = &d->ev[e];
    OUT("%s at sigma1 = %.8g on branch %d (a = %.6g, b = %.6g): %s -> %s\n", st_event_name(v->kind), v->sigma1,
        v->branch + 1, v->u[0], v->u[1], st_class_name(v->before), st_class_name(v->after));
  }
#undef OUT
  return len;
}
