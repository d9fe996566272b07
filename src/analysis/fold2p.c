/* fold2p.c: two-parameter continuation of folds (minimally augmented system)
 * and Neimark-Sacker points (multiplier test function) on harmonic balance. */
#include "fold2p.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"
#include "linalg.h"
#include "log.h"

/* aux layout of the continued branches */
enum { F2P_AUX_AXI = 0, F2P_AUX_ATH, F2P_AUX_ANGLE, F2P_AUX_NEUTRAL, F2P_AUX_X };

static const char *const param_names[F2P_NPARAM] = {"f", "c1", "c2", "K", "mu", "alpha"};

const char *f2p_param_name(f2p_param q) { return (q >= 0 && q < F2P_NPARAM) ? param_names[q] : "?"; }

int f2p_param_parse(const char *s, f2p_param *out) {
  for (int i = 0; i < F2P_NPARAM; i++)
    if (strcmp(s, param_names[i]) == 0) {
      *out = (f2p_param)i;
      return 0;
    }
  return -1;
}

static double *param_field(cp_params *P, f2p_param q) {
  switch (q) {
    case F2P_F: return &P->f;
    case F2P_C1: return &P->c1;
    case F2P_C2: return &P->c2;
    case F2P_K: return &P->K;
    case F2P_MU: return &P->mu;
    case F2P_ALPHA: return &P->alpha;
    case F2P_NPARAM: break;
  }
  return &P->f;
}

double f2p_get(const cp_params *P, f2p_param q) {
  cp_params c = *P;
  return *param_field(&c, q);
}

void f2p_set(cp_params *P, f2p_param q, double v) { *param_field(P, q) = v; }

void f2p_opts_default(f2p_opts *o) {
  o->q_min = -1e300;
  o->q_max = 1e300;
  o->sigma1_min = -1e300;
  o->sigma1_max = 1e300;
  o->ds_max = 1e-2;
  o->q_scale = 0.0;
  o->max_points = 600;
  o->tail_max = 1e-5;
}

/* ---- shared context ----------------------------------------------------- */

typedef struct {
  hb *h;
  cp_params P0;         /* h's parameters on entry (restored on exit) */
  f2p_param q;
  f2p_kind kind;
  int n;                /* harmonic-balance unknowns */
  double smin, smax;    /* sigma1 window */
  double tail_max;      /* largest |c_H| / |c_1| accepted */
  double *mem;
  double *b, *c;        /* borders (n): left and right null vectors of R_X */
  double *J, *Jp, *Jm;  /* n x (n+1) harmonic-balance Jacobians */
  double *A, *v, *w;    /* (n+1)^2 bordered matrix; (n+1) solutions */
  double *R, *Rp, *Rm;  /* n residuals */
  double *X;            /* NS: the orbit of the last evaluation (warm start) at (sl, ql) */
  double *X0;           /* NS: the orbit at the start (s0, q0) */
  double sl, ql, s0, q0, qs; /* qs: q per unit arclength */
  char err[256];
} f2ctx;

static void ctx_set_q(f2ctx *x, double qv) {
  cp_params P = x->P0;
  f2p_set(&P, x->q, qv);
  hb_set_params(x->h, &P);
}

static void ctx_free(f2ctx *x) {
  if (x->h) hb_set_params(x->h, &x->P0);
  free(x->mem);
}

