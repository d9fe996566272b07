/* test_shoot.c: shooting for periodic orbits of the full equations.
 *
 * - monodromy matrix and dy/dp from the variational equations = central
 *   differences of the flow map;
 * - mu = 0 (cart decoupled from the pendulum): the exact FRC of xi is the
 *   linear oscillator's f / sqrt((1 - p^2)^2 + (c1 p)^2) at every point of
 *   the continued branch, and the Floquet multipliers have moduli
 *   exp(-c1 T/2) (cart pair) and exp(-c2 T/2) (pendulum pair: Liouville,
 *   the product of its pair is exp(-c2 T)), T = 2 pi / p;
 * - a coupled case: Newton converges from the linear guess, the orbit is
 *   periodic, and its first harmonic tends to the linear response as f -> 0. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "linalg.h"
#include "shoot.h"

static const double PI2 = 6.283185307179586;

static void check_monodromy_fd(void) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.005, 1.0};
  shooter *s = NULL;
  char err[256];
  CHECK_MSG(shoot_create(&P, CP_MODEL_FULL, NULL, &s, err, sizeof err) == 0, "%s", err);
  if (!s) return;
  double p = 0.97, y0[4] = {0.02, -0.01, 0.3, 0.1}, yT[4], M[16], dp[4];
  CHECK_MSG(shoot_flow(s, p, y0, yT, M, dp, NULL, err, sizeof err) == 0, "%s", err);
  double h = 1e-5, maxd = 0.0, maxm = 0.0;
  for (int j = 0; j < 5; j++) {
    double yp[4], ym[4], Tp[4], Tm[4];
    for (int i = 0; i < 4; i++) yp[i] = ym[i] = y0[i];
    double pp = p, pm = p;
    if (j < 4) {
      yp[j] += h;
      ym[j] -= h;
    } else {
      pp += h;
      pm -= h;
    }
    CHECK(shoot_flow(s, pp, yp, Tp, NULL, NULL, NULL, err, sizeof err) == 0);
    CHECK(shoot_flow(s, pm, ym, Tm, NULL, NULL, NULL, err, sizeof err) == 0);
    for (int i = 0; i < 4; i++) {
      double fd = (Tp[i] - Tm[i]) / (2 * h), an = (j < 4) ? M[i * 4 + j] : dp[i];
      maxd = fmax(maxd, fabs(fd - an));
      maxm = fmax(maxm, fabs(an));
    }
  }
  CHECK_MSG(maxd < 1e-6 * (1 + maxm), "sensitivities vs central differences: %.3g (scale %.3g)", maxd, maxm);
  /* the flow map without sensitivities gives the same end state */
  double yT2[4];
  CHECK(shoot_flow(s, p, y0, yT2, NULL, NULL, NULL, err, sizeof err) == 0);
  for (int i = 0; i < 4; i++) CHECK_NEAR(yT2[i], yT[i], 1e-9);
  /* a failing call names itself */
  CHECK(shoot_flow(s, -1.0, y0, yT, NULL, NULL, NULL, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "shoot_flow");
  shoot_destroy(s);
}

/* A shooter for P and its exact response over [lo, hi] into *frc (NULL after a failed check). */
static shooter *traced(const cp_params *P, double lo, double hi, shoot_frc *frc) {
  shooter *s = NULL;
  char err[256];
  memset(frc, 0, sizeof *frc);
  CHECK_MSG(shoot_create(P, CP_MODEL_FULL, NULL, &s, err, sizeof err) == 0, "%s", err);
  if (!s) return NULL;
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = lo, fo.sigma1_max = hi;
  CHECK_MSG(shoot_frc_trace(s, &fo, frc, err, sizeof err) == 0, "%s", err);
  return s;
}

static void check_mu0(void) {
  /* K = 0.75 keeps the pendulum resonance p = K outside the range */
  cp_params P = {0.0, 15.0, 0.75, 0.05, 0.04, 0.002, 1.0};
  shoot_frc frc;
  shooter *s = traced(&P, -0.1, 0.1, &frc);
  if (!s) return;
  CHECK(frc.nbranch == 1);
  if (frc.nbranch >= 1) {
    const cont_branch *b = frc.br[0];
    CHECK(b->np > 10);
    CHECK_NEAR(b->lam[0], -0.1, 1e-12);
    CHECK_NEAR(b->lam[b->np - 1], 0.1, 1e-12);
    double maxrel = 0.0, maxm1 = 0.0, maxm2 = 0.0;
    for (int i = 0; i < b->np; i++) {
      double p = 1 + b->lam[i], T = PI2 / p;
      double lin = P.f / sqrt((1 - p * p) * (1 - p * p) + (P.c1 * p) * (P.c1 * p));
      maxrel = fmax(maxrel, fabs(b->aux[i * b->naux + SHOOT_AUX_AMP_XI] - lin) / lin);
      /* sort the moduli: the two pairs are exp(-c2 T/2) > exp(-c1 T/2) */
      double m[4];
      for (int k = 0; k < 4; k++) m[k] = hypot(b->wr[i * 4 + k], b->wi[i * 4 + k]);
      for (int a = 0; a < 4; a++)
        for (int c = a + 1; c < 4; c++)
          if (m[c] > m[a]) {
            double t = m[a];
            m[a] = m[c];
            m[c] = t;
          }
      double e1 = exp(-P.c1 * T / 2), e2 = exp(-P.c2 * T / 2);
      maxm1 = fmax(maxm1, fmax(fabs(m[2] - e1), fabs(m[3] - e1)));
      maxm2 = fmax(maxm2, fmax(fabs(m[0] - e2), fabs(m[1] - e2)));
      CHECK(b->stable[i] == 1);
    }
    CHECK_MSG(maxrel < 1e-7, "exact FRC vs linear oscillator: max rel error %.3g", maxrel);
    CHECK_MSG(maxm1 < 1e-7, "cart multipliers vs exp(-c1 T/2): %.3g", maxm1);
    CHECK_MSG(maxm2 < 1e-7, "pendulum multipliers vs exp(-c2 T/2): %.3g", maxm2);
    CHECK(b->nev == 0);
  }
  shoot_frc_free(&frc);
  shoot_destroy(s);
}

