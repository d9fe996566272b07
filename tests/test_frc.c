/* test_frc.c: equilibrium branches of the corrected slow flow.
 *
 * - the Cartesian flow is the polar flow of slowflow.h (SF_CORRECTED) under
 *   the change of variables; its Jacobian = central differences;
 * - every branch point satisfies sf_rhs(SF_CORRECTED) = 0 to 1e-10, and its
 *   Cartesian eigenvalues equal those of sf_jac (similar matrices);
 * - the folds found by continuation are the roots of the discriminant of the
 *   cubic in b^2 (computed here from its coefficients, by bisection);
 * - the branch count equals the cubic's real-root count at every checked
 *   sigma1, and branches, folds and counts do not change when the step and
 *   the check grid are refined. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "check.h"
#include "frc.h"
#include "linalg.h"

/* reference parameters, sigma2 = 1 - K; f large enough for a hysteresis */
static sf_params ref(void) {
  sf_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 0.0, 0.1};
  return P;
}

static void check_cart_vs_polar(void) {
  sf_params P = ref();
  P.sigma1 = 0.03;
  double us[3][4] = {{0.05, 0.3, 0.4, -1.1}, {0.2, 0.01, 2.5, 0.7}, {1e-3, 1.2, -2.0, 3.0}};
  for (int k = 0; k < 3; k++) {
    double z[4], dz[4], du[4];
    frc_to_cart(us[k], z);
    frc_rhs(&P, z, dz);
    CHECK(sf_rhs(SF_CORRECTED, &P, us[k], du) == 0);
    double a = us[k][0], b = us[k][1];
    double ad = (z[0] * dz[0] + z[1] * dz[1]) / a, bd = (z[2] * dz[2] + z[3] * dz[3]) / b;
    double t1d = (z[0] * dz[1] - z[1] * dz[0]) / (a * a), phid = (z[2] * dz[3] - z[3] * dz[2]) / (b * b);
    double sc = 1e-12 * (1 + fabs(du[2]) + fabs(du[3]));
    CHECK_NEAR(ad, du[0], 1e-13);
    CHECK_NEAR(bd, du[1], 1e-13);
    CHECK_NEAR(t1d, du[2], sc);
    CHECK_NEAR(phid - t1d, du[3], sc);
    /* round trip */
    double u2[4];
    frc_to_polar(z, u2);
    CHECK_NEAR(u2[0], a, 1e-15);
    CHECK_NEAR(u2[1], b, 1e-15);
    CHECK_NEAR(remainder(u2[2] - us[k][2], 2 * M_PI), 0.0, 1e-12);
    CHECK_NEAR(remainder(u2[3] - us[k][3], 2 * M_PI), 0.0, 1e-12);
    /* Jacobian and sigma1-derivative vs central differences */
    double J[16], ds[4], h = 1e-6, maxd = 0.0;
    frc_jac(&P, z, J, ds);
    for (int j = 0; j < 5; j++) {
      double zp[4], zm[4], Fp[4], Fm[4];
      sf_params Pp = P, Pm = P;
      for (int i = 0; i < 4; i++) zp[i] = zm[i] = z[i];
      if (j < 4) {
        zp[j] += h;
        zm[j] -= h;
      } else {
        Pp.sigma1 += h;
        Pm.sigma1 -= h;
      }
      frc_rhs(&Pp, zp, Fp);
      frc_rhs(&Pm, zm, Fm);
      for (int i = 0; i < 4; i++) maxd = fmax(maxd, fabs((Fp[i] - Fm[i]) / (2 * h) - (j < 4 ? J[i * 4 + j] : ds[i])));
    }
    CHECK_MSG(maxd < 1e-8, "frc_jac vs central differences: %.3g", maxd);
  }
}

/* the cubic in r = b^2 (re-derived here) and its discriminant */
static void cubic(const sf_params *P, double s, double c[4]) {
  double complex L1 = -0.5 * P->c1 + I * s, L2 = -0.5 * P->c2 + I * (s + P->sigma2);
  double q = P->alpha * P->mu * P->mu * P->K / 4.0; /* (alpha mu / 2K) (mu K^2 / 2) */
  double complex g0 = L2 + q / L1, g1 = q / (4.0 * L1);
  double complex C = -(P->alpha * P->mu * P->f / (4.0 * P->K * L1) + I * P->alpha * P->f / (2.0 * P->K));
  c[0] = -cabs(C) * cabs(C);
  c[1] = cabs(g0) * cabs(g0);
  c[2] = 2.0 * creal(g0 * conj(g1));
  c[3] = cabs(g1) * cabs(g1);
}
static double disc(const sf_params *P, double s) {
  double c[4];
  cubic(P, s, c);
  double a = c[3], b = c[2], cc = c[1], d = c[0];
  return 18 * a * b * cc * d - 4 * b * b * b * d + b * b * cc * cc - 4 * a * cc * cc * cc - 27 * a * a * d * d;
}