static int ctx_init(f2ctx *x, hb *h, f2p_param q, f2p_kind kind, const f2p_opts *o) {
  memset(x, 0, sizeof *x);
  x->h = h;
  x->P0 = *hb_params(h);
  x->q = q;
  x->kind = kind;
  x->n = hb_size(h);
  x->smin = o ? o->sigma1_min : -1e300;
  x->smax = o ? o->sigma1_max : 1e300;
  x->qs = 1.0;
  x->tail_max = o ? o->tail_max : 1e-5;
  size_t n = (size_t)x->n, N = n + 1;
  x->mem = malloc(sizeof(double) * (2 * n + 3 * n * N + N * N + 2 * N + 5 * n));
  if (!x->mem) return -1;
  double *p = x->mem;
  x->b = p, p += n;
  x->c = p, p += n;
  x->J = p, p += n * N;
  x->Jp = p, p += n * N;
  x->Jm = p, p += n * N;
  x->A = p, p += N * N;
  x->v = p, p += N;
  x->w = p, p += N;
  x->R = p, p += n;
  x->Rp = p, p += n;
  x->Rm = p, p += n;
  x->X = p, p += n;
  x->X0 = p;
  return 0;
}

/* ---- fold system ---------------------------------------------------------- */

/* Bordered solves at the Jacobian x->J: v (with g in v[n]) from
 * [[R_X, b], [c^T, 0]] (v, g) = e, and w from the transposed system. */
static int bordered(f2ctx *x) {
  int n = x->n, N = n + 1;
  for (int t = 0; t < 2; t++) {
    double *sol = t ? x->w : x->v;
    for (int i = 0; i < n; i++) {
      for (int j = 0; j < n; j++) x->A[t ? j * N + i : i * N + j] = x->J[i * N + j];
      x->A[t ? n * N + i : i * N + n] = x->b[i];
      x->A[t ? i * N + n : n * N + i] = x->c[i];
    }
    x->A[n * N + n] = 0.0;
    for (int i = 0; i < N; i++) sol[i] = i == n ? 1.0 : 0.0;
    if (la_solve(N, x->A, sol) != 0) return -1;
  }
  return 0;
}

static int fold_inside(f2ctx *x, double s) {
  if (s >= x->smin && s <= x->smax) return 1;
  cp_errf(x->err, sizeof x->err, "sigma1 = %g left the window [%g, %g]", s, x->smin, x->smax);
  return 0;
}

/* the orbit X still resolved by H harmonics: |c_H| / |c_1| <= tail_max
 * (orbits swinging towards the top need ever more; the curve ends there) */
static int resolved(f2ctx *x, const double *X) {
  double c1 = 0.0, cH = 0.0, a, b;
  for (int v = 0; v < 2; v++) {
    hb_coef(x->h, X, v, 1, &a, &b);
    c1 = fmax(c1, hypot(a, b));
    hb_coef(x->h, X, v, hb_harmonics(x->h), &a, &b);
    cH = fmax(cH, hypot(a, b));
  }
  if (cH <= x->tail_max * c1) return 1;
  cp_errf(x->err, sizeof x->err, "H = %d harmonics no longer resolve the orbit (|c_H|/|c_1| = %.2g > %.2g)",
          hb_harmonics(x->h), c1 > 0.0 ? cH / c1 : INFINITY, x->tail_max);
  return 0;
}

/* G(z, q) = (R(X; 1 + sigma1), g), z = (X, sigma1) */
static int fold_res(void *user, const double *z, double lam, double *G) {
  f2ctx *x = user;
  int n = x->n;
  if (!fold_inside(x, z[n]) || !resolved(x, z)) return -1;
  ctx_set_q(x, lam);
  if (hb_jacobian(x->h, 1.0 + z[n], z, x->J, G) != 0 || bordered(x) != 0) return -1;
  G[n] = x->v[n];
  return 0;
}

/* w^T (Ja - Jb) v / (2 h) over columns 0..n (X and sigma1) into out, negated */
static void dir_diff(const f2ctx *x, const double *Ja, const double *Jb, double h, double *out, int stride) {
  int n = x->n, N = n + 1;
  for (int j = 0; j < N; j++) {
    double acc = 0.0;
    for (int i = 0; i < n; i++) acc += x->w[i] * (Ja[i * N + j] - Jb[i * N + j]);
    out[j * stride] = -acc / (2.0 * h);
  }
}

