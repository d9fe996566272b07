/* test_hb.c: harmonic balance of the full equations against shooting.
 *
 * - the analytic Jacobian [dR/dX | dR/dp] = central differences of the
 *   residual (full and small-angle models, odd-only and all harmonics);
 * - the odd-harmonic orbit solves the all-harmonic system too (its even
 *   harmonics and mean vanish): the symmetry the reduction relies on;
 * - the monodromy along the harmonic-balance orbit = CVODES's sensitivities
 *   from the same initial state;
 * - the condensed problem (xi eliminated): Jacobian = central differences,
 *   X(T) solves the R1 rows exactly; the c1 = 0 guard;
 * - hysteresis example: H by the convergence test (HB_H_TOL); the frequency response's
 *   amplitudes = shooting's (each sampled point re-solved by shooting from
 *   its state) to 1e-6; its two folds and two Neimark-Sacker points = those
 *   of shooting continuation run locally around each event;
 * - a paper case (Figs 12-13, c1 = 0.03): amplitudes = shooting's to 1e-6. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case.h"
#include "check.h"
#include "hb.h"

/* a workspace with 7 harmonics on the hysteresis example's parameters */
static const cp_params P7 = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
static hb *ws7(cp_model model, int symmetric) {
  hb_opts o;
  hb_opts_default(&o);
  o.H = 7;
  o.symmetric = symmetric;
  hb *h = NULL;
  char err[256];
  CHECK_MSG(hb_create(&P7, model, &o, &h, err, sizeof err) == 0, "%s", err);
  return h;
}

static void check_jacobian(cp_model model, int symmetric) {
  hb *h = ws7(model, symmetric);
  if (!h) return;
  int n = hb_size(h);
  CHECK(n == (symmetric ? 16 : 30));
  double *X = calloc((size_t)n, sizeof *X), *J = malloc(sizeof(double) * (size_t)(n * (n + 1)));
  double *R = malloc(sizeof(double) * (size_t)n), *Rp = malloc(sizeof(double) * (size_t)n),
         *Rm = malloc(sizeof(double) * (size_t)n);
  /* an orbit-like point with every harmonic present */
  for (int i = 0; i < n; i++) X[i] = 0.3 * sin(1.7 * i + 0.4) / (1.0 + i % (n / 2));
  double p = 0.72, hstep = 1e-6, maxd = 0.0, maxj = 0.0;
  CHECK(hb_jacobian(h, p, X, J, R) == 0);
  for (int j = 0; j <= n; j++) {
    double keep = j < n ? X[j] : p;
    if (j < n) X[j] = keep + hstep;
    CHECK(hb_residual(h, j < n ? p : p + hstep, X, Rp) == 0);
    if (j < n) X[j] = keep - hstep;
    CHECK(hb_residual(h, j < n ? p : p - hstep, X, Rm) == 0);
    if (j < n) X[j] = keep;
    for (int i = 0; i < n; i++) {
      double fd = (Rp[i] - Rm[i]) / (2 * hstep);
      maxd = fmax(maxd, fabs(fd - J[i * (n + 1) + j]));
      maxj = fmax(maxj, fabs(J[i * (n + 1) + j]));
    }
  }
  CHECK_MSG(maxd < 1e-8 * (1.0 + maxj), "Jacobian vs central differences (model %d, symmetric %d): %.3g (scale %.3g)",
            (int)model, symmetric, maxd, maxj);
  /* the residual returned with the Jacobian is the residual */
  CHECK(hb_residual(h, p, X, Rp) == 0);
  for (int i = 0; i < n; i++) CHECK_NEAR(R[i], Rp[i], 1e-15);
  free(X);
  free(J);
  free(R);
  free(Rp);
  free(Rm);
  hb_destroy(h);
}

/* odd-only orbit, embedded in all harmonics, still solves the full system;
 * the monodromy of both layouts and of CVODES agree */
