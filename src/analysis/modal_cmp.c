/* modal_cmp.c: each method's frequency response beside the exact one (modal_cmp.h). */
#include "modal_cmp.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frc.h"
#include "hb.h"
#include "log.h"
#include "shoot.h"
#include "steady.h"

void mc_resp_init(mc_resp *r) {
  memset(r, 0, sizeof *r);
  r->peak[0] = r->peak[1] = NAN;
}

void mc_resp_free(mc_resp *r) {
  for (int i = 0; i < r->nl; i++) free(r->buf[i]);
  mc_resp_init(r);
}

/* golden-section search for the largest g(s) on [lo, hi] (g unimodal there),
 * until the bracket is 1e-5 of its start (24 steps): at a smooth peak the
 * value is then off by ~(1e-5 bracket / peak width)^2 ~ 1e-12 relative, below
 * the orbit solves' own accuracy (40 steps changed it by < 1e-12) */
typedef double (*peak_fn)(void *u, double s);
static double golden_max(peak_fn g, void *u, double lo, double hi) {
  const double r = 0.5 * (sqrt(5.0) - 1.0), stop = 1e-5 * (hi - lo);
  double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo), g1 = g(u, x1), g2 = g(u, x2);
  for (int it = 0; it < 40 && hi - lo > stop; it++) {
    if (g1 >= g2) {
      hi = x2, x2 = x1, g2 = g1;
      x1 = hi - r * (hi - lo), g1 = g(u, x1);
    } else {
      lo = x1, x1 = x2, g1 = g2;
      x2 = lo + r * (hi - lo), g2 = g(u, x2);
    }
  }
  return fmax(g1, g2);
}

/* the bracket [lam[i-1], lam[i+1]] around the largest amplitude of a sampled curve,
 * if sigma1 is monotonic there (no fold in between); returns i or -1 */
static int peak_bracket(const double *lam, const double *amp, size_t stride, size_t n, double *lo, double *hi) {
  size_t im = 0;
  for (size_t i = 1; i < n; i++)
    if (amp[i * stride] > amp[im * stride]) im = i;
  if (im == 0 || im + 1 >= n) return -1;
  double a = lam[im - 1], b = lam[im], c = lam[im + 1];
  if (!((a < b && b < c) || (a > b && b > c))) return -1;
  *lo = fmin(a, c);
  *hi = fmax(a, c);
  return (int)im;
}

/* exact peak: orbits solved inside the bracket, the guess (initial state or
 * Fourier coefficients, b->n of them in X) interpolated along the branch; by
 * shooting (sh) or harmonic balance (h) */
typedef struct {
  shooter *sh;
  hb *h;
  double *X;
  const cont_branch *b;
  int i, which;
} exact_peak;

static double exact_amp(void *u, double s) {
  exact_peak *e = u;
  const cont_branch *b = e->b;
  size_t n = (size_t)b->n;
  int j = (s - b->lam[e->i]) * (b->lam[e->i + 1] - b->lam[e->i]) >= 0.0 ? e->i : e->i - 1;
  double t = (s - b->lam[j]) / (b->lam[j + 1] - b->lam[j]);
  for (size_t k = 0; k < n; k++) e->X[k] = b->x[(size_t)j * n + k] + t * (b->x[(size_t)(j + 1) * n + k] - b->x[(size_t)j * n + k]);
  shoot_orbit orb;
  char err[256];
  int rc = e->h ? hb_orbit_solve(e->h, 1.0 + s, e->X, &orb, err, sizeof err)
                : shoot_orbit_solve(e->sh, 1.0 + s, e->X, &orb, err, sizeof err);
  if (rc != 0) return -INFINITY;
  return e->which == 0 ? orb.amp_xi : orb.amp_th;
}

/* modal peak: the branch's root nearest the interpolated amplitude */
typedef struct {
  const md_diagram *d;
  const md_branch *B;
  int i, which;
} modal_peak;

