/* test_steady.c: (34)'s steady states from the quintic (equations to 1e-10,
 * Sturm counts, no root lost on a fine sigma1 grid, branches through folds),
 * Gamma1 = Gamma3 = 0 for (34), characteristic polynomial vs eigenvalues
 * (Vieta), Routh-Hurwitz vs eigenvalues for the corrected flow. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "steady.h"

/* a dimensionless case with up to three states per sigma1 and two folds */
static sf_params multi(void) {
  sf_params P = {0.05, 1.0, 1.05, 0.01, 0.03, 0.002, 0.0, 0.003};
  return P;
}

/* relative residual of docs/theory.md §3's two equations, written out independently */
static double notes_resid(const sf_params *P, const double u[4]) {
  double a = u[0], b = u[1], K2 = P->K * P->K, D = K2 - 1.0, m2a = P->mu * P->mu * P->alpha;
  double c1 = cos(u[2]), s2 = sin(u[3]);
  double t1[4] = {P->f * c1, a * 2 * P->sigma1, a * P->c1 * P->c1 / 4, a * m2a * (2 + K2 * b * b) / (2 * D)};
  double r1 = t1[0] + t1[1] + t1[2] + t1[3], s1 = fabs(t1[0]) + fabs(t1[1]) + fabs(t1[2]) + fabs(t1[3]);
  double lhs = P->alpha * P->mu / (2 * D) * a * (P->c2 - K2 * P->c1) * s2;
  double t2[3] = {m2a * K2 * K2 * b * (b * b + 4) / (8 * D), -P->c2 * P->c2 * b / 8, -b * (P->sigma1 + P->sigma2)};
  double r2 = lhs - t2[0] - t2[1] - t2[2], sc2 = fabs(lhs) + fabs(t2[0]) + fabs(t2[1]) + fabs(t2[2]);
  return fmax(fabs(r1) / s1, fabs(r2) / sc2);
}

static int sturm_positive(const sf_params *P) {
  double c[6];
  int n = 0;
  for (int s = 1; s >= -1; s -= 2) {
    st_quintic(P, s, c);
    n += st_sturm_count(5, c, 0.0, INFINITY);
  }
  return n;
}

/* Vieta: sum, pair sums, triple sums and product of the eigenvalues */
static void check_vieta(const st_point *pt) {
  double re[4], im[4];
  memcpy(re, pt->eig_re, sizeof re);
  memcpy(im, pt->eig_im, sizeof im);
  /* elementary symmetric polynomials e1..e4 of the complex eigenvalues */
  double er[5] = {1, 0, 0, 0, 0}, ei[5] = {0, 0, 0, 0, 0};
  for (int k = 0; k < 4; k++)
    for (int j = k + 1; j >= 1; j--) {
      double nr = er[j] + er[j - 1] * re[k] - ei[j - 1] * im[k];
      double ni = ei[j] + er[j - 1] * im[k] + ei[j - 1] * re[k];
      er[j] = nr;
      ei[j] = ni;
    }
  double scale = 0.0;
  for (int k = 0; k < 4; k++) scale = fmax(scale, hypot(re[k], im[k]));
  for (int j = 1; j <= 4; j++) {
    double want = (j % 2 ? -1.0 : 1.0) * er[j];
    double tol = 1e-9 * pow(1.0 + scale, j);
    CHECK_MSG(fabs(pt->gamma[j - 1] - want) <= tol, "Gamma%d = %.17g, Vieta %.17g", j, pt->gamma[j - 1], want);
    CHECK(fabs(ei[j]) <= tol);
  }
}

