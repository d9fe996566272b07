/* modal.c: modal asymptotics (docs/theory.md §8): the coupled normal modes, the
 * averaged slow flow of one resonant mode with the other slaved, all steady
 * states from one complex quintic, branches through folds, backbone. */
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
  /* physical first harmonics: the slaved mode's linear response plus its response
   * to the cubic terms of the first harmonic (one step, consistent to this order) */
  double complex ws = c.z0 + c.z1 * w;
  ws += (m->phi[o][0] * poly6(c.n[0], w) + m->phi[o][1] * poly6(c.n[1], w)) / c.Ds;
  double complex Qx = m->phi[r][0] * w + m->phi[o][0] * ws, Qt = m->phi[r][1] * w + m->phi[o][1] * ws;
  st->amp_xi = cabs(Qx);
  st->amp_th = cabs(Qt);
  st->phase_xi = -carg(Qx);
  st->phase_th = -carg(Qt);
  double x[2] = {creal(w), cimag(w)}, dx[2], J[4];
  md_rhs(&c, x, dx, J);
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

/* ---- branches ------------------------------------------------------------ */

/* A track: states at increasing sigma1 between two ends; each end open (-1) or
 * joined at a fold to an end of another track (2 * track + end, end 0 = start). */
typedef struct {
  md_state *pt;
  size_t n, cap;
  int link[2];
  int used;
} track;

typedef struct {
  const md_system *sys;
  track *tr;
  size_t ntr, captr;
  int act[MD_MAX_STATES]; /* track of each current state (current states sorted by |w|) */
  int nact;
  int max_count;
  char *err;
  size_t errsz;
} tracer;

static int track_push(tracer *T, int t, const md_state *st) {
  track *k = &T->tr[t];
  if (buf_grow((void **)&k->pt, &k->cap, k->n + 1, sizeof *k->pt) != 0) return -1;
  k->pt[k->n++] = *st;
  return 0;
}

static int track_new(tracer *T) {
  if (buf_grow((void **)&T->tr, &T->captr, T->ntr + 1, sizeof *T->tr) != 0) return -1;
  memset(&T->tr[T->ntr], 0, sizeof T->tr[0]);
  T->tr[T->ntr].link[0] = T->tr[T->ntr].link[1] = -1;
  return (int)T->ntr++;
}

static int states_at(tracer *T, double sigma, md_state *S, int *n) {
  if (md_states(T->sys, 1.0 + sigma, S, n, T->err, T->errsz) != 0) return -1;
  if (*n > T->max_count) T->max_count = *n;
  return 0;
}

/* best assignment of the na states A into the nb >= na states B (least largest
 * distance), by trying every injective map (at most 5! = 120); perm[i] = index into B */
static void assign_rec(const md_state *A, int na, const md_state *B, int nb, int i, int *cur, int *used, double dmax,
                       double *best, int *perm) {
  if (dmax >= *best) return;
  if (i == na) {
    *best = dmax;
    memcpy(perm, cur, sizeof(int) * (size_t)na);
    return;
  }
  for (int j = 0; j < nb; j++) {
    if (used[j]) continue;
    used[j] = 1;
    cur[i] = j;
    assign_rec(A, na, B, nb, i + 1, cur, used, fmax(dmax, cabs(A[i].w - B[j].w)), best, perm);
    used[j] = 0;
  }
}

static double assign(const md_state *A, int na, const md_state *B, int nb, int *perm) {
  int cur[MD_MAX_STATES], used[MD_MAX_STATES] = {0};
  double best = INFINITY;
  if (na == 0) return 0.0;
  assign_rec(A, na, B, nb, 0, cur, used, 0.0, &best, perm);
  return best;
}

static double min_sep(const md_state *S, int n) {
  double d = INFINITY;
  for (int i = 0; i < n; i++)
    for (int j = i + 1; j < n; j++) d = fmin(d, cabs(S[i].w - S[j].w));
  return d;
}

/* a fold point between the two states a, b at sigma (their midpoint, re-described) */
static md_state fold_point(const md_system *s, const md_state *a, const md_state *b) {
  md_state f = *a;
  f.w = 0.5 * (a->w + b->w);
  md_describe(s, &f);
  f.fold = 1;
  return f;
}

