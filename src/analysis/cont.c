/* cont.c: pseudo-arclength continuation with fold and bifurcation detection.
 *
 * Internally the extended unknown is z = (x, w lam) with w = lam_weight, so
 * the arclength norm is plain Euclidean in z.  Predictor: z + ds t.
 * Corrector: Newton on [F(z); t.(z - z_pred)] = 0 (the bordered system).
 * Tangent at a new point: [F_z; t_prev] t = (0, ..., 0, 1), normalised, which
 * keeps the orientation.  Test functions for events (signs compared between
 * successive points, roots located by an Illinois iteration on the step):
 *   fold:                lam-component of the tangent
 *   real crossing:       prod(lambda_i)       / prod(m_i - 1)
 *   Hopf / NS:           prod_{i<j}(l_i+l_j)  / prod_{i<j}(m_i m_j - 1)
 *   period doubling:     prod(m_i + 1)
 * Here: the options, the corrector and the tracing; the branch storage, the
 * test functions and the event location are in cont_branch.c. */
#include "cont.h"
#include "cont_int.h"

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "log.h"

void cont_opts_default(cont_opts *o) {
  o->ds0 = 1e-2;
  o->ds_min = 1e-8;
  o->ds_max = 5e-2;
  o->lam_min = -1e300;
  o->lam_max = 1e300;
  o->max_points = 2000;
  o->dir = 1;
  o->newton_max = 8;
  o->newton_fast = 3;
  o->tol = 1e-10;
  o->max_turn = 0.3;
  o->fd_rel = 1e-7;
  o->lam_weight = 1.0;
  o->stab_tol = 1e-9;
  o->locate = 1;
  o->locate_tol = 1e-9;
  o->detect_loop = 1;
  o->chord = 0;
  o->turn_target = 0.0;
}

const char *cont_event_name(cont_event_kind k) {
  switch (k) {
    case CONT_EV_FOLD: return "fold";
    case CONT_EV_BRANCH: return "branch point";
    case CONT_EV_HOPF: return "Hopf";
    case CONT_EV_NS: return "Neimark-Sacker";
    case CONT_EV_PD: return "period doubling";
  }
  return "?";
}

const char *cont_stop_name(cont_stop s) {
  switch (s) {
    case CONT_STOP_BOUND: return "bound";
    case CONT_STOP_MAXPTS: return "max points";
    case CONT_STOP_LOOP: return "closed loop";
    case CONT_STOP_FAIL: return "step failure";
  }
  return "?";
}

int cont_classify(cont_spectrum sp, int neig, const double *wr, const double *wi, double tol, int *nunst) {
  int nu = 0, marginal = 0;
  for (int i = 0; i < neig; i++) {
    double g = (sp == CONT_SPEC_FLOQUET) ? hypot(wr[i], wi[i]) - 1.0 : wr[i];
    if (g > tol)
      nu++;
    else if (g >= -tol)
      marginal++;
  }
  if (nunst) *nunst = nu;
  if (nu > 0) return -1;
  return marginal ? 0 : 1;
}


/* ---- evaluation (the workspace cont_ws is in cont_int.h) --------------- */

static int eval_res(cont_ws *ws, const double *z, double *F) {
  ws->nres++;
  return ws->pb->res(ws->pb->user, z, z[ws->n] / ws->w, F);
}

int cont_jac_fd(const cont_problem *pb, const double *x, double lam, double rel, double *J) {
  int n = pb->n, N = n + 1;
  double *buf = malloc(sizeof(double) * (size_t)(3 * n + 1));
  if (!buf) return -1;
  double *F0 = buf, *F1 = buf + n, *xp = buf + 2 * n;
  int rc = pb->res(pb->user, x, lam, F0);
  if (rc != 0) goto done;
  memcpy(xp, x, sizeof(double) * (size_t)n);
  for (int j = 0; j < N; j++) {
    double base = (j < n) ? x[j] : lam;
    double h = rel * (1.0 + fabs(base));
    if (j < n) {
      xp[j] = base + h;
      rc = pb->res(pb->user, xp, lam, F1);
      xp[j] = base;
    } else {
      rc = pb->res(pb->user, xp, lam + h, F1);
    }
    if (rc != 0) goto done;
    for (int i = 0; i < n; i++) J[i * N + j] = (F1[i] - F0[i]) / h;
  }
done:
  free(buf);
  return rc;
}

