/* test_model.c: equations of motion: Jacobian vs differences, energy and
 * power consistency, linear frequencies vs the 2x2 eigenproblem. */
#include "check.h"
#include "linalg.h"
#include "model.h"

static void check_jacobian(cp_model model) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.005, 0.95};
  double y[4] = {0.3, -0.2, 0.7, 0.4}, J[16];
  CHECK(model_jac(&P, model, 1.3, y, J) == 0);
  for (int j = 0; j < 4; j++) {
    double yp[4], ym[4], fp[4], fm[4], h = 1e-6;
    for (int k = 0; k < 4; k++) yp[k] = ym[k] = y[k];
    yp[j] += h, ym[j] -= h;
    model_rhs(&P, model, 1.3, yp, fp);
    model_rhs(&P, model, 1.3, ym, fm);
    for (int i = 0; i < 4; i++) CHECK_NEAR(J[i * 4 + j], (fp[i] - fm[i]) / (2 * h), 1e-8);
  }
  /* dfdp vs differences in p */
  double d[4], fp[4], fm[4];
  CHECK(model_dfdp(&P, model, 1.3, y, d) == 0);
  cp_params Pp = P, Pm = P;
  Pp.p += 1e-6, Pm.p -= 1e-6;
  model_rhs(&Pp, model, 1.3, y, fp);
  model_rhs(&Pm, model, 1.3, y, fm);
  for (int i = 0; i < 4; i++) CHECK_NEAR(d[i], (fp[i] - fm[i]) / 2e-6, 1e-8);
}

/* dE/dtau along the flow must equal model_power (chain rule, no integration). */
static void check_power(cp_model model) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.005, 0.95};
  double y[4] = {0.1, 0.2, -0.5, 0.3}, dy[4];
  model_rhs(&P, model, 0.7, y, dy);
  double h = 1e-6, grad = 0;
  for (int j = 0; j < 4; j++) {
    double yp[4], ym[4];
    for (int k = 0; k < 4; k++) yp[k] = ym[k] = y[k];
    yp[j] += h, ym[j] -= h;
    grad += (model_energy(&P, model, yp) - model_energy(&P, model, ym)) / (2 * h) * dy[j];
  }
  CHECK_NEAR(grad, model_power(&P, model, 0.7, y), 1e-8);
}

int main(void) {
  check_jacobian(CP_MODEL_FULL);
  check_jacobian(CP_MODEL_SMALL);
  check_power(CP_MODEL_FULL);
  check_power(CP_MODEL_SMALL);

  /* linear frequencies: eigenvalues of M0^-1 S */
  cp_params P = {0.2, 7.5, 0.84, 0, 0, 0, 1};
  double w[2];
  CHECK(model_linear_freqs(&P, w) == 0);
  double a = 1, b = P.mu, c = P.mu * P.alpha, d = 1, det = a * d - b * c;
  double A[4] = {d / det * 1 - b / det * 0, -b / det * P.K * P.K, -c / det * 1, a / det * P.K * P.K};
  double wr[2], wi[2];
  CHECK(la_eig(2, A, wr, wi) == 0);
  double lo = wr[0] < wr[1] ? wr[0] : wr[1], hi = wr[0] < wr[1] ? wr[1] : wr[0];
  CHECK_NEAR(w[0], sqrt(lo), 1e-12);
  CHECK_NEAR(w[1], sqrt(hi), 1e-12);
  /* decoupled limit mu -> 0: frequencies 1 and K */
  cp_params P0 = {0, 7.5, 0.84, 0, 0, 0, 1};
  CHECK(model_linear_freqs(&P0, w) == 0);
  CHECK_NEAR(w[0], 0.84, 1e-14);
  CHECK_NEAR(w[1], 1.0, 1e-14);
  /* singular mass matrix is refused */
  cp_params Ps = {0.5, 4.0, 0.84, 0, 0, 0, 1};
  double y[4] = {0, 0, 0, 0}, dy[4];
  CHECK(model_rhs(&Ps, CP_MODEL_FULL, 0, y, dy) == -1);
  /* polynomial roots: (x-1)(x-2)(x+3) = x^3 - 7x + 6 */
  double coef[4] = {6, -7, 0, 1}, roots[3];
  CHECK(la_poly_real_roots(3, coef, 1e-9, roots) == 3);
  CHECK_DONE();
}
