/* analysis_int.h: what the analysis methods share (analysis.c, methods.c):
 * the context a method's run function gets, warnings, output files, branch
 * helpers.  Not used outside the analysis stage. */
#ifndef CP_ANALYSIS_INT_H
#define CP_ANALYSIS_INT_H

#include <stdio.h>

#include "analysis.h"
#include "fs.h"
#include "shoot.h"
#include "steady.h"

/* What a method's run function gets. */
typedef struct analysis_ctx {
  const cp_case *c;
  const cp_traj *traj;      /* the simulated trajectory, or NULL */
  const double *tau;        /* n: the tau samples (the trajectory's, else a grid) */
  size_t n;
  const char *outdir;       /* where files go, or NULL: none */
  analysis_result *res;
} analysis_ctx;

/* Add a warning to the result (and the log). */
void analysis_warn(analysis_result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* An output file of outdir, written to a temporary name (fs.h). */
typedef struct {
  cp_ofile o;
  FILE *fp;
} analysis_file;
int analysis_file_open(analysis_file *f, const char *dir, const char *name, char *err, size_t errsz);

/* The steady_*.csv column off_grid: 1 when sigma1 is not exactly one of the
 * case's sigma1_points grid values (a bisected fold, a continuation point). */
int analysis_off_grid(const cp_analysis_opts *a, double sigma1);
int analysis_file_commit(analysis_file *f, char *err, size_t errsz);
/* analysis_file_open, then the '#' label line (fmt, ...) and the header
 * line; the file's stream, or NULL + err (outputs.c). */
FILE *analysis_csv_open(analysis_file *f, const char *dir, const char *name, const char *header, char *err,
                        size_t errsz, const char *fmt, ...) __attribute__((format(printf, 7, 8)));

/* n points of a branch (all arrays; freed by analysis_result_free). */
int analysis_branch_alloc(analysis_branch *b, int n);

/* Room for nbranch branches in m (zeroed). */
int analysis_out_branches(analysis_out *m, int nbranch);

/* Fill m from a steady-state diagram: branches, intervals, events, peaks, Gamma maxima. */
int analysis_out_from_diagram(analysis_out *m, const st_diagram *d);

/* Fill m's intervals from its branches (a class boundary at the next point,
 * or at an event located there) and its peak.  ev_index[e]: the point index
 * event e lies at (-1 unknown), for nevent events already in m. */
int analysis_out_finish(analysis_out *m, const int *ev_index);

/* "full (6)-(7)" / "small-angle (8)-(9)": the integrated model, in CSV label lines. */
const char *analysis_model_name(const cp_case *c);

/* The run functions of the registry's rows (methods.c). */
int analysis_run_mms(analysis_ctx *x, char *err, size_t errsz);
int analysis_run_paper34(analysis_ctx *x, char *err, size_t errsz);
int analysis_run_corrected(analysis_ctx *x, char *err, size_t errsz);
int analysis_run_exact(analysis_ctx *x, char *err, size_t errsz);
int analysis_run_sweeps(analysis_ctx *x, char *err, size_t errsz);
/* Fill m from periodic-orbit branches (shooting or harmonic balance: lam =
 * sigma1, SHOOT_AUX_* amplitudes, Floquet stability): branches, events
 * (amps, if given, fills an event's amplitudes from its state), intervals and
 * peak.  0 or -1 (out of memory).  In hb_run.c. */
int analysis_out_from_orbits(analysis_out *m, const shoot_frc *fr, int (*amps)(void *, const double *, double *, double *),
                             void *user);
/* harmonic balance and the two-parameter curves (hb_run.c) */
int analysis_run_hb(analysis_ctx *x, char *err, size_t errsz);
int analysis_run_fold2p(analysis_ctx *x, char *err, size_t errsz);
/* the exact response over both coupled modes (wide.c); its window: 1 and
 * [*lo, *hi], or 0 when the row has nothing to add (the case's window
 * holds both linear frequencies, or they are not defined) */
int analysis_run_wide(analysis_ctx *x, char *err, size_t errsz);
/* first-harmonic amplitudes of the harmonic-balance orbit X (user: its hb),
 * analysis_out_from_orbits' amps for hb rows (hb_run.c) */
int hb_event_amps(void *user, const double *X, double *a, double *b);
int analysis_wide_window(const cp_case *c, double *lo, double *hi);
int analysis_run_modal(analysis_ctx *x, char *err, size_t errsz);    /* modal_run.c */
int analysis_run_accuracy(analysis_ctx *x, char *err, size_t errsz); /* modal_run.c */
/* exact orbits at analysis.exact_at, events.csv (outputs.c) */
int analysis_run_exact_at(analysis_ctx *x, char *err, size_t errsz);
int analysis_run_events(analysis_ctx *x, char *err, size_t errsz);
/* The exact row's part of exact_at: the orbits at analysis.exact_at on the
 * branches of fr (all coexisting ones), traced by s; exact_at.csv. */
int analysis_exact_at_write(analysis_ctx *x, shooter *s, const shoot_frc *fr, char *err, size_t errsz);
/* m->evorb for the events of m, which analysis_out_from_orbits made from
 * fr: the orbit at each located event described by describe (amplitudes
 * into the event too).  0 or -1 (out of memory); an orbit describe fails
 * on keeps ok = 0 (outputs.c). */
int analysis_events_describe(analysis_out *m, const shoot_frc *fr,
                             int (*describe)(void *, double p, const double *x, shoot_orbit *orb), void *user);
/* The same for harmonic-balance branches traced with h (hb_describe). */
struct hb;
int analysis_hb_events_describe(analysis_out *m, const shoot_frc *fr, struct hb *h);
/* The case's shooting options (analysis.shoot_*). */
void analysis_shoot_opts(const cp_case *c, shoot_opts *o);

#endif