/* Jacobian (unscaled, into ws->J) and residual (into ws->F) at z. */
static int eval_jac(cont_ws *ws, const double *z) {
  const cont_problem *pb = ws->pb;
  double lam = z[ws->n] / ws->w;
  ws->njac++;
  if (pb->jac) {
    int fw = 0;
    int rc = pb->jac(pb->user, z, lam, ws->J, ws->F, &fw);
    if (rc != 0) return rc;
    if (!fw) return eval_res(ws, z, ws->F);
    ws->nres++;
    return 0;
  }
  ws->nres += ws->n + 2;
  int rc = cont_jac_fd(pb, z, lam, ws->o->fd_rel, ws->J);
  if (rc != 0) return rc;
  return eval_res(ws, z, ws->F);
}

static double norm_inf(int n, const double *v) {
  double m = 0.0;
  for (int i = 0; i < n; i++)
    if (fabs(v[i]) > m || isnan(v[i])) m = isnan(v[i]) ? INFINITY : fabs(v[i]);
  return m;
}

/* bordered matrix [F_x, F_lam/w; t] into ws->A */
static void build_bordered(cont_ws *ws, const double *t) {
  int n = ws->n, N = ws->N;
  for (int i = 0; i < n; i++) {
    for (int j = 0; j < n; j++) ws->A[i * N + j] = ws->J[i * N + j];
    ws->A[i * N + n] = ws->J[i * N + n] / ws->w;
  }
  for (int j = 0; j < N; j++) ws->A[n * N + j] = t[j];
}

/* Unit tangent at the point whose Jacobian is in ws->J, oriented by tprev:
 * solve [F_z; tprev] tn = e_N.  Returns 0 or -1 (singular). */
int cont_tangent(cont_ws *ws, const double *tprev, double *tn) {
  int N = ws->N;
  build_bordered(ws, tprev);
  for (int i = 0; i < N; i++) tn[i] = 0.0;
  tn[N - 1] = 1.0;
  if (la_solve(N, ws->A, tn) != 0) return -1;
  double nn = 0.0;
  for (int i = 0; i < N; i++) nn += tn[i] * tn[i];
  nn = sqrt(nn);
  if (!(nn > 0.0) || !isfinite(nn)) return -1;
  for (int i = 0; i < N; i++) tn[i] /= nn;
  return 0;
}

/* Broyden's rank-one update of ws->J (unscaled) from the step z - zo and
 * the residual change F - Fo: superlinear convergence without Jacobians
 * (systems up to 63 unknowns; larger ones iterate on the plain chord). */
static void broyden(cont_ws *ws, const double *z) {
  int n = ws->n, N = ws->N;
  double dx[64], dd = 0.0;
  if (N > 64) return;
  for (int j = 0; j < N; j++) {
    dx[j] = (z[j] - ws->zo[j]) / (j == n ? ws->w : 1.0);
    dd += dx[j] * dx[j];
  }
  if (!(dd > 0.0)) return;
  for (int i = 0; i < n; i++) {
    double r = ws->F[i] - ws->Fo[i];
    for (int j = 0; j < N; j++) r -= ws->J[i * N + j] * dx[j];
    for (int j = 0; j < N; j++) ws->J[i * N + j] += r * dx[j] / dd;
  }
}

/* Corrector: from zp, Newton on [F(z); t.(z - zp)] = 0.  On success z holds
 * the point, ws->J/ws->F its Jacobian and residual, *iters the count.  In
 * chord mode the Jacobian of the last evaluated point is carried on with
 * Broyden updates while F contracts at least 4x per iteration (only F is
 * evaluated), evaluated afresh when it does not, and once more at the
 * converged point (its tangent and the next step start from it). */