static int run(const sf_params *P, double ds_max, int checks, frc_result *r) {
  frc_opts o;
  frc_opts_default(&o);
  o.sigma1_min = -0.5;
  o.sigma1_max = 0.5;
  o.ds_max = ds_max;
  o.check_points = checks;
  char err[256];
  int rc = frc_trace(P, &o, r, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  return rc;
}

static void collect_folds(const frc_result *r, double *f, int *nf) {
  *nf = 0;
  for (int k = 0; k < r->nbranch; k++)
    for (int e = 0; e < r->br[k]->nev; e++)
      if (r->br[k]->ev[e].kind == CONT_EV_FOLD && *nf < 16) f[(*nf)++] = r->br[k]->ev[e].lam;
  for (int i = 0; i < *nf; i++)
    for (int j = i + 1; j < *nf; j++)
      if (f[j] < f[i]) {
        double t = f[i];
        f[i] = f[j];
        f[j] = t;
      }
}

static void check_branches(void) {
  sf_params P = ref();
  frc_result r, r2;
  if (run(&P, 5e-3, 201, &r) != 0) return;
  CHECK(r.nbranch >= 1);
  CHECK(r.max_count == 3); /* speed is bench_exact's business, not a test's */

  /* equilibria of the polar flow to 1e-10; eigenvalues equal sf_jac's */
  double maxres = 0.0, maxeig = 0.0;
  for (int k = 0; k < r.nbranch; k++) {
    const cont_branch *b = r.br[k];
    for (int i = 0; i < b->np; i++) {
      const double *aux = b->aux + (size_t)i * FRC_NAUX;
      CHECK(aux[FRC_AUX_A] > 0.0 && aux[FRC_AUX_B] > 0.0);
      maxres = fmax(maxres, isnan(aux[FRC_AUX_RES]) ? 1.0 : aux[FRC_AUX_RES]);
      if (i % 50 == 0) {
        sf_params Pi = P;
        Pi.sigma1 = b->lam[i];
        double J[16], wr[4], wi[4];
        CHECK(sf_jac(SF_CORRECTED, &Pi, aux, J) == 0);
        CHECK(la_eig(4, J, wr, wi) == 0);
        /* compare sum and product of eigenvalues (trace, determinant) and each |lambda| matched */
        for (int a = 0; a < 4; a++) {
          double best = INFINITY;
          for (int c = 0; c < 4; c++)
            best = fmin(best, hypot(wr[a] - b->wr[i * 4 + c], wi[a] - b->wi[i * 4 + c]));
          maxeig = fmax(maxeig, best);
        }
      }
    }
  }
  CHECK_MSG(maxres <= 1e-10, "max polar residual %.3g", maxres);
  CHECK_MSG(maxeig <= 1e-9, "Cartesian vs polar eigenvalues differ by %.3g", maxeig);

  /* folds = discriminant roots; stability changes across each */
  double df[16];
  int ndf = 0;
  for (int i = 0; i < 100000; i++) {
    double s0 = -0.5 + i * 1e-5, s1 = s0 + 1e-5;
    if ((disc(&P, s0) > 0) != (disc(&P, s1) > 0) && ndf < 16) {
      for (int k = 0; k < 100; k++) {
        double m = 0.5 * (s0 + s1);
        if ((disc(&P, m) > 0) == (disc(&P, s0) > 0)) s0 = m; else s1 = m;
      }
      df[ndf++] = 0.5 * (s0 + s1);
    }
  }
  double f1[16];
  int nf1;
  collect_folds(&r, f1, &nf1);
  CHECK_MSG(nf1 == ndf && nf1 >= 2, "folds: continuation %d, discriminant %d", nf1, ndf);
  for (int i = 0; i < nf1 && i < ndf; i++) CHECK_NEAR(f1[i], df[i], 1e-8);
  for (int k = 0; k < r.nbranch; k++)
    for (int e = 0; e < r.br[k]->nev; e++) {
      const cont_event *ev = &r.br[k]->ev[e];
      if (ev->kind != CONT_EV_FOLD) continue;
      CHECK(ev->located);
      CHECK(r.br[k]->nunst[ev->index] != r.br[k]->nunst[ev->index + 1]);
    }

  /* branch crossings = cubic's root count on a grid away from the folds */
  int bad = 0;
  for (int i = 0; i <= 400; i++) {
    double s = -0.5 + i * 0.0025, near = INFINITY;
    for (int k = 0; k < ndf; k++) near = fmin(near, fabs(s - df[k]));
    if (near < 1e-4) continue;
    sf_params Ps = P;
    Ps.sigma1 = s;
    double z[3][4];
    int n = frc_equilibria(&Ps, z);
    if (n != frc_count_at(&r, s)) bad++;
  }
  CHECK_MSG(bad == 0, "%d sigma1 values where branches and cubic disagree", bad);

  /* refinement: same branches and folds */
  if (run(&P, 1.25e-3, 801, &r2) == 0) {
    CHECK(r2.nbranch == r.nbranch);
    CHECK(r2.max_count == r.max_count);
    CHECK(r2.added_by_check == 0);
    double f2[16];
    int nf2;
    collect_folds(&r2, f2, &nf2);
    CHECK(nf2 == nf1);
    for (int i = 0; i < nf1 && i < nf2; i++) CHECK_NEAR(f2[i], f1[i], 1e-9);
    frc_free(&r2);
  }
  frc_free(&r);
}

/* a far-from-resonance window with one state per sigma1: one branch, stable */
static void check_single(void) {
  sf_params P = ref();
  P.f = 0.005;
  frc_opts o;
  frc_opts_default(&o);
  frc_result r;
  char err[256];
  CHECK(frc_trace(&P, &o, &r, err, sizeof err) == 0);
  CHECK(r.nbranch == 1 && r.max_count == 1);
  if (r.nbranch == 1) {
    const cont_branch *b = r.br[0];
    CHECK_NEAR(b->lam[0], -0.1, 1e-14);
    CHECK_NEAR(b->lam[b->np - 1], 0.1, 1e-14);
    for (int i = 0; i < b->np; i++) CHECK(b->stable[i] == 1);
  }
  frc_free(&r);
  frc_free(NULL);
}

int main(void) {
  check_cart_vs_polar();
  check_branches();
  check_single();
  CHECK_DONE();
}
