/* test_modal.c: the modal asymptotics of docs/theory.md §8 against the model.
 *
 * Every coefficient is checked against a numerical projection of model_rhs in
 * modal coordinates eta (q = Phi eta, eta'' = Phi^-1 q''):
 *  - modes: Phi^T M0 Phi = I; d eta''/d eta = -diag(w^2), d eta''/d eta' =
 *    -Phi^T D Phi, d eta''/df = Phi^T (1, 1) by central differences at rest;
 *  - the cubic remainder: Richardson extraction (s = 0.0025, 0.005, 0.01) of the
 *    third-order part of eta''(s eta, s eta', s f) on 24 random directions (more than the 20 cubic
 *    monomials of (eta_a, eta_b, eta_a', eta_b'), and with f) against
 *    Phi^T md_cubic_phys(...), both models;
 *  - the averaged coefficients e0..e5: the first harmonic of the model's own
 *    residual on the ansatz q = Re(Q e^{ip tau}) (quadrature over a period)
 *    against E(w); the difference falls like s^5 when w and f scale with s;
 *  - slow-flow Jacobian against differences; the slaved reduction's steady
 *    states complete against a Newton multistart; backbone; internal-resonance warnings;
 *  - both modes: md_E2 = the first harmonic of the cubic remainder by
 *    quadrature with w and v independent, its Jacobian, every state solving it;
 *  - accuracy against the exact shooting response: at f = 0.002 on the
 *    paper's hysteresis-free case with the largest swings (c1 = 0.03) the
 *    amplitude error of xi is below 2 % over the whole window; along the distinguished limit
 *    c ~ f^(2/3) of a folding case, the fitted slopes of the peak and fold
 *    errors against f lie in the bands stated below. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "modal.h"
#include "modal_cmp.h"

static unsigned long rng = 12345;
static double urand(void) {
  rng = rng * 6364136223846793005UL + 1442695040888963407UL;
  return ((double)(rng >> 11) * (1.0 / 9007199254740992.0)) * 2.0 - 1.0;
}

/* eta'' from model_rhs at modal state (eta, etad) */
static void modal_acc(const cp_params *P, cp_model model, const md_modes *m, const double eta[2],
                      const double etad[2], double tau, double out[2]) {
  double y[4], dy[4];
  y[0] = m->phi[0][0] * eta[0] + m->phi[1][0] * eta[1];
  y[1] = m->phi[0][0] * etad[0] + m->phi[1][0] * etad[1];
  y[2] = m->phi[0][1] * eta[0] + m->phi[1][1] * eta[1];
  y[3] = m->phi[0][1] * etad[0] + m->phi[1][1] * etad[1];
  model_rhs(P, model, tau, y, dy);
  /* Phi^-1 = Phi^T M0 */
  double mq[2] = {dy[1] + P->mu * dy[3], P->mu * dy[1] + dy[3] / P->alpha};
  for (int k = 0; k < 2; k++) out[k] = m->phi[k][0] * mq[0] + m->phi[k][1] * mq[1];
}

static void test_modes(const cp_params *P0) {
  char err[256];
  md_modes m;
  CHECK(md_modes_compute(P0, &m, err, sizeof err) == 0);
  double mu = P0->mu, al = P0->alpha;
  for (int j = 0; j < 2; j++)
    for (int k = 0; k < 2; k++) {
      double mjk = m.phi[j][0] * m.phi[k][0] + mu * (m.phi[j][0] * m.phi[k][1] + m.phi[j][1] * m.phi[k][0]) +
                   m.phi[j][1] * m.phi[k][1] / al;
      CHECK_NEAR(mjk, j == k ? 1.0 : 0.0, 1e-13);
    }
  /* linear coefficients by central differences of model_rhs in modal coordinates */
  cp_params P = *P0;
  double h = 1e-6;
  for (int k = 0; k < 2; k++) {
    double e[2] = {0, 0}, v[2] = {0, 0}, ap[2], am[2];
    P.f = 0.0;
    e[k] = h;
    modal_acc(&P, CP_MODEL_FULL, &m, e, v, 0.0, ap);
    e[k] = -h;
    modal_acc(&P, CP_MODEL_FULL, &m, e, v, 0.0, am);
    for (int i = 0; i < 2; i++) CHECK_NEAR((ap[i] - am[i]) / (2 * h), i == k ? -m.w[k] * m.w[k] : 0.0, 1e-8);
    e[k] = 0.0;
    v[k] = h;
    modal_acc(&P, CP_MODEL_FULL, &m, e, v, 0.0, ap);
    v[k] = -h;
    modal_acc(&P, CP_MODEL_FULL, &m, e, v, 0.0, am);
    for (int i = 0; i < 2; i++) CHECK_NEAR((ap[i] - am[i]) / (2 * h), -m.damp[i][k], 1e-8);
  }
  double z[2] = {0, 0}, ap[2], am[2];
  P.f = h;
  modal_acc(&P, CP_MODEL_FULL, &m, z, z, 0.0, ap);
  P.f = -h;
  modal_acc(&P, CP_MODEL_FULL, &m, z, z, 0.0, am);
  for (int i = 0; i < 2; i++) CHECK_NEAR((ap[i] - am[i]) / (2 * h), m.g[i], 1e-8);
}