int cont_correct(cont_ws *ws, const double *zp, const double *t, double *z, int *iters) {
  int n = ws->n, N = ws->N, chord = ws->o->chord, fresh = !chord;
  memcpy(z, zp, sizeof(double) * (size_t)N);
  double prev = INFINITY;
  for (int it = 0; it <= ws->o->newton_max; it++) {
    if ((fresh ? eval_jac(ws, z) : eval_res(ws, z, ws->F)) != 0) return -1;
    double fn = norm_inf(n, ws->F);
    if (!isfinite(fn)) return -1;
    if (fn <= ws->o->tol) {
      /* the tangent and the next step need the Jacobian here */
      if (!fresh && eval_jac(ws, z) != 0) return -1;
      *iters = it;
      return 0;
    }
    /* diverging: give up early so the step gets shortened */
    if (it >= 2 && fn > 2.0 * prev) return -1;
    if (chord && !fresh && it > 0) broyden(ws, z);
    fresh = !chord || fn > 0.25 * prev;
    prev = fn;
    if (it == ws->o->newton_max) break;
    if (chord) {
      memcpy(ws->zo, z, sizeof(double) * (size_t)N);
      memcpy(ws->Fo, ws->F, sizeof(double) * (size_t)n);
    }
    build_bordered(ws, t);
    double border = 0.0;
    for (int j = 0; j < N; j++) border += t[j] * (z[j] - zp[j]);
    for (int i = 0; i < n; i++) ws->r[i] = ws->F[i];
    ws->r[n] = border;
    if (la_solve(N, ws->A, ws->r) != 0) return -1;
    for (int j = 0; j < N; j++) z[j] -= ws->r[j];
  }
  return -1;
}

/* Newton at fixed lam (z[n] held): F_x dx = F. */
static int newton_fixed(cont_ws *ws, double *z, int *iters) {
  int n = ws->n, N = ws->N;
  double prev = INFINITY;
  for (int it = 0; it <= ws->o->newton_max; it++) {
    if (eval_jac(ws, z) != 0) return -1;
    double fn = norm_inf(n, ws->F);
    if (!isfinite(fn)) return -1;
    if (fn <= ws->o->tol) {
      if (iters) *iters = it;
      return 0;
    }
    if (it >= 3 && fn > 2.0 * prev) return -1;
    prev = fn;
    if (it == ws->o->newton_max) break;
    for (int i = 0; i < n; i++)
      for (int j = 0; j < n; j++) ws->A[i * n + j] = ws->J[i * N + j];
    memcpy(ws->r, ws->F, sizeof(double) * (size_t)n);
    if (la_solve(n, ws->A, ws->r) != 0) return -1;
    for (int j = 0; j < n; j++) z[j] -= ws->r[j];
  }
  return -1;
}

static int ws_init(cont_ws *ws, const cont_problem *pb, const cont_opts *o) {
  memset(ws, 0, sizeof(*ws));
  ws->pb = pb;
  ws->o = o;
  ws->n = pb->n;
  ws->N = pb->n + 1;
  ws->w = (o->lam_weight > 0.0) ? o->lam_weight : 1.0;
  size_t n = (size_t)pb->n, N = n + 1;
  size_t ne = (size_t)(pb->neig > 0 ? pb->neig : 1), na = (size_t)(pb->naux > 0 ? pb->naux : 1);
  ws->J = malloc(sizeof(double) * (n * N + N * N + N + n + n + N + 2 * ne + na + N + n));
  if (!ws->J) return -1;
  ws->A = ws->J + n * N;
  ws->r = ws->A + N * N;
  ws->F = ws->r + N;
  ws->x = ws->F + n;
  ws->zt = ws->x + n;
  ws->wr = ws->zt + N;
  ws->wi = ws->wr + ne;
  ws->aux = ws->wi + ne;
  ws->zo = ws->aux + na;
  ws->Fo = ws->zo + N;
  return 0;
}

static void ws_free(cont_ws *ws) { free(ws->J); }

