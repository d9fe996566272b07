/* sweep.c: up- and down-sweeps of the full equations in time, steady state
 * by convergence of the Poincare section, state carried over in sigma1. */
#include "sweep.h"

#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "linalg.h"
#include "log.h"

void sweep_opts_default(sweep_opts *o) {
  o->sigma1_min = -0.1;
  o->sigma1_max = 0.1;
  o->npoints = 101;
  o->tol = 1e-8;
  o->min_periods = 3;
  o->max_periods = 3000;
  o->window = 50;
  o->window_decay = 0.9;
  o->envelope = 20;
  o->newton = 1;
  o->certify = 1;
}

void sweep_destroy(sweep_result *r) {
  if (!r) return;
  free(r->sigma1);
  free(r->y);
  free(r->amp_xi);
  free(r->amp_th);
  free(r->ptp_xi);
  free(r->ptp_th);
  free(r->max_mult);
  free(r->periods);
  free(r->converged);
  free(r);
}

static sweep_result *alloc_result(int n) {
  sweep_result *r = calloc(1, sizeof(*r));
  if (!r) return NULL;
  size_t m = (size_t)n;
  r->n = n;
  r->sigma1 = malloc(sizeof(double) * m);
  r->y = malloc(sizeof(double) * m * 4);
  r->amp_xi = malloc(sizeof(double) * m);
  r->amp_th = malloc(sizeof(double) * m);
  r->ptp_xi = malloc(sizeof(double) * m);
  r->ptp_th = malloc(sizeof(double) * m);
  r->max_mult = malloc(sizeof(double) * m);
  r->periods = malloc(sizeof(int) * m);
  r->converged = malloc(sizeof(int) * m);
  if (!r->sigma1 || !r->y || !r->amp_xi || !r->amp_th || !r->ptp_xi || !r->ptp_th || !r->max_mult || !r->periods ||
      !r->converged) {
    sweep_destroy(r);
    return NULL;
  }
  return r;
}

/* ---- the linear-regime certificate (docs/theory.md §4, sweeps) ----------
 * A stable orbit y* found by Newton at the start of a sigma1 value is the
 * candidate the section iterates y_k should approach.  Near y* the section
 * map is y* + M e + R(e) (M: monodromy, e = y - y*, spectral radius rho < 1).
 * With r = (1 + rho)/2 and P solving the discrete Lyapunov equation
 * (M/r)^T P (M/r) - P = -I, |M e|_P <= lam |e|_P with
 * lam = r (1 - 1/lambda_max(P))^(1/2) < 1 (the scaling keeps lam near rho
 * for a non-normal M, where the plain equation's bound is near 1).  If the measured remainder
 * R_k = e_k - M e_{k-1} satisfies |R_k|_P <= (1 - lam)/2 |e_{k-1}|_P, the
 * map contracts by at least (1 + lam)/2 there; a quadratic remainder (C |e|^2)
 * keeps that true on the whole P-ball the iterates then stay in, so they
 * converge to y*.  Asked on two successive steps, it stands in for the
 * iterations that would otherwise run until the steps are 1e-3 small. */
typedef struct {
  int ok;             /* a candidate is held */
  double y[4], M[16]; /* the stable orbit and its monodromy */
  double P[16], lam;  /* Lyapunov matrix and the P-norm contraction */
  int passed;         /* consecutive steps that passed */
  int have_dy;        /* dy: the orbit's slope dy0/dsigma1 = -(M - I)^-1 dy(2 pi)/dp */
  double dy[4];
} sweep_cand;

static double pnorm(const double P[16], const double e[4]) {
  double v = 0.0;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) v += e[i] * P[i * 4 + j] * e[j];
  return sqrt(fmax(v, 0.0));
}

/* P of the scaled Lyapunov equation as a 16 x 16 solve (vec P), symmetrised;
 * lam as above.  rho: M's spectral radius.  Returns 0, or -1 when the solve
 * fails or lam is not below 1. */
