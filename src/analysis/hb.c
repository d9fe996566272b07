/* hb.c: harmonic balance of the full equations: the workspace, the
 * alternating frequency-time residual (FFTW3), its exact discrete Jacobian,
 * the condensed problem with xi eliminated. */
#include "hb_int.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "log.h"

/* FFTW's planner is not thread-safe; execution is. */
static pthread_mutex_t plan_lock = PTHREAD_MUTEX_INITIALIZER;

void hb_opts_default(hb_opts *o) {
  o->H = 23;
  o->symmetric = 1;
  o->nfft = 0;
  o->stab_steps = 256;
  o->newton_tol = 1e-10;
}

int hb_size(const hb *h) { return h->n; }
int hb_harmonics(const hb *h) { return h->H; }
const cp_params *hb_params(const hb *h) { return &h->P; }
void hb_set_params(hb *h, const cp_params *P) { h->P = *P; }

static int pow2_at_least(int v) {
  int r = 1;
  while (r < v) r *= 2;
  return r;
}

void hb_destroy(hb *h) {
  if (!h) return;
  pthread_mutex_lock(&plan_lock);
  if (h->c2r) fftw_destroy_plan(h->c2r);
  if (h->r2c) fftw_destroy_plan(h->r2c);
  if (h->c2r_fine) fftw_destroy_plan(h->c2r_fine);
  pthread_mutex_unlock(&plan_lock);
  fftw_free(h->cin);
  fftw_free(h->spec);
  fftw_free(h->cf_spec);
  fftw_free(h->u);
  fftw_free(h->rt);
  fftw_free(h->cf);
  fftw_free(h->cs);
  fftw_free(h->cfine);
  fftw_free(h->yfine);
  fftw_free(h->cs_fine);
  fftw_free(h->col);
  fftw_free(h->xf);
  free(h->hk);
  free(h);
}

int hb_create(const cp_params *P, cp_model model, const hb_opts *o, hb **out, char *err, size_t errsz) {
  *out = NULL;
  hb_opts oo;
  hb_opts_default(&oo);
  if (o) oo = *o;
  if (oo.H < 1 || oo.H > 4096) {
    cp_errf(err, errsz, "hb_create: harmonics H = %d outside [1, 4096]", oo.H);
    return -1;
  }
  hb *h = calloc(1, sizeof *h);
  if (!h) {
    cp_errf(err, errsz, "hb_create: out of memory");
    return -1;
  }
  *h = (hb){.P = *P, .model = model, .o = oo, .H = oo.H};
  h->P.p = 1.0;
  /* 4H samples keep every product index k - m of the Jacobian unaliased; the
   * non-polynomial terms then alias only from harmonics beyond 3H, whose
   * coefficients lie far below the truncation error at H */
  h->N = h->o.nfft > 0 ? h->o.nfft : pow2_at_least(4 * h->H + 4 > 32 ? 4 * h->H + 4 : 32);
  if (h->N < 4 * h->H || (h->N & (h->N - 1)) != 0) {
    cp_errf(err, errsz, "hb_create: nfft = %d must be a power of two >= 4H = %d", h->N, 4 * h->H);
    free(h);
    return -1;
  }
  h->Ns = h->o.stab_steps > 0 ? h->o.stab_steps : 256;
  if (h->Ns < 2 * h->H) h->Ns = 2 * h->H; /* the fine grid must resolve every harmonic */
  h->Ns += (4 - h->Ns % 4) % 4;           /* whole double steps over half a period (symmetric) */
  /* symmetric orbits, y(s + pi) = -y(s), hold odd harmonics only */
  h->has0 = !h->o.symmetric;
  h->nk = h->o.symmetric ? (h->H + 1) / 2 : h->H + 1;
  h->hk = malloc(sizeof(int) * (size_t)h->nk);
  if (!h->hk) {
    cp_errf(err, errsz, "hb_create: out of memory");
    free(h);
    return -1;
  }
  for (int i = 0; i < h->nk; i++) h->hk[i] = h->o.symmetric ? 2 * i + 1 : i;
  h->H = h->hk[h->nk - 1];
  h->m = 2 * h->nk - h->has0;
  h->n = 2 * h->m;
  size_t N = (size_t)h->N, Nc = N / 2 + 1, F = 2 * (size_t)h->Ns;
  h->cin = fftw_malloc(sizeof(double complex) * (F / 2 + 1 > Nc ? F / 2 + 1 : Nc));
  h->spec = fftw_malloc(sizeof(double complex) * Nc);
  h->cf_spec = fftw_malloc(sizeof(double complex) * Nc * NCF);
  h->u = fftw_malloc(sizeof(double) * N * NU);
  h->rt = fftw_malloc(sizeof(double) * N * 2);
  h->cf = fftw_malloc(sizeof(double) * N * NCF);
  h->cs = fftw_malloc(sizeof(double) * N);
  h->cfine = fftw_malloc(sizeof(double complex) * (F / 2 + 1));
  h->yfine = fftw_malloc(sizeof(double) * F * 4);
  h->cs_fine = fftw_malloc(sizeof(double) * F);
  h->col = fftw_malloc(sizeof(double) * (size_t)h->m);
  size_t nn = (size_t)h->n;
  h->xf = fftw_malloc(sizeof(double) * (nn + nn + nn * (nn + 1)));
  if (h->xf) h->Rf = h->xf + nn, h->Jf = h->Rf + nn;
  if (!h->col || !h->xf || !h->cin || !h->spec || !h->cf_spec || !h->u || !h->rt || !h->cf || !h->cs || !h->cfine ||
      !h->yfine || !h->cs_fine) {
    cp_errf(err, errsz, "hb_create: out of memory (H = %d)", h->H);
    hb_destroy(h);
    return -1;
  }
  /* plans on fftw_malloc'ed (equally aligned) arrays, reused with the new-array execute */
  pthread_mutex_lock(&plan_lock);
  h->c2r = fftw_plan_dft_c2r_1d(h->N, h->cin, h->u, FFTW_ESTIMATE);
  h->r2c = fftw_plan_dft_r2c_1d(h->N, h->rt, h->spec, FFTW_ESTIMATE);
  h->c2r_fine = fftw_plan_dft_c2r_1d((int)F, h->cfine, h->yfine, FFTW_ESTIMATE);
  pthread_mutex_unlock(&plan_lock);
  if (!h->c2r || !h->r2c || !h->c2r_fine) {
    cp_errf(err, errsz, "fftw_plan_dft_1d: NULL (N = %d)", h->N);
    hb_destroy(h);
    return -1;
  }
  for (int j = 0; j < h->N; j++) h->cs[j] = cos(TWO_PI * j / h->N);
  for (size_t j = 0; j < F; j++) h->cs_fine[j] = cos(M_PI * (double)j / h->Ns);
  *out = h;
  return 0;
}

