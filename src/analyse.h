/* analyse.h: case + exact trajectory -> asymptotic and exact analysis products (CSV, summary.json, result arrays)
 *
 * The per-case analysis driver of `cartpend run` and `cartpend analyse`:
 *  - the paper's second-order multiple-scales reconstruction (mms.h) at the
 *    trajectory's tau samples, with its error against the trajectory;
 *  - time histories of both slow flows, the paper's (34) and the corrected
 *    flow of NOTES §7 (slowflow.h), each labelled;
 *  - steady-state branches with stability of both flows over the case's
 *    sigma1 range: (34) from its quintic (steady.h), the corrected flow by
 *    continuation (frc.h), both classified by steady.h;
 *  - the exact frequency response of the full equations by shooting and
 *    continuation (shoot.h) and up/down sweeps (sweep.h), when enabled.
 * Files in outdir (each written to a temporary name, then renamed):
 *   mms.csv, slowflow_paper34.csv, slowflow_corrected.csv, steady_paper34.csv,
 *   steady_corrected.csv, exact_frc.csv, sweep_up.csv, sweep_down.csv,
 *   summary.json.  Every CSV starts with a '#' label line naming the method. */
#ifndef CP_ANALYSE_H
#define CP_ANALYSE_H

#include <stddef.h>

#include "case.h"
#include "sim.h"
#include "slowflow.h"

#define AN_MAX_WARN 24
#define AN_WARN_LEN 256

/* A slow-flow time history (u = a, b, theta1, theta2 at tau). */
typedef struct {
  size_t n;             /* samples computed (may stop early: see ok/err) */
  double *tau;          /* n (tau) */
  double *u;            /* n x 4: a, b (1), theta1, theta2 (rad) */
  double *delta, *gamma;/* n: the figures' phases delta = sigma1 tau - theta1, gamma = (sigma1+sigma2) tau - theta1 - theta2 (rad) */
  int ok;               /* 1: the whole window was integrated */
  char err[256];        /* why not, if !ok */
} an_history;

/* One branch for plotting, ordered along itself (it may fold back in sigma1). */
typedef struct {
  int n;
  double *sigma1;       /* n: detuning p - 1 */
  double *a, *b;        /* n: amplitudes of xi (1) and theta (rad); exact: first-harmonic amplitudes */
  int *stable;          /* n: 1 asymptotically stable, 0 neutrally stable, -1 unstable */
} an_branch;

/* Branches and bifurcations of one method. */
typedef struct {
  const char *label;    /* "paper eq. (34)", "corrected slow flow (NOTES §7)", "exact (shooting)" */
  int nbranch;
  an_branch *br;        /* nbranch, owned */
  int nfold, nhopf;     /* located folds and Hopf-type points (for (34): collisions) */
  double peak_a, peak_sigma1; /* largest a on any branch and where */
  double gamma_absmax[4];     /* max |Gamma_k| of (39) over all steady states (slow flows only) */
  char intervals[4096]; /* stability intervals and events, text */
} an_method;

enum { AN_PAPER34 = 0, AN_CORRECTED = 1, AN_EXACT = 2, AN_NMETHOD = 3 };

/* Everything the figures and the report need.  Free with analysis_result_free. */
typedef struct {
  sf_params sf;               /* slow-flow parameters (sigma1 = p - 1 of the case) */
  double eps;                 /* small parameter used for the scalings */
  /* MMS reconstruction at the trajectory's tau */
  size_t n_mms;
  double *mms_tau, *mms_xi, *mms_th; /* n_mms */
  double mms_err_xi, mms_err_th;     /* max |MMS - trajectory| over tau (1, rad); NaN if not computed */
  /* slow-flow histories: [SF_PAPER34], [SF_CORRECTED] */
  an_history hist[2];
  /* steady / periodic branches: [AN_PAPER34], [AN_CORRECTED], [AN_EXACT] */
  an_method method[AN_NMETHOD];
  int have_exact;             /* method[AN_EXACT] filled */
  /* sweeps: [0] up, [1] down (n = 0 when not run) */
  an_branch sweep[2];
  int nwarn;
  char warn[AN_MAX_WARN][AN_WARN_LEN];
  double seconds;             /* wall time of analyse_case */
} cp_analysis_result;

/* Run the analysis of case c.  exact_traj (optional) is the simulated
 * trajectory: the MMS and the slow flows are evaluated at its tau and the
 * MMS is compared with it; without it a tau grid [tau0, tau1] step dtau is
 * used and no error is reported.  outdir (optional) receives the files
 * listed above.  Failures of optional parts (exact FRC, sweeps, a slow flow
 * hitting its a -> 0 guard) become warnings; a failure to write a file or
 * to compute the steady states returns -1 + err.  Caller owns res; free with
 * analysis_result_free (also after a failure). */
int analyse_case(const cp_case *c, const cp_traj *exact_traj, const char *outdir, cp_analysis_result *res,
                 char *err, size_t errsz);

/* Release the arrays of a result (accepts NULL and a zeroed result). */
void analysis_result_free(cp_analysis_result *r);

#endif