/* third-order part of eta''(s eta, s etad, s f) by Richardson over s, 2s, 4s (odd series) */
static void cubic_numeric(const cp_params *P0, cp_model model, const md_modes *m, const double eta[2],
                          const double etad[2], double fhat, double s, double C[2]) {
  double R[3][2];
  for (int j = 0; j < 3; j++) {
    double t = s * (1 << j), e[2] = {t * eta[0], t * eta[1]}, v[2] = {t * etad[0], t * etad[1]};
    cp_params P = *P0;
    P.c1 = P.c2 = 0.0;
    P.f = t * fhat;
    modal_acc(&P, model, m, e, v, 0.0, R[j]);
  }
  for (int i = 0; i < 2; i++) {
    double A = R[1][i] - 2 * R[0][i], B = R[2][i] - 2 * R[1][i];
    C[i] = (32 * A - B) / (144 * s * s * s);
  }
}

#ifndef CUBIC_S
#define CUBIC_S 0.0025
#endif
static void test_cubic(const cp_params *P0, cp_model model) {
  char err[256];
  md_modes m;
  CHECK(md_modes_compute(P0, &m, err, sizeof err) == 0);
  double worst = 0.0;
  for (int t = 0; t < 24; t++) {
    double eta[2] = {urand(), urand()}, etad[2] = {urand(), urand()}, fhat = t < 12 ? 0.0 : urand();
    double Cn[2], N[2];
    cubic_numeric(P0, model, &m, eta, etad, fhat, CUBIC_S, Cn);
    /* closed form: Phi^T N(Phi eta, Phi eta', acc_lin, f) with acc_lin = Phi(-Lambda eta + g f) */
    double q[2], v[2], acc[2], lam[2] = {-m.w[0] * m.w[0] * eta[0] + m.g[0] * fhat, -m.w[1] * m.w[1] * eta[1] + m.g[1] * fhat};
    for (int i = 0; i < 2; i++) {
      q[i] = m.phi[0][i] * eta[0] + m.phi[1][i] * eta[1];
      v[i] = m.phi[0][i] * etad[0] + m.phi[1][i] * etad[1];
      acc[i] = m.phi[0][i] * lam[0] + m.phi[1][i] * lam[1];
    }
    cp_params P = *P0;
    P.c1 = P.c2 = 0.0;
    md_cubic_phys(&P, model, q, v, acc, fhat, N);
    for (int k = 0; k < 2; k++) {
      double Cc = m.phi[k][0] * N[0] + m.phi[k][1] * N[1];
      double scale = fabs(Cc) + 1e-3 * (fabs(Cn[0]) + fabs(Cn[1]) + 1e-12);
      worst = fmax(worst, fabs(Cn[k] - Cc) / scale);
    }
  }
  printf("cubic remainder (%s model), 24 directions: worst relative difference %.2e\n",
         model == CP_MODEL_FULL ? "full" : "small-angle", worst);
  /* Richardson leaves O(s^4): 1.6e-4, 1e-5, 6e-7 at s = 0.01, 0.005, 0.0025 */
  CHECK_MSG(worst < 5e-6, "cubic coefficients vs model_rhs: %.3g", worst);
}

