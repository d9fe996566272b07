/* test_cont.c: the continuation engine on problems with known answers.
 *
 * 1. Duffing x'' + 2 zeta x' + x + gamma x^3 = F cos(w t), first-harmonic
 *    balance (averaged equations for x = u cos wt + v sin wt).  Folds in w are
 *    the roots of the discriminant of the cubic in A^2 (computed here
 *    independently by bisection); the stability flag must flip at both; the
 *    peak lies on the backbone w^2 = 1 + (3/4) gamma A^2 at A = F/(2 zeta w).
 * 2. Hopf normal form: Hopf at lam = 0 with frequency 1.
 * 3. Logistic map fixed point 1 - 1/lam: branch point at lam = 1 (multiplier
 *    through +1 without fold), period doubling at lam = 3.
 * 4. Rotating linear map with cubic saturation: Neimark-Sacker at lam = 1. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "cont.h"
#include "linalg.h"

typedef struct {
  double zeta, gamma, F;
} duff;

static int duff_res(void *user, const double *x, double w, double *R) {
  const duff *d = user;
  double u = x[0], v = x[1], r2 = u * u + v * v;
  double c = 1.0 - w * w + 0.75 * d->gamma * r2;
  R[0] = -2.0 * d->zeta * w * u + c * v;
  R[1] = -2.0 * d->zeta * w * v + d->F - c * u;
  return 0;
}

static int duff_jac(void *user, const double *x, double w, double *J, double *R, int *fw) {
  const duff *d = user;
  double u = x[0], v = x[1], r2 = u * u + v * v;
  double c = 1.0 - w * w + 0.75 * d->gamma * r2;
  double g = 1.5 * d->gamma; /* dc/du = g u, dc/dv = g v */
  J[0] = -2.0 * d->zeta * w + g * u * v;
  J[1] = c + g * v * v;
  J[2] = -2.0 * d->zeta * u - 2.0 * w * v;
  J[3] = -c - g * u * u;
  J[4] = -2.0 * d->zeta * w - g * u * v;
  J[5] = -2.0 * d->zeta * v + 2.0 * w * u;
  duff_res(user, x, w, R);
  *fw = 1;
  return 0;
}

/* eigenvalues of the averaged flow (R / (2w))_x */
static int duff_test(void *user, const double *x, double w, double *wr, double *wi, double *aux) {
  double J[6], R[2], A[4];
  int fw;
  duff_jac(user, x, w, J, R, &fw);
  A[0] = J[0] / (2 * w);
  A[1] = J[1] / (2 * w);
  A[2] = J[3] / (2 * w);
  A[3] = J[4] / (2 * w);
  aux[0] = hypot(x[0], x[1]);
  return la_eig(2, A, wr, wi);
}

/* discriminant of the cubic in z = A^2 at frequency w */
static double duff_disc(const duff *d, double w) {
  double c0 = 1.0 - w * w, e = 2.0 * d->zeta * w;
  double a = 9.0 / 16.0 * d->gamma * d->gamma, b = 1.5 * d->gamma * c0, c = c0 * c0 + e * e, dd = -d->F * d->F;
  return 18 * a * b * c * dd - 4 * b * b * b * dd + b * b * c * c - 4 * a * c * c * c - 27 * a * a * dd * dd;
}

static int duff_folds(const duff *d, double w0, double w1, double *fold, int max) {
  int nf = 0, N = 20000;
  double h = (w1 - w0) / N, prev = duff_disc(d, w0);
  for (int i = 1; i <= N && nf < max; i++) {
    double w = w0 + i * h, cur = duff_disc(d, w);
    if ((prev > 0) != (cur > 0)) {
      double lo = w - h, hi = w;
      for (int k = 0; k < 200; k++) {
        double m = 0.5 * (lo + hi);
        if ((duff_disc(d, m) > 0) == (duff_disc(d, lo) > 0)) lo = m; else hi = m;
      }
      fold[nf++] = 0.5 * (lo + hi);
    }
    prev = cur;
  }
  return nf;
}

