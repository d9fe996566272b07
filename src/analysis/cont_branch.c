/* cont_branch.c: a branch of the continuation (cont.h): its storage, the
 * test functions evaluated on its points, and the events (folds, branch
 * points, Hopf / Neimark-Sacker, period doubling) located between two of
 * them by an Illinois iteration on the step (the test functions are listed
 * at the top of cont.c). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "cont_int.h"

/* ---- branch storage ---------------------------------------------------- */

cont_branch *cont_branch_new(const cont_problem *pb) {
  cont_branch *b = calloc(1, sizeof(*b));
  if (!b) return NULL;
  b->n = pb->n;
  b->neig = (pb->test && pb->spectrum != CONT_SPEC_NONE) ? pb->neig : 0;
  b->naux = pb->test ? pb->naux : 0;
  return b;
}

void cont_branch_destroy(cont_branch *b) {
  if (!b) return;
  for (int i = 0; i < b->nev; i++) free(b->ev[i].x);
  free(b->ev);
  free(b->lam);
  free(b->x);
  free(b->s);
  free(b->tlam);
  free(b->nunst);
  free(b->stable);
  free(b->wr);
  free(b->wi);
  free(b->aux);
  free(b);
}

/* Room for need points in every per-point array (they share b->cap). */
int cont_branch_reserve(cont_branch *b, int need) {
  if (need <= b->cap) return 0;
  size_t n = (size_t)b->n, ne = (size_t)(b->neig ? b->neig : 1), na = (size_t)(b->naux ? b->naux : 1);
  struct {
    void **p;
    size_t elem;  /* bytes per point */
  } arr[] = {
      {(void **)&b->lam, sizeof(double)},     {(void **)&b->x, sizeof(double) * n},
      {(void **)&b->s, sizeof(double)},       {(void **)&b->tlam, sizeof(double)},
      {(void **)&b->nunst, sizeof(int)},      {(void **)&b->stable, sizeof(int)},
      {(void **)&b->wr, sizeof(double) * ne}, {(void **)&b->wi, sizeof(double) * ne},
      {(void **)&b->aux, sizeof(double) * na},
  };
  int cap = b->cap;
  for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
    int c = b->cap; /* each from the old capacity: the same rule, the same new one */
    if (buf_grow_int(arr[i].p, &c, need, arr[i].elem) != 0) return -1;
    cap = c;
  }
  b->cap = cap;
  return 0;
}

int cont_branch_add_event(cont_branch *b, cont_event_kind kind, int index, const double *x, double lam,
                            double omega, int located) {
  if (buf_grow_int((void **)&b->ev, &b->evcap, b->nev + 1, sizeof *b->ev) != 0) return -1;
  cont_event *e = &b->ev[b->nev];
  e->x = malloc(sizeof(double) * (size_t)b->n);
  if (!e->x) return -1;
  memcpy(e->x, x, sizeof(double) * (size_t)b->n);
  e->kind = kind;
  e->index = index;
  e->lam = lam;
  e->omega = omega;
  e->located = located;
  b->nev++;
  return 0;
}

/* Evaluate the test callback at z into ws->wr/wi/aux. */
static int run_test(cont_ws *ws, const double *z) {
  const cont_problem *pb = ws->pb;
  if (!pb->test) return 0;
  ws->ntest++;
  return pb->test(pb->user, z, z[ws->n] / ws->w, ws->wr, ws->wi, ws->aux);
}

/* Append the point z (scaled) with tangent component tl; runs the test. */
int cont_branch_push(cont_ws *ws, cont_branch *b, const double *z, double tl) {
  if (cont_branch_reserve(b, b->np + 1) != 0) return -1;
  int k = b->np, n = b->n;
  memcpy(b->x + (size_t)k * (size_t)n, z, sizeof(double) * (size_t)n);
  b->lam[k] = z[n] / ws->w;
  b->tlam[k] = tl;
  if (k == 0) {
    b->s[k] = 0.0;
  } else {
    double d = 0.0;
    const double *xp = b->x + (size_t)(k - 1) * (size_t)n;
    for (int i = 0; i < n; i++) d += (z[i] - xp[i]) * (z[i] - xp[i]);
    double dl = ws->w * (b->lam[k] - b->lam[k - 1]);
    b->s[k] = b->s[k - 1] + sqrt(d + dl * dl);
  }
  b->nunst[k] = -1;
  b->stable[k] = -2;
  if (ws->pb->test) {
    if (run_test(ws, z) != 0) return -2;
    if (b->neig) {
      memcpy(b->wr + (size_t)k * (size_t)b->neig, ws->wr, sizeof(double) * (size_t)b->neig);
      memcpy(b->wi + (size_t)k * (size_t)b->neig, ws->wi, sizeof(double) * (size_t)b->neig);
      b->stable[k] = cont_classify(ws->pb->spectrum, b->neig, ws->wr, ws->wi, ws->o->stab_tol, &b->nunst[k]);
    }
    if (b->naux) memcpy(b->aux + (size_t)k * (size_t)b->naux, ws->aux, sizeof(double) * (size_t)b->naux);
  }
  b->np++;
  return 0;
}