/* first harmonic (projected on mode r) of the model's residual on the ansatz */
static double complex E_numeric(const md_system *s, double p, double complex w) {
  md_coef c;
  md_coef_at(s, p, &c);
  const md_modes *m = &s->modes;
  int r = s->r, o = 1 - r, N = 256;
  /* the slaved mode with its response to the cubic terms, as md_describe reconstructs it */
  double complex ws = c.z0 + c.z1 * w;
  double complex wb = conj(w), mono[6] = {1.0, w, wb, w * w, w * wb, w * w * wb}, n0 = 0, n1 = 0;
  for (int k = 0; k < 6; k++) n0 += c.n[0][k] * mono[k], n1 += c.n[1][k] * mono[k];
  ws += (m->phi[o][0] * n0 + m->phi[o][1] * n1) / c.Ds;
  double complex Q[2] = {m->phi[r][0] * w + m->phi[o][0] * ws, m->phi[r][1] * w + m->phi[o][1] * ws};
  cp_params P = s->par;
  P.p = p;
  double complex acc = 0.0;
  for (int k = 0; k < N; k++) {
    double tau = 2.0 * M_PI * k / (p * N);
    double complex ph = cexp(I * p * tau);
    double y[4] = {creal(Q[0] * ph), creal(I * p * Q[0] * ph), creal(Q[1] * ph), creal(I * p * Q[1] * ph)}, dy[4];
    double qa[2] = {creal(-p * p * Q[0] * ph), creal(-p * p * Q[1] * ph)};
    model_rhs(&P, s->model, tau, y, dy);
    double cth = s->model == CP_MODEL_FULL ? cos(y[2]) : 1.0, d0 = qa[0] - dy[1], d1 = qa[1] - dy[3];
    /* Lagrangian-form residual: diag(1, 1/alpha) M(theta) (q''_ansatz - q''_model) */
    double L0 = d0 + P.mu * cth * d1, L1 = (P.mu * P.alpha * cth * d0 + d1) / P.alpha;
    acc += (m->phi[r][0] * L0 + m->phi[r][1] * L1) * conj(ph);
  }
  return 2.0 * acc / N;
}

/* E(w) against the projected model residual with w and f scaled together by s:
 * what averaging drops is of fifth order (|w|, |z0| ~ s), so halving s divides
 * the difference by about 32, while the cubic part itself falls like s^3 */
static void test_averaging(const cp_params *P0, cp_model model, int r) {
  char err[256];
  double ratio_min = INFINITY, rel_max = 0.0;
  for (int t = 0; t < 6; t++) {
    double complex dir = cexp(I * 2.0 * M_PI * (t + 0.3) / 6.0);
    double d[2];
    for (int h = 0; h < 2; h++) {
      double sc = 1.0 / (1 << h);
      cp_params P = *P0;
      P.f *= sc;
      md_system s;
      CHECK(md_system_init(&s, &P, model, r, err, sizeof err) == 0);
      double p = s.modes.w[r] * 1.01;
      md_coef c;
      md_coef_at(&s, p, &c);
      double complex w = 0.02 * sc * dir;
      double complex lin = c.e[1] * w + c.e[2] * conj(w) - P.f * s.modes.g[r];
      double complex nl_closed = md_E(&c, w) - lin, nl_num = E_numeric(&s, p, w) - lin;
      d[h] = cabs(nl_num - nl_closed);
      rel_max = fmax(rel_max, d[h] / cabs(nl_closed));
    }
    ratio_min = fmin(ratio_min, d[0] / d[1]);
  }
  printf("averaged coefficients (%s, mode %c): nonlinear part within %.2e relative at |w| = 0.02; "
         "difference ratio on halving |w| and f together: >= %.1f (fifth order: 32)\n",
         model == CP_MODEL_FULL ? "full" : "small-angle", r ? 'b' : 'a', rel_max, ratio_min);
  /* what is left is of fifth order in (w, f): the harmonics and the slaved mode's
   * cubic response fed back through the cubic terms (and sin, cos beyond cubic) */
  CHECK_MSG(rel_max < 5e-2, "averaged cubic coefficients: %.3g", rel_max);
  CHECK_MSG(ratio_min > 24.0, "difference should fall like s^5, ratio %.3g", ratio_min);
}

