/* analysis.h: case + simulated trajectory -> the analysis stage's results
 * (structs the figures and the report read) and its files.
 *
 * The stage is a list of methods, one row each in analysis_methods[]
 * (analysis.c says how to add one):
 *   mms        the paper's second-order multiple-scales reconstruction (mms.h)
 *              at the trajectory's tau, with its error against it;      mms.csv
 *   paper34    the paper's modulation equations (34): time history from the
 *              case's initial amplitudes (slowflow.h), all steady states from
 *              the quintic with stability (steady.h);
 *                                          slowflow_paper34.csv, steady_paper34.csv
 *   corrected  the corrected slow flow (theory §7): time history, branches by
 *              continuation (frc.h), classified by steady.h;
 *                                      slowflow_corrected.csv, steady_corrected.csv
 *   exact      periodic orbits of the integrated equations by shooting and
 *              continuation, Floquet stability (shoot.h);            exact_frc.csv
 *   modal      the modal averaging (theory §8): the coupled modes, all steady
 *              states of the resonant mode's slow flow (modal.h);    steady_modal.csv
 *   sweeps     up and down sweeps in time (sweep.h);   sweep_up.csv, sweep_down.csv
 *   hb         periodic orbits by harmonic balance, H by a convergence test,
 *              Floquet stability, events checked against exact's (hb.h,
 *              docs/theory.md §9);                                  hb_frc.csv
 *   wide       the exact response (harmonic balance) over a window holding both
 *              coupled linear frequencies (wide.c);                exact_wide.csv
 *   fold2p     fold and Neimark-Sacker curves in (sigma1, analysis.fold2p),
 *              cusps (fold2p.h, docs/theory.md §10);  folds_2p.csv, ns_2p.csv
 *   exact_at   exact periodic orbits at the sigma1 of analysis.exact_at (with
 *              exact on: every orbit on its branches there);
 *                                          exact_at.csv (, exact_at_orbits.csv)
 *   events     every method's folds, Neimark-Sacker and other points, and the
 *              fold2p cusps, in one file;                            events.csv
 *   accuracy   every branch method's errors against the exact response
 * and summary.json of all of them.  Files are written to a temporary name and
 * renamed; every CSV starts with a '#' label line naming the method. */
#ifndef CP_ANALYSIS_H
#define CP_ANALYSIS_H

#include <stddef.h>

#include "buf.h"
#include "case.h"
#include "fold2p.h"
#include "sim.h"
#include "slowflow.h"

#define ANALYSIS_MAX_WARN 24
#define ANALYSIS_WARN_LEN 256

/* The methods, in the order they run (rows of analysis_methods[]). */
typedef enum {
  ANALYSIS_MMS = 0,
  ANALYSIS_PAPER34,
  ANALYSIS_CORRECTED,
  ANALYSIS_MODAL,
  ANALYSIS_EXACT,
  ANALYSIS_SWEEPS,
  ANALYSIS_HB,
  ANALYSIS_WIDE,
  ANALYSIS_FOLD2P,
  ANALYSIS_EXACT_AT,
  ANALYSIS_EVENTS,
  ANALYSIS_ACCURACY,
  ANALYSIS_NMETHOD
} analysis_id;

/* Stability of a point: asymptotically stable, neutrally stable, unstable. */
enum { ANALYSIS_STABLE = 1, ANALYSIS_NEUTRAL = 0, ANALYSIS_UNSTABLE = -1, ANALYSIS_UNKNOWN = -2 };

/* A slow-flow time history (u = a, b, theta1, theta2 at tau). */
typedef struct {
  size_t n;             /* samples computed (may stop early: see ok/err) */
  double *tau;          /* n (tau) */
  double *u;            /* n x 4: a, b (1), theta1, theta2 (rad) */
  double *delta, *gamma;/* n: the figures' phases delta = sigma1 tau - theta1, gamma = (sigma1+sigma2) tau - theta1 - theta2 (rad) */
  int ok;               /* 1: the whole window was integrated */
  char err[256];        /* why not, if !ok */
} analysis_history;

/* One branch, ordered along itself (it may fold back in sigma1). */
typedef struct {
  int n;
  double *sigma1;       /* n: detuning p - 1 */
  double *a, *b;        /* n: amplitudes of xi (1) and theta (rad); exact and sweeps: first-harmonic amplitudes */
  int *stable;          /* n: ANALYSIS_STABLE / _NEUTRAL / _UNSTABLE */
  int sign;             /* (34): the quintic's s = s1 s2 (+1, -1); 0 otherwise */
} analysis_branch;

/* A run of one stability class along a branch. */
typedef struct {
  int branch;           /* 0-based */
  int cls;              /* ANALYSIS_STABLE / _NEUTRAL / _UNSTABLE */
  double from, to;      /* sigma1 in branch order (from > to: traversed backwards, past a fold) */
} analysis_interval;

/* A located bifurcation on a branch. */
typedef struct {
  const char *kind;     /* "fold", "hopf", "collision", "Neimark-Sacker", ... (static) */
  int branch;           /* 0-based */
  double sigma1;
  double a, b;          /* state there; NaN if not recorded */
  int before, after;    /* classes either side; ANALYSIS_UNKNOWN if not recorded */
} analysis_event;