static double modal_amp(void *u, double s) {
  modal_peak *e = u;
  const md_branch *B = e->B;
  int j = (s - B->pt[e->i].sigma1) * (B->pt[e->i + 1].sigma1 - B->pt[e->i].sigma1) >= 0.0 ? e->i : e->i - 1;
  double t = (s - B->pt[j].sigma1) / (B->pt[j + 1].sigma1 - B->pt[j].sigma1);
  double complex guess = B->pt[j].w + t * (B->pt[j + 1].w - B->pt[j].w);
  if (e->d->sys.two_mode) { /* Newton on both modes from the branch's own interpolated state */
    md_state st;
    memset(&st, 0, sizeof st);
    st.sigma1 = s;
    st.w = guess;
    st.ws = B->pt[j].ws + t * (B->pt[j + 1].ws - B->pt[j].ws);
    st.two_mode = 1;
    if (md_polish2(&e->d->sys, 1.0 + s, &st.w, &st.ws, NULL) != 0) return -INFINITY;
    md_describe(&e->d->sys, &st);
    return e->which == 0 ? st.amp_xi : st.amp_th;
  }
  md_state S[MD_MAX_STATES];
  int n, best = 0;
  char err[256];
  if (md_states(&e->d->sys, 1.0 + s, S, &n, err, sizeof err) != 0 || n == 0) return -INFINITY;
  for (int k = 1; k < n; k++)
    if (cabs(S[k].w - guess) < cabs(S[best].w - guess)) best = k;
  return e->which == 0 ? S[best].amp_xi : S[best].amp_th;
}

/* a line from n points with stride access into fresh arrays */
static int add_line(mc_resp *r, size_t n, const double *s, size_t ss, const double *a, size_t sa, const double *b,
                    size_t sb) {
  if (r->nl >= MC_MAXL || n == 0) return r->nl >= MC_MAXL ? -1 : 0;
  double *v = malloc(sizeof(double) * 3 * n);
  if (!v) return -1;
  for (size_t i = 0; i < n; i++) {
    v[i] = s[i * ss];
    v[n + i] = a[i * sa];
    v[2 * n + i] = b[i * sb];
  }
  r->buf[r->nl] = v;
  r->a[r->nl] = (md_line){n, v, v + n};
  r->b[r->nl] = (md_line){n, v, v + 2 * n};
  r->nl++;
  return 0;
}

static void add_fold(mc_resp *r, double s) {
  if (r->nf < MC_MAXF) r->fold[r->nf++] = s;
}

/* ascale: expected amplitude of the states (sets the arclength step with the window) */
static void exact_opts(shoot_frc_opts *o, double smin, double smax, double ascale) {
  shoot_frc_opts_default(o);
  o->sigma1_min = smin;
  o->sigma1_max = smax;
  o->ds_max = fmin(o->ds_max, 0.02 * (smax - smin) + 0.01 * ascale);
  o->ds0 = 0.2 * o->ds_max;
  o->max_points = 20000;
}

/* traced branches (guesses of nX unknowns) -> lines, folds and the peaks
 * refined between the samples (the sampling error would hide the method's) */
static int resp_from_frc(mc_resp *r, const shoot_frc *fr, exact_peak ep, int nX, char *err, size_t errsz) {
  for (int k = 0; k < fr->nbranch; k++) {
    const cont_branch *b = fr->br[k];
    if (b->n != nX || add_line(r, (size_t)b->np, b->lam, 1, b->aux + SHOOT_AUX_AMP_XI, (size_t)b->naux,
                               b->aux + SHOOT_AUX_AMP_TH, (size_t)b->naux) != 0) {
      cp_errf(err, errsz, "exact response: out of memory, or a branch of %d unknowns (%d expected)", b->n, nX);
      return -1;
    }
    for (int e = 0; e < b->nev; e++)
      if (b->ev[e].kind == CONT_EV_FOLD) add_fold(r, b->ev[e].lam);
  }
  for (int w = 0; w < 2; w++) {
    double best = -INFINITY;
    for (int k = 0; k < fr->nbranch; k++) {
      const cont_branch *b = fr->br[k];
      double lo, hi;
      int aux = w == 0 ? SHOOT_AUX_AMP_XI : SHOOT_AUX_AMP_TH;
      ep.b = b;
      ep.which = w;
      ep.i = peak_bracket(b->lam, b->aux + aux, (size_t)b->naux, (size_t)b->np, &lo, &hi);
      best = fmax(best, ep.i > 0 ? golden_max(exact_amp, &ep, lo, hi) : -INFINITY);
    }
    r->peak[w] = isfinite(best) ? best : NAN;
  }
  return 0;
}