static void test_jacobian_states(const cp_params *P0) {
  char err[256];
  md_system s;
  CHECK(md_system_init(&s, P0, CP_MODEL_FULL, 0, err, sizeof err) == 0);
  s.two_mode = 0; /* the slaved reduction's quintic: its roots are all of E = 0 */
  md_coef c;
  md_coef_at(&s, s.modes.w[0] * 0.97, &c);
  double x[2] = {0.05, -0.03}, dx[2], J[4], h = 1e-7;
  md_rhs(&c, x, dx, J);
  for (int j = 0; j < 2; j++) {
    double xp[2] = {x[0], x[1]}, xm[2] = {x[0], x[1]}, fp[2], fm[2];
    xp[j] += h;
    xm[j] -= h;
    md_rhs(&c, xp, fp, NULL);
    md_rhs(&c, xm, fm, NULL);
    for (int i = 0; i < 2; i++) CHECK_NEAR((fp[i] - fm[i]) / (2 * h), J[i * 2 + j], 1e-7);
  }
  /* completeness: a Newton multistart over a polar grid finds nothing the quintic missed */
  int worst_missing = 0, most = 0;
  for (int k = 0; k < 40; k++) {
    double p = s.modes.w[0] * (0.85 + 0.2 * k / 39.0);
    md_state S[MD_MAX_STATES];
    int n;
    CHECK(md_states(&s, p, S, &n, err, sizeof err) == 0);
    most = n > most ? n : most;
    md_coef_at(&s, p, &c);
    for (int ia = 0; ia < 12; ia++)
      for (int ip = 0; ip < 12; ip++) {
        double complex w = 1e-3 * pow(10.0, 3.0 * ia / 11.0) * cexp(I * 2.0 * M_PI * ip / 12.0);
        int ok = 0;
        for (int it = 0; it < 60; it++) {
          double xx[2] = {creal(w), cimag(w)}, f[2], JJ[4];
          md_rhs(&c, xx, f, JJ);
          double det = JJ[0] * JJ[3] - JJ[1] * JJ[2];
          if (!(fabs(det) > 0)) break;
          double du = -(JJ[3] * f[0] - JJ[1] * f[1]) / det, dv = -(-JJ[2] * f[0] + JJ[0] * f[1]) / det;
          w += du + I * dv;
          if (!(cabs(w) < 1e3)) break;
          if (hypot(du, dv) < 1e-13 * (1 + cabs(w))) {
            ok = 1;
            break;
          }
        }
        if (!ok) continue;
        int found = 0;
        for (int j = 0; j < n; j++)
          if (cabs(S[j].w - w) < 1e-7 * (1 + cabs(w))) found = 1;
        if (!found) worst_missing++;
      }
    for (int j = 0; j < n; j++) CHECK(S[j].resid < 1e-10);
  }
  printf("steady states: up to %d per p, %d Newton-multistart solutions not among the quintic's roots\n", most,
         worst_missing);
  CHECK(most == 3);
  CHECK(worst_missing == 0);
  /* backbone: a free undamped state of mode a alone solves E = 0 there */
  md_system u = s;
  u.par.c1 = u.par.c2 = u.par.f = 0.0;
  CHECK(md_modes_compute(&u.par, &u.modes, err, sizeof err) == 0);
  double pb, ax, at;
  CHECK(md_backbone(&u, 0.1, &pb, &ax, &at) == 0);
  md_coef_at(&u, pb, &c);
  CHECK_NEAR(cabs(md_E(&c, 0.1)), 0.0, 1e-14);
  CHECK(pb < u.modes.w[0]); /* the pendulum softens */
}

/* Both modes: md_E2 against the first harmonic of the cubic remainder by
 * quadrature (w and v independent), md_E2_jac against differences, and every
 * state md_states returns solving md_E2 = 0 with the slow flow's Jacobian
 * that of the reduced flow where the other mode barely responds. */