/* advance the current states A (at sa, tracks T->act) to B at sb, subdividing
 * until every step is a plain continuation or a single fold */
static int advance(tracer *T, double sa, const md_state *A, int na, double sb, const md_state *B, int nb,
                   int depth) {
  double width = sb - sa, tiny = 1e-10 * (1.0 + fabs(sb));
  int perm[MD_MAX_STATES];
  if (na == nb) {
    double d = assign(A, na, B, nb, &perm[0]);
    double sep = fmin(min_sep(A, na), min_sep(B, nb));
    if (d <= 0.3 * sep || width <= tiny || depth > 60) {
      int act[MD_MAX_STATES];
      for (int i = 0; i < na; i++) {
        if (track_push(T, T->act[i], &B[perm[i]]) != 0) return -1;
        act[perm[i]] = T->act[i];
      }
      memcpy(T->act, act, sizeof(int) * (size_t)nb);
      return 0;
    }
  } else if (abs(na - nb) == 2 && (width <= tiny || depth > 60)) {
    int act[MD_MAX_STATES], k = 0, lone[2];
    if (nb > na) { /* a pair is born: a new branch folds out of nothing */
      assign(A, na, B, nb, perm);
      int taken[MD_MAX_STATES] = {0};
      for (int i = 0; i < na; i++) {
        if (track_push(T, T->act[i], &B[perm[i]]) != 0) return -1;
        act[perm[i]] = T->act[i];
        taken[perm[i]] = 1;
      }
      for (int j = 0; j < nb; j++)
        if (!taken[j]) lone[k++] = j;
      md_state f = fold_point(T->sys, &B[lone[0]], &B[lone[1]]);
      int t1 = track_new(T), t2 = track_new(T);
      if (t1 < 0 || t2 < 0) return -1;
      if (track_push(T, t1, &f) || track_push(T, t1, &B[lone[0]]) || track_push(T, t2, &f) ||
          track_push(T, t2, &B[lone[1]]))
        return -1;
      T->tr[t1].link[0] = 2 * t2;
      T->tr[t2].link[0] = 2 * t1;
      act[lone[0]] = t1;
      act[lone[1]] = t2;
    } else { /* a pair dies: the two tracks join at the fold */
      assign(B, nb, A, na, perm);
      int taken[MD_MAX_STATES] = {0};
      for (int j = 0; j < nb; j++) {
        if (track_push(T, T->act[perm[j]], &B[j]) != 0) return -1;
        act[j] = T->act[perm[j]];
        taken[perm[j]] = 1;
      }
      for (int i = 0; i < na; i++)
        if (!taken[i]) lone[k++] = i;
      md_state f = fold_point(T->sys, &A[lone[0]], &A[lone[1]]);
      int t1 = T->act[lone[0]], t2 = T->act[lone[1]];
      if (track_push(T, t1, &f) || track_push(T, t2, &f)) return -1;
      T->tr[t1].link[1] = 2 * t2 + 1;
      T->tr[t2].link[1] = 2 * t1 + 1;
    }
    memcpy(T->act, act, sizeof(int) * (size_t)nb);
    T->nact = nb;
    return 0;
  } else if (width <= tiny || depth > 60) {
    /* a state through infinity (the quintic's degree drops): it ends or starts a track */
    int act[MD_MAX_STATES], taken[MD_MAX_STATES] = {0};
    if (nb > na) {
      assign(A, na, B, nb, perm);
      for (int i = 0; i < na; i++) {
        if (track_push(T, T->act[i], &B[perm[i]]) != 0) return -1;
        act[perm[i]] = T->act[i];
        taken[perm[i]] = 1;
      }
      for (int j = 0; j < nb; j++) {
        if (taken[j]) continue;
        int t = track_new(T);
        if (t < 0 || track_push(T, t, &B[j]) != 0) return -1;
        act[j] = t;
      }
    } else {
      assign(B, nb, A, na, perm);
      for (int j = 0; j < nb; j++) {
        if (track_push(T, T->act[perm[j]], &B[j]) != 0) return -1;
        act[j] = T->act[perm[j]];
      }
    }
    memcpy(T->act, act, sizeof(int) * (size_t)nb);
    T->nact = nb;
    return 0;
  }
  /* subdivide */
  double sm = 0.5 * (sa + sb);
  md_state M[MD_MAX_STATES];
  int nm;
  if (states_at(T, sm, M, &nm) != 0) return -1;
  if (advance(T, sa, A, na, sm, M, nm, depth + 1) != 0) return -1;
  return advance(T, sm, M, nm, sb, B, nb, depth + 1);
}