/* The condensed problem (xi eliminated): its Jacobian against central
 * differences of its residual, and X(T) solving the R1 rows of the full
 * residual with the R2 rows equal to the condensed residual. */
static void check_condensed(cp_model model, int symmetric) {
  hb *h = ws7(model, symmetric);
  if (!h) return;
  cp_params P = P7;
  int n = hb_size(h), m = n / 2;
  double *T = calloc((size_t)m, sizeof(double)), *J = calloc((size_t)(m * (m + 1)), sizeof(double));
  double *R = calloc((size_t)m, sizeof(double)), *Rp = calloc((size_t)m, sizeof(double)), *Rm = calloc((size_t)m, sizeof(double));
  double *X = calloc((size_t)n, sizeof(double)), *Rf = calloc((size_t)n, sizeof(double));
  double p = 0.83;
  /* a large-amplitude theta with a few harmonics */
  for (int i = 0; i < m; i++) T[i] = 0.6 / (1.0 + 3.0 * i) * (i % 2 ? -1.0 : 1.0);
  CHECK(hb_jacobian_red(h, p, T, J, R) == 0);
  double maxd = 0.0, maxj = 0.0, hstep = 1e-6;
  for (int j = 0; j <= m; j++) {
    if (j < m) T[j] += hstep;
    CHECK(hb_residual_red(h, j < m ? p : p + hstep, T, Rp) == 0);
    if (j < m) T[j] -= 2.0 * hstep;
    CHECK(hb_residual_red(h, j < m ? p : p - hstep, T, Rm) == 0);
    if (j < m) T[j] += hstep;
    for (int i = 0; i < m; i++) {
      double fd = (Rp[i] - Rm[i]) / (2.0 * hstep), an = J[i * (m + 1) + j];
      maxd = fmax(maxd, fabs(fd - an));
      maxj = fmax(maxj, fabs(an));
    }
  }
  CHECK_MSG(maxd < 1e-7 * (1.0 + maxj), "condensed Jacobian vs central differences (model %d, symmetric %d): %.3g (scale %.3g)",
            model, symmetric, maxd, maxj);
  hb_expand(h, p, T, X);
  CHECK(hb_residual(h, p, X, Rf) == 0);
  double r1 = 0.0, d2 = 0.0;
  for (int i = 0; i < m; i++) r1 = fmax(r1, fabs(Rf[i])), d2 = fmax(d2, fabs(Rf[m + i] - R[i]));
  CHECK_MSG(r1 < 1e-13 && d2 < 1e-13, "condensed: R1(X(T)) = %.3g, R2 - condensed residual = %.3g", r1, d2);
  for (int i = 0; i < m; i++) CHECK_NEAR(X[m + i], T[i], 0.0);
  /* c1 = 0 with p = 1 in the window: the xi block of harmonic 1 is singular there */
  CHECK(hb_condensable(h, 0.9, 1.1));
  P.c1 = 0.0;
  hb_set_params(h, &P);
  CHECK(hb_condense_margin(h, 1.0) == 0.0 && !hb_condensable(h, 0.9, 1.1) && hb_condensable(h, 1.05, 1.1));
  free(T), free(J), free(R), free(Rp), free(Rm), free(X), free(Rf);
  hb_destroy(h);
}