static int fold_jac(void *user, const double *z, double lam, double *JG, double *G, int *fw) {
  f2ctx *x = user;
  int n = x->n, N = n + 1, ld = n + 2;
  double p = 1.0 + z[n];
  if (!fold_inside(x, z[n])) return -1;
  ctx_set_q(x, lam);
  if (hb_jacobian(x->h, p, z, x->J, G) != 0 || bordered(x) != 0) return -1;
  G[n] = x->v[n];
  for (int i = 0; i < n; i++)
    for (int j = 0; j < N; j++) JG[i * ld + j] = x->J[i * N + j];

  /* g_z = -w^T (R_X)_z v: central differences of the Jacobian along v */
  double vn = 0.0, xn = 1.0;
  for (int i = 0; i < n; i++) {
    vn = fmax(vn, fabs(x->v[i]));
    xn = fmax(xn, fabs(z[i]));
  }
  double eps = 1e-6 * xn / (vn > 0.0 ? vn : 1.0);
  double *zt = x->X; /* scratch (fold curves do not use the warm start) */
  for (int i = 0; i < n; i++) zt[i] = z[i] + eps * x->v[i];
  if (hb_jacobian(x->h, p, zt, x->Jp, x->Rp) != 0) return -1;
  for (int i = 0; i < n; i++) zt[i] = z[i] - eps * x->v[i];
  if (hb_jacobian(x->h, p, zt, x->Jm, x->Rm) != 0) return -1;
  dir_diff(x, x->Jp, x->Jm, eps, JG + n * ld, 1);

  /* q column: R_q and g_q by central differences in q */
  double q0 = lam, dq = 1e-6 * fmax(fabs(q0), 1e-6);
  ctx_set_q(x, q0 + dq);
  int rc = hb_jacobian(x->h, p, z, x->Jp, x->Rp);
  ctx_set_q(x, q0 - dq);
  if (rc == 0) rc = hb_jacobian(x->h, p, z, x->Jm, x->Rm);
  ctx_set_q(x, q0);
  if (rc != 0) return -1;
  for (int i = 0; i < n; i++) JG[i * ld + N] = (x->Rp[i] - x->Rm[i]) / (2.0 * dq);
  double acc = 0.0;
  for (int i = 0; i < n; i++) {
    double d = 0.0;
    for (int j = 0; j < n; j++) d += (x->Jp[i * N + j] - x->Jm[i * N + j]) * x->v[j];
    acc += x->w[i] * d;
  }
  JG[n * ld + N] = -acc / (2.0 * dq);
  *fw = 1;
  return 0;
}

static void normalise(int n, const double *src, double *dst) {
  double s = 0.0;
  for (int i = 0; i < n; i++) s += src[i] * src[i];
  s = s > 0.0 ? 1.0 / sqrt(s) : 1.0;
  for (int i = 0; i < n; i++) dst[i] = src[i] * s;
}

static void amps(const hb *h, const double *X, double *axi, double *ath) {
  double a, b;
  hb_coef(h, X, 0, 1, &a, &b);
  *axi = hypot(a, b);
  hb_coef(h, X, 1, 1, &a, &b);
  *ath = hypot(a, b);
}

/* accepted point: amplitudes, and the borders refreshed to its null vectors */
static int fold_test(void *user, const double *z, double lam, double *wr, double *wi, double *aux) {
  (void)wr;
  (void)wi;
  f2ctx *x = user;
  int n = x->n;
  ctx_set_q(x, lam);
  if (hb_jacobian(x->h, 1.0 + z[n], z, x->J, x->R) != 0 || bordered(x) != 0) return -1;
  normalise(n, x->v, x->c);
  normalise(n, x->w, x->b);
  amps(x->h, z, &aux[F2P_AUX_AXI], &aux[F2P_AUX_ATH]);
  aux[F2P_AUX_ANGLE] = 0.0;
  aux[F2P_AUX_NEUTRAL] = 0.0;
  return 0;
}

/* Initial borders at a fold: inverse iteration for the right and left null
 * vectors of R_X (nearly singular there). */