/* The periodic orbit at an event (orbit methods), when it was described. */
typedef struct {
  int ok;               /* 1: described */
  double y0[4];         /* state at forcing phase 0 */
  double mult_re[4], mult_im[4]; /* Floquet multipliers */
} analysis_event_orbit;

/* What one method found (branches: steady states, orbits or sweeps). */
typedef struct {
  int done;                   /* computed */
  const char *label;          /* e.g. "paper eq. (34)" (static) */
  double smin, smax;          /* sigma1 range */
  int nbranch;
  analysis_branch *br;        /* nbranch, owned; sweeps: [0] up, [1] down */
  int ninterval;
  analysis_interval *iv;      /* ninterval, owned */
  int nevent;
  analysis_event *ev;         /* nevent, owned */
  analysis_event_orbit *evorb;/* nevent or NULL, owned: the orbit at each event (exact) */
  int nfold, nhopf;           /* folds, and Hopf-type points (for (34): collisions) */
  double peak_a, peak_sigma1; /* largest a on any branch and where */
  int have_gamma;
  double gamma_absmax[4];     /* max |Gamma_k| of (39) over all steady states (slow flows) */
  int have_err;               /* against the exact response (the accuracy row): */
  double err_peak_a;          /*   |peak a - exact peak a| / exact peak a */
  double err_window_a;        /*   largest relative error of a over the window (md_lines_max_relerr) */
  double err_fold;            /*   largest distance of an exact fold to the nearest fold (NaN: exact has none) */
  double slope_peak_a, slope_fold; /*   log-log slopes of the peak-a and fold errors against f over four
                               *   rescaled parameter sets (analysis.accuracy_slopes; NaN: no fit) */
  double slope_f[2];          /*   the largest and smallest f of that fit (0, 0: not attempted) */
  char how[96];               /* what exactly computed the branches, for studies and pages ("harmonic
                               * balance, H = 19 odd harmonics", "shooting + continuation", ...; "" unset) */
} analysis_out;

/* Everything the figures and the report need.  Free with analysis_result_free. */
typedef struct {
  sf_params sf;               /* slow-flow parameters (sigma1 = p - 1 of the case) */
  double eps;                 /* small parameter used for the scalings */
  /* MMS reconstruction at the trajectory's tau */
  size_t n_mms;
  double *mms_tau, *mms_xi, *mms_th; /* n_mms */
  double mms_err_xi, mms_err_th;     /* max |MMS - trajectory| over tau (1, rad); NaN if not computed */
  analysis_history hist[2];          /* slow-flow histories: [SF_PAPER34], [SF_CORRECTED] */
  analysis_out out[ANALYSIS_NMETHOD];
  int hb_H;                   /* harmonics the hb row chose (0: not run) */
  f2p_result fold2p;          /* the fold2p row's curves and cusps (empty: not run) */
  int nwarn;
  char warn[ANALYSIS_MAX_WARN][ANALYSIS_WARN_LEN];
  double seconds;             /* wall time of analysis_run */
} analysis_result;

/* Row flags of the registry. */
enum {
  ANALYSIS_BRANCHES = 1,  /* its branches are steady states/orbits: the stability table and the peaks show it */
  ANALYSIS_OPTIONAL = 2   /* a failure is a warning (the rest of the analysis stands) */
};

struct analysis_ctx;

/* One method of the analysis stage. */
typedef struct {
  analysis_id id;
  const char *key;        /* log and summary.json name */
  const char *label;      /* row label of the report's tables */
  const char *short_label;/* column headings ("(34)") */
  unsigned flags;
  int (*wanted)(const cp_case *c);
  /* fill res->out[id] (and its other fields), write its files; 0 or -1 + err */
  int (*run)(struct analysis_ctx *x, char *err, size_t errsz);
  const char *outputs;    /* the files it writes */
} analysis_method;

extern const analysis_method analysis_methods[ANALYSIS_NMETHOD];

/* Run the analysis of case c.  traj (optional) is the simulated trajectory:
 * the MMS and the slow flows are evaluated at its tau and the MMS is
 * compared with it; without it a tau grid [tau0, tau1] step dtau is used and
 * no error is reported.  outdir (optional) receives the files listed above.
 * Failures of optional methods become warnings; a failure to write a file or
 * of a required method returns -1 + err.  Caller owns res; free with
 * analysis_result_free (also after a failure). */
int analysis_run(const cp_case *c, const cp_traj *traj, const char *outdir, analysis_result *res, char *err,
                 size_t errsz);

/* Release the arrays of a result (accepts NULL and a zeroed result). */
void analysis_result_free(analysis_result *r);

/* "asymptotically stable", "neutrally stable", "unstable", "unknown". */
const char *analysis_class_name(int cls);

/* A method's intervals and events as text, one line a branch or event (the
 * report's tables, summary.json): appended to out.  0 or -1 (out of memory). */
int analysis_intervals_text(const analysis_out *m, cp_str *out);

#endif
