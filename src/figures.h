/* figures.h: trajectories, slow flows and response branches (plain arrays)
 * -> the paper's figure types as PNG/SVG/PDF, each with its data as CSV.
 *
 * Every function writes <outbase>.<fmt> for each format asked for and
 * <outbase>.csv holding exactly the plotted data under a header row.  No
 * SUNDIALS types and no case parsing here: callers pass arrays.  Labels are
 * Pango markup ("<i>ω</i><sub>1</sub> = 2.5 s<sup>−1</sup>"); the CSV gets
 * them as plain UTF-8. */
#ifndef CP_FIGURES_H
#define CP_FIGURES_H

#include <stddef.h>

#include "plot.h"

/* Options common to all figure types. */
typedef struct {
  unsigned formats;    /* PL_PNG | PL_SVG | PL_PDF */
  double width_mm;     /* 0: the figure type's default (double column) */
  double height_mm;    /* 0: from the figure type's aspect ratio */
  double font_pt;      /* base font size; 0: 8 pt */
  double dpi;          /* PNG resolution; 0: 300 */
  pl_palette palette;  /* Paul Tol bright (default) or vibrant */
  int grid;            /* light grid at the major ticks */
} fig_opts;

/* Defaults: png+svg+pdf, double column, 8 pt, 300 dpi, bright, no grid. */
void fig_opts_default(fig_opts *o);

/* Fill o from the case file's figure options: formats list, width_mm,
 * height_mm, font_pt, dpi (0 keeps the default).  Returns 0 or -1 + err. */
int fig_opts_from(const char *formats, double width_mm, double height_mm, double font_pt,
                  double dpi, fig_opts *o, char *err, size_t errsz);

/* One case of a time history. */
typedef struct {
  const char *label;       /* legend markup */
  size_t n;                /* samples */
  const double *tau;       /* n: dimensionless time tau = omega1 t */
  const double *xi;        /* n: cart displacement xi = X/l */
  const double *theta;     /* n: link angle theta (rad) */
} fig_th_case;

/* Time histories, the paper's Figs 2-5: cases overlaid in a 2 x 2 grid,
 * (a) xi on tau in [0,w1], (b) xi on [0,w2], (c) theta on [0,w1], (d) theta
 * on [0,w2] (w <= 0: 100 and 200).  Returns 0 or -1 + err. */
int fig_time_history(const fig_th_case *c, int ncase, double w1, double w2, const fig_opts *o,
                     const char *outbase, char *err, size_t errsz);

typedef enum {
  FIG_MOD_AMPLITUDES = 1, /* a(tau), b(tau): Figs 6, 8 */
  FIG_MOD_PHASES = 2,     /* delta(tau), gamma(tau): Figs 7, 9 */
  FIG_MOD_BOTH = 3        /* 2 x 2: a, b, delta, gamma */
} fig_mod_kind;

/* One case of a slow-flow (modulation equation) solution. */
typedef struct {
  const char *label;
  size_t n;
  const double *tau;            /* n */
  const double *a, *b;          /* n: amplitudes of xi and theta (NULL if not plotted) */
  const double *delta, *gamma;  /* n: phases (rad; NULL if not plotted) */
} fig_mod_case;

/* Amplitudes and/or phases against tau for several cases; flow names the
 * slow flow in the title ("paper eq. (34)" or "corrected slow flow").
 * Returns 0 or -1 + err. */
int fig_modulation(const fig_mod_case *c, int ncase, fig_mod_kind kind, const char *flow,
                   const fig_opts *o, const char *outbase, char *err, size_t errsz);

/* One response branch: an ordered series (folds kept, never sorted). */
typedef struct {
  size_t n;
  const double *sigma1;         /* n: detuning, p = 1 + sigma1 */
  const double *a, *b;          /* n: amplitudes of xi and theta */
  const unsigned char *stable;  /* n: 1 not unstable (solid), 0 unstable (dashed); NULL: all 1 */
} fig_branch;

/* A bifurcation marked on a response: a fold (x) or a Neimark-Sacker point
 * (diamond; a Hopf point of a slow flow is one of the orbit it averages). */
typedef enum { FIG_EV_FOLD = 0, FIG_EV_NS = 1 } fig_event_kind;

typedef struct {
  fig_event_kind kind;
  int exact;                    /* 1: of the exact response, 0: of the slow flow */
  double sigma1, a, b;          /* where (NaN a or b: not drawn in that panel) */
} fig_event;

/* One case of a frequency response. */
typedef struct {
  const char *label;
  int nbranch;
  const fig_branch *branch;     /* slow-flow steady states */
  int nexact;
  const fig_branch *exact;      /* full-equation periodic responses (may be 0) */
  int nvline;
  const double *vline;          /* sigma1 of the linear natural frequencies */
  const char *const *vline_label; /* nvline labels (markup) or NULL */
  int nevent;
  const fig_event *event;       /* folds and NS points of either curve (may be 0) */
  int nsweep;
  const fig_branch *sweep;      /* time sweeps in their order: [0] up, [1] down (may be 0); stable = settled */
} fig_frc_case;

/* Frequency response a(sigma1), b(sigma1) in two panels: stable solid,
 * unstable dashed (slow flow thick, exact response thin with open circles),
 * folds (x) and Neimark-Sacker points (diamonds) in their curve's colour,
 * the time sweeps as markers (filled where settled, open where not) with an
 * arrow at each jump, marker lines at the linear natural
 * frequencies (one label per distinct frequency, placed clear of the other
 * labels and the curves).  The legend row above the panels says what each
 * style means.  The CSV has a row per plotted point, its curve slow_flow,
 * exact, sweep_up, sweep_down, or for an event slow_flow_fold, slow_flow_ns,
 * exact_fold, exact_ns (branch 0, stable -1).  Returns 0 or -1 + err. */
int fig_frc(const fig_frc_case *c, int ncase, const char *flow, const fig_opts *o,
            const char *outbase, char *err, size_t errsz);

/* The colour fig_frc draws case i's events in: that of the curve they lie
 * on (exact: its exact response, else its slow flow). */
pl_rgb fig_frc_event_color(const fig_opts *o, const fig_frc_case *c, int ncase, int i, int exact);

/* MMS reconstruction against the exact (numerical) solution on one grid. */
typedef struct {
  const char *label;            /* title markup (case and MMS order) */
  size_t n;
  const double *tau;            /* n */
  const double *xi_exact, *xi_mms;         /* n */
  const double *theta_exact, *theta_mms;   /* n, or both NULL */
} fig_compare_data;

/* Exact vs MMS above, their difference below (log_diff: |MMS - exact| on a
 * log axis; else the signed difference).  Returns 0 or -1 + err. */
int fig_compare(const fig_compare_data *d, int log_diff, const fig_opts *o, const char *outbase,
                char *err, size_t errsz);

#endif