static void check_symmetry_and_monodromy(void) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  hb_opts o;
  hb_opts_default(&o);
  o.H = 23;
  hb *hs = NULL, *hf = NULL;
  char err[256];
  CHECK_MSG(hb_create(&P, CP_MODEL_FULL, &o, &hs, err, sizeof err) == 0, "%s", err);
  o.symmetric = 0;
  CHECK_MSG(hb_create(&P, CP_MODEL_FULL, &o, &hf, err, sizeof err) == 0, "%s", err);
  if (!hs || !hf) return;
  int ns = hb_size(hs), nf = hb_size(hf);
  double *Xs = calloc((size_t)ns, sizeof *Xs), *Xf = calloc((size_t)nf, sizeof *Xf),
         *Rf = calloc((size_t)nf, sizeof *Rf);
  double p = 1.0 - 0.30; /* inside the hysteresis window: large swings */
  shoot_orbit os, of;
  hb_linear_guess(hs, p, Xs);
  CHECK_MSG(hb_orbit_solve(hs, p, Xs, &os, err, sizeof err) == 0, "%s", err);
  hb_resize(hs, Xs, hf, Xf);
  CHECK(hb_residual(hf, p, Xf, Rf) == 0);
  double rmax = 0.0;
  for (int i = 0; i < nf; i++) rmax = fmax(rmax, fabs(Rf[i]));
  CHECK_MSG(rmax < 1e-11, "odd-harmonic orbit in the all-harmonic residual: %.3g", rmax);
  CHECK_MSG(hb_orbit_solve(hf, p, Xf, &of, err, sizeof err) == 0, "%s", err);
  for (int k = 0; k <= 22; k += 2) {
    double a, b;
    hb_coef(hf, Xf, 1, k, &a, &b);
    CHECK_MSG(fabs(a) + fabs(b) < 1e-12, "even harmonic %d of th: %.3g %.3g", k, a, b);
  }
  double dm = 0.0;
  for (int i = 0; i < 16; i++) dm = fmax(dm, fabs(os.M[i] - of.M[i]));
  CHECK_MSG(dm < 1e-9, "monodromy, half period squared vs whole period: %.3g", dm);
  /* CVODES from the same state */
  shooter *s = NULL;
  CHECK_MSG(shoot_create(&P, CP_MODEL_FULL, NULL, &s, err, sizeof err) == 0, "%s", err);
  if (s) {
    double yT[4], M[16];
    CHECK(shoot_flow(s, p, os.y0, yT, M, NULL, NULL, err, sizeof err) == 0);
    double dy = 0.0, dM = 0.0, sc = 0.0;
    for (int i = 0; i < 4; i++) dy = fmax(dy, fabs(yT[i] - os.y0[i]));
    for (int i = 0; i < 16; i++) {
      dM = fmax(dM, fabs(M[i] - os.M[i]));
      sc = fmax(sc, fabs(M[i]));
    }
    CHECK_MSG(dy < 1e-5, "harmonic-balance orbit is periodic under the exact flow: |y(2 pi) - y0| = %.3g", dy);
    CHECK_MSG(dM < 1e-5 * sc, "monodromy vs CVODES sensitivities: %.3g (scale %.3g)", dM, sc);
    shoot_destroy(s);
  }
  free(Xs);
  free(Xf);
  free(Rf);
  hb_destroy(hs);
  hb_destroy(hf);
}

/* max |amp_hb - amp_shoot| over about nsample points spread along the branches */
static double agreement(hb *h, shooter *s, const shoot_frc *fr, int nsample, int *ncmp) {
  int total = 0;
  for (int b = 0; b < fr->nbranch; b++) total += fr->br[b]->np;
  int stride = total / nsample > 1 ? total / nsample : 1;
  double da = 0.0;
  char err[256];
  *ncmp = 0;
  for (int b = 0, g = 0; b < fr->nbranch; b++) {
    const cont_branch *br = fr->br[b];
    for (int i = 0; i < br->np; i++, g++) {
      if (g % stride) continue;
      double p = 1.0 + br->lam[i], y[4];
      shoot_orbit oh, ob;
      if (hb_describe(h, p, br->x + (size_t)i * (size_t)br->n, &oh, err, sizeof err) != 0) return INFINITY;
      memcpy(y, oh.y0, sizeof y);
      if (shoot_orbit_solve(s, p, y, &ob, err, sizeof err) != 0) return INFINITY;
      da = fmax(da, fmax(fabs(ob.amp_xi - oh.amp_xi), fabs(ob.amp_th - oh.amp_th)));
      (*ncmp)++;
    }
  }
  return da;
}