static void test_two_mode(const cp_params *P0, cp_model model, int r) {
  char err[256];
  md_system s;
  CHECK(md_system_init(&s, P0, model, r, err, sizeof err) == 0);
  CHECK(s.two_mode == 1);
  const md_modes *m = &s.modes;
  const cp_params *P = &s.par;
  int o = 1 - r, N = 256;
  double p = m->w[r] * 1.02, worst = 0.0;
  for (int t = 0; t < 8; t++) {
    double complex w = 0.3 * cexp(I * (0.7 * t + 0.2)), v = 0.05 * cexp(I * (1.9 * t + 1.0)), E[2], amp[2], num[2] = {0, 0};
    amp[r] = w, amp[o] = v;
    double complex Q[2] = {m->phi[0][0] * amp[0] + m->phi[1][0] * amp[1], m->phi[0][1] * amp[0] + m->phi[1][1] * amp[1]};
    md_E2(&s, p, w, v, E, NULL);
    for (int k = 0; k < N; k++) {
      double ph = 2.0 * M_PI * k / N, q[2], qd[2], qa[2], Nc[2], fc = P->f * cos(ph);
      for (int i = 0; i < 2; i++)
        q[i] = creal(Q[i] * cexp(I * ph)), qd[i] = creal(I * p * Q[i] * cexp(I * ph)), qa[i] = -p * p * q[i];
      md_cubic_phys(P, model, q, qd, qa, fc, Nc);
      /* Lagrangian form M0 q'' + D q' + S q - F cos - N */
      double L0 = qa[0] + P->mu * qa[1] + P->c1 * qd[0] + q[0] - fc - Nc[0];
      double L1 = P->mu * qa[0] + qa[1] / P->alpha + P->c2 / P->alpha * qd[1] + P->K * P->K / P->alpha * q[1] - fc - Nc[1];
      for (int j = 0; j < 2; j++) num[j] += 2.0 / N * (m->phi[j == 0 ? r : o][0] * L0 + m->phi[j == 0 ? r : o][1] * L1) * cexp(-I * ph);
    }
    for (int j = 0; j < 2; j++) worst = fmax(worst, cabs(num[j] - E[j]) / (cabs(num[j]) + 1e-300));
    double J[16], h = 1e-6;
    md_E2_jac(&s, p, w, v, J);
    for (int c = 0; c < 4; c++) {
      double complex d = (c % 2 ? I : 1.0) * h, Ep[2], Em[2];
      md_E2(&s, p, w + (c < 2 ? d : 0.0), v + (c < 2 ? 0.0 : d), Ep, NULL);
      md_E2(&s, p, w - (c < 2 ? d : 0.0), v - (c < 2 ? 0.0 : d), Em, NULL);
      for (int q2 = 0; q2 < 2; q2++) {
        double complex g = (Ep[q2] - Em[q2]) / (2.0 * h);
        CHECK_NEAR(J[(2 * q2) * 4 + c], creal(g), 1e-8);
        CHECK_NEAR(J[(2 * q2 + 1) * 4 + c], cimag(g), 1e-8);
      }
    }
  }
  printf("both modes (%s, mode %c): md_E2 = quadrature of the cubic remainder within %.2e relative\n",
         model == CP_MODEL_FULL ? "full" : "small-angle", r ? 'b' : 'a', worst);
  CHECK_MSG(worst < 1e-12, "md_E2 vs quadrature %.3g", worst);
  int nstates = 0;
  for (int k = 0; k < 21; k++) {
    double pk = m->w[r] * (0.9 + 0.01 * k);
    md_state S[MD_MAX_STATES];
    int n;
    CHECK(md_states(&s, pk, S, &n, err, sizeof err) == 0);
    for (int j = 0; j < n; j++) {
      CHECK(S[j].two_mode == 1 && S[j].resid < 1e-11);
      nstates++;
    }
  }
  CHECK(nstates >= 21);
}

static void test_warnings(void) {
  char w[4][300];
  md_system s;
  char err[256];
  /* K chosen so that w_b = 3 w_a: (1 - mu^2 alpha) w^4 - (1 + K^2) w^2 + K^2 = 0 with w_b^2 = 9 w_a^2 */
  double mu = 0.1, al = 15.0, dd = 1.0 - mu * mu * al;
  /* w_a^2 w_b^2 = K^2/dd = 9 w_a^4 and w_a^2 + w_b^2 = (1+K^2)/dd = 10 w_a^2: K^2/(9 dd) = ((1+K^2)/(10 dd))^2 */
  double lo = 0.05, hi = 0.9;
  for (int it = 0; it < 100; it++) {
    double K = 0.5 * (lo + hi), g = K * K / (9 * dd) - pow((1 + K * K) / (10 * dd), 2);
    if (g > 0) hi = K; else lo = K;
  }
  cp_params P = {mu, al, 0.5 * (lo + hi), 0.01, 0.01, 0.001, 1.0};
  CHECK(md_system_init(&s, &P, CP_MODEL_FULL, 0, err, sizeof err) == 0);
  int n = md_warnings(&s, s.modes.w[0] * 0.95, s.modes.w[0] * 1.05, 0.05, &w[0][0], sizeof w[0], 4);
  CHECK(n >= 1);
  CHECK_STR_CONTAINS(w[0], "one-to-three");
  cp_params Q = {0.0001, 1.0, 1.0001, 0.01, 0.01, 0.001, 1.0};
  CHECK(md_system_init(&s, &Q, CP_MODEL_FULL, 0, err, sizeof err) == 0);
  n = md_warnings(&s, 0.95, 1.05, 0.05, &w[0][0], sizeof w[0], 4);
  CHECK(n >= 1);
  int found = 0;
  for (int i = 0; i < n; i++) found |= strstr(w[i], "one-to-one") != NULL;
  CHECK(found);
  cp_params R = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  CHECK(md_system_init(&s, &R, CP_MODEL_FULL, 0, err, sizeof err) == 0);
  CHECK(md_warnings(&s, 0.7, 0.85, 0.05, &w[0][0], sizeof w[0], 4) == 0);
}

