/* wide.c: the analysis stage's `wide` row — the exact periodic response of
 * the full equations over a sigma1 window that holds both coupled linear
 * frequencies (the paper's window [-0.1, 0.1] misses the lower mode, at
 * 0.795 omega1 for K = 0.84), beside the case's own window.
 *
 * The window: analysis.wide_range if given, else from the coupled linear
 * frequencies w_a < w_b (model_linear_freqs, the modes of docs/theory.md §8)
 * with half their gap as margin on either side — room for the softening
 * pendulum mode's peak, which bends to lower frequency as it grows — never
 * below p = w_a / 2, and the case's own window inside it; extended below by
 * as much again (twice at most) while the response stays open there (a fold
 * in its lowest tenth, or the branch from its lower end not reaching the
 * upper one).  Skipped when the case's window already holds both
 * frequencies (its own figure shows them).
 *
 * The method: harmonic balance (hb.h), 20-50x faster than shooting per
 * curve; H starts at the hb row's choice (or 15) and grows by 8 until the
 * first harmonics of the orbits with the largest amplitudes change by at
 * most 1e-9 at H + 4 (events the continuation could only interpolate are
 * counted in the CSV's label line); the orbit with the largest theta amplitude is
 * solved again by shooting (shoot.h, verified) from the harmonic-balance
 * state, and a difference above 1e-6 is warned about. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_int.h"
#include "csv.h"
#include "hb.h"
#include "log.h"

enum { WIDE_H0 = 15, WIDE_HMAX = 47 };
static const double WIDE_HTOL = 1e-9;   /* |amp(H) - amp(H + 4)| accepted */
static const double WIDE_SHOOT_TOL = 1e-6; /* |amp_hb - amp_shoot| accepted */

static int is_set(const cp_case *c) { return c->analysis.wide_range[0] != 0.0 || c->analysis.wide_range[1] != 0.0; }

int analysis_wide_window(const cp_case *c, double *lo, double *hi) {
  const double *r = c->analysis.wide_range;
  if (is_set(c)) {
    *lo = r[0], *hi = r[1];
    return 1;
  }
  double w[2];
  if (model_linear_freqs(&c->par, w) != 0) return 0;
  if (c->analysis.sigma1_min <= w[0] - 1.0 && c->analysis.sigma1_max >= w[1] - 1.0) return 0;
  double m = 0.5 * (w[1] - w[0]);
  /* never below p = w_a / 2; the case's own window inside it */
  *lo = fmin(fmax(w[0] - 1.0 - m, 0.5 * w[0] - 1.0), c->analysis.sigma1_min);
  *hi = fmax(w[1] - 1.0 + m, c->analysis.sigma1_max);
  return 1;
}

/* Does the response leave its window open below: more than one branch (the
 * one from the lower end did not reach the upper end's small state), or a
 * fold in the lowest tenth of the window? */
static int open_below(const shoot_frc *fr, double lo, double hi) {
  if (fr->nbranch > 1) return 1;
  for (int b = 0; b < fr->nbranch; b++)
    for (int e = 0; e < fr->br[b]->nev; e++)
      if (fr->br[b]->ev[e].kind == CONT_EV_FOLD && fr->br[b]->ev[e].lam < lo + 0.1 * (hi - lo)) return 1;
  return 0;
}

/* Indices (branch, point) of up to 4 probe orbits: the largest theta and xi
 * amplitudes and the points a third and two thirds along the longest branch. */
static int probes(const shoot_frc *fr, int pb[4], int pj[4]) {
  int n = 0, lb = 0;
  double amax[2] = {-1.0, -1.0};
  for (int q = 0; q < 2; q++) {
    for (int b = 0; b < fr->nbranch; b++) {
      const cont_branch *br = fr->br[b];
      if (br->np > fr->br[lb]->np) lb = b;
      for (int j = 0; j < br->np; j++) {
        double v = br->aux[(size_t)j * (size_t)br->naux + (q ? SHOOT_AUX_AMP_XI : SHOOT_AUX_AMP_TH)];
        if (v > amax[q]) amax[q] = v, pb[n] = b, pj[n] = j;
      }
    }
    if (amax[q] >= 0.0) n++;
  }
  for (int k = 1; k <= 2 && fr->nbranch > 0; k++) pb[n] = lb, pj[n++] = k * fr->br[lb]->np / 3;
  return n;
}