static int fold_borders(f2ctx *x, const double *X, double sigma1, double q0) {
  int n = x->n, N = n + 1;
  ctx_set_q(x, q0);
  if (hb_jacobian(x->h, 1.0 + sigma1, X, x->J, x->R) != 0) return -1;
  for (int t = 0; t < 2; t++) {
    double *vec = t ? x->b : x->c;
    for (int i = 0; i < n; i++) vec[i] = 1.0 / sqrt((double)n) * (1.0 + 0.1 * sin(1.3 * i));
    for (int it = 0; it < 3; it++) {
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) x->A[t ? j * n + i : i * n + j] = x->J[i * N + j];
      if (la_solve(n, x->A, vec) != 0) return -1;
      normalise(n, vec, vec);
    }
  }
  return 0;
}

/* ---- Neimark-Sacker system ------------------------------------------------ */

/* the orbit at (sigma1, q) by Newton from the last one, into x->X */
static int ns_orbit(f2ctx *x, double sigma1, double lam) {
  if (!fold_inside(x, sigma1)) return -1;
  ctx_set_q(x, lam);
  cont_problem pb;
  cont_opts co;
  hb_problem(x->h, &pb);
  hb_cont_opts(x->h, &co);
  co.newton_max = 12;
  int it;
  /* Newton from the nearer of the last orbit and the start one (the second
   * direction of a curve starts back at the start) */
  double dl = hypot(sigma1 - x->sl, (lam - x->ql) / x->qs), d0 = hypot(sigma1 - x->s0, (lam - x->q0) / x->qs);
  memcpy(x->R, d0 < dl ? x->X0 : x->X, sizeof(double) * (size_t)x->n);
  if (cont_newton(&pb, &co, x->R, sigma1, &it, x->err, sizeof x->err) != 0) return -1;
  if (!resolved(x, x->R)) return -1;
  memcpy(x->X, x->R, sizeof(double) * (size_t)x->n);
  x->sl = sigma1;
  x->ql = lam;
  return 0;
}

/* Re prod_{i<j}(m_i m_j - 1) and the critical pair (closest product to 1) */
static double ns_test(const shoot_orbit *o, double *angle, int *neutral) {
  double complex pr = 1.0;
  double best = INFINITY;
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++) {
      double complex mi = o->mult_re[i] + I * o->mult_im[i], mj = o->mult_re[j] + I * o->mult_im[j];
      pr *= mi * mj - 1.0;
      double d = cabs(mi * mj - 1.0);
      if (d < best) {
        best = d;
        *neutral = o->mult_im[i] == 0.0 || o->mult_im[j] == 0.0;
        *angle = *neutral ? 0.0 : fabs(carg(mi));
      }
    }
  return creal(pr);
}

/* orbit, multipliers and test value at (sigma1, q); 0 or -1 */
static int ns_eval(f2ctx *x, double sigma1, double lam, shoot_orbit *o, double *psi, double *ang, int *neu) {
  if (ns_orbit(x, sigma1, lam) != 0 || hb_describe(x->h, 1.0 + sigma1, x->X, o, x->err, sizeof x->err) != 0)
    return -1;
  *psi = ns_test(o, ang, neu);
  return 0;
}

static int ns_res(void *user, const double *z, double lam, double *F) {
  f2ctx *x = user;
  shoot_orbit o;
  double ang;
  int neu;
  if (ns_eval(x, z[0], lam, &o, &F[0], &ang, &neu) != 0) return -1;
  /* a real multiplier at +1: the orbit folds here (a fold-Neimark-Sacker
   * point where the curve meets a fold curve); the orbit as a function of
   * (sigma1, q) ends, and so does this formulation */
  for (int i = 0; i < 4; i++)
    if (o.mult_im[i] == 0.0 && fabs(o.mult_re[i] - 1.0) < 1e-3) {
      cp_errf(x->err, sizeof x->err, "a multiplier reached +1 at sigma1 = %.8g, %s = %.8g (meets a fold curve)",
              z[0], f2p_param_name(x->q), lam);
      return -1;
    }
  return 0;
}