/* f = 0.002 on the paper's Figs 12-13 case with c1 = 0.03 (no fold, the largest
 * swings of the three: theta up to 0.39 rad): modal vs exact over [-0.1, 0.1] */
static void test_accuracy_window(void) {
  char err[256];
  cp_params P = {1.0 / 22.0, 33.0, 0.84, 0.03, 0.03, 0.002, 1.0};
  mc_resp ex, md;
  mc_resp_init(&ex);
  mc_resp_init(&md);
  CHECK(mc_modal(&P, CP_MODEL_FULL, -0.1, 0.1, 201, &md, err, sizeof err) == 0);
  CHECK(mc_exact(&P, CP_MODEL_FULL, -0.1, 0.1, 0.3, &ex, err, sizeof err) == 0);
  mc_metrics q = mc_compare(&md, &ex);
  printf("f = 0.002, paper case c1 = 0.03: exact folds %d; modal amplitude error of xi at most %.3g %% over the "
         "window, peak a %.3g %%, peak b %.3g %%\n", ex.nf, 100 * q.max_a, 100 * q.peak_a, 100 * q.peak_b);
  CHECK(ex.nf == 0);
  CHECK_MSG(q.max_a < 0.02, "modal amplitude error over the window %.3g", q.max_a); /* measured 0.217 % */
  CHECK(q.peak_a < 0.002 && q.peak_b < 0.005); /* measured 0.059 %, 0.128 % */
  mc_resp_free(&ex);
  mc_resp_free(&md);
}

/* The slopes' exact response by harmonic balance (mc_exact_hb) against
 * shooting (mc_exact) at the smallest forcing of the distinguished limit
 * below, where the asymptotic errors it measures are smallest (peak ~6e-6,
 * fold ~2e-6): its peaks and folds must agree well below those.  Measured:
 * peaks 4.1e-7 and 4.8e-7 apart (relative; the same at H tolerances 1e-8 ..
 * 1e-12, so not harmonic balance's truncation), folds 3.9e-9. */
