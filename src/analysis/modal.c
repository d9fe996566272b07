/* modal.c: modal asymptotics (docs/theory.md §8): the coupled normal modes, the
 * averaged slow flow of one resonant mode with the other slaved, both modes'
 * averaged equations, all steady states from one complex quintic (polished on
 * both modes), backbone.  Branches: modal_trace.c (the slaved reduction) and
 * modal_two.c (both modes, by continuation). */
#include "modal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "linalg.h"
#include "log.h"

/* ---- normal modes ---------------------------------------------------------- */

int md_modes_compute(const cp_params *P, md_modes *m, char *err, size_t errsz) {
  double mu = P->mu, al = P->alpha, K2 = P->K * P->K;
  if (!(al > 0.0) || !(mu * mu * al < 1.0)) {
    cp_errf(err, errsz, "modal: mass matrix not positive definite (mu^2 alpha = %g)", mu * mu * al);
    return -1;
  }
  if (model_linear_freqs(P, m->w) != 0) {
    cp_errf(err, errsz, "modal: the linearised system is not oscillatory (K = %g)", P->K);
    return -1;
  }
  for (int k = 0; k < 2; k++) {
    double w2 = m->w[k] * m->w[k];
    /* (S - w^2 M0) phi = 0 from whichever row is better conditioned */
    double r1[2] = {w2 * mu, 1.0 - w2}, r2[2] = {K2 - w2, al * mu * w2};
    const double *v = hypot(r1[0], r1[1]) >= hypot(r2[0], r2[1]) ? r1 : r2;
    double n2 = v[0] * v[0] + 2.0 * mu * v[0] * v[1] + v[1] * v[1] / al;
    double sg = (v[1] > 0.0 || (v[1] == 0.0 && v[0] > 0.0)) ? 1.0 : -1.0;
    m->phi[k][0] = sg * v[0] / sqrt(n2);
    m->phi[k][1] = sg * v[1] / sqrt(n2);
  }
  for (int j = 0; j < 2; j++) {
    for (int k = 0; k < 2; k++)
      m->damp[j][k] = P->c1 * m->phi[j][0] * m->phi[k][0] + P->c2 / al * m->phi[j][1] * m->phi[k][1];
    m->g[j] = m->phi[j][0] + m->phi[j][1];
  }
  return 0;
}

void md_cubic_phys(const cp_params *P, cp_model model, const double q[2], const double v[2],
                   const double acc[2], double fc, double N[2]) {
  double th = q[1], thd = v[1], mu = P->mu;
  if (model == CP_MODEL_SMALL) {
    N[0] = mu * thd * thd * th;
    N[1] = 0.0;
    return;
  }
  N[0] = mu * (0.5 * th * th * acc[1] + thd * thd * th);
  N[1] = 0.5 * mu * th * th * acc[0] + P->K * P->K / P->alpha * th * th * th / 6.0 - 0.5 * fc * th * th;
}

int md_system_init(md_system *s, const cp_params *P, cp_model model, int r, char *err, size_t errsz) {
  memset(s, 0, sizeof *s);
  s->par = *P;
  s->model = model;
  s->r = r ? 1 : 0;
  s->two_mode = 1;
  return md_modes_compute(P, &s->modes, err, errsz);
}

int md_nearest_mode(const md_modes *m, double p_lo, double p_hi) {
  double d[2];
  for (int k = 0; k < 2; k++)
    d[k] = m->w[k] < p_lo ? p_lo - m->w[k] : (m->w[k] > p_hi ? m->w[k] - p_hi : 0.0);
  if (d[0] == 0.0 && d[1] == 0.0) /* both inside: the one nearer the middle */
    return fabs(m->w[0] - 0.5 * (p_lo + p_hi)) <= fabs(m->w[1] - 0.5 * (p_lo + p_hi)) ? 0 : 1;
  return d[0] <= d[1] ? 0 : 1;
}

/* ---- averaging: polynomials in (w, conj w) --------------------------------- */

/* an amplitude affine in w: a0 + a1 w */
typedef struct {
  double complex a0, a1;
} aff;