static int branch_push(md_branch *b, const md_state *st) {
  if (buf_grow((void **)&b->pt, &b->cap, b->n + 1, sizeof *b->pt) != 0) return -1;
  b->pt[b->n++] = *st;
  return 0;
}

static int diagram_new_branch(md_diagram *d) {
  if (buf_grow((void **)&d->br, &d->capb, d->nbranch + 1, sizeof *d->br) != 0) return -1;
  memset(&d->br[d->nbranch], 0, sizeof d->br[0]);
  return (int)d->nbranch++;
}

static int diagram_event(md_diagram *d, md_event_kind k, int b, int i, const md_state *st) {
  if (buf_grow((void **)&d->ev, &d->cape, d->nevent + 1, sizeof *d->ev) != 0) return -1;
  d->ev[d->nevent++] = (md_event){k, b, i, st->sigma1, *st};
  return 0;
}

/* walk the chain of tracks from track t entered at end e (0: start) into branch b */
static int walk(md_diagram *d, track *tr, int t, int e, int b) {
  for (;;) {
    track *k = &tr[t];
    k->used = 1;
    for (size_t i = 0; i < k->n; i++) {
      const md_state *st = &k->pt[e == 0 ? i : k->n - 1 - i];
      md_branch *B = &d->br[b];
      /* a fold point shared by two tracks is stored once */
      if (B->n > 0 && st->fold && B->pt[B->n - 1].fold && B->pt[B->n - 1].sigma1 == st->sigma1) continue;
      if (branch_push(B, st) != 0) return -1;
    }
    int far = 1 - e, next = k->link[far];
    if (next < 0) return 0;
    int nt = next / 2, ne = next % 2;
    if (tr[nt].used) return 0; /* a closed loop */
    t = nt;
    e = ne;
  }
}

/* Hopf points: trace through 0 with det > 0 between neighbours, by bisection */
static int find_hopf(md_diagram *d, char *err, size_t errsz) {
  for (size_t b = 0; b < d->nbranch; b++) {
    md_branch *B = &d->br[b];
    for (size_t i = 0; i + 1 < B->n; i++) {
      md_state lo = B->pt[i], hi = B->pt[i + 1];
      if (!(lo.det > 0.0 && hi.det > 0.0) || (lo.trace < 0.0) == (hi.trace < 0.0) || lo.fold || hi.fold) continue;
      for (int it = 0; it < 50; it++) {
        double sm = 0.5 * (lo.sigma1 + hi.sigma1);
        md_state S[MD_MAX_STATES];
        int n;
        if (md_states(&d->sys, 1.0 + sm, S, &n, err, errsz) != 0 || n == 0) return -1;
        double complex guess = 0.5 * (lo.w + hi.w);
        int best = 0;
        for (int k = 1; k < n; k++)
          if (cabs(S[k].w - guess) < cabs(S[best].w - guess)) best = k;
        if ((S[best].trace < 0.0) == (lo.trace < 0.0))
          lo = S[best];
        else
          hi = S[best];
      }
      if (diagram_event(d, MD_EV_HOPF, (int)b, (int)i, &lo) != 0) return -1;
    }
  }
  return 0;
}

