/* slowflow.c: the paper's modulation equations (34) and the corrected slow flow
 * (docs/theory.md §7), their analytic Jacobians, and CVODE integration over tau. */
#include "slowflow.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"
#include "ode.h"

const char *sf_name(sf_kind k) {
  return k == SF_PAPER34 ? "paper eq. (34)" : "corrected slow flow (docs/theory.md §7)";
}

static int amp_ok(const double u[4]) {
  return isfinite(u[0]) && isfinite(u[1]) && fabs(u[0]) >= SF_AMP_MIN && fabs(u[1]) >= SF_AMP_MIN;
}

/* (34) as printed; the theta1' equation is substituted into b theta2'. */
static void rhs_paper34(const sf_params *P, const double u[4], double du[4]) {
  double a = u[0], b = u[1], t1 = u[2], t2 = u[3];
  double K2 = P->K * P->K, D = K2 - 1.0, G = K2 * P->c1 - P->c2;
  double am = P->alpha * P->mu;
  du[0] = 0.5 * P->f * sin(t1);
  du[1] = a * am * G * cos(t2) / (2.0 * P->K * D);
  du[2] = P->sigma1 + P->c1 * P->c1 / 8.0 + P->mu * am * (2.0 + K2 * b * b) / (4.0 * D) +
          P->f * cos(t1) / (2.0 * a);
  du[3] = P->sigma1 + P->sigma2 - du[2] + P->c2 * P->c2 / 8.0 -
          am / (2.0 * D) * (P->mu * K2 * K2 * (b * b / 4.0 + 1.0) + a * G * sin(t2) / b);
}

static void jac_paper34(const sf_params *P, const double u[4], double J[16]) {
  double a = u[0], b = u[1], t1 = u[2], t2 = u[3];
  double K2 = P->K * P->K, D = K2 - 1.0, G = K2 * P->c1 - P->c2;
  double am = P->alpha * P->mu;
  memset(J, 0, 16 * sizeof J[0]);
  /* a' = f/2 sin th1 */
  J[0 * 4 + 2] = 0.5 * P->f * cos(t1);
  /* b' = a am G cos th2 / (2 K D) */
  J[1 * 4 + 0] = am * G * cos(t2) / (2.0 * P->K * D);
  J[1 * 4 + 3] = -a * am * G * sin(t2) / (2.0 * P->K * D);
  /* th1' */
  J[2 * 4 + 0] = -P->f * cos(t1) / (2.0 * a * a);
  J[2 * 4 + 1] = P->mu * am * K2 * b / (2.0 * D);
  J[2 * 4 + 2] = -P->f * sin(t1) / (2.0 * a);
  /* th2' = s1 + s2 - th1' + c2^2/8 + E */
  double c = -am / (2.0 * D);
  for (int j = 0; j < 4; j++) J[3 * 4 + j] = -J[2 * 4 + j];
  J[3 * 4 + 0] += c * G * sin(t2) / b;
  J[3 * 4 + 1] += c * (P->mu * K2 * K2 * b / 2.0 - a * G * sin(t2) / (b * b));
  J[3 * 4 + 3] += c * a * G * cos(t2) / b;
}

/* docs/theory.md §7, re-derived from the first-order solvability conditions with
 * A = a/2 e^{i delta}, B = b/2 e^{i gamma}, theta1 = sigma1 tau - delta,
 * theta2 = sigma2 tau + delta - gamma. */
static void rhs_corrected(const sf_params *P, const double u[4], double du[4]) {
  double a = u[0], b = u[1], t1 = u[2], t2 = u[3];
  double K = P->K, K2 = K * K, mu = P->mu, al = P->alpha, f = P->f;
  double g = b * (1.0 + b * b / 4.0);
  du[0] = -0.5 * P->c1 * a - 0.5 * mu * K2 * g * sin(t2) + 0.5 * f * sin(t1);
  du[1] = -0.5 * P->c2 * b + al * mu / (2.0 * K) * a * sin(t2) + al * f / (2.0 * K) * sin(t1 + t2);
  du[2] = P->sigma1 + (mu * K2 * g * cos(t2) + f * cos(t1)) / (2.0 * a);
  du[3] = P->sigma1 + P->sigma2 - du[2] + (al * mu * a * cos(t2) + al * f * cos(t1 + t2)) / (2.0 * K * b);
}

static void jac_corrected(const sf_params *P, const double u[4], double J[16]) {
  double a = u[0], b = u[1], t1 = u[2], t2 = u[3];
  double K = P->K, K2 = K * K, mu = P->mu, al = P->alpha, f = P->f;
  double g = b * (1.0 + b * b / 4.0), gp = 1.0 + 0.75 * b * b;
  double s12 = sin(t1 + t2), c12 = cos(t1 + t2);
  /* a' */
  J[0] = -0.5 * P->c1;
  J[1] = -0.5 * mu * K2 * gp * sin(t2);
  J[2] = 0.5 * f * cos(t1);
  J[3] = -0.5 * mu * K2 * g * cos(t2);
  /* b' */
  J[4] = al * mu / (2.0 * K) * sin(t2);
  J[5] = -0.5 * P->c2;
  J[6] = al * f / (2.0 * K) * c12;
  J[7] = al * mu / (2.0 * K) * a * cos(t2) + al * f / (2.0 * K) * c12;
  /* th1' = sigma1 + N / (2a) */
  double N = mu * K2 * g * cos(t2) + f * cos(t1);
  J[8] = -N / (2.0 * a * a);
  J[9] = mu * K2 * gp * cos(t2) / (2.0 * a);
  J[10] = -f * sin(t1) / (2.0 * a);
  J[11] = -mu * K2 * g * sin(t2) / (2.0 * a);
  /* th2' = sigma1 + sigma2 - th1' + M / (2 K b) */
  double M = al * mu * a * cos(t2) + al * f * c12;
  J[12] = -J[8] + al * mu * cos(t2) / (2.0 * K * b);
  J[13] = -J[9] - M / (2.0 * K * b * b);
  J[14] = -J[10] - al * f * s12 / (2.0 * K * b);
  J[15] = -J[11] + (-al * mu * a * sin(t2) - al * f * s12) / (2.0 * K * b);
}