/* ---- frequency <-> time ------------------------------------------------ */

/* position of the sine coefficient of hk[i] (> 0) in a variable's block */
int hb_spos(const hb *h, int i) { return h->nk + i - h->has0; }

/* Spectrum U_k (zero for the harmonics not kept) of the d-th s-derivative
 * of the variable whose coefficients start at c, into spec[0..nc). */
void hb_to_spec(const hb *h, const double *c, int d, double complex *spec, size_t nc) {
  for (size_t k = 0; k < nc; k++) spec[k] = 0.0;
  for (int i = 0; i < h->nk; i++) {
    int k = h->hk[i];
    if (k == 0) {
      spec[0] = d == 0 ? c[0] : 0.0;
      continue;
    }
    double complex U = 0.5 * (c[i] - I * c[hb_spos(h, i)]), ik = I * (double)k;
    for (int q = 0; q < d; q++) U *= ik;
    spec[k] = U;
  }
}

/* time samples of variable v (0 xi, 1 th; coefficients at c) and its first two derivatives into h->u */
static void samples_var(hb *h, const double *c, int v) {
  size_t N = (size_t)h->N, nc = N / 2 + 1;
  for (int d = 0; d < 3; d++) {
    hb_to_spec(h, c, d, h->cin, nc);
    fftw_execute_dft_c2r(h->c2r, h->cin, h->u + (size_t)(v * 3 + d) * N);
  }
}

/* time samples of xi, th and their first two derivatives into h->u */
void hb_samples(hb *h, const double *X) {
  for (int v = 0; v < 2; v++) samples_var(h, X + v * h->m, v);
}

/* Galerkin coefficients (cosine, sine of the kept harmonics) of the samples t (N) into r (m). */
static void project(hb *h, double *t, double *r) {
  fftw_execute_dft_r2c(h->r2c, t, h->spec);
  double s = 1.0 / h->N;
  for (int i = 0; i < h->nk; i++) {
    int k = h->hk[i];
    if (k == 0) {
      r[i] = creal(h->spec[0]) * s;
      continue;
    }
    r[i] = 2.0 * creal(h->spec[k]) * s;
    r[hb_spos(h, i)] = -2.0 * cimag(h->spec[k]) * s;
  }
}