static int ns_test_cb(void *user, const double *z, double lam, double *wr, double *wi, double *aux) {
  (void)wr;
  (void)wi;
  f2ctx *x = user;
  shoot_orbit o;
  double ang, psi;
  int neu;
  if (ns_eval(x, z[0], lam, &o, &psi, &ang, &neu) != 0) return -1;
  aux[F2P_AUX_AXI] = o.amp_xi;
  aux[F2P_AUX_ATH] = o.amp_th;
  aux[F2P_AUX_ANGLE] = ang;
  aux[F2P_AUX_NEUTRAL] = neu;
  memcpy(aux + F2P_AUX_X, x->X, sizeof(double) * (size_t)x->n);
  return 0;
}

static void ctx_problem(f2ctx *x, cont_problem *pb) {
  if (x->kind == F2P_FOLD)
    *pb = (cont_problem){.n = x->n + 1, .res = fold_res, .jac = fold_jac, .test = fold_test,
                         .spectrum = CONT_SPEC_NONE, .naux = F2P_AUX_X, .user = x};
  else
    *pb = (cont_problem){.n = 1, .res = ns_res, .test = ns_test_cb, .spectrum = CONT_SPEC_NONE,
                         .naux = F2P_AUX_X + x->n, .user = x};
}

/* ---- tracing -------------------------------------------------------------- */

void f2p_curve_free(f2p_curve *c) {
  if (!c) return;
  free(c->sigma1);
  cont_branch_destroy(c->br);
  memset(c, 0, sizeof *c);
}

void f2p_free(f2p_result *r) {
  if (!r) return;
  for (int i = 0; i < r->ncurve; i++) f2p_curve_free(&r->c[i]);
  free(r->c);
  free(r->cusp);
  memset(r, 0, sizeof *r);
}

static double f2p_qscale(const f2p_opts *o, double q0) {
  return o->q_scale > 0.0 ? o->q_scale : 5.0 * fmax(fabs(q0), 1e-6);
}

static void curve_opts(const f2p_opts *o, double q0, cont_opts *co) {
  cont_opts_default(co);
  co->tol = 1e-11;
  co->lam_min = o->q_min;
  co->lam_max = o->q_max;
  co->ds0 = 0.2 * o->ds_max;
  co->ds_max = o->ds_max;
  co->max_points = o->max_points;
  co->dir = 0;
  co->detect_loop = 1;
  co->locate_tol = 1e-9;
  co->lam_weight = 1.0 / f2p_qscale(o, q0);
}

/* the branch's points as a curve (sigma1 from x's last component) */
static int curve_from_branch(f2ctx *x, cont_branch *b, f2p_curve *out) {
  memset(out, 0, sizeof *out);
  size_t np = (size_t)b->np;
  out->sigma1 = malloc(sizeof(double) * 5 * (np ? np : 1) + sizeof(int) * (np ? np : 1));
  if (!out->sigma1) return -1;
  out->q = out->sigma1 + np;
  out->amp_xi = out->q + np;
  out->amp_th = out->amp_xi + np;
  out->angle = out->amp_th + np;
  out->neutral = (int *)(out->angle + np);
  out->kind = x->kind;
  out->param = x->q;
  out->np = b->np;
  for (size_t i = 0; i < np; i++) {
    const double *aux = b->aux + i * (size_t)b->naux;
    out->sigma1[i] = b->x[(i + 1) * (size_t)b->n - 1];
    out->q[i] = b->lam[i];
    out->amp_xi[i] = aux[F2P_AUX_AXI];
    out->amp_th[i] = aux[F2P_AUX_ATH];
    out->angle[i] = aux[F2P_AUX_ANGLE];
    out->neutral[i] = aux[F2P_AUX_NEUTRAL] != 0.0;
  }
  out->stop[0] = b->stop[0];
  out->stop[1] = b->stop[1];
  out->br = b;
  return 0;
}