static int cand_lyapunov(sweep_cand *c, double rho) {
  double A[256], b[16], rs = 0.5 * (1.0 + rho), q = 1.0 / (rs * rs);
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      int r = i * 4 + j; /* equation (i, j): sum_kl M_ki P_kl M_lj / rs^2 - P_ij = -delta_ij */
      for (int k = 0; k < 4; k++)
        for (int l = 0; l < 4; l++) A[r * 16 + k * 4 + l] = q * c->M[k * 4 + i] * c->M[l * 4 + j];
      A[r * 16 + r] -= 1.0;
      b[r] = i == j ? -1.0 : 0.0;
    }
  if (la_solve(16, A, b) != 0) return -1;
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) c->P[i * 4 + j] = 0.5 * (b[i * 4 + j] + b[j * 4 + i]);
  double wr[4], wi[4], pmax = 0.0, pmin = INFINITY;
  if (la_eig(4, c->P, wr, wi) != 0) return -1;
  for (int i = 0; i < 4; i++) pmax = fmax(pmax, wr[i]), pmin = fmin(pmin, wr[i]);
  if (!(pmin > 0.0) || !(pmax >= 1.0) || !isfinite(pmax)) return -1;
  c->lam = rs * sqrt(1.0 - 1.0 / pmax);
  return c->lam < 1.0 ? 0 : -1;
}

/* Newton from y at p (quasi-Newton from Mg, a guess of the monodromy
 * matrix, when not NULL): the candidate, when the orbit is stable. */
static void cand_find(shooter *s, double p, const double y[4], const double *Mg, sweep_cand *c) {
  shoot_orbit orb;
  char e2[256];
  double dp[4] = {NAN, NAN, NAN, NAN}, A[16];
  c->ok = c->passed = c->have_dy = 0;
  memcpy(c->y, y, sizeof c->y);
  if ((Mg ? shoot_orbit_refine(s, p, c->y, Mg, &orb, dp, e2, sizeof e2)
          : shoot_orbit_solve(s, p, c->y, &orb, e2, sizeof e2)) != 0 ||
      orb.stable != 1)
    return;
  memcpy(c->M, orb.M, sizeof c->M);
  for (int i = 0; i < 16; i++) A[i] = orb.M[i] - (i % 5 == 0 ? 1.0 : 0.0);
  for (int i = 0; i < 4; i++) c->dy[i] = -dp[i];
  c->have_dy = isfinite(dp[0]) && la_solve(4, A, c->dy) == 0;
  double rho = 0.0;
  for (int i = 0; i < 4; i++) rho = fmax(rho, hypot(orb.mult_re[i], orb.mult_im[i]));
  c->ok = rho < 1.0 && cand_lyapunov(c, rho) == 0;
}

/* One section step y0 -> y1: 1 when it is the second passing step in a row. */
static int cand_step(sweep_cand *c, const double y0[4], const double y1[4]) {
  double e0[4], r[4];
  for (int i = 0; i < 4; i++) e0[i] = y0[i] - c->y[i];
  for (int i = 0; i < 4; i++) {
    r[i] = y1[i] - c->y[i];
    for (int j = 0; j < 4; j++) r[i] -= c->M[i * 4 + j] * e0[j];
  }
  double n0 = pnorm(c->P, e0);
  c->passed = n0 > 0.0 && pnorm(c->P, r) <= 0.5 * (1.0 - c->lam) * n0 ? c->passed + 1 : 0;
  return c->passed >= 2;
}