/* per-sample geometry: c = cos th, s_ = sin th (small-angle: 1, th) */
static void trig(const hb *h, double th, double *c, double *sn) {
  if (h->model == CP_MODEL_FULL) {
    *c = cos(th);
    *sn = sin(th);
  } else {
    *c = 1.0;
    *sn = th;
  }
}

int hb_finite_all(int n, const double *v) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) return 0;
  return 1;
}

/* residual samples into h->rt (R1 then R2); with dp, their p-derivatives
 * into dp (2 x N).  -1 when the mass matrix is singular somewhere. */
static int residual_samples(hb *h, double p, double *dp) {
  const cp_params *P = &h->P;
  size_t N = (size_t)h->N;
  const double *x0 = h->u + X0 * N, *x1 = h->u + X1 * N, *x2 = h->u + X2 * N;
  const double *t0 = h->u + T0 * N, *t1 = h->u + T1 * N, *t2 = h->u + T2 * N;
  double mu = P->mu, al = P->alpha, K2 = P->K * P->K, p2 = p * p;
  for (size_t j = 0; j < N; j++) {
    double c, sn;
    trig(h, t0[j], &c, &sn);
    if (1.0 - mu * mu * al * c * c <= 1e-12) return -1;
    double fc = P->f * h->cs[j];
    double in1 = x2[j] + mu * c * t2[j] - mu * sn * t1[j] * t1[j]; /* inertia of R1 / p^2 */
    double in2 = mu * al * c * x2[j] + t2[j];
    h->rt[j] = p2 * in1 + P->c1 * p * x1[j] + x0[j] - fc;
    h->rt[N + j] = p2 * in2 + P->c2 * p * t1[j] + K2 * sn - al * fc * c;
    if (dp) {
      dp[j] = 2.0 * p * in1 + P->c1 * x1[j];
      dp[N + j] = 2.0 * p * in2 + P->c2 * t1[j];
    }
  }
  return 0;
}

int hb_residual(hb *h, double p, const double *X, double *R) {
  h->P.p = p;
  hb_samples(h, X);
  if (residual_samples(h, p, NULL) != 0) return -1;
  project(h, h->rt, R);
  project(h, h->rt + h->N, R + h->m);
  return hb_finite_all(h->n, R) ? 0 : -1;
}

/* spectrum value at index q (|q| <= N/2) of a real signal's r2c output */
static double complex at(const double complex *sp, int q) { return q >= 0 ? sp[q] : conj(sp[-q]); }