static int sgn(double v) { return (v > 0.0) - (v < 0.0); }

/* cusps: turning points in q (the branch's fold events) where sigma1 turns too */
static int find_cusps(const hb *h, const f2p_curve *c, f2p_result *res, int curve_index) {
  const cont_branch *b = c->br;
  for (int e = 0; e < b->nev; e++) {
    const cont_event *ev = &b->ev[e];
    if (ev->kind != CONT_EV_FOLD) continue;
    int k = ev->index;
    if (k < 1 || k + 2 >= c->np) continue;
    if (sgn(c->sigma1[k] - c->sigma1[k - 1]) == sgn(c->sigma1[k + 2] - c->sigma1[k + 1])) continue;
    if (!res) continue;
    if (buf_grow((void **)&res->cusp, &res->cuspcap, (size_t)res->ncusp + 1, sizeof *res->cusp) != 0) return -1;
    f2p_cusp *cu = &res->cusp[res->ncusp++];
    cu->sigma1 = ev->x[b->n - 1];
    cu->q = ev->lam;
    amps(h, ev->x, &cu->amp_xi, &cu->amp_th);
    cu->curve = curve_index;
  }
  return 0;
}

static int trace_common(f2ctx *x, const cont_problem *pb, const double *z0, double q0, const f2p_opts *o,
                        f2p_curve *out, char *err, size_t errsz) {
  cont_opts co;
  curve_opts(o, q0, &co);
  cont_branch *b = NULL;
  x->err[0] = '\0';
  /* the NS formulation ends where the curve meets a fold (the orbit stops
   * being regular): stop there instead of creeping with ever smaller steps */
  if (x->kind == F2P_NS) co.ds_min = 1e-4;
  if (cont_trace(pb, &co, z0, q0, &b, err, errsz) != 0) {
    size_t len = strlen(err);
    if (x->err[0] && len + 1 < errsz) snprintf(err + len, errsz - len, " (last: %s)", x->err);
    return -1;
  }
  if (curve_from_branch(x, b, out) != 0) {
    cont_branch_destroy(b);
    cp_errf(err, errsz, "fold2p: out of memory");
    return -1;
  }
  return 0;
}

int fold2p_trace(hb *h, f2p_param q, const cont_event *ev, const f2p_opts *o, f2p_curve *out, f2p_result *res,
                 int curve_index, char *err, size_t errsz) {
  memset(out, 0, sizeof *out);
  f2ctx x;
  if (ctx_init(&x, h, q, F2P_FOLD, o) != 0) {
    cp_errf(err, errsz, "fold2p: out of memory");
    return -1;
  }
  int n = x.n, rc = -1;
  double q0 = f2p_get(&x.P0, q);
  double *z0 = malloc(sizeof(double) * (size_t)(n + 1));
  if (!z0) {
    cp_errf(err, errsz, "fold2p: out of memory");
    goto done;
  }
  memcpy(z0, ev->x, sizeof(double) * (size_t)n);
  z0[n] = ev->lam;
  if (fold_borders(&x, z0, ev->lam, q0) != 0) {
    cp_errf(err, errsz, "fold2p: null vectors at the fold sigma1 = %g failed", ev->lam);
    goto done;
  }
  cont_problem pb;
  ctx_problem(&x, &pb);
  if (trace_common(&x, &pb, z0, q0, o, out, err, errsz) != 0) goto done;
  if (find_cusps(h, out, res, curve_index) != 0) {
    cp_errf(err, errsz, "fold2p: out of memory");
    f2p_curve_free(out);
    goto done;
  }
  rc = 0;
done:
  free(z0);
  ctx_free(&x);
  return rc;
}