static void test_exact_hb(void) {
  char err[256];
  md_modes m;
  cp_params P = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  CHECK(md_modes_compute(&P, &m, err, sizeof err) == 0);
  double q = pow(0.5, 13), q23 = pow(q, 2.0 / 3.0), sr = m.w[0] - 1.0;
  P.f *= q;
  P.c1 *= q23;
  P.c2 *= q23;
  mc_resp sh, hb;
  mc_resp_init(&sh);
  mc_resp_init(&hb);
  CHECK_MSG(mc_exact(&P, CP_MODEL_FULL, sr - 0.25 * q23, sr + 0.0002 * q23, 0.4, &sh, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(mc_exact_hb(&P, CP_MODEL_FULL, sr - 0.25 * q23, sr + 0.0002 * q23, 0.4, &hb, err, sizeof err) == 0, "%s",
            err);
  CHECK(sh.nf == 2 && hb.nf == 2);
  double dpa = fabs(hb.peak[0] - sh.peak[0]) / sh.peak[0], dpb = fabs(hb.peak[1] - sh.peak[1]) / sh.peak[1];
  double dfold = sh.nf == 2 && hb.nf == 2 ? fmax(fabs(hb.fold[0] - sh.fold[0]), fabs(hb.fold[1] - sh.fold[1])) : NAN;
  printf("harmonic balance vs shooting, f = %.4g: peaks a %.3g, b %.3g (relative), folds %.3g\n", P.f, dpa, dpb, dfold);
  CHECK_MSG(dpa < 1e-6 && dpb < 1e-6, "peaks differ by %.3g, %.3g", dpa, dpb);
  CHECK_MSG(dfold < 1e-8, "folds differ by %.3g", dfold);
  mc_resp_free(&sh);
  mc_resp_free(&hb);
}

static double slope(const double *x, const double *y, int n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    double lx = log(x[i]), ly = log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* The distinguished limit of a folding case (the hysteresis example's mu, alpha, K):
 * f = 0.01 q, c = (0.05, 0.04) q^(2/3), the window's offset from w_a ~ q^(2/3),
 * q = 2^-10 .. 2^-13 (theta amplitudes 0.34 .. 0.17 rad).  First-order averaging
 * with eps ~ q^(2/3): the fold's sigma1 is off by O(eps^2) = O(f^(4/3)); the
 * peak amplitude (fixed by the first-harmonic energy balance, which the
 * averaging gets right to the dissipation of the neglected harmonics) by at
 * least as fast.  Bands: fold slope 4/3 +- 0.15 (measured 1.34), peak slope
 * in [1.2, 2.2] (measured 1.39; both modes solved, docs/theory.md §8). */
static void test_accuracy_slopes(void) {
  char err[256];
  double f[4], ea[4], ef[4];
  md_modes m;
  cp_params B = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  CHECK(md_modes_compute(&B, &m, err, sizeof err) == 0);
  double sr = m.w[0] - 1.0;
  for (int k = 0; k < 4; k++) {
    double q = pow(0.5, 10 + k), q23 = pow(q, 2.0 / 3.0);
    cp_params P = B;
    P.f *= q;
    P.c1 *= q23;
    P.c2 *= q23;
    double smin = sr - 0.25 * q23, smax = sr + 0.0002 * q23;
    mc_resp ex, md;
    mc_resp_init(&ex);
    mc_resp_init(&md);
    CHECK(mc_modal(&P, CP_MODEL_FULL, smin, smax, 51, &md, err, sizeof err) == 0);
    CHECK(mc_exact(&P, CP_MODEL_FULL, smin, smax, 0.4, &ex, err, sizeof err) == 0);
    mc_metrics e = mc_compare(&md, &ex);
    CHECK(ex.nf == 2 && md.nf == 2);
    f[k] = P.f;
    ea[k] = e.peak_a;
    ef[k] = e.fold;
    printf("  f = %.4g: peak a error %.3g, fold sigma1 error %.3g (window %.3g wide)\n", P.f, e.peak_a, e.fold,
           smax - smin);
    mc_resp_free(&ex);
    mc_resp_free(&md);
  }
  double sa = slope(f, ea, 4), sf = slope(f, ef, 4);
  printf("distinguished limit: slope of the peak error %.3f, of the fold error %.3f (theory: fold 4/3)\n", sa, sf);
  CHECK_MSG(fabs(sf - 4.0 / 3.0) < 0.15, "fold error slope %.3f", sf);
  CHECK_MSG(sa > 1.2 && sa < 2.2, "peak error slope %.3f", sa);
  CHECK(ef[3] < 2e-6 && ea[3] < 1e-4);
}

int main(void) {
  cp_params paper = {1.0 / 22.0, 33.0, 0.84, 0.05, 0.03, 0.002, 1.0}; /* fig12, c1 = 0.05 */
  cp_params hyst = {0.1, 15.0, 0.9, 0.05, 0.04, 0.01, 1.0};
  test_modes(&paper);
  test_modes(&hyst);
  test_cubic(&paper, CP_MODEL_FULL);
  test_cubic(&hyst, CP_MODEL_FULL);
  test_cubic(&hyst, CP_MODEL_SMALL);
  test_averaging(&hyst, CP_MODEL_FULL, 0);
  test_averaging(&paper, CP_MODEL_FULL, 1);
  test_averaging(&hyst, CP_MODEL_SMALL, 1);
  test_jacobian_states(&hyst);
  test_two_mode(&hyst, CP_MODEL_FULL, 0);
  test_two_mode(&paper, CP_MODEL_FULL, 1);
  test_two_mode(&hyst, CP_MODEL_SMALL, 1);
  test_warnings();
  test_accuracy_window();
  test_accuracy_slopes();
  test_exact_hb();
  CHECK_DONE();
}