/* coefficients of A B conj(C) on the monomials 1, w, conj w, w^2, |w|^2, |w|^2 w,
 * added with weight k: the first-harmonic part of a product of three signals
 * Re(X e^{ipt}) is (X1 X2 conj X3 + X1 conj X2 X3 + conj X1 X2 X3) / 8 */
static void triple_add(double complex out[6], double complex k, aff A, aff B, aff C) {
  double complex c0 = conj(C.a0), c1 = conj(C.a1), ab1 = A.a0 * B.a1 + A.a1 * B.a0;
  out[0] += k * A.a0 * B.a0 * c0;
  out[1] += k * ab1 * c0;
  out[2] += k * A.a0 * B.a0 * c1;
  out[3] += k * A.a1 * B.a1 * c0;
  out[4] += k * ab1 * c1;
  out[5] += k * A.a1 * B.a1 * c1;
}

static double complex poly6(const double complex e[6], double complex w) {
  double complex wb = conj(w);
  return e[0] + e[1] * w + e[2] * wb + e[3] * w * w + e[4] * w * wb + e[5] * w * w * wb;
}

void md_coef_at(const md_system *s, double p, md_coef *c) {
  const cp_params *P = &s->par;
  const md_modes *m = &s->modes;
  int r = s->r, o = 1 - r;
  double mu = P->mu, p2 = p * p;
  memset(c, 0, sizeof *c);
  c->p = p;
  /* the other mode, slaved: Ds w_s + i p d_sr w = f g_s */
  c->Ds = m->w[o] * m->w[o] - p2 + I * p * m->damp[o][o];
  c->z0 = P->f * m->g[o] / c->Ds;
  c->z1 = -I * p * m->damp[o][r] / c->Ds;
  aff Th = {m->phi[o][1] * c->z0, m->phi[r][1] + m->phi[o][1] * c->z1};
  aff Xi = {m->phi[o][0] * c->z0, m->phi[r][0] + m->phi[o][0] * c->z1};
  aff One = {1.0, 0.0};
  /* first harmonics Nhat = 2 <N e^{-ip tau}> of the cubic remainder (md_cubic_phys),
   * with q' -> i p Q and q'' -> -p^2 Q */
  if (s->model == CP_MODEL_SMALL) {
    triple_add(c->n[0], mu * p2 / 4.0, Th, Th, Th); /* mu th'^2 th */
  } else {
    double K2a = P->K * P->K / P->alpha;
    triple_add(c->n[0], -mu * p2 / 8.0, Th, Th, Th); /* mu (th^2 th''/2 + th'^2 th) */
    triple_add(c->n[1], -mu * p2 / 8.0, Th, Th, Xi); /* mu th^2 xi''/2 */
    triple_add(c->n[1], -mu * p2 / 4.0, Th, Xi, Th);
    triple_add(c->n[1], K2a / 8.0, Th, Th, Th);        /* (K^2/alpha) th^3/6 */
    triple_add(c->n[1], -P->f / 4.0, Th, One, Th);     /* -f cos(p tau) th^2/2 */
    triple_add(c->n[1], -P->f / 8.0, Th, Th, One);
  }
  /* mode r's projection of the cubic terms, plus the damping coupling of the
   * slaved mode's own response to them (w_s += Phi_s^T Nhat / Ds): a dissipative
   * term of the same order as the damping's, with the same monomials */
  double complex kc = I * p * m->damp[r][o] / c->Ds;
  for (int k = 0; k < 6; k++)
    c->e[k] = -(m->phi[r][0] * c->n[0][k] + m->phi[r][1] * c->n[1][k]) +
              kc * (m->phi[o][0] * c->n[0][k] + m->phi[o][1] * c->n[1][k]);
  /* linear part of mode r, exact at p: (w_r^2 - p^2 + i p d_rr) w + i p d_rs w_s - f g_r */
  c->e[1] += m->w[r] * m->w[r] - p2 + I * p * m->damp[r][r] + I * p * m->damp[r][o] * c->z1;
  c->e[0] += I * p * m->damp[r][o] * c->z0 - P->f * m->g[r];
}

double complex md_E(const md_coef *c, double complex w) { return poly6(c->e, w); }