int sweep_run(shooter *s, const sweep_opts *o, int dir, const double *y_start, sweep_result **out, char *err,
              size_t errsz) {
  *out = NULL;
  int n = o->npoints >= 2 ? o->npoints : 2;
  sweep_result *r = alloc_result(n);
  if (!r) {
    cp_errf(err, errsz, "sweep_run: out of memory");
    return -1;
  }
  r->dir = dir < 0 ? -1 : 1;
  double t0 = cp_now(), y[4], yn[4];
  sweep_cand pc[2] = {{0}, {0}}; /* the last two candidates */
  for (int i = 0; i < n; i++) {
    int k = (r->dir > 0) ? i : n - 1 - i;
    double sig = o->sigma1_min + (o->sigma1_max - o->sigma1_min) * k / (n - 1), p = 1.0 + sig;
    r->sigma1[i] = sig;
    if (i == 0) {
      if (y_start)
        memcpy(y, y_start, sizeof y);
      else
        shoot_linear_guess(shoot_params(s), p, y);
    }
    /* iterate the Poincare map until the section point settles, or until
     * it plainly circles instead: twice in a row, over `window` periods the
     * largest step between section points is no smaller than over the
     * window before and the points went round (net displacement under half
     * the path): an invariant circle of the section, modulated motion.  A
     * transient that first grows, or drifts past a fold's ghost (steps
     * flat, but going one way), is let run. */
    int per = 0, conv = 0, unsettled = 0, flat = 0, tried = 0;
    double wmax = 0.0, wmax_prev = INFINITY, path = 0.0, ystart[4];
    memcpy(ystart, y, sizeof ystart);
    /* the stable orbit Newton finds from the carried state, or extrapolated
     * from the last two settled orbits (their states and, where known, their
     * slopes in sigma1: cubic Hermite), quasi-Newton from their monodromy
     * matrices extrapolated: where the iterates should go, taken once they
     * are certified to (above) */
    sweep_cand cand = {0};
    if (o->newton && o->certify) {
      double yg[4], Mg[16], h = sig - r->sigma1[i > 0 ? i - 1 : 0];
      memcpy(yg, y, sizeof yg);
      int line = i >= 2 && r->converged[i - 1] && r->converged[i - 2] && pc[0].ok && pc[1].ok;
      if (line) {
        const double *y1 = r->y + 4 * (i - 1), *y0 = r->y + 4 * (i - 2);
        for (int j = 0; j < 4; j++)
          yg[j] = pc[0].have_dy && pc[1].have_dy
                      ? 5.0 * y0[j] + 2.0 * h * pc[1].dy[j] - 4.0 * y1[j] + 4.0 * h * pc[0].dy[j]
                      : 2.0 * y1[j] - y0[j];
        for (int j = 0; j < 16; j++) Mg[j] = 2.0 * pc[0].M[j] - pc[1].M[j];
      }
      cand_find(s, p, yg, line ? Mg : NULL, &cand);
    }
    pc[1] = pc[0];
    pc[0] = cand;
    while (per < o->max_periods) {
      if (shoot_flow(s, p, y, yn, NULL, NULL, NULL, err, errsz) != 0) {
        sweep_destroy(r);
        return -1;
      }
      per++;
      double d = 0.0, sc = 0.0;
      for (int j = 0; j < 4; j++) {
        d = fmax(d, fabs(yn[j] - y[j]));
        sc = fmax(sc, fabs(yn[j]));
      }
      int certified = cand.ok && cand_step(&cand, y, yn);
      memcpy(y, yn, sizeof y);
      if (certified && per >= o->min_periods) {
        memcpy(y, cand.y, sizeof y);
        conv = 1;
        break;
      }
      if (per >= o->min_periods && d <= o->tol * (sc + 1e-6)) {
        conv = 1;
        break;
      }
      /* close to a fixed point of the section: Newton on the periodic orbit
       * from here; taken when it converges nearby (within 100 section
       * steps: the map contracts no slower than 0.99) to a stable orbit,
       * which is where these iterations were heading */
      if (o->newton && !tried && per >= o->min_periods && d <= 1e-3 * (sc + 1e-6)) {
        double ys[4], dist = 0.0;
        char e2[256];
        shoot_orbit orb;
        tried = 1;
        memcpy(ys, y, sizeof ys);
        if (shoot_orbit_solve(s, p, ys, &orb, e2, sizeof e2) == 0 && orb.stable == 1) {
          for (int j = 0; j < 4; j++) dist = fmax(dist, fabs(ys[j] - y[j]));
          if (dist <= 100.0 * d) {
            memcpy(y, ys, sizeof y);
            conv = 1;
            break;
          }
        }
      }
      wmax = fmax(wmax, d);
      path += d;
      if (o->window > 0 && per % o->window == 0) {
        double net = 0.0;
        for (int j = 0; j < 4; j++) net = fmax(net, fabs(y[j] - ystart[j]));
        flat = wmax > o->window_decay * wmax_prev && net < 0.5 * path ? flat + 1 : 0;
        if (flat >= 2) {
          unsettled = 1;
          break;
        }
        wmax_prev = wmax;
        wmax = path = 0.0;
        memcpy(ystart, y, sizeof ystart);
      }
    }
    if (!conv)
      log_warn("analysis", "sweep: section not converged at sigma1=%.5g after %d periods%s", sig, per,
               unsettled ? " (not approaching a periodic orbit)" : "");
    /* settled: the orbit's period; not settled: the envelope of the
     * modulated motion, the largest values over `envelope` more periods
     * (the multipliers those of the last one) */
    memcpy(r->y + (size_t)i * 4, y, sizeof y);
    r->amp_xi[i] = r->amp_th[i] = r->ptp_xi[i] = r->ptp_th[i] = 0.0;
    for (int e = 0; e <= (conv ? 0 : o->envelope); e++) {
      shoot_orbit orb;
      int last = conv || e == o->envelope;
      if ((last ? shoot_describe(s, p, y, &orb, err, errsz) : shoot_harmonics(s, p, y, yn, &orb, err, errsz)) != 0) {
        sweep_destroy(r);
        return -1;
      }
      r->amp_xi[i] = fmax(r->amp_xi[i], orb.amp_xi);
      r->amp_th[i] = fmax(r->amp_th[i], orb.amp_th);
      r->ptp_xi[i] = fmax(r->ptp_xi[i], orb.ptp_xi);
      r->ptp_th[i] = fmax(r->ptp_th[i], orb.ptp_th);
      if (last) {
        double mm = 0.0;
        for (int j = 0; j < 4; j++) mm = fmax(mm, hypot(orb.mult_re[j], orb.mult_im[j]));
        r->max_mult[i] = mm;
      } else {
        memcpy(y, yn, sizeof y);
        per++;
      }
    }
    r->periods[i] = per;
    r->converged[i] = conv;
  }
  r->seconds = cp_now() - t0;
  *out = r;
  return 0;
}