/* ---- test functions ----------------------------------------------------- */

enum { TF_FOLD = 0, TF_REAL, TF_CPLX, TF_PD, TF_COUNT };

/* Signed test functions of a spectrum: [TF_REAL, TF_CPLX, TF_PD]. */
static void spectrum_tests(cont_spectrum sp, int m, const double *wr, const double *wi, double out[TF_COUNT]) {
  double complex pr = 1.0, pc = 1.0, pd = 1.0;
  for (int i = 0; i < m; i++) {
    double complex li = wr[i] + I * wi[i];
    if (sp == CONT_SPEC_FLOQUET) {
      pr *= (li - 1.0);
      pd *= (li + 1.0);
    } else {
      pr *= li;
    }
    for (int j = i + 1; j < m; j++) {
      double complex lj = wr[j] + I * wi[j];
      pc *= (sp == CONT_SPEC_FLOQUET) ? (li * lj - 1.0) : (li + lj);
    }
  }
  out[TF_FOLD] = 0.0;
  out[TF_REAL] = creal(pr);
  out[TF_CPLX] = creal(pc);
  out[TF_PD] = (sp == CONT_SPEC_FLOQUET) ? creal(pd) : 1.0;
}

/* number of unstable eigenvalues with nonzero imaginary part */
static int unstable_complex(cont_spectrum sp, int m, const double *wr, const double *wi, double tol) {
  int c = 0;
  for (int i = 0; i < m; i++) {
    if (wi[i] == 0.0) continue;
    double g = (sp == CONT_SPEC_FLOQUET) ? hypot(wr[i], wi[i]) - 1.0 : wr[i];
    if (g > tol) c++;
  }
  return c;
}

static int sgn(double v) { return (v > 0.0) - (v < 0.0); }

/* Evaluate test function `which` at the point obtained by correcting
 * zk + h tk (border tk); the corrected point goes to zout. */
static int tf_at(cont_ws *ws, const double *zk, const double *tk, double h, int which, double *zout, double *g) {
  int N = ws->N, it = 0;
  for (int i = 0; i < N; i++) ws->zt[i] = zk[i] + h * tk[i];
  double *zp = malloc(sizeof(double) * (size_t)(2 * N));
  if (!zp) return -1;
  memcpy(zp, ws->zt, sizeof(double) * (size_t)N);
  int rc = cont_correct(ws, zp, tk, zout, &it);
  if (rc == 0) {
    if (which == TF_FOLD) {
      double *tn = zp + N;
      rc = cont_tangent(ws, tk, tn);
      if (rc == 0) *g = tn[N - 1];
    } else {
      rc = run_test(ws, zout);
      if (rc == 0) {
        double v[TF_COUNT];
        spectrum_tests(ws->pb->spectrum, ws->pb->neig, ws->wr, ws->wi, v);
        *g = v[which];
      }
    }
  }
  free(zp);
  return rc;
}

/* Locate a root of test function `which` between h = 0 (value g0) and h1
 * (value g1) by the Illinois method; the point goes to zev.  Returns 1 when
 * located to tolerance, 0 when only interpolated (the corrector can fail
 * close to a branch point, where the bordered Jacobian is singular: then the
 * tightest bracket found is interpolated linearly). */
static int locate(cont_ws *ws, const double *zk, const double *zk1, const double *tk, double h1, double g0,
                  double g1, int which, double *zev) {
  int N = ws->N;
  double *mem = malloc(sizeof(double) * (size_t)(3 * N));
  if (!mem) {
    double frac = (g0 != g1) ? g0 / (g0 - g1) : 0.5;
    for (int i = 0; i < N; i++) zev[i] = zk[i] + frac * (zk1[i] - zk[i]);
    return 0;
  }
  double *za = mem, *zb = mem + N, *zt = mem + 2 * N;
  memcpy(za, zk, sizeof(double) * (size_t)N);
  memcpy(zb, zk1, sizeof(double) * (size_t)N);
  double a = 0.0, b = h1, ga = g0, gb = g1, ga0 = g0, gb0 = g1; /* ga0, gb0: unscaled by Illinois */
  int ok = 0, side = 0;
  for (int it = 0; ws->o->locate && it < 40; it++) {
    double h = b - gb * (b - a) / (gb - ga);
    if (!(h > fmin(a, b) && h < fmax(a, b))) h = 0.5 * (a + b);
    double g;
    if (tf_at(ws, zk, tk, h, which, zt, &g) != 0) break;
    if (g == 0.0) {
      memcpy(za, zt, sizeof(double) * (size_t)N);
      ga0 = 0.0;
      ok = 1;
      break;
    }
    if (sgn(g) == sgn(gb)) {
      b = h;
      gb = gb0 = g;
      memcpy(zb, zt, sizeof(double) * (size_t)N);
      if (side == -1) ga *= 0.5;
      side = -1;
    } else {
      a = h;
      ga = ga0 = g;
      memcpy(za, zt, sizeof(double) * (size_t)N);
      if (side == 1) gb *= 0.5;
      side = 1;
    }
    if (fabs(b - a) < ws->o->locate_tol) {
      ok = 1;
      break;
    }
  }
  double frac = (ga0 != gb0) ? ga0 / (ga0 - gb0) : 0.5;
  for (int i = 0; i < N; i++) zev[i] = za[i] + frac * (zb[i] - za[i]);
  free(mem);
  return ok;
}