/* The largest change of the probes' first harmonics from H to H + 4. */
static double h_change(const cp_case *c, hb *h, const shoot_frc *fr, int H) {
  hb_opts ho;
  hb_opts_default(&ho);
  ho.H = H + 4;
  hb *h4 = NULL;
  char e2[256];
  if (hb_create(&c->par, c->model, &ho, &h4, e2, sizeof e2) != 0) return INFINITY;
  int pb[4], pj[4], np = probes(fr, pb, pj);
  double worst = 0.0, *X4 = malloc(sizeof *X4 * (size_t)hb_size(h4));
  if (!X4) np = 0, worst = INFINITY;
  for (int k = 0; k < np && worst < INFINITY; k++) {
    const cont_branch *br = fr->br[pb[k]];
    const double *X = br->x + (size_t)pj[k] * (size_t)br->n, *aux = br->aux + (size_t)pj[k] * (size_t)br->naux;
    shoot_orbit o4;
    hb_resize(h, X, h4, X4);
    if (hb_orbit_solve(h4, 1.0 + br->lam[pj[k]], X4, &o4, e2, sizeof e2) != 0) {
      worst = INFINITY;
      break;
    }
    worst = fmax(worst, fmax(fabs(o4.amp_xi - aux[SHOOT_AUX_AMP_XI]), fabs(o4.amp_th - aux[SHOOT_AUX_AMP_TH])));
  }
  free(X4);
  hb_destroy(h4);
  return worst;
}

/* The response over [lo, hi] at the smallest tried H that passes h_change;
 * 0 (fr, *hp, *Hp, *dH set) or -1 (warned). */
static int trace(analysis_ctx *x, double lo, double hi, shoot_frc *fr, hb **hp, int *Hp, double *dH) {
  const cp_case *c = x->c;
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = lo;
  fo.sigma1_max = hi;
  int H = x->res->hb_H > 0 ? x->res->hb_H : WIDE_H0;
  char e2[256] = "";
  for (;; H += 8) {
    hb_opts ho;
    hb_opts_default(&ho);
    ho.H = H | 1; /* odd harmonics: the symmetric orbits */
    memset(fr, 0, sizeof *fr);
    if (hb_create(&c->par, c->model, &ho, hp, e2, sizeof e2) != 0 || hb_frc_trace(*hp, &fo, fr, e2, sizeof e2) != 0) {
      analysis_warn(x->res, "wide-window response failed (H = %d): %s", ho.H, e2);
      hb_destroy(*hp);
      *hp = NULL;
      shoot_frc_free(fr);
      return -1;
    }
    *Hp = ho.H;
    *dH = h_change(c, *hp, fr, ho.H);
    if (*dH <= WIDE_HTOL || ho.H + 8 > WIDE_HMAX) break;
    shoot_frc_free(fr);
    hb_destroy(*hp);
    *hp = NULL;
  }
  if (!(*dH <= WIDE_HTOL))
    analysis_warn(x->res, "wide-window response: first harmonics still change by %.2g from H = %d to %d", *dH, *Hp,
                  *Hp + 4);
  return 0;
}

/* The folds and NS points the continuation could only interpolate (its
 * corrector failed near them): counted for the log line and the CSV label.
 * On the paper's cases such a fold agrees with shooting's to ~1e-6. */
static int interpolated_events(const shoot_frc *fr) {
  int n = 0;
  for (int b = 0; b < fr->nbranch; b++)
    for (int e = 0; e < fr->br[b]->nev; e++) {
      const cont_event *ev = &fr->br[b]->ev[e];
      n += !ev->located && (ev->kind == CONT_EV_FOLD || ev->kind == CONT_EV_NS);
    }
  return n;
}

/* The orbit of largest theta amplitude again by shooting: |amp_hb - amp_shoot|, or NaN. */
static double shoot_check(analysis_ctx *x, hb *h, const shoot_frc *fr, double *at) {
  int pb[4], pj[4];
  *at = NAN;
  if (probes(fr, pb, pj) == 0) return NAN;
  const cont_branch *br = fr->br[pb[0]];
  double p = 1.0 + br->lam[pj[0]];
  shoot_opts so;
  analysis_shoot_opts(x->c, &so);
  shooter *s = NULL;
  shoot_orbit oh, os;
  char e2[256];
  double d = NAN;
  if (hb_describe(h, p, br->x + (size_t)pj[0] * (size_t)br->n, &oh, e2, sizeof e2) == 0 &&
      shoot_create(&x->c->par, x->c->model, &so, &s, e2, sizeof e2) == 0) {
    double y[4] = {oh.y0[0], oh.y0[1], oh.y0[2], oh.y0[3]};
    if (shoot_orbit_solve(s, p, y, &os, e2, sizeof e2) == 0)
      d = fmax(fabs(os.amp_xi - oh.amp_xi), fabs(os.amp_th - oh.amp_th));
  }
  shoot_destroy(s);
  *at = p - 1.0;
  return d;
}

