/* hb.c: harmonic balance of the full equations (alternating frequency-time
 * with FFTW3), exact discrete Jacobian, monodromy along the orbit,
 * continuation in sigma1 and the convergence test for H. */
#include <complex.h> /* before fftw3.h: fftw_complex is then double complex */

#include "hb.h"

#include <fftw3.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "linalg.h"
#include "log.h"

#define TWO_PI 6.283185307179586476925286766559

/* FFTW's planner is not thread-safe; execution is. */
static pthread_mutex_t plan_lock = PTHREAD_MUTEX_INITIALIZER;

/* time samples of the unknowns: value, first and second s-derivative */
enum { X0 = 0, X1, X2, T0, T1, T2, NU };
/* linearised coefficient functions: eq e (R1, R2) x var v (xi, th) x order d (A, B, C) */
#define NCF 12
#define CF(e, v, d) (((e) * 2 + (v)) * 3 + (d))

struct hb {
  cp_params P;          /* P.p set per call */
  cp_model model;
  hb_opts o;
  int H, m, n, N;       /* highest harmonic, unknowns per variable, unknowns, AFT samples */
  int nk, has0;         /* harmonics kept (hk[0..nk)), whether 0 is one of them */
  int *hk;              /* 0..H, or the odd ones 1, 3, .., H (symmetric) */
  int Ns;               /* RK4 steps per period (monodromy) */
  fftw_plan c2r, r2c;   /* size N */
  fftw_plan c2r_fine;   /* size 2 Ns (orbit at the RK4 nodes) */
  double complex *cin;  /* N/2+1 scratch spectrum (c2r destroys its input) */
  double complex *spec; /* N/2+1 r2c output */
  double complex *cf_spec; /* NCF x (N/2+1) spectra of the coefficient functions / N */
  double *u;            /* NU x N time samples */
  double *rt;           /* 2 x N residual samples */
  double *cf;           /* NCF x N coefficient function samples */
  double *cs;           /* N: cos s_j */
  double complex *cfine; /* Ns+1 */
  double *yfine;        /* 4 x 2Ns */
  double *col;          /* m scratch */
  char err[256];        /* last failure, for the continuation callbacks */
};