void md_dE(const md_coef *c, double complex w, double complex *Ew, double complex *Ewb) {
  const double complex *e = c->e;
  double complex wb = conj(w);
  *Ew = e[1] + 2.0 * e[3] * w + e[4] * wb + 2.0 * e[5] * w * wb;
  *Ewb = e[2] + e[4] * w + e[5] * w * w;
}

/* dE/du, dE/dv for w = u + i v */
static void dE_uv(const md_coef *c, double complex w, double complex *Eu, double complex *Ev) {
  double complex Ew, Ewb;
  md_dE(c, w, &Ew, &Ewb);
  *Eu = Ew + Ewb;
  *Ev = I * (Ew - Ewb);
}

void md_rhs(const md_coef *c, const double x[2], double dx[2], double J[4]) {
  double complex w = x[0] + I * x[1], k = I / (2.0 * c->p);
  double complex g = k * md_E(c, w);
  dx[0] = creal(g);
  dx[1] = cimag(g);
  if (J) {
    double complex Eu, Ev;
    dE_uv(c, w, &Eu, &Ev);
    J[0] = creal(k * Eu);
    J[1] = creal(k * Ev);
    J[2] = cimag(k * Eu);
    J[3] = cimag(k * Ev);
  }
}

/* first harmonics Nhat of the cubic remainder (md_cubic_phys) for the complex
 * amplitudes Th, Xi of theta and xi: the products of md_coef_at, evaluated */
static void nhat_at(const md_system *s, double p, double complex Th, double complex Xi, double complex n[2],
                    double sc[2]) {
  const cp_params *P = &s->par;
  double mu = P->mu, p2 = p * p;
  double complex T3 = Th * Th * conj(Th);
  if (s->model == CP_MODEL_SMALL) {
    n[0] = mu * p2 / 4.0 * T3;
    n[1] = 0.0;
    sc[0] = cabs(n[0]);
    sc[1] = 0.0;
    return;
  }
  double K2a = P->K * P->K / P->alpha;
  double complex a = -mu * p2 / 8.0 * (Th * Th * conj(Xi) + 2.0 * Th * Xi * conj(Th)), b = K2a / 8.0 * T3;
  double complex c = -P->f / 8.0 * (2.0 * Th * conj(Th) + Th * Th);
  n[0] = -mu * p2 / 8.0 * T3;
  n[1] = a + b + c;
  sc[0] = cabs(n[0]);
  sc[1] = cabs(a) + cabs(b) + cabs(c);
}

void md_E2(const md_system *s, double p, double complex w, double complex v, double complex E[2], double scale[2]) {
  const md_modes *m = &s->modes;
  const cp_params *P = &s->par;
  int r = s->r, o = 1 - r;
  double complex amp[2], n[2];
  double sc[2];
  amp[r] = w;
  amp[o] = v;
  double complex Xi = m->phi[0][0] * amp[0] + m->phi[1][0] * amp[1], Th = m->phi[0][1] * amp[0] + m->phi[1][1] * amp[1];
  nhat_at(s, p, Th, Xi, n, sc);
  for (int q = 0; q < 2; q++) {
    int j = q == 0 ? r : o, k = 1 - j;
    double complex lin = (m->w[j] * m->w[j] - p * p + I * p * m->damp[j][j]) * amp[j], cpl = I * p * m->damp[j][k] * amp[k];
    double complex nl = m->phi[j][0] * n[0] + m->phi[j][1] * n[1];
    E[q] = lin + cpl - P->f * m->g[j] - nl;
    if (scale)
      scale[q] = cabs(lin) + cabs(cpl) + fabs(P->f * m->g[j]) + fabs(m->phi[j][0]) * sc[0] + fabs(m->phi[j][1]) * sc[1];
  }
}

void md_E2_jac(const md_system *s, double p, double complex w, double complex v, double J[16]) {
  double h = 1e-6 * (1e-3 + cabs(w) + cabs(v));
  for (int j = 0; j < 4; j++) {
    double complex d = (j % 2 ? I : 1.0) * h, Ep[2], Em[2];
    double complex wp = w + (j < 2 ? d : 0.0), vp = v + (j < 2 ? 0.0 : d);
    double complex wm = w - (j < 2 ? d : 0.0), vm = v - (j < 2 ? 0.0 : d);
    md_E2(s, p, wp, vp, Ep, NULL);
    md_E2(s, p, wm, vm, Em, NULL);
    for (int q = 0; q < 2; q++) {
      double complex g = (Ep[q] - Em[q]) / (2.0 * h);
      J[(2 * q) * 4 + j] = creal(g);
      J[(2 * q + 1) * 4 + j] = cimag(g);
    }
  }
}

