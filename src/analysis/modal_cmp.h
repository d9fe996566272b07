/* modal_cmp.h: parameters + sigma1 window -> each method's frequency response beside the exact one, and their errors.
 *
 * The comparison behind the accuracy table of docs/theory.md §8, for the
 * study program bench/modal_accuracy.c, the tests and the report: the exact
 * periodic response of the full (or small-angle) equations by shooting and
 * continuation (shoot.h), and the steady states of the modal averaging
 * (modal.h), of the paper's (34) (steady.h) and of the corrected slow flow
 * (frc.h), each as lines of a (first harmonic of xi) and b (of theta) against
 * sigma1, with their folds and refined peaks (golden-section search between
 * the samples: orbits solved there for the exact response, the quintic's
 * roots for the modal one), so that sampling does not hide a method's error. */
#ifndef CP_MODAL_CMP_H
#define CP_MODAL_CMP_H

#include <stddef.h>
#include <stdio.h>

#include "modal.h"

enum { MC_MODAL = 0, MC_PAPER34 = 1, MC_CORR = 2, MC_NMETH = 3, MC_MAXL = 64, MC_MAXF = 32 };

/* one method's (or the exact) response as lines of a and b, and its folds */
typedef struct {
  int nl;
  md_line a[MC_MAXL], b[MC_MAXL];
  double *buf[MC_MAXL];
  int nf;
  double fold[MC_MAXF];
  double peak[2]; /* refined peaks of a and b (NAN: take the lines' peak) */
  int ok;
} mc_resp;

typedef struct {
  double peak_a, peak_b, max_a, fold;
  double max_a_at; /* sigma1 of the largest error of a */
} mc_metrics;

/* Empty / release a response. */
void mc_resp_init(mc_resp *r);
void mc_resp_free(mc_resp *r);

/* The exact response over [smin, smax] (ascale: the amplitude scale, sets the
 * arclength step with the window).  Returns 0 or -1 + err. */
int mc_exact(const cp_params *P, cp_model model, double smin, double smax, double ascale, mc_resp *r, char *err,
             size_t errsz);

/* The same by harmonic balance (docs/theory.md §9): H chosen by the
 * convergence test to MC_HB_TOL, so its orbits are shooting's to far below
 * the asymptotic errors it measures (test_modal compares the two), at a
 * small fraction of the cost: the slopes in f use it. */
#define MC_HB_TOL 1e-10
int mc_exact_hb(const cp_params *P, cp_model model, double smin, double smax, double ascale, mc_resp *r, char *err,
                size_t errsz);

/* The modal averaging's valid states (resonant mode: the nearest to the window). */
int mc_modal(const cp_params *P, cp_model model, double smin, double smax, int npts, mc_resp *r, char *err,
             size_t errsz);

/* The paper's (34) and the corrected slow flow at internal detuning sigma2. */
int mc_paper34(const cp_params *P, double sigma2, double smin, double smax, int npts, mc_resp *r, char *err,
               size_t errsz);
int mc_corrected(const cp_params *P, double sigma2, double smin, double smax, mc_resp *r, char *err, size_t errsz);

/* Errors of m against the exact ex: relative peak errors of a and b, largest
 * relative error of a over the window (md_lines_max_relerr), fold distance
 * (md_fold_error); NAN where a response is missing. */
mc_metrics mc_compare(const mc_resp *m, const mc_resp *ex);

/* All three methods and the exact response (by_hb: mc_exact_hb, else
 * shooting) for one parameter set: out[MC_NMETH]
 * metrics, the exact folds' count and its theta peak.  A failing asymptotic
 * method is reported on stderr and gives NAN metrics; a failing exact
 * response is an error.  Returns 0 or -1 + err. */
int mc_run_all(const cp_params *P, cp_model model, double sigma2, double smin, double smax, int npts, int by_hb,
               mc_metrics out[MC_NMETH], int *nfold_exact, double *peak_th, char *err, size_t errsz);

/* The slopes in f along the distinguished limit of first-order averaging about
 * the resonant mode's linear frequency w_r (docs/theory.md §8, "Orders"): the
 * parameter set rescaled by q = 2^-k (f ~ q, c1, c2 ~ q^(2/3), the window's
 * offset from w_r - 1 ~ q^(2/3)), four values of k from the first where the
 * exact theta amplitude (A0 at q = 1, ~ q^(1/3) along the family) is below
 * 0.3 rad; least-squares slopes of log peak-a error and log fold error
 * against log f per method (NAN: fewer than 3 usable values), f range into
 * frange (largest, smallest).  verbose (optional): one line per set.
 * Returns 0 or -1 + err (an exact response failed). */
int mc_slopes(const cp_params *P, cp_model model, double sigma2, double smin, double smax, int npts, double A0,
              double slope_a[MC_NMETH], double slope_f[MC_NMETH], double frange[2], FILE *verbose, char *err,
              size_t errsz);

#endif