int main(void) {
  char err[256] = "";

  /* Sturm counts of a known polynomial: (x-1)(x-2)(x+3)(x^2+1) */
  {
    double c[6] = {-6, 7, -7, 7, -1, 1}; /* expanded below */
    /* (x-1)(x-2) = x^2 - 3x + 2; (x+3)(x^2+1) = x^3 + 3x^2 + x + 3 */
    double p[3] = {2, -3, 1}, q[4] = {3, 1, 3, 1};
    for (int i = 0; i < 6; i++) c[i] = 0.0;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 4; j++) c[i + j] += p[i] * q[j];
    CHECK(st_sturm_count(5, c, -INFINITY, INFINITY) == 3);
    CHECK(st_sturm_count(5, c, 0.0, INFINITY) == 2);
    CHECK(st_sturm_count(5, c, 1.5, 10.0) == 1);
  }

  sf_params P = multi();
  /* fine grid: every state satisfies the equations, counts agree with Sturm,
   * and counts change only in pairs (no root lost between steps) */
  int nfine = 4001, prev = -1, mism = 0, odd = 0, total = 0, maxn = 0;
  double worst = 0.0, worst_notes = 0.0, worst_g13 = 0.0;
  for (int k = 0; k < nfine; k++) {
    P.sigma1 = -0.1 + 0.2 * k / (nfine - 1);
    st_point pts[10];
    int n = 0;
    CHECK_MSG(st_paper34_states(&P, pts, &n, err, sizeof err) == 0, "%s", err);
    if (n != sturm_positive(&P)) mism++;
    if (prev >= 0 && (n - prev) % 2 != 0) odd++;
    prev = n;
    total += n;
    if (n > maxn) maxn = n;
    for (int i = 0; i < n; i++) {
      worst = fmax(worst, pts[i].resid);
      worst_notes = fmax(worst_notes, notes_resid(&P, pts[i].u));
      CHECK(pts[i].u[0] > 0 && pts[i].u[1] > 0);
      /* Gamma1 = Gamma3 = 0 for (34), relative to the Jacobian's scale */
      double s = 0.0;
      for (int j = 0; j < 4; j++) s = fmax(s, hypot(pts[i].eig_re[j], pts[i].eig_im[j]));
      worst_g13 = fmax(worst_g13, fabs(pts[i].gamma[0]) / (1e-300 + s));
      worst_g13 = fmax(worst_g13, fabs(pts[i].gamma[2]) / (1e-300 + s * s * s));
      CHECK(pts[i].cls != ST_STABLE); /* zero trace: never asymptotically stable */
      if (k % 400 == 0) check_vieta(&pts[i]);
    }
  }
  CHECK_MSG(worst <= 1e-10, "max relative residual of (34)'s rates %.3g", worst);
  CHECK_MSG(worst_notes <= 1e-10, "max relative residual of (35)-(36) %.3g", worst_notes);
  CHECK_MSG(worst_g13 <= 1e-10, "Gamma1, Gamma3 relative to |lambda| %.3g", worst_g13);
  CHECK_MSG(mism == 0, "%d sigma1 values where the root count differs from the Sturm count", mism);
  CHECK(odd == 0);
  CHECK(maxn == 3);
  printf("fine grid: %d states on %d sigma1 values, max %d per value\n", total, nfine, maxn);

  /* the diagram: branches through folds, every grid state on some branch */
  st_diagram d;
  CHECK_MSG(st_diagram_paper34(&P, -0.1, 0.1, 201, &d, err, sizeof err) == 0, "%s", err);
  {
    int nfold = 0;
    for (int e = 0; e < d.nevent; e++) {
      if (d.ev[e].kind != ST_EV_FOLD) continue;
      nfold++;
      /* the count changes by two across the fold */
      sf_params Q = P;
      st_point pts[10];
      int nl, nr;
      Q.sigma1 = d.ev[e].sigma1 - 1e-6;
      st_paper34_states(&Q, pts, &nl, err, sizeof err);
      Q.sigma1 = d.ev[e].sigma1 + 1e-6;
      st_paper34_states(&Q, pts, &nr, err, sizeof err);
      CHECK_MSG(abs(nl - nr) == 2, "fold at %g: %d vs %d states", d.ev[e].sigma1, nl, nr);
      /* and the fold is a double root of the quintic */
      double c[6];
      Q.sigma1 = d.ev[e].sigma1;
      int s = d.br[d.ev[e].branch].sign;
      st_quintic(&Q, s, c);
      double b = d.ev[e].u[1], F = 0, Fb = 0, sc = 0;
      for (int i = 5; i >= 0; i--) F = F * b + c[i];
      for (int i = 5; i >= 1; i--) Fb = Fb * b + i * c[i];
      for (int i = 0; i <= 5; i++) sc += fabs(c[i]) * pow(b, i);
      CHECK_MSG(fabs(F) <= 1e-9 * sc && fabs(Fb) * b <= 1e-6 * sc, "fold F = %g, F_b b = %g (scale %g)", F, Fb * b, sc);
    }
    CHECK(nfold == 2);
    /* every grid state appears on some branch */
    int lost = 0;
    for (int k = 0; k < 201; k++) {
      sf_params Q = P;
      Q.sigma1 = -0.1 + 0.2 * k / 200;
      st_point pts[10];
      int n;
      st_paper34_states(&Q, pts, &n, err, sizeof err);
      for (int i = 0; i < n; i++) {
        int found = 0;
        for (int ib = 0; ib < d.nbranch && !found; ib++)
          for (int j = 0; j < d.br[ib].n; j++)
            if (fabs(d.br[ib].pt[j].sigma1 - Q.sigma1) < 1e-14 &&
                fabs(d.br[ib].pt[j].u[1] - pts[i].u[1]) <= 1e-9 * pts[i].u[1]) {
              found = 1;
              break;
            }
        if (!found) lost++;
      }
    }
    CHECK_MSG(lost == 0, "%d grid states missing from the branches", lost);
    /* branches are ordered: consecutive sigma1 at most one grid step apart */
    for (int ib = 0; ib < d.nbranch; ib++)
      for (int j = 1; j < d.br[ib].n; j++)
        CHECK(fabs(d.br[ib].pt[j].sigma1 - d.br[ib].pt[j - 1].sigma1) <= 0.001 + 1e-12);
    char txt[4096];
    st_intervals_text(&d, txt, sizeof txt);
    CHECK_STR_CONTAINS(txt, "neutrally stable");
    CHECK_STR_CONTAINS(txt, "fold at sigma1");
    printf("%s", txt);
  }
  st_diagram_free(&d);
  st_diagram_free(NULL);

  /* corrected flow: the damped flow settles on its far-from-resonance state;
   * Newton polishes it; Routh-Hurwitz agrees with the eigenvalues */
  {
    sf_params Q = multi();
    Q.sigma1 = -0.08;
    double u0[4] = {0.01, 0.001, 0.5, 0.5}, tau[2] = {0.0, 4000.0}, out[8];
    CHECK_MSG(sf_integrate(SF_CORRECTED, &Q, u0, tau, 2, out, NULL, err, sizeof err) == 0, "%s", err);
    st_point pt;
    memset(&pt, 0, sizeof pt);
    pt.sigma1 = Q.sigma1;
    memcpy(pt.u, out + 4, sizeof pt.u);
    double before[4];
    memcpy(before, pt.u, sizeof before);
    CHECK_MSG(st_newton4(SF_CORRECTED, &Q, pt.u, err, sizeof err) == 0, "%s", err);
    CHECK_NEAR(pt.u[0], before[0], 1e-6);
    CHECK_NEAR(pt.u[1], before[1], 1e-6);
    CHECK(st_stability(SF_CORRECTED, &Q, &pt, err, sizeof err) == 0);
    CHECK(pt.resid < 1e-12);
    check_vieta(&pt);
    int rh_ok = pt.rh[0] > 0 && pt.rh[1] > 0 && pt.rh[2] > 0 && pt.rh[3] > 0;
    CHECK(rh_ok == (pt.cls == ST_STABLE));
    CHECK(pt.cls == ST_STABLE); /* it attracted the integration */
    printf("corrected flow at sigma1 = %g: a = %.6g, b = %.6g, %s, G = %.4g %.4g %.4g %.4g\n", Q.sigma1, pt.u[0],
           pt.u[1], st_class_name(pt.cls), pt.gamma[0], pt.gamma[1], pt.gamma[2], pt.gamma[3]);
  }
  CHECK_DONE();
}
