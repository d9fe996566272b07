/* sweep.h: full equations + slowly stepped sigma1 -> steady responses of up- and down-sweeps in time (cross-check of the exact FRC).
 *
 * At each sigma1 the full equations are integrated period by period (the
 * Poincare map at forcing phase 0, shoot_flow without sensitivities) until
 * the section point converges (the last stretch by Newton on the periodic
 * orbit it approaches) or plainly circles (modulated motion); the state is
 * carried over to the next sigma1, as in a slow experimental sweep.  The response then lands on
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
  int window;                    /* Poincare-section test every this many periods (default 50; 0: off): */
  double window_decay;           /* stop, not converged, when twice in a row the window's largest section
                                    step is above this fraction of the previous window's (default 0.9) */
  int envelope;                  /* not settled: amplitudes are the largest over this many more periods (default 20) */
  int newton;                    /* 1 (default): once the section steps are below 1e-3 (relative), the orbit
                                    they approach by Newton (shooting), when stable and near; 0: iterate to tol */
  int certify;                   /* 1 (default, with newton): the stable orbit Newton finds from the carried state
                                    is taken as soon as two section steps in a row are certified to be in its
                                    linear regime (sweep.c: remainder test in the Lyapunov norm of its monodromy);
                                    0: only the 1e-3 rule above */
} sweep_opts;

/* One sweep, in the order it was run. */
typedef struct {
  int n;                         /* points */
  int dir;                       /* +1 up, -1 down */
  double *sigma1;                /* n */
  double *y;                     /* n x 4: converged section state (xi, xi', th, th') at s = 0 */
  double *amp_xi, *amp_th;       /* n: first-harmonic amplitudes at frequency p (1, rad); not converged:
                                    the largest over the last `envelope` periods (modulated motion) */
  double *ptp_xi, *ptp_th;       /* n: peak-to-peak over the last period (not converged: the largest) */
  double *max_mult;              /* n: largest Floquet multiplier modulus of the reached orbit (last period) */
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

/* The up- and the down-sweep of o at once, the down one on a copy of s in a
 * second thread (both cores).  Each result as from sweep_run with
 * y_start NULL; a direction that fails leaves its result NULL and its
 * error in err_up / err_down (errsz each).  Returns 0 when both ran, else -1. */
int sweep_run_both(shooter *s, const sweep_opts *o, sweep_result **up, sweep_result **down, char *err_up,
                   char *err_down, size_t errsz);

/* Release a sweep; accepts NULL. */
void sweep_destroy(sweep_result *r);

/* Indices i where amp_xi jumps between points i and i+1 by more than
 * factor (relative to the larger); up to max into idx, count returned. */
int sweep_jumps(const sweep_result *r, double factor, int *idx, int max);

#endif