int cont_newton(const cont_problem *pb, const cont_opts *o, double *x, double lam, int *iters,
                char *err, size_t errsz) {
  cont_ws ws;
  if (ws_init(&ws, pb, o) != 0) {
    cp_errf(err, errsz, "cont_newton: out of memory");
    return -1;
  }
  double *z = malloc(sizeof(double) * (size_t)ws.N);
  if (!z) {
    ws_free(&ws);
    cp_errf(err, errsz, "cont_newton: out of memory");
    return -1;
  }
  memcpy(z, x, sizeof(double) * (size_t)pb->n);
  z[pb->n] = ws.w * lam;
  int rc = newton_fixed(&ws, z, iters);
  if (rc == 0)
    memcpy(x, z, sizeof(double) * (size_t)pb->n);
  else
    cp_errf(err, errsz, "cont_newton: no convergence to %.3g in %d iterations at lam=%.6g (|F|=%.3g)",
            o->tol, o->newton_max, lam, norm_inf(pb->n, ws.F));
  free(z);
  ws_free(&ws);
  return rc;
}

/* ---- tracing ------------------------------------------------------------ */

/* Trace from the converged z0 (ws->J holds its Jacobian) in direction dir
 * into b (which receives z0 as its first point).  Returns 0, -1 on memory or
 * test-callback failure. */
static int trace_dir(cont_ws *ws, const double *z0, const double *J0, int dir, cont_branch *b, cont_stop *stop) {
  const cont_opts *o = ws->o;
  int n = ws->n, N = ws->N;
  size_t nJ = (size_t)n * (size_t)N;
  double *mem = malloc(sizeof(double) * ((size_t)(7 * N) + 2 * nJ));
  if (!mem) return -1;
  /* chord mode: the Jacobians at the last two points, extrapolated to the
   * predicted one (the corrector then contracts at O(ds^2), not O(ds)) */
  double *Jk = mem + 7 * N, *Jk1 = Jk + nJ;
  double *z = mem, *t = mem + N, *zp = mem + 2 * N, *zn = mem + 3 * N, *tn = mem + 4 * N, *t0 = mem + 5 * N;
  double *curv = mem + 6 * N; /* chord mode: dt/ds from the last two tangents (second-order predictor) */
  double ds_last = 0.0;
  int rc = 0;
  memcpy(z, z0, sizeof(double) * (size_t)N);
  memcpy(ws->J, J0, sizeof(double) * nJ);

  /* initial tangent: border with the lam direction; fall back to each x axis */
  for (int i = 0; i < N; i++) zp[i] = 0.0;
  zp[n] = 1.0;
  int ok = (cont_tangent(ws, zp, t) == 0);
  for (int j = 0; !ok && j < n; j++) {
    for (int i = 0; i < N; i++) zp[i] = (i == j) ? 1.0 : 0.0;
    memcpy(ws->J, J0, sizeof(double) * nJ);
    ok = (cont_tangent(ws, zp, t) == 0);
  }
  if (!ok) {
    *stop = CONT_STOP_FAIL;
    free(mem);
    return 0;
  }
  if ((t[n] < 0.0) != (dir < 0))
    for (int i = 0; i < N; i++) t[i] = -t[i];
  memcpy(t0, t, sizeof(double) * (size_t)N);
  memcpy(Jk, J0, sizeof(double) * nJ);
  if (cont_branch_push(ws, b, z, t[n]) != 0) {
    free(mem);
    return -1;
  }

  double ds = o->ds0, wlo = ws->w * o->lam_min, whi = ws->w * o->lam_max;
  *stop = CONT_STOP_MAXPTS;
  while (b->np < o->max_points) {
    int it = 0;
    for (int i = 0; i < N; i++) zp[i] = z[i] + ds * t[i];
    if (o->chord && ds_last > 0.0) {
      for (int i = 0; i < N; i++) zp[i] += 0.5 * ds * ds * curv[i];
      for (size_t i = 0; i < nJ; i++) ws->J[i] = Jk[i] + (ds / ds_last) * (Jk[i] - Jk1[i]);
    } else if (o->chord) {
      memcpy(ws->J, Jk, sizeof(double) * nJ);
    }
    int cr = cont_correct(ws, zp, t, zn, &it);
    if (cr == 0) cr = cont_tangent(ws, t, tn);
    if (cr == 0) {
      double dot = 0.0;
      for (int i = 0; i < N; i++) dot += t[i] * tn[i];
      if (dot < cos(o->max_turn) && ds > o->ds_min * 2.0) cr = -1;
    }
    if (cr != 0) {
      ds *= 0.5;
      if (ds < o->ds_min) {
        *stop = CONT_STOP_FAIL;
        break;
      }
      continue;
    }
    /* left the parameter window: finish on the bound */
    if (zn[n] < wlo || zn[n] > whi) {
      double bound = (zn[n] < wlo) ? wlo : whi;
      double fr = (bound - z[n]) / (zn[n] - z[n]);
      if (fabs(z[n] - bound) > 1e-14 * (1.0 + fabs(bound))) {
        for (int i = 0; i < N; i++) zp[i] = z[i] + fr * (zn[i] - z[i]);
        zp[n] = bound;
        if (newton_fixed(ws, zp, &it) == 0 && cont_tangent(ws, t, tn) == 0) {
          rc = cont_branch_push(ws, b, zp, tn[n]);
          if (rc == 0) rc = cont_detect_events(ws, b, z, t, zp, fr * ds);
        }
      }
      *stop = CONT_STOP_BOUND;
      break;
    }
    /* the converged point's own Jacobian, before events overwrite ws->J */
    memcpy(Jk1, Jk, sizeof(double) * nJ);
    memcpy(Jk, ws->J, sizeof(double) * nJ);
    rc = cont_branch_push(ws, b, zn, tn[n]);
    if (rc == 0) rc = cont_detect_events(ws, b, z, t, zn, ds);
    if (rc != 0) break;
    /* closed curve: back near the start, heading the same way */
    if (o->detect_loop && b->np > 4) {
      double d = 0.0, dot = 0.0;
      for (int i = 0; i < N; i++) {
        d += (zn[i] - z0[i]) * (zn[i] - z0[i]);
        dot += tn[i] * t0[i];
      }
      if (sqrt(d) < 0.75 * ds && dot > 0.9 && b->s[b->np - 1] > 4.0 * ds) {
        *stop = CONT_STOP_LOOP;
        break;
      }
    }
    double grow = 1.0, ds_taken = ds;
    if (it <= o->newton_fast)
      grow = 1.5;
    else if (it >= o->newton_max - 1)
      grow = 0.7;
    if (o->turn_target > 0.0) {
      /* curvature: aim at turn_target between successive tangents */
      double dot = 0.0;
      for (int i = 0; i < N; i++) dot += t[i] * tn[i];
      double ang = acos(fmax(-1.0, fmin(1.0, dot)));
      grow = fmin(grow, ang > 0.0 ? fmax(0.5, fmin(2.0, o->turn_target / ang)) : 2.0);
    }
    if (grow > 1.0)
      ds = fmin(grow * ds, o->ds_max);
    else if (grow < 1.0)
      ds = fmax(grow * ds, o->ds_min);
    for (int i = 0; i < N; i++) curv[i] = (tn[i] - t[i]) / ds_taken;
    ds_last = ds_taken;
    memcpy(z, zn, sizeof(double) * (size_t)N);
    memcpy(t, tn, sizeof(double) * (size_t)N);
  }
  free(mem);
  return rc;
}