int ns2p_trace(hb *h, f2p_param q, const cont_event *ev, const f2p_opts *o, f2p_curve *out, char *err,
               size_t errsz) {
  memset(out, 0, sizeof *out);
  f2ctx x;
  if (ctx_init(&x, h, q, F2P_NS, o) != 0) {
    cp_errf(err, errsz, "fold2p: out of memory");
    return -1;
  }
  memcpy(x.X, ev->x, sizeof(double) * (size_t)x.n);
  memcpy(x.X0, ev->x, sizeof(double) * (size_t)x.n);
  x.s0 = x.sl = ev->lam;
  x.q0 = x.ql = f2p_get(&x.P0, q);
  x.qs = f2p_qscale(o, x.q0);
  cont_problem pb;
  ctx_problem(&x, &pb);
  double z0 = ev->lam;
  int rc = trace_common(&x, &pb, &z0, x.q0, o, out, err, errsz);
  ctx_free(&x);
  return rc;
}

/* sigma1 on curve c where q = qv by linear interpolation (first crossing
 * within tol of sig), 1 if c crosses near sig there */
static int on_curve(const f2p_curve *c, double qv, double sig, double tol) {
  for (int i = 0; i + 1 < c->np; i++) {
    double a = c->q[i] - qv, b = c->q[i + 1] - qv;
    if (a * b > 0.0 || a == b) continue;
    double fr = a / (a - b), s = c->sigma1[i] + fr * (c->sigma1[i + 1] - c->sigma1[i]);
    if (fabs(s - sig) < tol) return 1;
  }
  return 0;
}

int fold2p_all(hb *h, const shoot_frc *fr, f2p_param q, const f2p_opts *o, f2p_result *out, char *err,
               size_t errsz) {
  memset(out, 0, sizeof *out);
  out->param = q;
  double t0 = cp_now(), q0 = f2p_get(hb_params(h), q);
  size_t cap = 0;
  for (int b = 0; b < fr->nbranch; b++)
    for (int e = 0; e < fr->br[b]->nev; e++) {
      const cont_event *ev = &fr->br[b]->ev[e];
      if (ev->kind != CONT_EV_FOLD && ev->kind != CONT_EV_NS) continue;
      f2p_kind kind = ev->kind == CONT_EV_FOLD ? F2P_FOLD : F2P_NS;
      int seen = 0;
      for (int c = 0; c < out->ncurve && !seen; c++) {
        double sg[16];
        /* near by interpolation, then the same point once refined */
        if (out->c[c].kind != kind || !on_curve(&out->c[c], q0, ev->lam, 1e-2)) continue;
        int k = f2p_crossings(h, &out->c[c], q0, sg, 16, err, errsz);
        for (int i = 0; i < k && !seen; i++) seen = fabs(sg[i] - ev->lam) < 1e-7;
      }
      if (seen) continue;
      if (buf_grow((void **)&out->c, &cap, (size_t)out->ncurve + 1, sizeof *out->c) != 0) {
        cp_errf(err, errsz, "fold2p: out of memory");
        f2p_free(out);
        return -1;
      }
      f2p_curve *cv = &out->c[out->ncurve];
      int rc = kind == F2P_FOLD ? fold2p_trace(h, q, ev, o, cv, out, out->ncurve, err, errsz)
                                : ns2p_trace(h, q, ev, o, cv, err, errsz);
      if (rc != 0) {
        log_warn("analysis", "two-parameter %s curve from sigma1 = %g: %s", kind == F2P_FOLD ? "fold" : "NS",
                 ev->lam, err);
        continue;
      }
      out->ncurve++;
    }
  out->seconds = cp_now() - t0;
  return 0;
}

