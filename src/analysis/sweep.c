/* sweep.c: up- and down-sweeps of the full equations in time, steady state
 * by convergence of the Poincare section, state carried over in sigma1. */
#include "sweep.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"

void sweep_opts_default(sweep_opts *o) {
  o->sigma1_min = -0.1;
  o->sigma1_max = 0.1;
  o->npoints = 101;
  o->tol = 1e-8;
  o->min_periods = 3;
  o->max_periods = 3000;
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
    /* iterate the Poincare map until the section point settles */
    int per = 0, conv = 0;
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
      memcpy(y, yn, sizeof y);
      if (per >= o->min_periods && d <= o->tol * (sc + 1e-6)) {
        conv = 1;
        break;
      }
    }
    if (!conv) log_warn("analysis", "sweep: section not converged at sigma1=%.5g after %d periods", sig, per);
    shoot_orbit orb;
    if (shoot_describe(s, p, y, &orb, err, errsz) != 0) {
      sweep_destroy(r);
      return -1;
    }
    memcpy(r->y + (size_t)i * 4, y, sizeof y);
    r->amp_xi[i] = orb.amp_xi;
    r->amp_th[i] = orb.amp_th;
    r->ptp_xi[i] = orb.ptp_xi;
    r->ptp_th[i] = orb.ptp_th;
    double mm = 0.0;
    for (int j = 0; j < 4; j++) mm = fmax(mm, hypot(orb.mult_re[j], orb.mult_im[j]));
    r->max_mult[i] = mm;
    r->periods[i] = per;
    r->converged[i] = conv;
  }
  r->seconds = cp_now() - t0;
  *out = r;
  return 0;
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