void hb_opts_default(hb_opts *o) {
  o->H = 23;
  o->symmetric = 1;
  o->nfft = 0;
  o->stab_steps = 512;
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
  fftw_free(h->col);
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
  h->Ns = h->o.stab_steps > 0 ? h->o.stab_steps : 512;
  if (h->Ns < 2 * h->H) h->Ns = 2 * h->H; /* the fine grid must resolve every harmonic */
  h->Ns += h->Ns % 2;                     /* whole steps over half a period (symmetric) */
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
  h->col = fftw_malloc(sizeof(double) * (size_t)h->m);
  if (!h->col || !h->cin || !h->spec || !h->cf_spec || !h->u || !h->rt || !h->cf || !h->cs || !h->cfine || !h->yfine) {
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
  *out = h;
  return 0;
}

/* ---- frequency <-> time ------------------------------------------------ */

/* position of the sine coefficient of hk[i] (> 0) in a variable's block */
static int spos(const hb *h, int i) { return h->nk + i - h->has0; }

/* Spectrum U_k (zero for the harmonics not kept) of the d-th s-derivative
 * of the variable whose coefficients start at c, into spec[0..nc). */
static void to_spec(const hb *h, const double *c, int d, double complex *spec, size_t nc) {
  for (size_t k = 0; k < nc; k++) spec[k] = 0.0;
  for (int i = 0; i < h->nk; i++) {
    int k = h->hk[i];
    if (k == 0) {
      spec[0] = d == 0 ? c[0] : 0.0;
      continue;
    }
    double complex U = 0.5 * (c[i] - I * c[spos(h, i)]), ik = I * (double)k;
    for (int q = 0; q < d; q++) U *= ik;
    spec[k] = U;
  }
}

/* time samples of xi, th and their first two derivatives into h->u */
static void samples(hb *h, const double *X) {
  size_t N = (size_t)h->N, nc = N / 2 + 1;
  for (int v = 0; v < 2; v++)
    for (int d = 0; d < 3; d++) {
      to_spec(h, X + v * h->m, d, h->cin, nc);
      fftw_execute_dft_c2r(h->c2r, h->cin, h->u + (size_t)(v * 3 + d) * N);
    }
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
    r[spos(h, i)] = -2.0 * cimag(h->spec[k]) * s;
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

static int finite_all(int n, const double *v) {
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
  samples(h, X);
  if (residual_samples(h, p, NULL) != 0) return -1;
  project(h, h->rt, R);
  project(h, h->rt + h->N, R + h->m);
  return finite_all(h->n, R) ? 0 : -1;
}

/* spectrum value at index q (|q| <= N/2) of a real signal's r2c output */
static double complex at(const double complex *sp, int q) { return q >= 0 ? sp[q] : conj(sp[-q]); }

int hb_jacobian(hb *h, double p, const double *X, double *J, double *R) {
  const cp_params *P = &h->P;
  h->P.p = p;
  samples(h, X);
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
          size_t rc = (size_t)(e * m + ik), rs = (size_t)(e * m + spos(h, ik));
          size_t cc = (size_t)(v * m + im), cs = (size_t)(v * m + spos(h, im));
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
  return finite_all(h->n, R) ? 0 : -1;
}

/* ---- orbit -------------------------------------------------------------- */

void hb_coef(const hb *h, const double *X, int var, int k, double *a, double *b) {
  *a = *b = 0.0;
  for (int i = 0; i < h->nk; i++)
    if (h->hk[i] == k) {
      *a = X[var * h->m + i];
      if (k > 0) *b = X[var * h->m + spos(h, i)];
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
      double ck = cos(k * s), sk = sin(k * s), b = c[spos(h, i)];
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
    X[v * h->m + spos(h, h->has0)] = y0[2 * v + 1] / p;
  }
}

void hb_resize(const hb *from, const double *Xfrom, const hb *to, double *Xto) {
  for (int v = 0; v < 2; v++)
    for (int i = 0; i < to->nk; i++) {
      double a, b;
      hb_coef(from, Xfrom, v, to->hk[i], &a, &b);
      Xto[v * to->m + i] = a;
      if (to->hk[i] > 0) Xto[v * to->m + spos(to, i)] = b;
    }
}

/* the orbit's state at the 2 Ns RK4 nodes s = pi j / Ns into h->yfine (4 x 2Ns) */
static void fine_orbit(hb *h, double p, const double *X) {
  size_t F = 2 * (size_t)h->Ns, nc = F / 2 + 1;
  for (int v = 0; v < 2; v++)
    for (int d = 0; d < 2; d++) {
      to_spec(h, X + v * h->m, d, h->cfine, nc);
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
  double s = M_PI * j / h->Ns;
  if (model_jac(&h->P, h->model, s / p, y, A) != 0) return -1;
  for (int i = 0; i < 16; i++) A[i] /= p;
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
 * (d xi/ds = xi'/p, d th/ds = th'/p), only rows 1 and 3 are full */
static void jac_mul(const double *A, const double *B, double *D) {
  for (int j = 0; j < 4; j++) {
    D[j] = A[1] * B[4 + j];
    D[8 + j] = A[11] * B[12 + j];
    for (int i = 1; i < 4; i += 2) {
      double acc = 0.0;
      for (int k = 0; k < 4; k++) acc += A[i * 4 + k] * B[k * 4 + j];
      D[i * 4 + j] = acc;
    }
  }
}

int hb_monodromy(hb *h, double p, const double *X, double M[16]) {
  h->P.p = p;
  fine_orbit(h, p, X);
  double hs = TWO_PI / h->Ns, Phi[16], A0[16], Am[16], A1[16], k1[16], k2[16], k3[16], k4[16], Z[16];
  for (int i = 0; i < 16; i++) Phi[i] = (i % 5 == 0) ? 1.0 : 0.0;
  if (fine_jac(h, p, 0, A0) != 0) return -1;
  /* classical RK4 on Phi' = A(s) Phi; nodes 2j, 2j+1, 2j+2 of the fine grid.
   * A symmetric orbit has A(s + pi) = A(s) (J is even in y at s + pi), so
   * M = Phi(pi)^2: half the period suffices */
  int steps = h->o.symmetric ? h->Ns / 2 : h->Ns;
  for (int j = 0; j < steps; j++) {
    if (fine_jac(h, p, 2 * j + 1, Am) != 0 || fine_jac(h, p, 2 * j + 2, A1) != 0) return -1;
    jac_mul(A0, Phi, k1);
    for (int i = 0; i < 16; i++) Z[i] = Phi[i] + 0.5 * hs * k1[i];
    jac_mul(Am, Z, k2);
    for (int i = 0; i < 16; i++) Z[i] = Phi[i] + 0.5 * hs * k2[i];
    jac_mul(Am, Z, k3);
    for (int i = 0; i < 16; i++) Z[i] = Phi[i] + hs * k3[i];
    jac_mul(A1, Z, k4);
    for (int i = 0; i < 16; i++) Phi[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    memcpy(A0, A1, sizeof A0);
  }
  if (h->o.symmetric)
    mat4_mul(Phi, Phi, M);
  else
    memcpy(M, Phi, sizeof Phi);
  return finite_all(16, M) ? 0 : -1;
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
  samples(h, X);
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

/* ---- continuation ------------------------------------------------------ */

static int cb_res(void *user, const double *x, double lam, double *F) {
  hb *h = user;
  if (hb_residual(h, 1.0 + lam, x, F) != 0) {
    cp_errf(h->err, sizeof h->err, "harmonic balance residual not finite at sigma1=%g", lam);
    return -1;
  }
  return 0;
}

static int cb_jac(void *user, const double *x, double lam, double *J, double *F, int *fw) {
  hb *h = user;
  if (hb_jacobian(h, 1.0 + lam, x, J, F) != 0) {
    cp_errf(h->err, sizeof h->err, "harmonic balance Jacobian not finite at sigma1=%g", lam);
    return -1;
  }
  *fw = 1; /* d/dsigma1 = d/dp */
  return 0;
}

static int cb_test(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  hb *h = user;
  shoot_orbit orb;
  if (hb_describe(h, 1.0 + lam, x, &orb, h->err, sizeof h->err) != 0) return -1;
  memcpy(wr, orb.mult_re, sizeof orb.mult_re);
  memcpy(wi, orb.mult_im, sizeof orb.mult_im);
  /* the aux layout of shooting branches, so callers read both alike */
  const double v[SHOOT_NAUX] = {[SHOOT_AUX_AMP_XI] = orb.amp_xi,     [SHOOT_AUX_AMP_TH] = orb.amp_th,
                                [SHOOT_AUX_PTP_XI] = orb.ptp_xi,     [SHOOT_AUX_PTP_TH] = orb.ptp_th,
                                [SHOOT_AUX_PHASE_XI] = orb.phase_xi, [SHOOT_AUX_PHASE_TH] = orb.phase_th,
                                [SHOOT_AUX_MEAN_TH] = orb.mean_th};
  memcpy(aux, v, sizeof v);
  return 0;
}

void hb_problem(hb *h, cont_problem *pb) {
  *pb = (cont_problem){.n = h->n, .res = cb_res, .jac = cb_jac, .test = cb_test, .spectrum = CONT_SPEC_FLOQUET,
                       .neig = 4, .naux = SHOOT_NAUX, .user = h};
}

void hb_cont_opts(const hb *h, cont_opts *co) {
  cont_opts_default(co);
  co->tol = h->o.newton_tol;
  co->stab_tol = 1e-7; /* multipliers carry the RK4 error of the monodromy */
  co->locate_tol = 1e-8;
}

/* Newton at fixed p; when it fails from X, ramp the forcing up from a tenth
 * (the response is then nearly linear) in ten steps, each starting from the
 * last.  X updated; 0 or -1 + err. */
static int newton_ramped(hb *h, const cont_problem *pb, const cont_opts *co, double p, double *X, char *err,
                         size_t errsz) {
  int it;
  double *Xs = malloc(sizeof(double) * (size_t)h->n);
  if (!Xs) {
    cp_errf(err, errsz, "hb: out of memory");
    return -1;
  }
  memcpy(Xs, X, sizeof(double) * (size_t)h->n);
  if (cont_newton(pb, co, X, p - 1.0, &it, err, errsz) == 0) {
    free(Xs);
    return 0;
  }
  double f = h->P.f;
  int rc = 0;
  memcpy(X, Xs, sizeof(double) * (size_t)h->n);
  for (int i = 0; i < h->n; i++) X[i] *= 0.1;
  for (int k = 1; k <= 10 && rc == 0; k++) {
    h->P.f = f * k / 10.0;
    rc = cont_newton(pb, co, X, p - 1.0, &it, err, errsz);
  }
  h->P.f = f;
  free(Xs);
  return rc;
}

int hb_orbit_solve(hb *h, double p, double *X, shoot_orbit *orb, char *err, size_t errsz) {
  cont_problem pb;
  cont_opts co;
  hb_problem(h, &pb);
  hb_cont_opts(h, &co);
  co.newton_max = 30;
  if (newton_ramped(h, &pb, &co, p, X, err, errsz) != 0) return -1;
  return hb_describe(h, p, X, orb, err, errsz);
}

static int frc_push(shoot_frc *out, size_t *cap, cont_branch *b) {
  if (buf_grow((void **)&out->br, cap, (size_t)out->nbranch + 1, sizeof *out->br) != 0) return -1;
  out->br[out->nbranch++] = b;
  return 0;
}

int hb_frc_trace(hb *h, const shoot_frc_opts *o, shoot_frc *out, char *err, size_t errsz) {
  memset(out, 0, sizeof *out);
  double t0 = cp_now();
  cont_problem pb;
  cont_opts co, cn;
  hb_problem(h, &pb);
  hb_cont_opts(h, &co);
  /* the window and steps of shoot_frc_trace, so both trace comparable branches */
  co.lam_min = o->sigma1_min, co.lam_max = o->sigma1_max;
  co.ds0 = o->ds0, co.ds_max = o->ds_max, co.max_points = o->max_points;
  co.detect_loop = 0;
  if (o->turn > 0.0) co.turn_target = o->turn, co.ds_max = o->ds_max_turn; /* steps by the branch's curvature */
  cn = co;
  cn.newton_max = 30;
  int n = h->n, rc = -1;
  size_t cap = 0;
  double *xlo = malloc(sizeof(double) * 2 * (size_t)n), *xhi = xlo ? xlo + n : NULL;
  if (!xlo) {
    cp_errf(err, errsz, "hb_frc_trace: out of memory");
    return -1;
  }
  /* the small-amplitude orbit at either end, from the linear response */
  char e_lo[256] = "", e_hi[256] = "";
  hb_linear_guess(h, 1.0 + o->sigma1_min, xlo);
  hb_linear_guess(h, 1.0 + o->sigma1_max, xhi);
  int ok_lo = newton_ramped(h, &pb, &cn, 1.0 + o->sigma1_min, xlo, e_lo, sizeof e_lo) == 0;
  int ok_hi = newton_ramped(h, &pb, &cn, 1.0 + o->sigma1_max, xhi, e_hi, sizeof e_hi) == 0;
  if (!ok_lo && !ok_hi) {
    cp_errf(err, errsz, "hb_frc_trace: no orbit at either end of the range: %s; %s", e_lo, e_hi);
    goto done;
  }
  int reached = 0;
  if (ok_lo) {
    cont_branch *b = NULL;
    co.dir = 1;
    if (cont_trace(&pb, &co, xlo, o->sigma1_min, &b, err, errsz) != 0 || frc_push(out, &cap, b) != 0) {
      if (b) cp_errf(err, errsz, "hb_frc_trace: out of memory");
      else if (h->err[0]) cp_errf(err, errsz, "hb_frc_trace: %s", h->err);
      cont_branch_destroy(b);
      goto done;
    }
    /* the same small-amplitude orbit at the upper end (th mean modulo 2 pi)? */
    const double *xe = b->x + (size_t)(b->np - 1) * (size_t)n;
    double d = 0.0, sc = 0.0;
    for (int i = 0; i < n; i++) {
      double di = (h->has0 && i == h->m) ? remainder(xe[i] - xhi[i], TWO_PI) : xe[i] - xhi[i];
      d = fmax(d, fabs(di));
      sc = fmax(sc, fabs(xhi[i]));
    }
    reached = fabs(b->lam[b->np - 1] - o->sigma1_max) < 1e-9 && (!ok_hi || d <= 1e-5 * (1.0 + sc));
    if (!reached && b->stop[0] == CONT_STOP_FAIL)
      log_warn("analysis", "harmonic balance FRC: branch from sigma1=%g stopped at %g (%s)", o->sigma1_min,
               b->lam[b->np - 1], h->err);
  }
  if (!reached && ok_hi) {
    cont_branch *b2 = NULL;
    co.dir = -1;
    if (cont_trace(&pb, &co, xhi, o->sigma1_max, &b2, err, errsz) != 0 || frc_push(out, &cap, b2) != 0) {
      cont_branch_destroy(b2);
      goto done;
    }
  }
  for (int i = 0; i < out->nbranch; i++) out->nperiods += out->br[i]->ntest;
  rc = 0;
done:
  if (rc != 0) shoot_frc_free(out);
  out->seconds = cp_now() - t0;
  free(xlo);
  return rc;
}

/* ---- convergence in H -------------------------------------------------- */

/* first-harmonic amplitudes (xi, th) of the orbit at p with H harmonics
 * (settings base), Newton from Xref of the workspace ref; tail = largest
 * |c_H| / |c_1|.  0 or -1 */
static int amps_at(const cp_params *P, cp_model model, const hb_opts *base, int H, const hb *ref,
                   const double *Xref, double p, double amp[2], double *tail) {
  hb_opts ho = *base;
  ho.H = H;
  hb *h = NULL;
  char e[256];
  if (hb_create(P, model, &ho, &h, e, sizeof e) != 0) return -1;
  double *X = malloc(sizeof(double) * (size_t)h->n);
  int rc = -1;
  if (X) {
    cont_problem pb;
    cont_opts co;
    hb_problem(h, &pb);
    hb_cont_opts(h, &co);
    co.newton_max = 30;
    int it;
    hb_resize(ref, Xref, h, X);
    if (cont_newton(&pb, &co, X, p - 1.0, &it, e, sizeof e) == 0) {
      double c1 = 0.0, cH = 0.0;
      for (int v = 0; v < 2; v++) {
        double a, b;
        hb_coef(h, X, v, 1, &a, &b);
        amp[v] = hypot(a, b);
        c1 = fmax(c1, amp[v]);
        hb_coef(h, X, v, h->H, &a, &b);
        cH = fmax(cH, hypot(a, b));
      }
      if (tail) *tail = c1 > 0.0 ? cH / c1 : 0.0;
      rc = 0;
    }
  }
  free(X);
  hb_destroy(h);
  return rc;
}

int hb_choose_H(const cp_params *P, cp_model model, const hb_opts *base, const shoot_frc_opts *o, int Hmin,
                int Hmax, double tol, hb_hchoice *res, char *err, size_t errsz) {
  memset(res, 0, sizeof *res);
  if (Hmin < 1 || Hmax < Hmin + 4) {
    cp_errf(err, errsz, "hb_choose_H: need 1 <= Hmin and Hmin + 4 <= Hmax (got %d, %d)", Hmin, Hmax);
    return -1;
  }
  hb_opts bo;
  if (base)
    bo = *base;
  else
    hb_opts_default(&bo);
  hb_opts ho = bo;
  ho.H = Hmax;
  hb *h = NULL;
  if (hb_create(P, model, &ho, &h, err, errsz) != 0) return -1;
  shoot_frc fr;
  if (hb_frc_trace(h, o, &fr, err, errsz) != 0) {
    hb_destroy(h);
    return -1;
  }
  /* probes: evenly spread over all points, plus the largest th amplitude */
  enum { NPROBE = 9 };
  const double *px[NPROBE];
  double plam[NPROBE];
  int total = 0, np = 0;
  for (int b = 0; b < fr.nbranch; b++) total += fr.br[b]->np;
  double best = -1.0;
  for (int b = 0, g = 0; b < fr.nbranch; b++) {
    const cont_branch *br = fr.br[b];
    for (int i = 0; i < br->np; i++, g++) {
      double a = br->aux[(size_t)i * (size_t)br->naux + SHOOT_AUX_AMP_TH];
      if (a > best) {
        best = a;
        px[0] = br->x + (size_t)i * (size_t)br->n;
        plam[0] = br->lam[i];
      }
      if (np < NPROBE - 1 && g == (np * (total - 1)) / (NPROBE - 2)) {
        px[np + 1] = br->x + (size_t)i * (size_t)br->n;
        plam[np + 1] = br->lam[i];
        np++;
      }
    }
  }
  np = total > 0 ? np + 1 : 0;
  res->nprobe = np;
  res->amp_max = best;
  res->H = h->H;
  res->err = INFINITY;
  /* smallest H whose amplitudes match those at H + 4 at every probe
   * (symmetric: odd H, so H + 4 adds two harmonics) */
  int step = bo.symmetric ? 2 : 1;
  for (int H = bo.symmetric ? (Hmin | 1) : Hmin; H + 4 <= h->H; H += step) {
    double e = 0.0, tail = 0.0;
    for (int k = 0; k < np && e <= tol; k++) {
      double a[2], r[2], t;
      if (amps_at(P, model, &bo, H, h, px[k], 1.0 + plam[k], a, &t) != 0 ||
          amps_at(P, model, &bo, H + 4, h, px[k], 1.0 + plam[k], r, NULL) != 0) {
        e = INFINITY;
        break;
      }
      e = fmax(e, fmax(fabs(a[0] - r[0]), fabs(a[1] - r[1])));
      tail = fmax(tail, t);
    }
    if (e <= tol) {
      res->H = H;
      res->err = e;
      res->tail = tail;
      break;
    }
  }
  shoot_frc_free(&fr);
  hb_destroy(h);
  return 0;
}

/* ---- cross-check by shooting ------------------------------------------- */

double hb_event_shoot(shooter *s, hb *h, const cont_branch *br, const cont_event *ev) {
  int i0 = ev->index; /* the branch point just before the event */
  shoot_orbit o;
  char err[256];
  if (hb_describe(h, 1.0 + br->lam[i0], br->x + (size_t)i0 * (size_t)br->n, &o, err, sizeof err) != 0) return NAN;
  double y[4];
  memcpy(y, o.y0, sizeof y);
  shoot_orbit so;
  if (shoot_orbit_solve(s, 1.0 + br->lam[i0], y, &so, err, sizeof err) != 0) return NAN;
  cont_problem pb;
  cont_opts co;
  shoot_problem(s, &pb);
  cont_opts_default(&co);
  co.tol = 1e-9;
  co.stab_tol = 1e-7;
  co.locate_tol = 1e-8;
  co.ds0 = 2e-3;
  co.ds_max = 1e-2;
  co.max_points = 40; /* the event lies within one step of the branch (<= its ds_max) */
  co.detect_loop = 0;
  /* along the branch's own direction at i0 */
  co.dir = br->tlam[i0] >= 0.0 ? 1 : -1;
  cont_branch *b = NULL;
  double lam = NAN;
  if (cont_trace(&pb, &co, y, br->lam[i0], &b, err, sizeof err) == 0) {
    for (int e = 0; e < b->nev; e++)
      if (b->ev[e].kind == ev->kind && isnan(lam)) lam = b->ev[e].lam;
  }
  cont_branch_destroy(b);
  return lam;
}