int md_polish2(const md_system *s, double p, double complex *w, double complex *v, double J[16]) {
  double Jl[16];
  double complex E[2];
  double sc[2];
  int ok = 0;
  for (int it = 0; it < 40 && !ok; it++) {
    md_E2(s, p, *w, *v, E, sc);
    if (cabs(E[0]) <= 1e-13 * sc[0] && cabs(E[1]) <= 1e-13 * sc[1]) ok = 1;
    md_E2_jac(s, p, *w, *v, Jl);
    if (ok) break;
    double rhs[4] = {-creal(E[0]), -cimag(E[0]), -creal(E[1]), -cimag(E[1])};
    if (la_solve(4, Jl, rhs) != 0) return -1;
    *w += rhs[0] + I * rhs[1];
    *v += rhs[2] + I * rhs[3];
    if (!isfinite(creal(*w) + cimag(*w) + creal(*v) + cimag(*v))) return -1;
    if (hypot(hypot(rhs[0], rhs[1]), hypot(rhs[2], rhs[3])) <= 1e-15 * (1.0 + cabs(*w) + cabs(*v))) {
      md_E2(s, p, *w, *v, E, sc);
      md_E2_jac(s, p, *w, *v, Jl);
      ok = cabs(E[0]) <= 1e-12 * sc[0] && cabs(E[1]) <= 1e-12 * sc[1];
      break;
    }
  }
  if (J) memcpy(J, Jl, sizeof Jl);
  return ok ? 0 : -1;
}

int md_warnings(const md_system *s, double p_lo, double p_hi, double thresh, char *warn, size_t wlen, int maxw) {
  const md_modes *m = &s->modes;
  int n = 0;
  double r31 = m->w[1] / (3.0 * m->w[0]), r11 = m->w[1] / m->w[0];
  if (n < maxw && fabs(r31 - 1.0) < thresh)
    snprintf(warn + (size_t)n++ * wlen, wlen,
             "modal: internal resonance w_b = %.4f ~ 3 w_a = %.4f (one-to-three): the third harmonic of mode a "
             "drives mode b, which the single-mode averaging leaves out", m->w[1], 3.0 * m->w[0]);
  if (n < maxw && fabs(r11 - 1.0) < thresh)
    snprintf(warn + (size_t)n++ * wlen, wlen,
             "modal: internal resonance w_a = %.4f ~ w_b = %.4f (one-to-one): both modes are resonant at once, "
             "the slaved-mode reduction does not hold", m->w[0], m->w[1]);
  int o = 1 - s->r;
  double wo = m->w[o];
  if (n < maxw && wo >= p_lo * (1.0 - thresh) && wo <= p_hi * (1.0 + thresh))
    snprintf(warn + (size_t)n++ * wlen, wlen,
             "modal: the forcing window p in [%.4f, %.4f] reaches the other mode (w = %.4f), which is treated as "
             "non-resonant", p_lo, p_hi, wo);
  return n;
}

const char *md_class_name(md_class k) {
  return k == MD_STABLE ? "asymptotically stable" : k == MD_NEUTRAL ? "neutrally stable" : "unstable";
}

/* ---- steady states ------------------------------------------------------- */