int md_diagram_trace(const md_system *s, double smin, double smax, int npts, md_diagram *d, char *err,
                     size_t errsz) {
  memset(d, 0, sizeof *d);
  d->sys = *s;
  d->smin = smin;
  d->smax = smax;
  if (npts < 2 || !(smax > smin)) {
    cp_errf(err, errsz, "modal: need at least 2 points on an increasing sigma1 range");
    return -1;
  }
  tracer T = {.sys = &d->sys, .err = err, .errsz = errsz};
  md_state A[MD_MAX_STATES], B[MD_MAX_STATES];
  int na, nb, rc = -1;
  if (states_at(&T, smin, A, &na) != 0) goto done;
  for (int i = 0; i < na; i++) {
    int t = track_new(&T);
    if (t < 0 || track_push(&T, t, &A[i]) != 0) goto nomem;
    T.act[i] = t;
  }
  T.nact = na;
  for (int k = 1; k < npts; k++) {
    double sb = smin + (smax - smin) * k / (npts - 1);
    if (states_at(&T, sb, B, &nb) != 0) goto done;
    if (advance(&T, smin + (smax - smin) * (k - 1) / (npts - 1), A, na, sb, B, nb, 0) != 0) goto done;
    memcpy(A, B, sizeof B);
    na = nb;
  }
  /* join the tracks into branches: open chains first, then closed loops */
  for (int pass = 0; pass < 2; pass++)
    for (size_t t = 0; t < T.ntr; t++) {
      if (T.tr[t].used) continue;
      int e;
      if (T.tr[t].link[0] < 0)
        e = 0;
      else if (T.tr[t].link[1] < 0)
        e = 1;
      else if (pass == 1)
        e = 0;
      else
        continue;
      int b = diagram_new_branch(d);
      if (b < 0 || walk(d, T.tr, (int)t, e, b) != 0) goto nomem;
    }
  for (size_t b = 0; b < d->nbranch; b++)
    for (size_t i = 0; i < d->br[b].n; i++)
      if (d->br[b].pt[i].fold && diagram_event(d, MD_EV_FOLD, (int)b, (int)i, &d->br[b].pt[i]) != 0) goto nomem;
  if (find_hopf(d, err, errsz) != 0) goto done;
  d->max_count = T.max_count;
  rc = 0;
  goto done;
nomem:
  cp_errf(err, errsz, "modal: out of memory");
done:
  for (size_t t = 0; t < T.ntr; t++) free(T.tr[t].pt);
  free(T.tr);
  if (rc != 0) md_diagram_free(d);
  return rc;
}

void md_diagram_free(md_diagram *d) {
  if (!d) return;
  for (size_t b = 0; b < d->nbranch; b++) free(d->br[b].pt);
  free(d->br);
  free(d->ev);
  d->br = NULL;
  d->ev = NULL;
  d->nbranch = d->nevent = 0;
  d->capb = d->cape = 0;
}

double md_diagram_peak(const md_diagram *d, int which, double *sigma1) {
  double best = 0.0, at = NAN;
  for (size_t b = 0; b < d->nbranch; b++)
    for (size_t i = 0; i < d->br[b].n; i++) {
      double a = which == 0 ? d->br[b].pt[i].amp_xi : d->br[b].pt[i].amp_th;
      if (d->br[b].pt[i].valid && a > best) {
        best = a;
        at = d->br[b].pt[i].sigma1;
      }
    }
  if (sigma1) *sigma1 = at;
  return best;
}

/* ---- comparing frequency responses --------------------------------------- */