int mc_exact(const cp_params *P, cp_model model, double smin, double smax, double ascale, mc_resp *r, char *err,
             size_t errsz) {
  shooter *sh = NULL;
  if (shoot_create(P, model, NULL, &sh, err, errsz) != 0) return -1;
  shoot_frc_opts o;
  exact_opts(&o, smin, smax, ascale);
  shoot_frc fr = {0};
  double y0[4];
  int rc = shoot_frc_trace(sh, &o, &fr, err, errsz);
  if (rc == 0) rc = resp_from_frc(r, &fr, (exact_peak){.sh = sh, .X = y0}, 4, err, errsz);
  shoot_frc_free(&fr);
  shoot_destroy(sh);
  r->ok = rc == 0;
  return rc;
}

int mc_exact_hb(const cp_params *P, cp_model model, double smin, double smax, double ascale, mc_resp *r,
                char *err, size_t errsz) {
  shoot_frc_opts o;
  exact_opts(&o, smin, smax, ascale);
  hb_hchoice hc;
  if (hb_choose_H(P, model, NULL, &o, 3, 63, MC_HB_TOL, &hc, err, errsz) != 0) return -1;
  hb_opts ho;
  hb_opts_default(&ho);
  ho.H = hc.H;
  hb *h = NULL;
  if (hb_create(P, model, &ho, &h, err, errsz) != 0) return -1;
  shoot_frc fr = {0};
  double *X = malloc(sizeof *X * (size_t)hb_size(h));
  int rc = X ? hb_frc_trace(h, &o, &fr, err, errsz) : (cp_errf(err, errsz, "out of memory"), -1);
  if (rc == 0) rc = resp_from_frc(r, &fr, (exact_peak){.h = h, .X = X}, hb_size(h), err, errsz);
  free(X);
  shoot_frc_free(&fr);
  hb_destroy(h);
  r->ok = rc == 0;
  return rc;
}

int mc_modal(const cp_params *P, cp_model model, double smin, double smax, int npts, mc_resp *r, char *err,
                      size_t errsz) {
  md_system s;
  if (md_system_init(&s, P, model, 0, err, errsz) != 0) return -1;
  s.r = md_nearest_mode(&s.modes, 1.0 + smin, 1.0 + smax);
  md_diagram d;
  if (md_trace(&s, smin, smax, npts, &d, err, errsz) != 0) return -1;
  md_line La[MC_MAXL], Lb[MC_MAXL];
  double *ba = NULL, *bb = NULL;
  int na = md_diagram_lines(&d, 0, La, MC_MAXL, &ba), nb = md_diagram_lines(&d, 1, Lb, MC_MAXL, &bb), rc = 0;
  if (na < 0 || nb != na) rc = -1;
  for (int l = 0; rc == 0 && l < na; l++) rc = add_line(r, La[l].n, La[l].sigma1, 1, La[l].amp, 1, Lb[l].amp, 1);
  free(ba);
  free(bb);
  for (size_t e = 0; e < d.nevent; e++)
    if (d.ev[e].kind == MD_EV_FOLD && d.ev[e].st.valid) add_fold(r, d.ev[e].sigma1);
  for (int w = 0; rc == 0 && w < 2; w++) {
    double best = -INFINITY;
    for (size_t b = 0; b < d.nbranch; b++) {
      const md_branch *B = &d.br[b];
      double *t = malloc(sizeof(double) * 2 * (B->n + 1)), lo, hi;
      if (!t) continue;
      for (size_t i = 0; i < B->n; i++) {
        t[i] = B->pt[i].sigma1;
        t[B->n + i] = !B->pt[i].valid ? -1.0 : (w == 0 ? B->pt[i].amp_xi : B->pt[i].amp_th);
      }
      int i = peak_bracket(t, t + B->n, 1, B->n, &lo, &hi);
      free(t);
      modal_peak mp = {&d, B, i, w};
      if (i > 0) best = fmax(best, golden_max(modal_amp, &mp, lo, hi));
    }
    r->peak[w] = isfinite(best) ? best : NAN;
  }
  md_diagram_free(&d);
  r->ok = rc == 0;
  return rc;
}