static void check_case(const char *file, int want_events) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/%s", CP_SOURCE_DIR, file);
  cp_group g;
  CHECK_MSG(case_load(path, &g, err, sizeof err) == 0, "%s", err);
  if (g.ncase < 1) return;
  const cp_case *c = &g.cases[0];
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = c->analysis.sigma1_min;
  fo.sigma1_max = c->analysis.sigma1_max;
  hb_hchoice hc;
  CHECK_MSG(hb_choose_H(&c->par, c->model, NULL, &fo, 3, 41, HB_H_TOL, &hc, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(hc.err <= HB_H_TOL && hc.H < 37, "%s: H = %d, convergence %.3g", file, hc.H, hc.err);
  printf("%s: H = %d (|amp(H) - amp(H+4)| = %.2g, largest th amplitude %.3g)\n", file, hc.H, hc.err, hc.amp_max);
  hb_opts ho;
  hb_opts_default(&ho);
  ho.H = hc.H;
  hb *h = NULL;
  shooter *s = NULL;
  CHECK_MSG(hb_create(&c->par, c->model, &ho, &h, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(shoot_create(&c->par, c->model, NULL, &s, err, sizeof err) == 0, "%s", err);
  shoot_frc fr = {0};
  if (h && s) {
    CHECK_MSG(hb_frc_trace(h, &fo, &fr, err, sizeof err) == 0, "%s", err);
    CHECK(fr.nbranch >= 1);
    int ncmp = 0;
    double da = agreement(h, s, &fr, 16, &ncmp);
    CHECK_MSG(da <= 1e-6, "%s: amplitudes vs shooting: %.3g", file, da);
    CHECK(ncmp >= 12);
    printf("%s: %d points re-solved by shooting, max amplitude difference %.2g\n", file, ncmp, da);
    int nev = 0;
    for (int b = 0; b < fr.nbranch; b++)
      for (int e = 0; e < fr.br[b]->nev; e++, nev++) {
        const cont_event *ev = &fr.br[b]->ev[e];
        double ls = hb_event_shoot(s, h, fr.br[b], ev);
        CHECK_MSG(fabs(ls - ev->lam) <= 1e-6, "%s: %s at sigma1 = %.10f, shooting %.10f", file,
                  cont_event_name(ev->kind), ev->lam, ls);
        printf("%s: %s at sigma1 = %.10f (shooting %.10f)\n", file, cont_event_name(ev->kind), ev->lam, ls);
      }
    CHECK_MSG(nev == want_events, "%s: %d events, want %d", file, nev, want_events);
  }
  shoot_frc_free(&fr);
  shoot_destroy(s);
  hb_destroy(h);
  group_free(&g);
}

static void check_bad_input(void) {
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  hb_opts o;
  hb_opts_default(&o);
  hb *h = NULL;
  char err[256];
  o.H = 0;
  CHECK(hb_create(&P, CP_MODEL_FULL, &o, &h, err, sizeof err) != 0 && h == NULL);
  CHECK_STR_CONTAINS(err, "harmonics");
  o.H = 9;
  o.nfft = 24;
  CHECK(hb_create(&P, CP_MODEL_FULL, &o, &h, err, sizeof err) != 0 && h == NULL);
  CHECK_STR_CONTAINS(err, "nfft");
  hb_destroy(NULL);
}

int main(void) {
  check_jacobian(CP_MODEL_FULL, 1);
  check_jacobian(CP_MODEL_FULL, 0);
  check_jacobian(CP_MODEL_SMALL, 1);
  check_condensed(CP_MODEL_FULL, 1);
  check_condensed(CP_MODEL_FULL, 0);
  check_condensed(CP_MODEL_SMALL, 1);
  check_symmetry_and_monodromy();
  check_bad_input();
  check_case("cases/examples/hysteresis.yaml", 4);
  check_case("cases/paper/fig12.yaml", 0);
  CHECK_DONE();
}
