/* mms.c: second-order multiple-scales reconstruction (paper §3) and the
 * first-order reconstruction of the resonant slow flows. */
#include "mms.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "linalg.h"

int mms_divisor_warnings(const cp_params *P, double thresh, char warn[][MMS_WARN_LEN], int maxw) {
  double K = P->K, p = P->p;
  struct {
    const char *name, *why;
    double v;
  } d[4] = {
      {"K^2 - 1", "internal resonance K ~ 1", K * K - 1.0},
      {"9K^2 - 1", "internal resonance 3K ~ 1", 9.0 * K * K - 1.0},
      {"1 - p^2", "primary resonance p ~ 1", 1.0 - p * p},
      {"K^2 - p^2", "pendulum resonance p ~ K", K * K - p * p},
  };
  int n = 0;
  for (int i = 0; i < 4 && n < maxw; i++)
    if (fabs(d[i].v) < thresh) {
      snprintf(warn[n], MMS_WARN_LEN,
               "small divisor %s = %.4g (%s; K = %.6g, p = %.6g): the non-resonant MMS terms scale like 1/(%s)",
               d[i].name, d[i].v, d[i].why, K, p, d[i].name);
      n++;
    }
  return n;
}

/* one term coef * A^na conj(A)^nac B^nb conj(B)^nbc e^{i w tau} (+ cc) */
typedef struct {
  double complex c;
  int na, nac, nb, nbc;
  double w;
  int order;
} term;

enum { MAXT = 12 };

static int xi_terms(const cp_params *P, term *t) {
  double K = P->K, K2 = K * K, D = K2 - 1.0, D9 = 9.0 * K2 - 1.0, mu = P->mu, al = P->alpha;
  double c1 = P->c1, c2 = P->c2, p = P->p;
  int n = 0;
  t[n++] = (term){1.0, 1, 0, 0, 0, 1.0, 0};
  /* (22) */
  t[n++] = (term){mu * K2 / D9, 0, 0, 3, 0, 3.0 * K, 1};
  t[n++] = (term){-mu * K2 / D, 0, 0, 2, 1, K, 1};
  t[n++] = (term){-mu * K2 / D, 0, 0, 1, 0, K, 1};
  /* (26) */
  t[n++] = (term){I * mu * K * (3.0 * K2 * c1 - c2) / (D9 * D9), 0, 0, 3, 0, 3.0 * K, 2};
  t[n++] = (term){mu * mu * al * (K + 2.0) / (4.0 * D * (K + 1.0)), 1, 0, 2, 0, 1.0 + 2.0 * K, 2};
  t[n++] = (term){mu * mu * al * (K - 2.0) / (4.0 * D * (K - 1.0)), 1, 0, 0, 2, 1.0 - 2.0 * K, 2};
  t[n++] = (term){-I * mu * K * (K2 * c1 - c2) / (D * D), 0, 0, 1, 0, K, 2};
  t[n++] = (term){-I * mu * K * (K2 * c1 - 4.0 * K2 * c2 + c2) / (D * D), 0, 0, 2, 1, K, 2};
  t[n++] = (term){P->f / (2.0 * (1.0 - p * p)), 0, 0, 0, 0, p, 2};
  return n;
}

static int th_terms(const cp_params *P, term *t) {
  double K = P->K, K2 = K * K, D = K2 - 1.0, D9 = 9.0 * K2 - 1.0, mu = P->mu, al = P->alpha;
  double p = P->p;
  int n = 0;
  t[n++] = (term){1.0, 0, 0, 1, 0, K, 0};
  /* (23) */
  t[n++] = (term){al * mu / D, 1, 0, 0, 0, 1.0, 1};
  /* (27) */
  t[n++] = (term){I * mu * al * (K2 * P->c1 - P->c2) / (D * D), 1, 0, 0, 0, 1.0, 2};
  t[n++] = (term){-9.0 * mu * mu * al * K2 / (8.0 * D9), 0, 0, 3, 0, 3.0 * K, 2};
  t[n++] = (term){al * P->f / (2.0 * (K2 - p * p)), 0, 0, 0, 0, p, 2};
  return n;
}