static int write_csv(const analysis_ctx *x, const shoot_frc *fr, int H, double dH, double dS, int nint, char *err,
                     size_t errsz) {
  analysis_file f;
  FILE *fp = analysis_csv_open(&f, x->outdir, "exact_wide.csv",
                               "branch,sigma1,amp_xi,amp_theta,phase_xi,phase_theta,stable,max_abs_multiplier", err,
                               errsz,
                               "periodic responses of the %s equations over a window holding both coupled linear "
                               "frequencies, by harmonic balance (odd harmonics up to H = %d: first harmonics change "
                               "by %.2g at H + 4; the largest orbit re-solved by shooting differs by %.2g) + "
                               "pseudo-arclength continuation; multipliers: Floquet; %d fold/NS event(s) in events.csv "
                               "(source wide) interpolated between two points, not located",
                               analysis_model_name(x->c), H, dH, dS, nint);
  if (!fp) return -1;
  for (int i = 0; i < fr->nbranch; i++) {
    const cont_branch *b = fr->br[i];
    for (int j = 0; j < b->np; j++) {
      const double *aux = b->aux + (size_t)j * (size_t)b->naux, *wr = b->wr + (size_t)j * (size_t)b->neig,
                   *wi = b->wi + (size_t)j * (size_t)b->neig;
      double mm = 0.0; /* the largest |Floquet multiplier| */
      for (int k = 0; k < b->neig; k++) mm = fmax(mm, hypot(wr[k], wi[k]));
      fprintf(fp, "%d", i + 1);
      csv_nums(fp, (double[]){b->lam[j], aux[SHOOT_AUX_AMP_XI], aux[SHOOT_AUX_AMP_TH], aux[SHOOT_AUX_PHASE_XI],
                              aux[SHOOT_AUX_PHASE_TH]}, 5);
      fprintf(fp, ",%d", b->stable[j]);
      csv_nums(fp, &mm, 1);
      fputc('\n', fp);
    }
  }
  return analysis_file_commit(&f, err, errsz);
}

int analysis_run_wide(analysis_ctx *x, char *err, size_t errsz) {
  analysis_out *m = &x->res->out[ANALYSIS_WIDE];
  double lo, hi;
  if (!analysis_wide_window(x->c, &lo, &hi)) return 0; /* the case's window holds both frequencies */
  double t0 = cp_now();
  shoot_frc fr;
  hb *h = NULL;
  int H = 0;
  double dH = NAN;
  if (trace(x, lo, hi, &fr, &h, &H, &dH) != 0) return 0;
  /* a lower-mode peak bent past the window's lower end (a fold near it, or
   * the trace from there not reaching the upper end): extend it, twice at most */
  double w[2];
  for (int ext = 0; ext < 2 && !is_set(x->c) && model_linear_freqs(&x->c->par, w) == 0 && open_below(&fr, lo, hi); ext++) {
    double lo2 = fmax(lo - 0.5 * (w[1] - w[0]), 0.5 * w[0] - 1.0);
    if (!(lo2 < lo - 1e-9)) break;
    shoot_frc_free(&fr);
    hb_destroy(h);
    h = NULL;
    lo = lo2;
    if (trace(x, lo, hi, &fr, &h, &H, &dH) != 0) return 0;
  }
  int nint = interpolated_events(&fr);
  double at, dS = shoot_check(x, h, &fr, &at);
  if (!(dS <= WIDE_SHOOT_TOL))
    analysis_warn(x->res, "wide-window response: harmonic balance (H = %d) and shooting differ by %.3g in amplitude at "
                          "sigma1 = %.6g", H, dS, at);
  int rc = 0;
  m->smin = lo;
  m->smax = hi;
  if (analysis_out_from_orbits(m, &fr, hb_event_amps, h) != 0 || analysis_hb_events_describe(m, &fr, h) != 0) {
    cp_errf(err, errsz, "analysis: wide-window response: out of memory");
    rc = -1;
  } else {
    m->done = 1;
    log_info("analysis", "%s: wide window [%.4g, %.4g]: %d branch(es), %d fold(s), %d event(s) only interpolated, "
             "H = %d, |hb - shooting| = %.2g, %.3f s", x->c->name, lo, hi, m->nbranch, m->nfold, nint, H, dS,
             cp_now() - t0);
    if (x->outdir) rc = write_csv(x, &fr, H, dH, dS, nint, err, errsz);
  }
  shoot_frc_free(&fr);
  hb_destroy(h);
  return rc;
}