static void check_duffing(int analytic_jac, int dir) {
  duff d = {0.05, 0.3, 0.1};
  double wf[4];
  int nf = duff_folds(&d, 0.5, 2.0, wf, 4);
  CHECK_MSG(nf == 2, "independent fold count %d", nf);
  if (nf != 2) return;

  cont_problem pb = {2, duff_res, analytic_jac ? duff_jac : NULL, duff_test, CONT_SPEC_EIGEN, 2, 1, &d};
  cont_opts o;
  cont_opts_default(&o);
  o.lam_min = 0.5;
  o.lam_max = 2.0;
  o.ds_max = 0.05;
  o.dir = dir;
  if (!analytic_jac) o.tol = 1e-9;
  /* start far from resonance: the linear response at w = 0.5 (or in the middle for dir = 0) */
  double w0 = dir == 0 ? 0.8 : 0.5;
  double x0[2] = {d.F / (1.0 - w0 * w0), 0.0};
  cont_branch *b = NULL;
  char err[256];
  int rc = cont_trace(&pb, &o, x0, w0, &b, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  if (rc != 0) return;

  /* ends on both bounds */
  CHECK_NEAR(b->lam[0], dir == 0 ? 0.5 : w0, 1e-12);
  CHECK_NEAR(b->lam[b->np - 1], 2.0, 1e-12);
  CHECK(b->stop[1] == CONT_STOP_BOUND);

  /* every point satisfies the amplitude equation */
  double maxrel = 0.0, Amax = 0.0, wAmax = 0.0;
  for (int i = 0; i < b->np; i++) {
    double w = b->lam[i], A2 = b->x[2 * i] * b->x[2 * i] + b->x[2 * i + 1] * b->x[2 * i + 1];
    double c = 1 - w * w + 0.75 * d.gamma * A2, e = 2 * d.zeta * w;
    double rel = fabs((c * c + e * e) * A2 - d.F * d.F) / (d.F * d.F);
    if (rel > maxrel) maxrel = rel;
    if (sqrt(A2) > Amax) {
      Amax = sqrt(A2);
      wAmax = w;
    }
    CHECK(b->aux[i] == sqrt(A2) || fabs(b->aux[i] - sqrt(A2)) < 1e-14);
  }
  CHECK_MSG(maxrel < 1e-7, "amplitude equation residual %.3g", maxrel);

  /* the peak lies on the backbone: A = F/(2 zeta w), w^2 = 1 + 3/4 gamma A^2 */
  double ws = 1.0;
  for (int k = 0; k < 200; k++) {
    double A = d.F / (2 * d.zeta * ws);
    ws = sqrt(1 + 0.75 * d.gamma * A * A);
  }
  double As = d.F / (2 * d.zeta * ws);
  CHECK_NEAR(Amax, As, 2e-3 * As);   /* sampled maximum: step-size limited */
  CHECK_NEAR(wAmax, ws, 2e-2);

  /* both folds, located, at the discriminant's roots, stability flips */
  int nfold = 0;
  for (int e = 0; e < b->nev; e++) {
    const cont_event *ev = &b->ev[e];
    CHECK_MSG(ev->kind == CONT_EV_FOLD, "unexpected event %s at %.6g", cont_event_name(ev->kind), ev->lam);
    if (ev->kind != CONT_EV_FOLD) continue;
    CHECK(ev->located);
    double best = fmin(fabs(ev->lam - wf[0]), fabs(ev->lam - wf[1]));
    CHECK_MSG(best < 1e-6, "fold at %.9f, discriminant roots %.9f %.9f", ev->lam, wf[0], wf[1]);
    int k = ev->index;
    CHECK_MSG(b->stable[k] != b->stable[k + 1], "stability does not flip at fold %.6g", ev->lam);
    CHECK(b->stable[k] != -2 && b->stable[k + 1] != -2);
    nfold++;
  }
  CHECK_MSG(nfold == 2, "%d folds found", nfold);
  if (nfold == 2) {
    /* upper fold first along the branch (hardening), lower after it */
    CHECK_NEAR(b->ev[0].lam, fmax(wf[0], wf[1]), 1e-6);
    CHECK_NEAR(b->ev[1].lam, fmin(wf[0], wf[1]), 1e-6);
    /* stable - unstable - stable: one unstable real eigenvalue on the middle part */
    int k = b->ev[0].index + 1;
    CHECK(b->stable[k] == -1 && b->nunst[k] == 1);
    CHECK(b->stable[0] == 1 && b->stable[b->np - 1] == 1);
  }
  cont_branch_destroy(b);
}

/* x' = lam x - y - x r^2, y' = x + lam y - y r^2: Hopf at lam = 0, omega 1 */
static int hopf_res(void *user, const double *x, double lam, double *F) {
  (void)user;
  double r2 = x[0] * x[0] + x[1] * x[1];
  F[0] = lam * x[0] - x[1] - x[0] * r2;
  F[1] = x[0] + lam * x[1] - x[1] * r2;
  return 0;
}
static int hopf_test(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  (void)aux;
  double J[6];
  cont_problem pb = {2, hopf_res, NULL, NULL, CONT_SPEC_NONE, 0, 0, user};
  if (cont_jac_fd(&pb, x, lam, 1e-7, J) != 0) return -1;
  double A[4] = {J[0], J[1], J[3], J[4]};
  return la_eig(2, A, wr, wi);
}

static void check_hopf(void) {
  cont_problem pb = {2, hopf_res, NULL, hopf_test, CONT_SPEC_EIGEN, 2, 0, NULL};
  cont_opts o;
  cont_opts_default(&o);
  o.lam_min = -0.5;
  o.lam_max = 0.5;
  o.stab_tol = 1e-6;
  o.tol = 1e-12;
  double x0[2] = {0, 0};
  cont_branch *b = NULL;
  char err[256];
  CHECK(cont_trace(&pb, &o, x0, -0.5, &b, err, sizeof err) == 0);
  if (!b) return;
  CHECK(b->nev == 1);
  if (b->nev == 1) {
    CHECK(b->ev[0].kind == CONT_EV_HOPF);
    CHECK_NEAR(b->ev[0].lam, 0.0, 1e-6);
    CHECK_NEAR(b->ev[0].omega, 1.0, 1e-5);
    CHECK(b->stable[b->ev[0].index] == 1 && b->stable[b->ev[0].index + 1] == -1);
  }
  cont_branch_destroy(b);
}

/* logistic map g(x) = lam x (1 - x); F = g - x; multiplier 2 - lam on x = 1 - 1/lam */
static int logi_res(void *user, const double *x, double lam, double *F) {
  (void)user;
  F[0] = lam * x[0] * (1 - x[0]) - x[0];
  return 0;
}
static int logi_test(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  (void)user;
  (void)aux;
  wr[0] = lam * (1 - 2 * x[0]);
  wi[0] = 0;
  return 0;
}

static void check_logistic(void) {
  cont_problem pb = {1, logi_res, NULL, logi_test, CONT_SPEC_FLOQUET, 1, 0, NULL};
  cont_opts o;
  cont_opts_default(&o);
  o.lam_min = 0.5;
  o.lam_max = 3.5;
  o.tol = 1e-12;
  double x0[1] = {1 - 1 / 0.5};
  cont_branch *b = NULL;
  char err[256];
  CHECK(cont_trace(&pb, &o, x0, 0.5, &b, err, sizeof err) == 0);
  if (!b) return;
  int bp = 0, pd = 0;
  for (int e = 0; e < b->nev; e++) {
    if (b->ev[e].kind == CONT_EV_BRANCH) {
      bp++;
      /* at a transcritical point the bordered Jacobian is singular and the
       * corrector may land on the crossing branch: only the bracket is
       * interpolated there, so the tolerance is the step's, not Newton's */
      CHECK_NEAR(b->ev[e].lam, 1.0, 1e-3);
    } else if (b->ev[e].kind == CONT_EV_PD) {
      pd++;
      CHECK_NEAR(b->ev[e].lam, 3.0, 1e-7);
      CHECK_NEAR(b->ev[e].x[0], 1 - 1 / 3.0, 1e-7);
    } else {
      CHECK_MSG(0, "unexpected %s at %g", cont_event_name(b->ev[e].kind), b->ev[e].lam);
    }
  }
  CHECK(bp == 1 && pd == 1);
  /* unstable (m > 1) below 1, stable in (1, 3), unstable (m < -1) above 3 */
  for (int i = 0; i < b->np; i++) {
    double l = b->lam[i];
    if (l < 0.99) CHECK(b->stable[i] == -1);
    if (l > 1.01 && l < 2.99) CHECK(b->stable[i] == 1);
    if (l > 3.01) CHECK(b->stable[i] == -1);
  }
  cont_branch_destroy(b);
}

/* z -> lam R(0.7) z - |z|^2 z: multipliers lam e^{+-0.7 i} at z = 0 */
static int ns_res(void *user, const double *x, double lam, double *F) {
  (void)user;
  double c = cos(0.7), s = sin(0.7), r2 = x[0] * x[0] + x[1] * x[1];
  F[0] = lam * (c * x[0] - s * x[1]) - r2 * x[0] - x[0];
  F[1] = lam * (s * x[0] + c * x[1]) - r2 * x[1] - x[1];
  return 0;
}
static int ns_test(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  (void)aux;
  double J[6];
  cont_problem pb = {2, ns_res, NULL, NULL, CONT_SPEC_NONE, 0, 0, user};
  if (cont_jac_fd(&pb, x, lam, 1e-7, J) != 0) return -1;
  double A[4] = {J[0] + 1, J[1], J[3], J[4] + 1}; /* map Jacobian = F_x + I */
  return la_eig(2, A, wr, wi);
}

static void check_ns(void) {
  cont_problem pb = {2, ns_res, NULL, ns_test, CONT_SPEC_FLOQUET, 2, 0, NULL};
  cont_opts o;
  cont_opts_default(&o);
  o.lam_min = 0.5;
  o.lam_max = 1.5;
  o.stab_tol = 1e-6;
  o.tol = 1e-12;
  double x0[2] = {0, 0};
  cont_branch *b = NULL;
  char err[256];
  CHECK(cont_trace(&pb, &o, x0, 0.5, &b, err, sizeof err) == 0);
  if (!b) return;
  CHECK(b->nev == 1);
  if (b->nev == 1) {
    CHECK(b->ev[0].kind == CONT_EV_NS);
    CHECK_NEAR(b->ev[0].lam, 1.0, 1e-6);
    CHECK_NEAR(b->ev[0].omega, 0.7, 1e-5);
  }
  cont_branch_destroy(b);
}

/* fixed-lam Newton converges quadratically from a nearby guess */
static void check_newton(void) {
  duff d = {0.05, 0.3, 0.1};
  cont_problem pb = {2, duff_res, duff_jac, NULL, CONT_SPEC_NONE, 0, 0, &d};
  cont_opts o;
  cont_opts_default(&o);
  double x[2] = {0.0, 0.0};
  int it = 0;
  char err[256];
  CHECK(cont_newton(&pb, &o, x, 0.5, &it, err, sizeof err) == 0);
  double R[2];
  duff_res(&d, x, 0.5, R);
  CHECK(fabs(R[0]) < 1e-10 && fabs(R[1]) < 1e-10);
  CHECK(it <= 6);
  /* an impossible tolerance fails with a message naming the call */
  o.tol = 0.0;
  o.newton_max = 3;
  x[0] = x[1] = 0.0;
  CHECK(cont_newton(&pb, &o, x, 0.5, &it, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "cont_newton");
}

int main(void) {
  check_duffing(1, 1);
  check_duffing(0, 1);
  check_duffing(1, 0);
  check_hopf();
  check_logistic();
  check_ns();
  check_newton();
  cont_branch_destroy(NULL);
  CHECK_DONE();
}