double md_lines_peak(const md_line *L, int nl, double *at) {
  double best = 0.0, s = NAN, s0 = INFINITY, s1 = -INFINITY;
  for (int l = 0; l < nl; l++)
    for (size_t i = 0; i < L[l].n; i++) s0 = fmin(s0, L[l].sigma1[i]), s1 = fmax(s1, L[l].sigma1[i]);
  for (int l = 0; l < nl; l++) {
    const double *x = L[l].sigma1, *a = L[l].amp;
    size_t im = 0;
    for (size_t i = 1; i < L[l].n; i++)
      if (a[i] > a[im]) im = i;
    if (L[l].n == 0) continue;
    double am = a[im], sm = x[im];
    if (im > 0 && im + 1 < L[l].n) {
      /* the vertex of the parabola through the three points around the largest,
       * in arclength of the curve scaled to the window and the amplitude */
      double ws = s1 > s0 ? s1 - s0 : 1.0, wa = am > 0.0 ? am : 1.0;
      double h0 = hypot((x[im] - x[im - 1]) / ws, (a[im] - a[im - 1]) / wa);
      double h1 = hypot((x[im + 1] - x[im]) / ws, (a[im + 1] - a[im]) / wa);
      double t[3] = {-h0, 0.0, h1}, y[3] = {a[im - 1], a[im], a[im + 1]};
      double d01 = (y[1] - y[0]) / (t[1] - t[0]), d12 = (y[2] - y[1]) / (t[2] - t[1]);
      double c2 = (d12 - d01) / (t[2] - t[0]), c1 = d01 - c2 * (t[0] + t[1]);
      if (c2 < 0.0 && h0 > 0.0 && h1 > 0.0) {
        double tv = -c1 / (2.0 * c2);
        if (tv > t[0] && tv < t[2]) {
          am = y[1] + c1 * tv + c2 * tv * tv;
          sm = tv < 0 ? x[im] + (x[im] - x[im - 1]) * tv / h0 : x[im] + (x[im + 1] - x[im]) * tv / h1;
        }
      }
    }
    if (am > best) {
      best = am;
      s = sm;
    }
  }
  if (at) *at = s;
  return best;
}

double md_lines_max_relerr(const md_line *m, int nm, const md_line *ref, int nref, double *at) {
  double worst = 0.0, ws = NAN;
  for (int r = 0; r < nref; r++)
    for (size_t i = 0; i < ref[r].n; i++) {
      double s = ref[r].sigma1[i], A = ref[r].amp[i], best = INFINITY;
      for (int l = 0; l < nm; l++)
        for (size_t j = 0; j + 1 < m[l].n; j++) {
          double s0 = m[l].sigma1[j], s1 = m[l].sigma1[j + 1], tol = 1e-9 * (1.0 + fabs(s));
          if (!(fmin(s0, s1) - tol <= s && s <= fmax(s0, s1) + tol)) continue;
          double t = s1 != s0 ? fmin(1.0, fmax(0.0, (s - s0) / (s1 - s0))) : 0.0;
          double Am = m[l].amp[j] + t * (m[l].amp[j + 1] - m[l].amp[j]);
          best = fmin(best, fabs(Am - A));
        }
      double e = isfinite(best) ? (A > 0.0 ? best / A : 0.0) : 1.0;
      if (e > worst) {
        worst = e;
        ws = s;
      }
    }
  if (at) *at = ws;
  return worst;
}

double md_fold_error(const double *fm, int nfm, const double *fref, int nfref) {
  if (nfref == 0) return 0.0;
  if (nfm == 0) return INFINITY;
  double worst = 0.0;
  for (int i = 0; i < nfref; i++) {
    double best = INFINITY;
    for (int j = 0; j < nfm; j++) best = fmin(best, fabs(fm[j] - fref[i]));
    worst = fmax(worst, best);
  }
  return worst;
}

int md_next_run(const md_branch *B, size_t *i, size_t *j) {
  while (*i < B->n && !B->pt[*i].valid) (*i)++;
  if (*i >= B->n) return 0;
  *j = *i;
  while (*j < B->n && B->pt[*j].valid) (*j)++;
  return 1;
}

int md_diagram_lines(const md_diagram *d, int which, md_line *L, int maxl, double **buf) {
  size_t tot = 0;
  for (size_t b = 0; b < d->nbranch; b++) tot += d->br[b].n;
  double *v = malloc(sizeof(double) * (2 * tot + 1));
  if (!v) return -1;
  *buf = v;
  int nl = 0;
  for (size_t b = 0; b < d->nbranch; b++) {
    const md_branch *B = &d->br[b];
    for (size_t i = 0, j; md_next_run(B, &i, &j); i = j) {
      if (nl < maxl) {
        size_t n = j - i;
        for (size_t k = 0; k < n; k++) {
          v[k] = B->pt[i + k].sigma1;
          v[n + k] = which == 0 ? B->pt[i + k].amp_xi : B->pt[i + k].amp_th;
        }
        L[nl++] = (md_line){n, v, v + n};
        v += 2 * n;
      }
    }
  }
  return nl;
}