/* Join the reverse of bb (its first point = start) with bf into a new branch. */
static cont_branch *join(const cont_problem *pb, const cont_branch *bb, const cont_branch *bf) {
  cont_branch *b = cont_branch_new(pb);
  if (!b) return NULL;
  int nb = bb->np, nf = bf->np, n = b->n, ne = b->neig, na = b->naux;
  if (cont_branch_reserve(b, nb + nf - 1) != 0) {
    cont_branch_destroy(b);
    return NULL;
  }
  int k = 0;
  for (int src = 0; src < 2; src++) {
    const cont_branch *s = src ? bf : bb;
    int cnt = src ? nf - 1 : nb;
    for (int j = 0; j < cnt; j++, k++) {
      int i = src ? j + 1 : nb - 1 - j;
      b->lam[k] = s->lam[i];
      memcpy(b->x + (size_t)k * (size_t)n, s->x + (size_t)i * (size_t)n, sizeof(double) * (size_t)n);
      b->tlam[k] = src ? s->tlam[i] : -s->tlam[i];
      b->nunst[k] = s->nunst[i];
      b->stable[k] = s->stable[i];
      if (ne) {
        memcpy(b->wr + (size_t)k * (size_t)ne, s->wr + (size_t)i * (size_t)ne, sizeof(double) * (size_t)ne);
        memcpy(b->wi + (size_t)k * (size_t)ne, s->wi + (size_t)i * (size_t)ne, sizeof(double) * (size_t)ne);
      }
      if (na) memcpy(b->aux + (size_t)k * (size_t)na, s->aux + (size_t)i * (size_t)na, sizeof(double) * (size_t)na);
      b->s[k] = (k == 0) ? 0.0 : b->s[k - 1] + fabs(s->s[i] - s->s[src ? i - 1 : i + 1]);
    }
  }
  b->np = k;
  /* events: backward ones reversed and re-indexed, then forward ones shifted */
  for (int e = bb->nev - 1; e >= 0; e--) {
    const cont_event *ev = &bb->ev[e];
    if (cont_branch_add_event(b, ev->kind, nb - 2 - ev->index, ev->x, ev->lam, ev->omega, ev->located) != 0) {
      cont_branch_destroy(b);
      return NULL;
    }
  }
  for (int e = 0; e < bf->nev; e++) {
    const cont_event *ev = &bf->ev[e];
    if (cont_branch_add_event(b, ev->kind, ev->index + nb - 1, ev->x, ev->lam, ev->omega, ev->located) != 0) {
      cont_branch_destroy(b);
      return NULL;
    }
  }
  b->stop[0] = bb->stop[0];
  b->stop[1] = bf->stop[0];
  return b;
}