void md_describe(const md_system *s, md_state *st) {
  md_coef c;
  double p = 1.0 + st->sigma1;
  md_coef_at(s, p, &c);
  const md_modes *m = &s->modes;
  int r = s->r, o = 1 - r;
  double complex w = st->w, wb = conj(w);
  st->amp_mode = cabs(w);
  /* residual relative to the size of the terms */
  double complex mono[6] = {1.0, w, wb, w * w, w * wb, w * w * wb};
  double tsum = 0.0;
  for (int k = 0; k < 6; k++) tsum += cabs(c.e[k] * mono[k]);
  st->resid = tsum > 0.0 ? cabs(md_E(&c, w)) / tsum : 0.0;
  double x[2] = {creal(w), cimag(w)}, dx[2], J[4];
  double complex ws;
  if (st->two_mode) {
    /* both modes solved: residual and the slow flow of w with v following
     * quasi-statically (E1 = 0): dE0/dw - dE0/dv (dE1/dv)^-1 dE1/dw, times i/(2p) */
    double complex E[2];
    double sc[2], J4[16];
    ws = st->ws;
    md_E2(s, p, w, ws, E, sc);
    st->resid = fmax(sc[0] > 0.0 ? cabs(E[0]) / sc[0] : 0.0, sc[1] > 0.0 ? cabs(E[1]) / sc[1] : 0.0);
    md_E2_jac(s, p, w, ws, J4);
    double a = J4[10], b = J4[11], cc = J4[14], d = J4[15], det = a * d - b * cc, Je[4];
    double inv[4] = {d / det, -b / det, -cc / det, a / det};
    for (int i = 0; i < 2; i++)
      for (int j = 0; j < 2; j++) {
        double acc = J4[i * 4 + j];
        for (int k = 0; k < 2; k++)
          for (int l = 0; l < 2; l++) acc -= J4[i * 4 + 2 + k] * inv[k * 2 + l] * J4[(2 + l) * 4 + j];
        Je[i * 2 + j] = acc;
      }
    /* (i / (2p)) times the complex-linear map on (Re, Im): rows (-Im, Re) / (2p) */
    double k2 = 1.0 / (2.0 * p);
    J[0] = -k2 * Je[2], J[1] = -k2 * Je[3], J[2] = k2 * Je[0], J[3] = k2 * Je[1];
  } else {
    /* physical first harmonics: the slaved mode's linear response plus its response
     * to the cubic terms of the first harmonic (one step, consistent to this order) */
    ws = c.z0 + c.z1 * w;
    ws += (m->phi[o][0] * poly6(c.n[0], w) + m->phi[o][1] * poly6(c.n[1], w)) / c.Ds;
    st->ws = ws;
    md_rhs(&c, x, dx, J);
  }
  double complex Qx = m->phi[r][0] * w + m->phi[o][0] * ws, Qt = m->phi[r][1] * w + m->phi[o][1] * ws;
  st->amp_xi = cabs(Qx);
  st->amp_th = cabs(Qt);
  st->phase_xi = -carg(Qx);
  st->phase_th = -carg(Qt);
  st->trace = J[0] + J[3];
  st->det = J[0] * J[3] - J[1] * J[2];
  double disc = 0.25 * st->trace * st->trace - st->det;
  if (disc >= 0.0) {
    double q = sqrt(disc);
    st->eig_re[0] = 0.5 * st->trace - q;
    st->eig_re[1] = 0.5 * st->trace + q;
    st->eig_im[0] = st->eig_im[1] = 0.0;
  } else {
    st->eig_re[0] = st->eig_re[1] = 0.5 * st->trace;
    st->eig_im[0] = -sqrt(-disc);
    st->eig_im[1] = sqrt(-disc);
  }
  double scale = fabs(J[0]) + fabs(J[1]) + fabs(J[2]) + fabs(J[3]), tol = 1e-9 * scale;
  double emax = fmax(st->eig_re[0], st->eig_re[1]);
  st->cls = emax < -tol ? MD_STABLE : (emax > tol ? MD_UNSTABLE : MD_NEUTRAL);
  st->valid = st->amp_th <= MD_THETA_MAX;
}

/* complex polynomial product: out[0..na+nb] = a[0..na] * b[0..nb] (added) */
static void cpoly_mul_add(const double complex *a, int na, const double complex *b, int nb, double complex k,
                          double complex *out) {
  for (int i = 0; i <= na; i++)
    for (int j = 0; j <= nb; j++) out[i + j] += k * a[i] * b[j];
}

/* all complex roots of c[0] + ... + c[deg] x^deg: eigenvalues of the real 2deg x 2deg
 * embedding [[A, -B], [B, A]] of the companion matrix A + iB (they come with
 * their conjugates, which the caller's Newton step sorts out) */