int sf_rhs(sf_kind k, const sf_params *P, const double u[4], double du[4]) {
  if (!amp_ok(u)) return -1;
  if (k == SF_PAPER34)
    rhs_paper34(P, u, du);
  else
    rhs_corrected(P, u, du);
  return 0;
}

int sf_jac(sf_kind k, const sf_params *P, const double u[4], double J[16]) {
  if (!amp_ok(u)) return -1;
  if (k == SF_PAPER34)
    jac_paper34(P, u, J);
  else
    jac_corrected(P, u, J);
  return 0;
}

/* ---- generic CVODE driver (ode.h) ---- */

int sf_ode_solve(int n, sf_ode_fn f, sf_ode_jac_fn jac, void *user, const double *y0, const double *t,
                 size_t nt, double rtol, double atol, double *out, size_t *nout, char *err,
                 size_t errsz) {
  ode *s = NULL;
  int rc = -1;
  size_t k = 0;
  if (nout) *nout = 0;
  if (n < 1 || n > 16 || nt == 0) {
    if (err) snprintf(err, errsz, "sf_ode_solve: bad size n=%d nt=%zu", n, nt);
    return -1;
  }
  /* the first sample is the initial state itself */
  memcpy(out, y0, (size_t)n * sizeof *out);
  k = 1;
  if (nt == 1) {
    rc = 0;
    goto done;
  }
  ode_opts o;
  ode_opts_default(&o);
  o.method = ODE_BDF;
  o.iter = ODE_NEWTON;
  o.rtol = rtol;
  o.atol = atol;
  o.max_steps = 1000000L;
  if (ode_create(n, f, jac, user, &o, t[0], y0, &s, err, errsz) != 0) goto done;
  for (; k < nt; k++) {
    double tr = t[k - 1];
    int r = ode_advance(s, t[k], out + k * (size_t)n, &tr, err, errsz);
    if (r != 0) {
      if (r == -2) cp_errf(err, errsz, "CVode: right-hand side refused the state at t=%.9g", tr);
      goto done;
    }
  }
  rc = 0;
done:
  if (nout) *nout = k;
  ode_destroy(s);
  return rc;
}

/* ---- slow-flow integration ---- */

typedef struct {
  sf_kind k;
  const sf_params *P;
  double tbad;      /* time of the guard violation */
  double ubad[4];
} sf_user;

static int sf_f(double t, const double *y, double *dy, void *user) {
  sf_user *s = user;
  if (sf_rhs(s->k, s->P, y, dy) != 0) {
    s->tbad = t;
    memcpy(s->ubad, y, sizeof s->ubad);
    return -1;
  }
  return 0;
}

static int sf_j(double t, const double *y, double *J, void *user) {
  sf_user *s = user;
  (void)t;
  return sf_jac(s->k, s->P, y, J) != 0 ? -1 : 0;
}

int sf_integrate(sf_kind k, const sf_params *P, const double u0[4], const double *tau, size_t n,
                 double *out, size_t *nout, char *err, size_t errsz) {
  return sf_integrate_tol(k, P, u0, tau, n, 1e-10, 1e-12, out, nout, err, errsz);
}

int sf_integrate_tol(sf_kind k, const sf_params *P, const double u0[4], const double *tau, size_t n, double rtol,
                     double atol, double *out, size_t *nout, char *err, size_t errsz) {
  sf_user s = {k, P, 0.0, {0, 0, 0, 0}};
  if (nout) *nout = 0;
  if (!amp_ok(u0)) {
    if (err)
      snprintf(err, errsz, "sf_integrate (%s): initial a = %g, b = %g: polar form needs |a|, |b| >= %g",
               sf_name(k), u0[0], u0[1], SF_AMP_MIN);
    return -1;
  }
  char e2[256] = "";
  s.tbad = NAN;
  int rc = sf_ode_solve(4, sf_f, sf_j, &s, u0, tau, n, rtol, atol, out, nout, e2, sizeof e2);
  if (rc != 0 && err) {
    if (isfinite(s.tbad))
      snprintf(err, errsz, "sf_integrate (%s): %s -> 0 (a = %.3g, b = %.3g) at tau = %.6g: polar form singular",
               sf_name(k), fabs(s.ubad[0]) < SF_AMP_MIN ? "a" : "b", s.ubad[0], s.ubad[1], s.tbad);
    else
      snprintf(err, errsz, "sf_integrate (%s): %s", sf_name(k), e2);
  }
  return rc;
}
