/* sweep.h: full equations + slowly stepped sigma1 -> steady responses of up- and down-sweeps in time (cross-check of the exact FRC).
 *
 * At each sigma1 the full equations are integrated period by period (the
 * Poincare map at forcing phase 0, shoot_flow without sensitivities) until
 * the section point converges; the converged state is carried over to the
 * next sigma1, as in a slow experimental sweep.  The response then lands on
 * a stable periodic orbit and jumps where that orbit's branch folds. */
#ifndef CP_SWEEP_H
#define CP_SWEEP_H

#include <stddef.h>

#include "shoot.h"

typedef struct {
  double sigma1_min, sigma1_max; /* sweep range */
  int npoints;                   /* sigma1 samples (>= 2), default 101 */
  double tol;                    /* section convergence |y_{k+1} - y_k|_inf <= tol (|y|_inf + 1e-6), default 1e-8 */
  int min_periods;               /* at least this many periods per sigma1 (default 3) */
  int max_periods;               /* give up (flag not converged) after this many (default 3000) */
} sweep_opts;

/* One sweep, in the order it was run. */
typedef struct {
  int n;                         /* points */
  int dir;                       /* +1 up, -1 down */
  double *sigma1;                /* n */
  double *y;                     /* n x 4: converged section state (xi, xi', th, th') at s = 0 */
  double *amp_xi, *amp_th;       /* n: first-harmonic amplitudes at frequency p (1, rad) */
  double *ptp_xi, *ptp_th;       /* n: peak-to-peak over the last period */
  double *max_mult;              /* n: largest Floquet multiplier modulus of the reached orbit */
  int *periods;                  /* n: periods integrated at this sigma1 */
  int *converged;                /* n: 1 section converged, 0 hit max_periods (e.g. quasi-periodic) */
  double seconds;                /* wall time */
} sweep_result;

/* Defaults listed in sweep_opts, range [-0.1, 0.1]. */
void sweep_opts_default(sweep_opts *o);

/* Run one sweep in direction dir (+1: sigma1_min -> sigma1_max, -1: the
 * reverse) with shooter s, starting from y_start (NULL: the linear response
 * at the first sigma1).  Caller owns *out; free with sweep_destroy.  Returns
 * 0 or -1 + err (integration failure, naming the call). */
int sweep_run(shooter *s, const sweep_opts *o, int dir, const double *y_start, sweep_result **out, char *err,
              size_t errsz);

/* Release a sweep; accepts NULL. */
void sweep_destroy(sweep_result *r);

/* Indices i where amp_xi jumps between points i and i+1 by more than
 * factor (relative to the larger); up to max into idx, count returned. */
int sweep_jumps(const sweep_result *r, double factor, int *idx, int max);

#endif