int hb_jacobian(hb *h, double p, const double *X, double *J, double *R) {
  const cp_params *P = &h->P;
  h->P.p = p;
  hb_samples(h, X);
  size_t N = (size_t)h->N, nc = N / 2 + 1;
  double *dp = h->cf; /* 2N scratch, overwritten below by the coefficient functions */
  if (residual_samples(h, p, dp) != 0) return -1;
  project(h, h->rt, R);
  project(h, h->rt + N, R + h->m);
  int m = h->m, n = h->n, ld = n + 1;
  double *colp = h->col;
  for (int e = 0; e < 2; e++) {
    project(h, dp + (size_t)e * N, colp);
    for (int r = 0; r < m; r++) J[(size_t)(e * m + r) * (size_t)ld + (size_t)n] = colp[r];
  }

  /* sampled coefficients of the linearisation dR_e = sum_v A du_v + B du_v' + C du_v'' */
  const double *x2 = h->u + X2 * N, *t0 = h->u + T0 * N, *t1 = h->u + T1 * N, *t2 = h->u + T2 * N;
  double mu = P->mu, al = P->alpha, K2 = P->K * P->K, p2 = p * p;
  int full = h->model == CP_MODEL_FULL;
  for (size_t j = 0; j < N; j++) {
    double c, sn;
    trig(h, t0[j], &c, &sn);
    double *cf = h->cf;
    cf[CF(0, 0, 0) * N + j] = 1.0;
    cf[CF(0, 0, 1) * N + j] = P->c1 * p;
    cf[CF(0, 0, 2) * N + j] = p2;
    cf[CF(0, 1, 0) * N + j] = full ? -mu * p2 * (sn * t2[j] + c * t1[j] * t1[j]) : -mu * p2 * t1[j] * t1[j];
    cf[CF(0, 1, 1) * N + j] = -2.0 * mu * p2 * sn * t1[j];
    cf[CF(0, 1, 2) * N + j] = mu * p2 * c;
    cf[CF(1, 0, 0) * N + j] = 0.0;
    cf[CF(1, 0, 1) * N + j] = 0.0;
    cf[CF(1, 0, 2) * N + j] = mu * al * p2 * c;
    cf[CF(1, 1, 0) * N + j] =
        full ? -mu * al * p2 * sn * x2[j] + K2 * c + al * P->f * h->cs[j] * sn : K2;
    cf[CF(1, 1, 1) * N + j] = P->c2 * p;
    cf[CF(1, 1, 2) * N + j] = p2;
  }
  for (int k = 0; k < NCF; k++) {
    double complex *sp = h->cf_spec + (size_t)k * nc;
    fftw_execute_dft_r2c(h->r2c, h->cf + (size_t)k * N, sp);
    for (size_t q = 0; q < nc; q++) sp[q] /= (double)N;
  }

  /* dR_k = sum over +-mm of G(k - mm, mm) dU_mm with G(q, mm) = A_q + i mm B_q - mm^2 C_q;
   * cos(mm s): dU_{+-mm} = 1/2; sin(mm s): dU_{+-mm} = -+i/2; rows: Re R_0, 2 Re R_k, -2 Im R_k */
  for (int e = 0; e < 2; e++)
    for (int v = 0; v < 2; v++) {
      const double complex *A = h->cf_spec + (size_t)CF(e, v, 0) * nc;
      const double complex *B = h->cf_spec + (size_t)CF(e, v, 1) * nc;
      const double complex *C = h->cf_spec + (size_t)CF(e, v, 2) * nc;
      for (int ik = 0; ik < h->nk; ik++)
        for (int im = 0; im < h->nk; im++) {
          int k = h->hk[ik], mm = h->hk[im];
          double complex gp = at(A, k - mm) + I * (double)mm * at(B, k - mm) - (double)(mm * mm) * at(C, k - mm);
          double complex gm = at(A, k + mm) - I * (double)mm * at(B, k + mm) - (double)(mm * mm) * at(C, k + mm);
          double complex dcos = mm == 0 ? gp : 0.5 * (gp + gm);
          double complex dsin = -0.5 * I * gp + 0.5 * I * gm;
          size_t rc = (size_t)(e * m + ik), rs = (size_t)(e * m + hb_spos(h, ik));
          size_t cc = (size_t)(v * m + im), cs = (size_t)(v * m + hb_spos(h, im));
          if (k == 0) {
            J[rc * (size_t)ld + cc] = creal(dcos);
            if (mm > 0) J[rc * (size_t)ld + cs] = creal(dsin);
            continue;
          }
          J[rc * (size_t)ld + cc] = 2.0 * creal(dcos);
          J[rs * (size_t)ld + cc] = -2.0 * cimag(dcos);
          if (mm > 0) {
            J[rc * (size_t)ld + cs] = 2.0 * creal(dsin);
            J[rs * (size_t)ld + cs] = -2.0 * cimag(dsin);
          }
        }
    }
  return hb_finite_all(h->n, R) ? 0 : -1;
}

/* ---- the condensed problem: xi eliminated ------------------------------ */

/* R1 is linear in xi with constant coefficients, L xi = p^2 xi'' + c1 p xi' + xi:
 * on harmonic k (cosine a, sine b) it is the 2x2 block [[d, e], [-e, d]],
 * d = 1 - k^2 p^2, e = c1 p k (1 for k = 0).  v (one variable's block) <- D^-1 v. */
static void dinv(const hb *h, double p, double *v) {
  for (int i = 0; i < h->nk; i++) {
    int k = h->hk[i];
    if (k == 0) continue;
    double d = 1.0 - (double)(k * k) * p * p, e = h->P.c1 * p * k, det = d * d + e * e;
    double a = v[i], b = v[hb_spos(h, i)];
    v[i] = (d * a - e * b) / det;
    v[hb_spos(h, i)] = (e * a + d * b) / det;
  }
}

double hb_condense_margin(const hb *h, double p) {
  double w = INFINITY;
  for (int i = 0; i < h->nk; i++) {
    int k = h->hk[i];
    if (k == 0) continue;
    double d = 1.0 - (double)(k * k) * p * p, e = h->P.c1 * p * k;
    w = fmin(w, hypot(d, e) / (1.0 + (double)(k * k) * p * p));
  }
  return w;
}

/* the full X (into h->xf) whose xi solves R1 = 0 for the theta coefficients T */
void hb_expand_xi(hb *h, double p, const double *T) {
  const cp_params *P = &h->P;
  size_t N = (size_t)h->N;
  int m = h->m;
  samples_var(h, T, 1);
  const double *t0 = h->u + T0 * N, *t1 = h->u + T1 * N, *t2 = h->u + T2 * N;
  double mu = P->mu, p2 = p * p;
  for (size_t j = 0; j < N; j++) {
    double c, sn;
    trig(h, t0[j], &c, &sn);
    h->rt[j] = -(mu * p2 * (c * t2[j] - sn * t1[j] * t1[j]) - P->f * h->cs[j]);
  }
  project(h, h->rt, h->xf);
  dinv(h, p, h->xf);
  memcpy(h->xf + m, T, sizeof(double) * (size_t)m);
}

