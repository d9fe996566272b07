/* hb_orbit.c: a harmonic-balance orbit -> its monodromy matrix (RK4 on the
 * variational equation along the Fourier-series orbit, Richardson-
 * extrapolated) and its description (multipliers, harmonics, peak-to-peak). */
#include "hb_int.h"

#include <math.h>
#include <string.h>

#include "linalg.h"
#include "log.h"

/* the orbit's state at the 2 Ns RK4 nodes s = pi j / Ns into h->yfine (4 x 2Ns) */
static void fine_orbit(hb *h, double p, const double *X) {
  size_t F = 2 * (size_t)h->Ns, nc = F / 2 + 1;
  for (int v = 0; v < 2; v++)
    for (int d = 0; d < 2; d++) {
      hb_to_spec(h, X + v * h->m, d, h->cfine, nc);
      double *y = h->yfine + (size_t)(2 * v + d) * F;
      fftw_execute_dft_c2r(h->c2r_fine, h->cfine, y);
      if (d == 1)
        for (size_t j = 0; j < F; j++) y[j] *= p;
    }
}

/* A = J(y(s_j)) / p at fine node j (the flow in s of shoot.h) */
static int fine_jac(hb *h, double p, int j, double A[16]) {
  size_t F = 2 * (size_t)h->Ns, jj = (size_t)j % F;
  double y[4];
  for (int i = 0; i < 4; i++) y[i] = h->yfine[(size_t)i * F + jj];
  /* the forcing at s_j = pi j / Ns from the table; cos th, sin th once */
  double c = 1.0, sn = y[2];
  if (h->model == CP_MODEL_FULL) c = cos(y[2]), sn = sin(y[2]);
  if (model_jac_cs(&h->P, h->model, h->P.f * h->cs_fine[jj], c, sn, y, A) != 0) return -1;
  double ip = 1.0 / p;
  for (int i = 0; i < 16; i++) A[i] *= ip;
  return 0;
}

/* D = A B for 4x4 row-major */
static void mat4_mul(const double *A, const double *B, double *D) {
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double acc = 0.0;
      for (int k = 0; k < 4; k++) acc += A[i * 4 + k] * B[k * 4 + j];
      D[i * 4 + j] = acc;
    }
}

/* D = A B for A = J/p of model_jac: rows 0 and 2 are e_1/p and e_3/p
 * (d xi/ds = xi'/p, d th/ds = th'/p), only rows 1 and 3 are full; the
 * loop over B's columns vectorises */
static void jac_mul(const double *restrict A, const double *restrict B, double *restrict D) {
  for (int j = 0; j < 4; j++) {
    D[j] = A[1] * B[4 + j];
    D[4 + j] = A[4] * B[j] + A[5] * B[4 + j] + A[6] * B[8 + j] + A[7] * B[12 + j];
    D[8 + j] = A[11] * B[12 + j];
    D[12 + j] = A[12] * B[j] + A[13] * B[4 + j] + A[14] * B[8 + j] + A[15] * B[12 + j];
  }
}

/* one classical RK4 step of Phi' = A(s) Phi of length hs, A at its start, middle and end */
static void rk4_step(const double *A0, const double *Am, const double *A1, double hs, double *Phi) {
  double k1[16], k2[16], k3[16], k4[16], Z[16];
  jac_mul(A0, Phi, k1);
  for (int i = 0; i < 16; i++) Z[i] = Phi[i] + 0.5 * hs * k1[i];
  jac_mul(Am, Z, k2);
  for (int i = 0; i < 16; i++) Z[i] = Phi[i] + 0.5 * hs * k2[i];
  jac_mul(Am, Z, k3);
  for (int i = 0; i < 16; i++) Z[i] = Phi[i] + hs * k3[i];
  jac_mul(A1, Z, k4);
  for (int i = 0; i < 16; i++) Phi[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

int hb_monodromy(hb *h, double p, const double *X, double M[16]) {
  h->P.p = p;
  fine_orbit(h, p, X);
  double hs = TWO_PI / h->Ns, Pf[16], Pc[16], A[5][16];
  for (int i = 0; i < 16; i++) Pf[i] = Pc[i] = (i % 5 == 0) ? 1.0 : 0.0;
  if (fine_jac(h, p, 0, A[0]) != 0) return -1;
  /* RK4 with step hs (fine nodes 2j, 2j+1, 2j+2) and, on the same nodes, with
   * step 2 hs; Richardson's (16 Phi_hs - Phi_2hs) / 15 removes the h^4 error
   * term (measured: 256 steps per period then beat 512 plain steps tenfold,
   * at half the Jacobian evaluations).  A symmetric orbit has A(s + pi) = A(s)
   * (J is even in y at s + pi), so M = Phi(pi)^2: half the period suffices */
  int steps = h->o.symmetric ? h->Ns / 2 : h->Ns;
  for (int j = 0; j < steps; j += 2) {
    for (int q = 1; q <= 4; q++)
      if (fine_jac(h, p, 2 * j + q, A[q]) != 0) return -1;
    rk4_step(A[0], A[1], A[2], hs, Pf);
    rk4_step(A[2], A[3], A[4], hs, Pf);
    rk4_step(A[0], A[2], A[4], 2.0 * hs, Pc);
    memcpy(A[0], A[4], sizeof A[0]);
  }
  double Phi[16];
  for (int i = 0; i < 16; i++) Phi[i] = (16.0 * Pf[i] - Pc[i]) / 15.0;
  if (h->o.symmetric)
    mat4_mul(Phi, Phi, M);
  else
    memcpy(M, Phi, sizeof Phi);
  return hb_finite_all(16, M) ? 0 : -1;
}

int hb_describe(hb *h, double p, const double *X, shoot_orbit *orb, char *err, size_t errsz) {
  memset(orb, 0, sizeof *orb);
  if (hb_monodromy(h, p, X, orb->M) != 0) {
    cp_errf(err, errsz, "hb_describe: monodromy not finite (p=%g)", p);
    return -1;
  }
  if (la_eig(4, orb->M, orb->mult_re, orb->mult_im) != 0) {
    cp_errf(err, errsz, "la_eig: monodromy eigenvalues failed (p=%g)", p);
    return -1;
  }
  size_t N = (size_t)h->N;
  double a[2], b[2], a0, b0;
  for (int v = 0; v < 2; v++) hb_coef(h, X, v, 1, &a[v], &b[v]);
  hb_coef(h, X, 1, 0, &a0, &b0);
  orb->sigma1 = p - 1.0;
  hb_state(h, p, X, 0.0, orb->y0);
  orb->amp_xi = hypot(a[0], b[0]);
  orb->amp_th = hypot(a[1], b[1]);
  orb->phase_xi = atan2(b[0], a[0]); /* a cos s + b sin s = amp cos(s - atan2(b, a)) */
  orb->phase_th = atan2(b[1], a[1]);
  orb->mean_th = a0;
  hb_samples(h, X);
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int v = 0; v < 2; v++)
    for (size_t j = 0; j < N; j++) {
      double u = h->u[(size_t)(3 * v) * N + j];
      lo[v] = fmin(lo[v], u);
      hi[v] = fmax(hi[v], u);
    }
  orb->ptp_xi = hi[0] - lo[0];
  orb->ptp_th = hi[1] - lo[1];
  orb->stable = cont_classify(CONT_SPEC_FLOQUET, 4, orb->mult_re, orb->mult_im, 1e-7, NULL);
  return 0;
}