int cont_trace(const cont_problem *pb, const cont_opts *o, const double *x0, double lam0,
               cont_branch **out, char *err, size_t errsz) {
  *out = NULL;
  if (!pb || !pb->res || pb->n < 1) {
    cp_errf(err, errsz, "cont_trace: invalid problem");
    return -1;
  }
  cont_ws ws;
  if (ws_init(&ws, pb, o) != 0) {
    cp_errf(err, errsz, "cont_trace: out of memory");
    return -1;
  }
  int n = pb->n, N = n + 1, rc = -1;
  size_t nJ = (size_t)n * (size_t)N;
  cont_branch *bf = NULL, *bb = NULL;
  double *z0 = malloc(sizeof(double) * ((size_t)N + nJ));
  if (!z0) {
    cp_errf(err, errsz, "cont_trace: out of memory");
    goto done;
  }
  double *J0 = z0 + N;
  memcpy(z0, x0, sizeof(double) * (size_t)n);
  z0[n] = ws.w * lam0;
  int it = 0;
  if (newton_fixed(&ws, z0, &it) != 0) {
    cp_errf(err, errsz, "cont_trace: first point does not converge at lam=%.6g (|F|=%.3g)", lam0,
            norm_inf(n, ws.F));
    goto done;
  }
  memcpy(J0, ws.J, sizeof(double) * nJ);

  bf = cont_branch_new(pb);
  if (!bf) {
    cp_errf(err, errsz, "cont_trace: out of memory");
    goto done;
  }
  int d0 = (o->dir < 0) ? -1 : 1;
  if (trace_dir(&ws, z0, J0, d0, bf, &bf->stop[0]) != 0) {
    cp_errf(err, errsz, "cont_trace: out of memory or test callback failed near lam=%.6g",
            bf->np ? bf->lam[bf->np - 1] : lam0);
    goto done;
  }
  if (o->dir == 0 && bf->stop[0] != CONT_STOP_LOOP) {
    bb = cont_branch_new(pb);
    if (!bb || trace_dir(&ws, z0, J0, -1, bb, &bb->stop[0]) != 0) {
      cp_errf(err, errsz, "cont_trace: out of memory or test callback failed (backward)");
      goto done;
    }
    cont_branch *j = join(pb, bb, bf);
    if (!j) {
      cp_errf(err, errsz, "cont_trace: out of memory joining the two directions");
      goto done;
    }
    cont_branch_destroy(bf);
    bf = j;
  } else {
    bf->stop[1] = bf->stop[0];
  }
  bf->nres = ws.nres;
  bf->njac = ws.njac;
  bf->ntest = ws.ntest;
  *out = bf;
  bf = NULL;
  rc = 0;
done:
  cont_branch_destroy(bf);
  cont_branch_destroy(bb);
  free(z0);
  ws_free(&ws);
  return rc;
}