static sf_params sfp(const cp_params *P, double sigma2) {
  sf_params q = {P->mu, P->alpha, P->K, P->c1, P->c2, P->f, 0.0, sigma2};
  return q;
}

int mc_paper34(const cp_params *P, double sigma2, double smin, double smax, int npts, mc_resp *r, char *err,
                        size_t errsz) {
  sf_params q = sfp(P, sigma2);
  st_diagram d;
  if (st_diagram_paper34(&q, smin, smax, npts, &d, err, errsz) != 0) return -1;
  int rc = 0;
  for (int b = 0; b < d.nbranch && rc == 0; b++) {
    const st_branch *B = &d.br[b];
    size_t n = (size_t)B->n;
    double *t = malloc(sizeof(double) * 3 * (n + 1));
    if (!t) rc = -1;
    for (size_t i = 0; t && i < n; i++) t[i] = B->pt[i].sigma1, t[n + i] = B->pt[i].u[0], t[2 * n + i] = B->pt[i].u[1];
    if (t) rc = add_line(r, n, t, 1, t + n, 1, t + 2 * n, 1);
    free(t);
  }
  for (int e = 0; e < d.nevent; e++)
    if (d.ev[e].kind == ST_EV_FOLD) add_fold(r, d.ev[e].sigma1);
  st_diagram_free(&d);
  r->ok = rc == 0;
  return rc;
}

int mc_corrected(const cp_params *P, double sigma2, double smin, double smax, mc_resp *r, char *err,
                          size_t errsz) {
  sf_params q = sfp(P, sigma2);
  frc_opts o;
  frc_opts_default(&o);
  o.sigma1_min = smin;
  o.sigma1_max = smax;
  o.ds_max = fmin(o.ds_max, 0.02 * (smax - smin));
  frc_result fr = {0};
  int rc = frc_trace(&q, &o, &fr, err, errsz);
  for (int k = 0; rc == 0 && k < fr.nbranch; k++) {
    const cont_branch *b = fr.br[k];
    if (add_line(r, (size_t)b->np, b->lam, 1, b->aux + FRC_AUX_A, (size_t)b->naux, b->aux + FRC_AUX_B,
                 (size_t)b->naux) != 0)
      rc = -1;
    for (int e = 0; e < b->nev; e++)
      if (b->ev[e].kind == CONT_EV_FOLD) add_fold(r, b->ev[e].lam);
  }
  frc_free(&fr);
  r->ok = rc == 0;
  return rc;
}

mc_metrics mc_compare(const mc_resp *m, const mc_resp *ex) {
  mc_metrics q = {NAN, NAN, NAN, NAN, NAN};
  if (!m->ok || !ex->ok) return q;
  /* a refined peak where there is one, else the lines' (parabola through the samples) */
  double pk[2][2];
  const mc_resp *rr[2] = {m, ex};
  for (int j = 0; j < 2; j++)
    for (int w = 0; w < 2; w++)
      pk[j][w] = isnan(rr[j]->peak[w]) ? md_lines_peak(w == 0 ? rr[j]->a : rr[j]->b, rr[j]->nl, NULL) : rr[j]->peak[w];
  q.peak_a = fabs(pk[0][0] - pk[1][0]) / pk[1][0];
  q.peak_b = fabs(pk[0][1] - pk[1][1]) / pk[1][1];
  q.max_a = md_lines_max_relerr(m->a, m->nl, ex->a, ex->nl, &q.max_a_at);
  q.fold = md_fold_error(m->fold, m->nf, ex->fold, ex->nf);
  return q;
}