/* A, B and their logarithmic rates lA = A'/A, lB = B'/B at tau, from A0, B0 at tau0 */
static void amps(const cp_params *P, double tau0, double complex A0, double complex B0, double tau,
                 double complex *A, double complex *B, double complex *lA, double complex *lB) {
  double K = P->K, K2 = K * K, D = K2 - 1.0, m2a = P->mu * P->mu * P->alpha;
  double c1 = P->c1, c2 = P->c2, t = tau - tau0;
  double B02 = creal(B0 * conj(B0));
  /* E = integral_0^t e^{-c2 s} ds */
  double E = c2 > 0 ? -expm1(-c2 * t) / c2 : t;
  double B2 = B02 * exp(-c2 * t);
  double phA = -(c1 * c1 / 8.0 + m2a / (2.0 * D)) * t - m2a * K2 * B02 / D * E;
  double phB = -(c2 * c2 / (8.0 * K) - m2a * K2 * K / (2.0 * D)) * t + m2a * K2 * K * B02 / (2.0 * D) * E;
  *A = A0 * exp(-0.5 * c1 * t) * cexp(I * phA);
  *B = B0 * exp(-0.5 * c2 * t) * cexp(I * phB);
  *lA = -0.5 * c1 - I * (c1 * c1 / 8.0 + m2a * (1.0 + 2.0 * K2 * B2) / (2.0 * D));
  *lB = -0.5 * c2 - I * (c2 * c2 / (8.0 * K) - m2a * K2 * K * (1.0 + B2) / (2.0 * D));
}

static double complex ipow(double complex z, int n) {
  double complex r = 1.0;
  for (int i = 0; i < n; i++) r *= z;
  return r;
}

/* sum of 2 Re(terms) and its tau-derivative */
static void sum_terms(const term *t, int n, int order, double tau, double complex A, double complex B,
                      double complex lA, double complex lB, double *v, double *dv) {
  double s = 0.0, ds = 0.0;
  for (int k = 0; k < n; k++) {
    if (t[k].order > order) continue;
    double complex z = t[k].c * ipow(A, t[k].na) * ipow(conj(A), t[k].nac) * ipow(B, t[k].nb) *
                       ipow(conj(B), t[k].nbc) * cexp(I * t[k].w * tau);
    double complex rate = t[k].na * lA + t[k].nac * conj(lA) + t[k].nb * lB + t[k].nbc * conj(lB) + I * t[k].w;
    s += 2.0 * creal(z);
    ds += 2.0 * creal(rate * z);
  }
  *v = s;
  *dv = ds;
}

static void eval_at(const cp_params *P, int order, double tau0, const double x[4], double tau, double y[4]) {
  term tx[MAXT], tt[MAXT];
  int nx = xi_terms(P, tx), nt = th_terms(P, tt);
  double complex A, B, lA, lB;
  amps(P, tau0, x[0] + I * x[1], x[2] + I * x[3], tau, &A, &B, &lA, &lB);
  sum_terms(tx, nx, order, tau, A, B, lA, lB, &y[0], &y[1]);
  sum_terms(tt, nt, order, tau, A, B, lA, lB, &y[2], &y[3]);
}

void mms_eval(const mms_solution *m, double tau, double y[4]) {
  double x[4] = {m->A0[0], m->A0[1], m->B0[0], m->B0[1]};
  eval_at(&m->par, m->order, m->tau0, x, tau, y);
}

void mms_amplitudes(const mms_solution *m, double tau, double A[2], double B[2]) {
  double complex a, b, la, lb;
  amps(&m->par, m->tau0, m->A0[0] + I * m->A0[1], m->B0[0] + I * m->B0[1], tau, &a, &b, &la, &lb);
  A[0] = creal(a);
  A[1] = cimag(a);
  B[0] = creal(b);
  B[1] = cimag(b);
}