int f2p_crossings(hb *h, const f2p_curve *c, double qv, double *sigma1, int max, char *err, size_t errsz) {
  const cont_branch *b = c->br;
  f2ctx x;
  if (!b || ctx_init(&x, h, c->param, c->kind, NULL) != 0) {
    cp_errf(err, errsz, "f2p_crossings: no branch or out of memory");
    return -1;
  }
  cont_problem pb;
  ctx_problem(&x, &pb);
  cont_opts co;
  cont_opts_default(&co);
  co.tol = 1e-11;
  co.newton_max = 20;
  int cnt = 0, rc = 0, nz = b->n;
  double *z = malloc(sizeof(double) * (size_t)nz);
  if (!z) rc = -1;
  for (int i = 0; rc == 0 && i + 1 < b->np && cnt < max; i++) {
    double a = b->lam[i] - qv, d = b->lam[i + 1] - qv;
    if (a * d > 0.0 || (a == 0.0 && i > 0) || a == d) continue;
    double fr = a / (a - d);
    for (int j = 0; j < nz; j++) z[j] = b->x[(size_t)i * (size_t)nz + (size_t)j] +
                                        fr * (b->x[(size_t)(i + 1) * (size_t)nz + (size_t)j] - b->x[(size_t)i * (size_t)nz + (size_t)j]);
    if (c->kind == F2P_FOLD) {
      if (fold_borders(&x, z, z[nz - 1], qv) != 0) rc = -1;
    } else {
      int k = fr < 0.5 ? i : i + 1;
      memcpy(x.X, b->aux + (size_t)k * (size_t)b->naux + F2P_AUX_X, sizeof(double) * (size_t)x.n);
      memcpy(x.X0, x.X, sizeof(double) * (size_t)x.n);
      x.sl = x.s0 = b->x[k];
      x.ql = x.q0 = b->lam[k];
    }
    int it;
    if (rc == 0 && cont_newton(&pb, &co, z, qv, &it, err, errsz) != 0) rc = -1;
    if (rc == 0) sigma1[cnt++] = z[nz - 1];
  }
  if (rc != 0 && !err[0]) cp_errf(err, errsz, "f2p_crossings: %s", x.err);
  free(z);
  ctx_free(&x);
  return rc == 0 ? cnt : -1;
}

int fold2p_write_csv(const f2p_result *r, f2p_kind kind, const char *dir, char *err, size_t errsz) {
  cp_str path = {0};
  if (str_path(&path, dir, kind == F2P_FOLD ? "folds_2p.csv" : "ns_2p.csv") != 0) {
    cp_errf(err, errsz, "fold2p_write_csv: out of memory");
    return -1;
  }
  cp_ofile f;
  if (ofile_open(&f, str_cstr(&path), err, errsz) != 0) {
    str_free(&path);
    return -1;
  }
  const char *qn = f2p_param_name(r->param);
  fprintf(f.fp, "# %s curves of the harmonic-balance periodic response in (sigma1, %s); amplitudes: first harmonic "
                "of the critical orbit; angle: argument of the critical Floquet pair (rad)\n",
          kind == F2P_FOLD ? "fold" : "Neimark-Sacker", qn);
  fprintf(f.fp, "curve,kind,sigma1,%s,amp_xi,amp_theta,angle\n", qn);
  for (int c = 0, k = 0; c < r->ncurve; c++) {
    const f2p_curve *cv = &r->c[c];
    if (cv->kind != kind) continue;
    for (int i = 0; i < cv->np; i++)
      fprintf(f.fp, "%d,%s,%.17g,%.17g,%.17g,%.17g,%.17g\n", k + 1,
              kind == F2P_FOLD ? "fold" : (cv->neutral[i] ? "neutral_saddle" : "ns"), cv->sigma1[i], cv->q[i],
              cv->amp_xi[i], cv->amp_th[i], cv->angle[i]);
    if (kind == F2P_FOLD)
      for (int u = 0; u < r->ncusp; u++)
        if (r->cusp[u].curve == c)
          fprintf(f.fp, "%d,cusp,%.17g,%.17g,%.17g,%.17g,0\n", k + 1, r->cusp[u].sigma1, r->cusp[u].q,
                  r->cusp[u].amp_xi, r->cusp[u].amp_th);
    k++;
  }
  str_free(&path);
  return ofile_commit(&f, err, errsz);
}