/* all methods and the exact response for one parameter set */
int mc_run_all(const cp_params *P, cp_model model, double sigma2, double smin, double smax, int npts, int by_hb,
                   mc_metrics out[MC_NMETH], int *nfold_exact, double *peak_th, char *err, size_t errsz) {
  mc_resp ex, m[MC_NMETH];
  mc_resp_init(&ex);
  for (int k = 0; k < MC_NMETH; k++) mc_resp_init(&m[k]);
  int rc = -1;
  /* each asymptotic method may fail on its own (say so in the table), the exact may not */
  char e2[256];
  if (mc_modal(P, model, smin, smax, npts, &m[MC_MODAL], e2, sizeof e2) != 0)
    fprintf(stderr, "modal_accuracy: modal: %s\n", e2);
  double ascale = m[MC_MODAL].ok ? md_lines_peak(m[MC_MODAL].b, m[MC_MODAL].nl, NULL) : 0.1;
  if ((by_hb ? mc_exact_hb : mc_exact)(P, model, smin, smax, ascale, &ex, err, errsz) != 0) goto done;
  if (mc_paper34(P, sigma2, smin, smax, npts, &m[MC_PAPER34], e2, sizeof e2) != 0)
    fprintf(stderr, "modal_accuracy: paper (34): %s\n", e2);
  if (mc_corrected(P, sigma2, smin, smax, &m[MC_CORR], e2, sizeof e2) != 0)
    fprintf(stderr, "modal_accuracy: corrected: %s\n", e2);
  for (int k = 0; k < MC_NMETH; k++) out[k] = mc_compare(&m[k], &ex);
  *nfold_exact = ex.nf;
  *peak_th = md_lines_peak(ex.b, ex.nl, NULL);
  rc = 0;
done:
  mc_resp_free(&ex);
  for (int k = 0; k < MC_NMETH; k++) mc_resp_free(&m[k]);
  return rc;
}

/* least-squares slope of log y against log x over the finite positive pairs (NAN if < 3) */
static double loglog_slope(const double *x, const double *y, int n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int k = 0;
  for (int i = 0; i < n; i++) {
    if (!(y[i] > 0.0) || !isfinite(y[i])) continue;
    double lx = log(x[i]), ly = log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    k++;
  }
  if (k < 3) return NAN;
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

int mc_slopes(const cp_params *P0, cp_model model, double sigma2, double smin, double smax, int npts, double A0,
              double slope_a[MC_NMETH], double slope_f[MC_NMETH], double frange[2], FILE *verbose, char *err,
              size_t errsz) {
  md_system s;
  if (md_system_init(&s, P0, model, 0, err, errsz) != 0) return -1;
  double sr = s.modes.w[md_nearest_mode(&s.modes, 1.0 + smin, 1.0 + smax)] - 1.0;
  double fx[4], ea[MC_NMETH][4], ef[MC_NMETH][4];
  int k0 = 0;
  /* start where the exact swings are small: theta amplitude ~ q^(1/3) along the family */
  while (A0 * pow(0.5, k0 / 3.0) > 0.3 && k0 < 30) k0++;
  for (int k = 0; k < 4; k++) {
    double q = pow(0.5, k0 + k), q23 = pow(q, 2.0 / 3.0), A;
    cp_params P = *P0;
    P.f *= q;
    P.c1 *= q23;
    P.c2 *= q23;
    mc_metrics mk[MC_NMETH];
    int nf;
    if (mc_run_all(&P, model, sigma2, sr + (smin - sr) * q23, sr + (smax - sr) * q23, npts, 1, mk, &nf, &A, err,
                   errsz) != 0)
      return -1;
    fx[k] = P.f;
    frange[k == 0 ? 0 : 1] = P.f;
    if (verbose)
      fprintf(verbose, "k=%d f=%g: exact theta peak %.3g, folds %d; modal peak err %.3g fold err %.3g\n", k0 + k, P.f,
              A, nf, mk[0].peak_a, mk[0].fold);
    for (int m = 0; m < MC_NMETH; m++) {
      ea[m][k] = mk[m].peak_a;
      ef[m][k] = nf > 0 ? mk[m].fold : NAN;
    }
  }
  for (int m = 0; m < MC_NMETH; m++) {
    slope_a[m] = loglog_slope(fx, ea[m], 4);
    slope_f[m] = loglog_slope(fx, ef[m], 4);
  }
  return 0;
}