int mms_init(mms_solution *m, const cp_params *P, int order, const double y0[4], double tau0, char *err,
             size_t errsz) {
  memset(m, 0, sizeof *m);
  m->par = *P;
  m->order = order < 0 ? 0 : (order > 2 ? 2 : order);
  m->tau0 = tau0;
  m->nwarn = mms_divisor_warnings(P, MMS_DIVISOR_WARN, m->warn, MMS_MAX_WARN);
  double K = P->K, p = P->p;
  if (K <= 0 || K * K == 1.0 || 9.0 * K * K == 1.0 || p * p == 1.0 || K * K == p * p) {
    if (err) snprintf(err, errsz, "mms_init: a divisor of the non-resonant expansion is zero (K = %g, p = %g)", K, p);
    return -1;
  }
  /* leading-order guess: xi = A e^{i tau} + cc, theta = B e^{i K tau} + cc */
  double complex A = 0.5 * (y0[0] - I * y0[1]) * cexp(-I * tau0);
  double complex B = 0.5 * (y0[2] - I * y0[3] / K) * cexp(-I * K * tau0);
  double x[4] = {creal(A), cimag(A), creal(B), cimag(B)};
  /* Newton on the four real unknowns, difference Jacobian (the map is not
   * holomorphic in A, B because of conj terms) */
  double res = INFINITY;
  for (int it = 0; it < 30; it++) {
    double y[4], F[4], J[16];
    eval_at(P, m->order, tau0, x, tau0, y);
    res = 0.0;
    for (int i = 0; i < 4; i++) {
      F[i] = y[i] - y0[i];
      res = fmax(res, fabs(F[i]));
    }
    if (res < 1e-15 * (1.0 + fabs(y0[0]) + fabs(y0[1]) + fabs(y0[2]) + fabs(y0[3]))) break;
    for (int j = 0; j < 4; j++) {
      double xp[4], xm[4], yp[4], ym[4], h = 1e-7 * (1.0 + fabs(x[j]));
      memcpy(xp, x, sizeof xp);
      memcpy(xm, x, sizeof xm);
      xp[j] += h;
      xm[j] -= h;
      eval_at(P, m->order, tau0, xp, tau0, yp);
      eval_at(P, m->order, tau0, xm, tau0, ym);
      for (int i = 0; i < 4; i++) J[i * 4 + j] = (yp[i] - ym[i]) / (2.0 * h);
    }
    int info = la_solve(4, J, F);
    if (info != 0) {
      if (err) snprintf(err, errsz, "mms_init: la_solve (dgesv) info %d: initial conditions do not fix A, B", info);
      return -1;
    }
    double step = 0.0;
    for (int i = 0; i < 4; i++) {
      x[i] -= F[i];
      step = fmax(step, fabs(F[i]));
    }
    if (step < 1e-16) break;
  }
  m->A0[0] = x[0];
  m->A0[1] = x[1];
  m->B0[0] = x[2];
  m->B0[1] = x[3];
  double y[4];
  eval_at(P, m->order, tau0, x, tau0, y);
  m->ic_resid = 0.0;
  for (int i = 0; i < 4; i++) m->ic_resid = fmax(m->ic_resid, fabs(y[i] - y0[i]));
  if (!(m->ic_resid < 1e-10 * (1.0 + fabs(y0[0]) + fabs(y0[1]) + fabs(y0[2]) + fabs(y0[3])))) {
    if (err) snprintf(err, errsz, "mms_init: Newton for A(0), B(0) did not converge (residual %.3g)", m->ic_resid);
    return -1;
  }
  return 0;
}

void mms_slowflow_ic(const sf_params *P, const double y0[4], double u0[4]) {
  double complex A = 0.5 * (y0[0] - I * y0[1]);
  double complex B = 0.5 * (y0[2] - I * y0[3] / P->K);
  double delta = carg(A), gamma = carg(B);
  u0[0] = 2.0 * cabs(A);
  u0[1] = 2.0 * cabs(B);
  u0[2] = -delta;
  u0[3] = delta - gamma;
}

void mms_slowflow_reconstruct(const sf_params *P, double tau, const double u[4], double *xi, double *theta) {
  double p = 1.0 + P->sigma1;
  *xi = u[0] * cos(p * tau - u[2]);
  *theta = u[1] * cos((P->K + P->sigma1 + P->sigma2) * tau - u[2] - u[3]);
}