static int cpoly_roots(int deg, const double complex *c, double complex *roots) {
  double cmax = 0.0;
  for (int i = 0; i <= deg; i++) cmax = fmax(cmax, cabs(c[i]));
  if (!(cmax > 0.0)) return -1;
  while (deg > 0 && cabs(c[deg]) <= 1e-14 * cmax) deg--;
  if (deg == 0) return 0;
  int n = 2 * deg;
  double R[100], wr[10], wi[10];
  memset(R, 0, sizeof R);
  for (int j = 0; j < deg; j++) {
    double complex a = -c[deg - 1 - j] / c[deg];
    R[0 * n + j] = creal(a);
    R[0 * n + deg + j] = -cimag(a);
    R[deg * n + j] = cimag(a);
    R[deg * n + deg + j] = creal(a);
  }
  for (int i = 1; i < deg; i++) {
    R[i * n + (i - 1)] = 1.0;
    R[(deg + i) * n + deg + (i - 1)] = 1.0;
  }
  if (la_eig(n, R, wr, wi) != 0) return -1;
  for (int i = 0; i < n; i++) roots[i] = wr[i] + I * wi[i];
  return n;
}

/* Newton on E(w) = 0 (2 real unknowns); 0 when |E| relative residual <= 1e-11 */
static int polish(const md_coef *c, double complex *w) {
  for (int it = 0; it < 60; it++) {
    double complex E = md_E(c, *w), Eu, Ev;
    dE_uv(c, *w, &Eu, &Ev);
    /* [Re Eu, Re Ev; Im Eu, Im Ev] (du, dv) = -(Re E, Im E) */
    double a = creal(Eu), b = creal(Ev), cc = cimag(Eu), d = cimag(Ev), det = a * d - b * cc;
    if (!(fabs(det) > 0.0) || !isfinite(det)) return -1;
    double du = -(d * creal(E) - b * cimag(E)) / det, dv = -(-cc * creal(E) + a * cimag(E)) / det;
    *w += du + I * dv;
    if (!isfinite(creal(*w)) || !isfinite(cimag(*w))) return -1;
    if (hypot(du, dv) <= 1e-15 * (1.0 + cabs(*w))) break;
  }
  double complex w0 = *w, mono[6] = {1.0, w0, conj(w0), w0 * w0, w0 * conj(w0), w0 * w0 * conj(w0)};
  double tsum = 0.0;
  for (int k = 0; k < 6; k++) tsum += cabs(c->e[k] * mono[k]);
  return cabs(md_E(c, w0)) <= 1e-11 * tsum ? 0 : -1;
}

static int cmp_state(const void *a, const void *b) {
  double x = ((const md_state *)a)->amp_mode, y = ((const md_state *)b)->amp_mode;
  return (x > y) - (x < y);
}