/* one direction of sweep_run_both */
typedef struct {
  shooter *s;
  const sweep_opts *o;
  int dir, rc;
  sweep_result *r;
  char *err;
  size_t errsz;
} sweep_job;

static void *sweep_thread(void *arg) {
  sweep_job *j = arg;
  j->rc = sweep_run(j->s, j->o, j->dir, NULL, &j->r, j->err, j->errsz);
  return NULL;
}

int sweep_run_both(shooter *s, const sweep_opts *o, sweep_result **up, sweep_result **down, char *err_up,
                   char *err_down, size_t errsz) {
  *up = *down = NULL;
  shooter *s2 = NULL;
  char e[256];
  sweep_job ju = {s, o, 1, 0, NULL, err_up, errsz}, jd = {NULL, o, -1, 0, NULL, err_down, errsz};
  pthread_t th;
  int threaded = 0;
  /* the down-sweep on its own integrator in a second thread; without one
   * (no memory, no thread) the two run one after the other */
  if (shoot_clone(s, &s2, e, sizeof e) == 0) {
    jd.s = s2;
    threaded = pthread_create(&th, NULL, sweep_thread, &jd) == 0;
  } else {
    log_debug("analysis", "sweeps one after the other: %s", e);
  }
  if (!threaded) jd.s = s;
  sweep_thread(&ju);
  if (threaded)
    pthread_join(th, NULL);
  else
    sweep_thread(&jd);
  shoot_destroy(s2);
  *up = ju.r;
  *down = jd.r;
  return ju.rc == 0 && jd.rc == 0 ? 0 : -1;
}

int sweep_jumps(const sweep_result *r, double factor, int *idx, int max) {
  int c = 0;
  for (int i = 0; i + 1 < r->n; i++) {
    double a = r->amp_xi[i], b = r->amp_xi[i + 1], big = fmax(a, b);
    if (big > 0.0 && fabs(a - b) > factor * big) {
      if (c < max) idx[c] = i;
      c++;
    }
  }
  return c;
}
