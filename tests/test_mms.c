/* test_mms.c: the paper's second-order multiple-scales reconstruction against
 * the exact small-angle solution (CVODE, rtol 1e-12) on a dimensionless case
 * with mu = eps mu^, c = eps c^, f = eps^2 f^ (mu^ = 1, c1^ = 0.5, c2^ = 0.3,
 * f^ = 1), alpha = 1, K = sqrt 2, p = 0.6 (far from every small divisor),
 * eps = 0.04, 0.02, 0.01.  Fitted slope of log(max error) against log(eps):
 *  - window tau in [0, 20]: ~1 (order 0), ~2 (order 1), ~3 (order 2);
 *  - window tau in [0, 1/eps]: ~1, ~2, and ~2 for order 2 as well: the
 *    reconstitution stops at eps^2 D2, so the phase drifts by O(eps^3 tau),
 *    i.e. O(eps^2) at tau ~ 1/eps (order 2 is still far below order 1).
 * Plus the small-divisor warnings and the initial-condition solve. */
#include <math.h>
#include <stdio.h>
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

static cp_params scaled(double eps) {
  cp_params P = {eps * 1.0, 1.0, sqrt(2.0), eps * 0.5, eps * 0.3, eps * eps * 1.0, 0.6};
  return P;
}

enum { NT = 2001 };

/* max |xi_mms - xi_exact| and |theta_mms - theta_exact| over [0, W] (W <= 0: 1/eps) */
static int errors(double eps, double W, double err_xi[3], double err_th[3]) {
  cp_params P = scaled(eps);
  const double y0[4] = {0.5, 0.0, 0.3, 0.0};
  static double tau[NT], ex[NT * 4];
  if (W <= 0) W = 1.0 / eps;
  for (int i = 0; i < NT; i++) tau[i] = W * i / (NT - 1);
  char err[256] = "";
  int rc = sf_ode_solve(4, exact_rhs, exact_jac, &P, y0, tau, NT, 1e-12, 1e-14, ex, NULL, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  if (rc) return -1;
  for (int order = 0; order <= 2; order++) {
    mms_solution m;
    rc = mms_init(&m, &P, order, y0, 0.0, err, sizeof err);
    CHECK_MSG(rc == 0, "%s", err);
    if (rc) return -1;
    CHECK(m.nwarn == 0);
    err_xi[order] = err_th[order] = 0.0;
    for (int i = 0; i < NT; i++) {
      double y[4];
      mms_eval(&m, tau[i], y);
      err_xi[order] = fmax(err_xi[order], fabs(y[0] - ex[i * 4]));
      err_th[order] = fmax(err_th[order], fabs(y[2] - ex[i * 4 + 2]));
    }
  }
  return 0;
}

int main(void) {
  const double eps[3] = {0.04, 0.02, 0.01};
  const double windows[2] = {20.0, 0.0};
  for (int w = 0; w < 2; w++) {
    double ex[3][3], et[3][3];
    for (int k = 0; k < 3; k++)
      if (errors(eps[k], windows[w], ex[k], et[k]) != 0) CHECK_DONE();
    for (int order = 0; order <= 2; order++) {
      double sx[3], st[3];
      for (int k = 0; k < 3; k++) sx[k] = ex[k][order], st[k] = et[k][order];
      double mx = conv_slope(3, eps, sx), mt = conv_slope(3, eps, st);
      printf("window %s, order %d: max|xi err| %.3e %.3e %.3e (ratios %.2f %.2f) ~ eps^%.2f; "
             "max|theta err| %.3e %.3e %.3e ~ eps^%.2f\n",
             w == 0 ? "[0,20]" : "[0,1/eps]", order, sx[0], sx[1], sx[2], sx[0] / sx[1], sx[1] / sx[2], mx, st[0],
             st[1], st[2], mt);
      double want = (w == 1 && order == 2) ? 2.0 : order + 1.0;
      CHECK_MSG(fabs(mx - want) < 0.3, "window %d order %d: xi slope %.2f, want %.0f", w, order, mx, want);
      CHECK_MSG(fabs(mt - want) < 0.3, "window %d order %d: theta slope %.2f, want %.0f", w, order, mt, want);
      if (order > 0)
        for (int k = 0; k < 3; k++) CHECK(ex[k][order] < 0.5 * ex[k][order - 1]);
    }
  }

  /* small-divisor warnings name the divisor and its size */
  {
    char warn[MMS_MAX_WARN][MMS_WARN_LEN];
    cp_params P = scaled(0.02);
    CHECK(mms_divisor_warnings(&P, MMS_DIVISOR_WARN, warn, MMS_MAX_WARN) == 0);
    P.K = 0.98;
    P.p = 0.97;
    int n = mms_divisor_warnings(&P, MMS_DIVISOR_WARN, warn, MMS_MAX_WARN);
    CHECK(n == 3);
    if (n == 3) {
      CHECK_STR_CONTAINS(warn[0], "K^2 - 1 = -0.0396");
      CHECK_STR_CONTAINS(warn[1], "1 - p^2 = 0.0591");
      CHECK_STR_CONTAINS(warn[2], "K^2 - p^2");
    }
    P.K = 1.0 / 3.0 + 0.001;
    P.p = 0.6;
    n = mms_divisor_warnings(&P, MMS_DIVISOR_WARN, warn, MMS_MAX_WARN);
    CHECK(n == 1 && strstr(warn[0], "9K^2 - 1"));
    /* exactly resonant: refused, not silently infinite */
    mms_solution m;
    char err[256] = "";
    const double y0[4] = {0.1, 0, 0.1, 0};
    P.K = 1.0;
    CHECK(mms_init(&m, &P, 2, y0, 0.0, err, sizeof err) == -1);
    CHECK_STR_CONTAINS(err, "divisor");
  }

  /* the initial conditions are met by the full order-2 reconstruction,
   * not just by its leading term, also from tau0 != 0 */
  {
    cp_params P = scaled(0.05);
    const double y0[4] = {0.4, -0.2, -0.3, 0.25};
    mms_solution m;
    char err[256] = "";
    CHECK_MSG(mms_init(&m, &P, 2, y0, 3.0, err, sizeof err) == 0, "%s", err);
    double y[4];
    mms_eval(&m, 3.0, y);
    for (int i = 0; i < 4; i++) CHECK_NEAR(y[i], y0[i], 1e-12);
    /* the derivative columns are the tau-derivatives of the reconstruction */
    double yp[4], ym[4], h = 1e-5;
    mms_eval(&m, 7.0 + h, yp);
    mms_eval(&m, 7.0 - h, ym);
    mms_eval(&m, 7.0, y);
    CHECK_NEAR(y[1], (yp[0] - ym[0]) / (2 * h), 1e-8);
    CHECK_NEAR(y[3], (yp[2] - ym[2]) / (2 * h), 1e-8);
    /* amplitudes decay as e^{-c tau/2} */
    double A[2], B[2];
    mms_amplitudes(&m, 3.0 + 100.0, A, B);
    CHECK_NEAR(hypot(A[0], A[1]), hypot(m.A0[0], m.A0[1]) * exp(-P.c1 * 50.0), 1e-12);
    CHECK_NEAR(hypot(B[0], B[1]), hypot(m.B0[0], m.B0[1]) * exp(-P.c2 * 50.0), 1e-12);
  }
  CHECK_DONE();
}