/* coupled case: the first harmonic of xi and th approaches the linearised
 * response as f -> 0 (relative error ~ f^2), and the orbit is periodic */
static void check_small_forcing(void) {
  double prev = 0.0;
  for (int k = 0; k < 3; k++) {
    double f = 1e-3 / (1 << k);
    cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, f, 1.0};
    shooter *s = NULL;
    char err[256];
    CHECK_MSG(shoot_create(&P, CP_MODEL_FULL, NULL, &s, err, sizeof err) == 0, "%s", err);
    if (!s) return;
    double p = 1.05, y[4], lin[4];
    shoot_linear_guess(&P, p, lin);
    for (int i = 0; i < 4; i++) y[i] = lin[i];
    shoot_orbit orb;
    CHECK_MSG(shoot_orbit_solve(s, p, y, &orb, err, sizeof err) == 0, "%s", err);
    double yT[4];
    CHECK(shoot_flow(s, p, y, yT, NULL, NULL, NULL, err, sizeof err) == 0);
    for (int i = 0; i < 4; i++) CHECK_NEAR(yT[i], y[i], 1e-8);
    double ath = hypot(lin[2], lin[3] / p), rel = fabs(orb.amp_th - ath) / ath;
    if (k > 0) CHECK_MSG(rel < prev / 3.0, "nonlinear correction does not fall like f^2: %.3g -> %.3g", prev, rel);
    prev = rel;
    CHECK(orb.ptp_xi > 1.9 * orb.amp_xi && orb.ptp_xi < 2.1 * orb.amp_xi);
    shoot_destroy(s);
  }
  CHECK(prev < 1e-3);
}

/* symmetric orbits from their first half (shoot.c, docs/theory.md §4):
 * along the hysteresis example's exact response (folds, Neimark-Sacker
 * points), every point's stored description equals that of the whole period
 * with the variational equations (shoot_flow: monodromy, samples) */
static void check_half_period(void) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  shoot_frc frc;
  shooter *s = traced(&P, -0.45, -0.2, &frc);
  if (!s) return;
  char err[256];
  long nh = shoot_nhalf(s), npt = 0;
  double damp = 0.0, dmult = 0.0, samp[128 * 4];
  for (int k = 0; k < frc.nbranch; k++) {
    const cont_branch *b = frc.br[k];
    for (int i = 0; i < b->np; i++, npt++) {
      double p = 1.0 + b->lam[i], yT[4], M[16], dp[4], wr[4], wi[4];
      const double *y0 = b->x + 4 * i, *aux = b->aux + (size_t)i * (size_t)b->naux;
      CHECK_MSG(shoot_flow(s, p, y0, yT, M, dp, samp, err, sizeof err) == 0, "%s", err);
      /* first harmonics of xi and theta (the periodic trapezoid rule, as shoot.c) */
      for (int v = 0; v < 2; v++) {
        double re = 0.0, im = 0.0;
        for (int j = 0; j < 128; j++) {
          re += samp[4 * j + 2 * v] * cos(PI2 * j / 128);
          im -= samp[4 * j + 2 * v] * sin(PI2 * j / 128);
        }
        damp = fmax(damp, fabs(hypot(re, im) / 64.0 - aux[v ? SHOOT_AUX_AMP_TH : SHOOT_AUX_AMP_XI]));
      }
      if (la_eig(4, M, wr, wi) != 0) continue;
      /* each stored multiplier has a whole-period one next to it */
      for (int j = 0; j < 4; j++) {
        double best = INFINITY;
        for (int q = 0; q < 4; q++) best = fmin(best, hypot(wr[q] - b->wr[4 * i + j], wi[q] - b->wi[4 * i + j]));
        dmult = fmax(dmult, best);
      }
    }
  }
  printf("half periods: %ld variational periods for %ld points; |amp - whole period| <= %.2g, "
         "|multiplier - whole period| <= %.2g\n", nh, npt, damp, dmult);
  CHECK(nh >= npt / 2); /* most converged points are symmetric orbits */
  CHECK_MSG(damp <= 1e-9, "amplitudes of half and whole periods differ by %.3g", damp);
  CHECK_MSG(dmult <= 1e-7, "multipliers of half and whole periods differ by %.3g", dmult);
  shoot_frc_free(&frc);
  shoot_destroy(s);
}

int main(void) {
  check_half_period();
  check_monodromy_fd();
  check_mu0();
  check_small_forcing();
  shoot_destroy(NULL);
  CHECK_DONE();
}
