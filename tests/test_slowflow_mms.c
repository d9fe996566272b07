/* test_slowflow_mms.c: the first-order reconstruction of both resonant slow
 * flows (xi ~ a cos(p tau - theta1), theta ~ b cos(...)) against the exact
 * small-angle solution at p = 1 + eps, K = 1 - eps (sigma1 = sigma2 = eps),
 * mu = eps mu^, c = eps c^, f = eps f^, alpha = 1, over tau in [0, 4/eps],
 * eps = 0.04, 0.02, 0.01: the corrected flow's error shrinks like eps (fitted
 * slope ~1.0: a first-order flow's O(eps^2) rate error accumulated over
 * tau ~ 1/eps; docs/theory.md §7 says eps^2, which this test does not reproduce),
 * while (34)'s error stays O(1) (slope ~0) and is more than ten times larger. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "conv.h"
#include "mms.h"

static int exact_rhs(double t, const double *y, double *dy, void *user) {
  return model_rhs(user, CP_MODEL_SMALL, t, y, dy) == 0 ? 0 : -1;
}
static int exact_jac(double t, const double *y, double *J, void *user) {
  return model_jac(user, CP_MODEL_SMALL, t, y, J) == 0 ? 0 : -1;
}

enum { NT = 4001 };

static double muh = 1.0, c1h = 0.5, c2h = 0.3, fh = 0.5;

/* max |xi_rec - xi_exact| + max |theta_rec - theta_exact| over [0, 4/eps] for flow k */
static int recon_error(double eps, sf_kind k, double *exi, double *eth) {
  cp_params P = {eps * muh, 1.0, 1.0 - eps, eps * c1h, eps * c2h, eps * fh, 1.0 + eps};
  sf_params S = {P.mu, P.alpha, P.K, P.c1, P.c2, P.f, eps, eps};
  const double y0[4] = {0.3, 0.0, 0.2, 0.0};
  static double tau[NT], ex[NT * 4], us[NT * 4];
  for (int i = 0; i < NT; i++) tau[i] = (4.0 / eps) * i / (NT - 1);
  char err[256] = "";
  int rc = sf_ode_solve(4, exact_rhs, exact_jac, &P, y0, tau, NT, 1e-12, 1e-14, ex, NULL, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  double u0[4];
  mms_slowflow_ic(&S, y0, u0);
  size_t nok = 0;
  rc = sf_integrate(k, &S, u0, tau, NT, us, &nok, err, sizeof err);
  CHECK_MSG(rc == 0, "%s: %s", sf_name(k), err);
  if (rc != 0) return -1;
  *exi = *eth = 0.0;
  for (size_t i = 0; i < nok; i++) {
    double xi, th;
    mms_slowflow_reconstruct(&S, tau[i], us + 4 * i, &xi, &th);
    *exi = fmax(*exi, fabs(xi - ex[4 * i]));
    *eth = fmax(*eth, fabs(th - ex[4 * i + 2]));
  }
  return 0;
}

int main(void) {
  const double eps[3] = {0.04, 0.02, 0.01};
  double ec[3][2], ep[3][2];
  for (int k = 0; k < 3; k++) {
    if (recon_error(eps[k], SF_CORRECTED, &ec[k][0], &ec[k][1]) != 0) CHECK_DONE();
    if (recon_error(eps[k], SF_PAPER34, &ep[k][0], &ep[k][1]) != 0) CHECK_DONE();
    printf("eps %.3g: corrected max|xi err| %.3e max|theta err| %.3e; (34) max|xi err| %.3e max|theta err| %.3e\n",
           eps[k], ec[k][0], ec[k][1], ep[k][0], ep[k][1]);
    CHECK(ep[k][0] > 10.0 * ec[k][0]);
  }
  for (int j = 0; j < 2; j++) {
    double ecj[3] = {ec[0][j], ec[1][j], ec[2][j]}, epj[3] = {ep[0][j], ep[1][j], ep[2][j]};
    double sc = conv_slope(3, eps, ecj), sp = conv_slope(3, eps, epj);
    printf("%s: corrected flow error ~ eps^%.2f, (34) error ~ eps^%.2f\n", j ? "theta" : "xi", sc, sp);
    CHECK_MSG(fabs(sc - 1.0) < 0.2, "corrected slope %.2f", sc);
    CHECK_MSG(fabs(sp) < 0.2, "(34) slope %.2f", sp);
  }
  CHECK_DONE();
}