void hb_expand(hb *h, double p, const double *T, double *X) {
  hb_expand_xi(h, p, T);
  memcpy(X, h->xf, sizeof(double) * (size_t)h->n);
}

int hb_residual_red(hb *h, double p, const double *T, double *R) {
  hb_expand_xi(h, p, T); /* theta's samples are in h->u already */
  h->P.p = p;
  samples_var(h, h->xf, 0);
  if (residual_samples(h, p, NULL) != 0) return -1;
  project(h, h->rt + h->N, R);
  return hb_finite_all(h->m, R) ? 0 : -1;
}

int hb_jacobian_red(hb *h, double p, const double *T, double *J, double *R) {
  int m = h->m, n = h->n, ld = n + 1;
  hb_expand_xi(h, p, T);
  if (hb_jacobian(h, p, h->xf, h->Jf, h->Rf) != 0) return -1;
  memcpy(R, h->Rf + m, sizeof(double) * (size_t)m);
  /* dXi = -D^-1 (J_xt dT + J_xp dp): J = J_tt - J_tx D^-1 J_xt (and the p column alike);
   * D^-1 J_x. is applied column by column in place (its rows are R1's) */
  double *Jx = h->Jf, *col = h->col;
  for (int c = 0; c <= m; c++) {
    int jc = c < m ? m + c : n;
    for (int r = 0; r < m; r++) col[r] = Jx[(size_t)r * (size_t)ld + (size_t)jc];
    dinv(h, p, col);
    for (int r = 0; r < m; r++) Jx[(size_t)r * (size_t)ld + (size_t)jc] = col[r];
  }
  for (int r = 0; r < m; r++) {
    const double *Jt = h->Jf + (size_t)(m + r) * (size_t)ld;
    double *out = J + (size_t)r * (size_t)(m + 1);
    for (int c = 0; c <= m; c++) out[c] = Jt[c < m ? m + c : n];
    for (int q = 0; q < m; q++) {
      double a = Jt[q];
      if (a == 0.0) continue;
      const double *Dq = h->Jf + (size_t)q * (size_t)ld;
      for (int c = 0; c < m; c++) out[c] -= a * Dq[m + c];
      out[m] -= a * Dq[n];
    }
  }
  return hb_finite_all(m * (m + 1), J) ? 0 : -1;
}

/* ---- orbit -------------------------------------------------------------- */

void hb_coef(const hb *h, const double *X, int var, int k, double *a, double *b) {
  *a = *b = 0.0;
  for (int i = 0; i < h->nk; i++)
    if (h->hk[i] == k) {
      *a = X[var * h->m + i];
      if (k > 0) *b = X[var * h->m + hb_spos(h, i)];
    }
}

void hb_state(const hb *h, double p, const double *X, double s, double y[4]) {
  for (int v = 0; v < 2; v++) {
    const double *c = X + v * h->m;
    double u = 0.0, du = 0.0;
    for (int i = 0; i < h->nk; i++) {
      int k = h->hk[i];
      if (k == 0) {
        u += c[i];
        continue;
      }
      double ck = cos(k * s), sk = sin(k * s), b = c[hb_spos(h, i)];
      u += c[i] * ck + b * sk;
      du += k * (b * ck - c[i] * sk);
    }
    y[2 * v] = u;
    y[2 * v + 1] = p * du; /* d/dtau = p d/ds */
  }
}

void hb_linear_guess(const hb *h, double p, double *X) {
  double y0[4];
  shoot_linear_guess(&h->P, p, y0);
  /* x = Re(Q e^{is}) = Re Q cos s - Im Q sin s, and y0 = (Re Q, -p Im Q) */
  for (int i = 0; i < h->n; i++) X[i] = 0.0;
  for (int v = 0; v < 2; v++) {
    X[v * h->m + h->has0] = y0[2 * v];
    X[v * h->m + hb_spos(h, h->has0)] = y0[2 * v + 1] / p;
  }
}

void hb_resize(const hb *from, const double *Xfrom, const hb *to, double *Xto) {
  for (int v = 0; v < 2; v++)
    for (int i = 0; i < to->nk; i++) {
      double a, b;
      hb_coef(from, Xfrom, v, to->hk[i], &a, &b);
      Xto[v * to->m + i] = a;
      if (to->hk[i] > 0) Xto[v * to->m + hb_spos(to, i)] = b;
    }
}
