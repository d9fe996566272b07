/* test_slowflow.c: analytic Jacobians of both slow flows against central
 * differences, the zero trace of (34) at its steady states, the guard at
 * a -> 0, and CVODE integration against a closed-form solution. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "slowflow.h"

static sf_params demo(void) {
  sf_params P = {0.05, 1.3, 0.93, 0.03, 0.02, 0.04, 0.01, 0.07};
  return P;
}

/* max |J_analytic - J_fd| / (1 + |J|) over the 16 entries */
static double jac_error(sf_kind k, const sf_params *P, const double u[4]) {
  double J[16], up[4], um[4], fp[4], fm[4], worst = 0.0;
  if (sf_jac(k, P, u, J) != 0) return INFINITY;
  for (int j = 0; j < 4; j++) {
    double h = 1e-6 * (1.0 + fabs(u[j]));
    memcpy(up, u, sizeof up);
    memcpy(um, u, sizeof um);
    up[j] += h;
    um[j] -= h;
    if (sf_rhs(k, P, up, fp) != 0 || sf_rhs(k, P, um, fm) != 0) return INFINITY;
    for (int i = 0; i < 4; i++) {
      double fd = (fp[i] - fm[i]) / (2.0 * h);
      double e = fabs(fd - J[i * 4 + j]) / (1.0 + fabs(J[i * 4 + j]));
      if (e > worst) worst = e;
    }
  }
  return worst;
}

int main(void) {
  sf_params P = demo();
  CHECK_STR_CONTAINS(sf_name(SF_PAPER34), "(34)");
  CHECK_STR_CONTAINS(sf_name(SF_CORRECTED), "corrected");

  /* analytic Jacobians = central differences at scattered states */
  const double states[][4] = {{0.3, 0.2, 0.4, -1.1}, {1.2, 0.05, 2.9, 0.3}, {0.07, 1.5, -0.8, 2.2}};
  for (int s = 0; s < 3; s++)
    for (int k = 0; k < 2; k++) {
      double e = jac_error((sf_kind)k, &P, states[s]);
      CHECK_MSG(e < 1e-7, "flow %d state %d: Jacobian mismatch %.3g", k, s, e);
    }

  /* (34): zero trace wherever sin th1 = 0 and cos th2 = 0 (docs/theory.md §3) */
  {
    double u[4] = {0.4, 0.3, M_PI, -M_PI / 2}, J[16];
    CHECK(sf_jac(SF_PAPER34, &P, u, J) == 0);
    CHECK_NEAR(J[0] + J[5] + J[10] + J[15], 0.0, 1e-14);
    /* the corrected flow keeps its damping: the trace is not zero there */
    CHECK(sf_jac(SF_CORRECTED, &P, u, J) == 0);
    CHECK(J[0] + J[5] + J[10] + J[15] < -0.5 * (P.c1 + P.c2));
  }

  /* guard: the polar form refuses a or b at 0 */
  {
    double u[4] = {0.0, 0.3, 0.1, 0.2}, du[4], J[16];
    CHECK(sf_rhs(SF_PAPER34, &P, u, du) == -1);
    CHECK(sf_jac(SF_CORRECTED, &P, u, J) == -1);
    u[0] = 0.3;
    u[1] = 1e-12;
    CHECK(sf_rhs(SF_CORRECTED, &P, u, du) == -1);
    char err[256] = "";
    double tau[2] = {0.0, 1.0}, out[8];
    CHECK(sf_integrate(SF_CORRECTED, &P, u, tau, 2, out, NULL, err, sizeof err) == -1);
    CHECK_STR_CONTAINS(err, "polar form");
  }

  /* CVODE vs closed form: with mu = 0 the corrected flow decouples and
   * A = a/2 e^{i delta} obeys 2A' + c1 A + i f/2 e^{i sigma1 tau} = 0, so
   * a(tau) e^{-i th1} ... is linear; compare a(tau) with the exact solution */
  {
    sf_params Q = P;
    Q.mu = 0.0;
    double u0[4] = {0.5, 0.2, 0.3, 0.1};
    enum { N = 41 };
    double tau[N], out[N * 4];
    for (int i = 0; i < N; i++) tau[i] = 5.0 * i;
    char err[256] = "";
    size_t nout = 0;
    int rc = sf_integrate(SF_CORRECTED, &Q, u0, tau, N, out, &nout, err, sizeof err);
    CHECK_MSG(rc == 0, "%s", err);
    CHECK(nout == N);
    /* Z = a e^{-i th1} satisfies Z' = (-c1/2 + i sigma1) Z + i f/2 ... derive:
     * a' = -c1 a/2 + f/2 sin th1, a th1' = a s1 + f/2 cos th1, so with
     * Z = a e^{i th1}: Z' = (-c1/2 + i s1) Z + i f/2. */
    double lr = -Q.c1 / 2, li = Q.sigma1;
    double zr0 = u0[0] * cos(u0[2]), zi0 = u0[0] * sin(u0[2]);
    /* particular solution Zp = -i f/2 / (lr + i li) */
    double den = lr * lr + li * li;
    double pr = -(Q.f / 2) * li / den, pi = -(Q.f / 2) * lr / den;
    double worst = 0.0;
    for (int i = 0; i < N; i++) {
      double t = tau[i], e = exp(lr * t);
      double cr = zr0 - pr, ci = zi0 - pi;
      double zr = pr + e * (cr * cos(li * t) - ci * sin(li * t));
      double zi = pi + e * (cr * sin(li * t) + ci * cos(li * t));
      double a = out[i * 4], th1 = out[i * 4 + 2];
      double d = hypot(a * cos(th1) - zr, a * sin(th1) - zi);
      if (d > worst) worst = d;
    }
    CHECK_MSG(worst < 1e-7, "corrected flow (mu = 0) vs closed form: %.3g", worst);
    /* and b decays as e^{-c2 tau/2} apart from the pendulum forcing: with
     * f = 0 too, b(tau) = b0 e^{-c2 tau/2} exactly */
    Q.f = 0.0;
    rc = sf_integrate(SF_CORRECTED, &Q, u0, tau, N, out, &nout, err, sizeof err);
    CHECK_MSG(rc == 0, "%s", err);
    CHECK_NEAR(out[(N - 1) * 4 + 1], u0[1] * exp(-Q.c2 * tau[N - 1] / 2), 1e-8);
  }
  CHECK_DONE();
}