int md_states(const md_system *s, double p, md_state *out, int *n, char *err, size_t errsz) {
  md_coef c;
  md_coef_at(s, p, &c);
  *n = 0;
  /* scale w = W x so that forcing and cubic terms are of one size */
  double a0 = cabs(c.e[0]), a5 = cabs(c.e[5]), a1 = cabs(c.e[1]);
  double W = (a0 > 0.0 && a5 > 0.0) ? cbrt(a0 / a5) : (a5 > 0.0 && a1 > 0.0 ? sqrt(a1 / a5) : 1.0);
  double complex e[6] = {c.e[0], c.e[1] * W, c.e[2] * W, c.e[3] * W * W, c.e[4] * W * W, c.e[5] * W * W * W};
  /* E = Nn(x) + y Dd(x) with y = conj x: y = -Nn/Dd into conj(E) = 0, times Dd^2:
   * (conj e0 + conj e2 x) Dd^2 - (conj e1 + conj e4 x) Nn Dd + (conj e3 + conj e5 x) Nn^2 = 0 */
  double complex Nn[3] = {e[0], e[1], e[3]}, Dd[3] = {e[2], e[4], e[5]};
  double complex DD[5] = {0}, ND[5] = {0}, NN[5] = {0}, q[6] = {0};
  cpoly_mul_add(Dd, 2, Dd, 2, 1.0, DD);
  cpoly_mul_add(Nn, 2, Dd, 2, 1.0, ND);
  cpoly_mul_add(Nn, 2, Nn, 2, 1.0, NN);
  double complex l1[2] = {conj(e[0]), conj(e[2])}, l2[2] = {conj(e[1]), conj(e[4])}, l3[2] = {conj(e[3]), conj(e[5])};
  cpoly_mul_add(l1, 1, DD, 4, 1.0, q);
  cpoly_mul_add(l2, 1, ND, 4, -1.0, q);
  cpoly_mul_add(l3, 1, NN, 4, 1.0, q);
  double complex roots[10];
  int nr = cpoly_roots(5, q, roots);
  if (nr < 0) {
    cp_errf(err, errsz, "modal: degenerate steady-state polynomial at p = %.10g", p);
    return -1;
  }
  md_state cand[12];
  int nc = 0;
  for (int k = 0; k < nr + 1 && nc < 12; k++) {
    /* every root and its conjugate are tried, and w = 0 (unforced case) */
    double complex w = k < nr ? roots[k] * W : 0.0;
    if (polish(&c, &w) != 0) continue;
    int dup = 0;
    for (int j = 0; j < nc; j++)
      if (cabs(cand[j].w - w) <= 1e-9 * (W + cabs(w))) dup = 1;
    if (dup) continue;
    memset(&cand[nc], 0, sizeof cand[nc]);
    cand[nc].sigma1 = p - 1.0;
    cand[nc].w = w;
    cand[nc].amp_mode = cabs(w);
    nc++;
  }
  if (nc > MD_MAX_STATES) {
    cp_errf(err, errsz, "modal: %d steady states at p = %.10g, more than a quintic allows", nc, p);
    return -1;
  }
  if (s->two_mode) {
    /* each root of the slaved reduction starts Newton on both modes' equations,
     * the other mode from its slaved response; one that does not converge, or
     * lands on a state found already (a pair the reduction has past the full
     * system's fold), is dropped */
    int k = 0;
    for (int j = 0; j < nc; j++) {
      double complex w = cand[j].w, v = c.z0 + c.z1 * w;
      v += (s->modes.phi[1 - s->r][0] * poly6(c.n[0], w) + s->modes.phi[1 - s->r][1] * poly6(c.n[1], w)) / c.Ds;
      if (md_polish2(s, p, &w, &v, NULL) != 0) continue;
      int dup = 0;
      for (int i = 0; i < k; i++)
        if (cabs(cand[i].w - w) + cabs(cand[i].ws - v) <= 1e-9 * (W + cabs(w) + cabs(v))) dup = 1;
      if (dup) continue;
      cand[k] = cand[j];
      cand[k].w = w;
      cand[k].ws = v;
      cand[k].two_mode = 1;
      cand[k].amp_mode = cabs(w);
      k++;
    }
    nc = k;
  }
  for (int j = 0; j < nc; j++) md_describe(s, &cand[j]);
  qsort(cand, (size_t)nc, sizeof cand[0], cmp_state);
  memcpy(out, cand, sizeof cand[0] * (size_t)nc);
  *n = nc;
  return 0;
}

int md_backbone(const md_system *s, double a, double *p, double *amp_xi, double *amp_th) {
  md_system u = *s;
  u.par.c1 = u.par.c2 = u.par.f = 0.0;
  md_modes_compute(&u.par, &u.modes, NULL, 0);
  md_coef c0, c1;
  md_coef_at(&u, 0.0, &c0);
  md_coef_at(&u, 1.0, &c1);
  /* E = (w_r^2 - p^2) w + (k0 + k2 p^2) |w|^2 w: every cubic term is p-free or ~ p^2 */
  double k0 = creal(c0.e[5]), k2 = creal(c1.e[5]) - k0, wr = s->modes.w[s->r];
  double den = 1.0 - k2 * a * a, num = wr * wr + k0 * a * a;
  if (!(den > 0.0) || !(num > 0.0)) return -1;
  *p = sqrt(num / den);
  *amp_xi = fabs(s->modes.phi[s->r][0]) * a;
  *amp_th = fabs(s->modes.phi[s->r][1]) * a;
  return 0;
}