/* Critical frequency at an event point: the complex eigenvalue closest to
 * the imaginary axis (Hopf: its |Im|) or to the unit circle (NS: its angle). */
static double critical_omega(cont_ws *ws, const double *zev, cont_event_kind kind) {
  if (run_test(ws, zev) != 0) return NAN;
  double best = INFINITY, om = 0.0;
  for (int i = 0; i < ws->pb->neig; i++) {
    if (ws->wi[i] == 0.0) continue;
    double d = (kind == CONT_EV_NS) ? fabs(hypot(ws->wr[i], ws->wi[i]) - 1.0) : fabs(ws->wr[i]);
    if (d < best) {
      best = d;
      om = (kind == CONT_EV_NS) ? fabs(atan2(ws->wi[i], ws->wr[i])) : fabs(ws->wi[i]);
    }
  }
  return om;
}

/* Compare points k and k+1 of b (reached from zk with tangent tk and step h)
 * and record the events between them. */
int cont_detect_events(cont_ws *ws, cont_branch *b, const double *zk, const double *tk, const double *zk1,
                         double h) {
  int k = b->np - 2, N = ws->N;
  double *zev = malloc(sizeof(double) * (size_t)N);
  if (!zev) return -1;
  int rc = 0, fold = 0;
  /* fold: lam-component of the tangent changes sign */
  if (sgn(b->tlam[k]) != sgn(b->tlam[k + 1]) && b->tlam[k] != 0.0) {
    fold = 1;
    int loc = locate(ws, zk, zk1, tk, h, b->tlam[k], b->tlam[k + 1], TF_FOLD, zev);
    rc = cont_branch_add_event(b, CONT_EV_FOLD, k, zev, zev[ws->n] / ws->w, 0.0, loc);
  }
  if (rc == 0 && b->neig > 0) {
    int m = b->neig;
    const double *wr0 = b->wr + (size_t)k * (size_t)m, *wi0 = b->wi + (size_t)k * (size_t)m;
    const double *wr1 = wr0 + m, *wi1 = wi0 + m;
    double v0[TF_COUNT], v1[TF_COUNT];
    spectrum_tests(ws->pb->spectrum, m, wr0, wi0, v0);
    spectrum_tests(ws->pb->spectrum, m, wr1, wi1, v1);
    /* real eigenvalue through 0 / multiplier through +1: part of the fold if one lies here */
    if (!fold && sgn(v0[TF_REAL]) != sgn(v1[TF_REAL]) && b->nunst[k] != b->nunst[k + 1]) {
      int loc = locate(ws, zk, zk1, tk, h, v0[TF_REAL], v1[TF_REAL], TF_REAL, zev);
      rc = cont_branch_add_event(b, CONT_EV_BRANCH, k, zev, zev[ws->n] / ws->w, 0.0, loc);
    }
    /* complex pair through the axis / circle: the unstable complex count changes */
    double tol = ws->o->stab_tol;
    int c0 = unstable_complex(ws->pb->spectrum, m, wr0, wi0, tol);
    int c1 = unstable_complex(ws->pb->spectrum, m, wr1, wi1, tol);
    if (rc == 0 && sgn(v0[TF_CPLX]) != sgn(v1[TF_CPLX]) && c0 != c1) {
      cont_event_kind kind = (ws->pb->spectrum == CONT_SPEC_FLOQUET) ? CONT_EV_NS : CONT_EV_HOPF;
      int loc = locate(ws, zk, zk1, tk, h, v0[TF_CPLX], v1[TF_CPLX], TF_CPLX, zev);
      rc = cont_branch_add_event(b, kind, k, zev, zev[ws->n] / ws->w, critical_omega(ws, zev, kind), loc);
    }
    if (rc == 0 && ws->pb->spectrum == CONT_SPEC_FLOQUET && sgn(v0[TF_PD]) != sgn(v1[TF_PD])) {
      int loc = locate(ws, zk, zk1, tk, h, v0[TF_PD], v1[TF_PD], TF_PD, zev);
      rc = cont_branch_add_event(b, CONT_EV_PD, k, zev, zev[ws->n] / ws->w, 0.0, loc);
    }
  }
  free(zev);
  return rc;
}
