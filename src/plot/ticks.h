/* ticks.h: axis range -> "nice" tick positions and short labels (1-2-5 steps).
 *
 * Pure functions, no cairo: the tick generator is tested on its own over
 * many ranges.  Labels are UTF-8 Pango markup (U+2212 minus, <sup> for
 * powers of ten); a shared exponent and/or offset goes into annot. */
#ifndef CP_PLOT_TICKS_H
#define CP_PLOT_TICKS_H

#define PL_MAX_TICKS 16
#define PL_MAX_MINOR 160
#define PL_LABEL_MAX 48

typedef struct {
  int n;                               /* number of major ticks */
  double v[PL_MAX_TICKS];              /* major tick positions (data units) */
  char label[PL_MAX_TICKS][PL_LABEL_MAX]; /* their labels (Pango markup) */
  int nminor;
  double minor[PL_MAX_MINOR];          /* minor tick positions (data units) */
  double step;                         /* major step (data units; log: decades) */
  int exponent;                        /* shared power of ten of the labels (0: none) */
  double offset;                       /* shared offset subtracted from labels (0: none) */
  char annot[128];                      /* markup for exponent/offset ("" if none) */
} pl_ticks;

/* Ticks for a linear axis on [lo, hi]: 4-10 major ticks on a 1-2-5 step,
 * all inside the range, labels short and distinct.  Returns 0, or -1 when
 * the range is not finite or hi <= lo (t is then emptied). */
int pl_ticks_linear(double lo, double hi, pl_ticks *t);

/* As pl_ticks_linear with at most maxn majors (2 <= maxn <= PL_MAX_TICKS):
 * the layout asks for fewer when labels would collide. */
int pl_ticks_linear_max(double lo, double hi, int maxn, pl_ticks *t);

/* For a count on [lo, hi]: as pl_ticks_linear_max, with fewer majors until
 * the step is a whole number (so every tick is one), and no minor ticks.
 * Returns 0, or -1 on a bad range or when no whole number lies inside. */
int pl_ticks_integer_max(double lo, double hi, int maxn, pl_ticks *t);

/* Ticks for a log axis on [lo, hi], 0 < lo < hi: decades (10^k labels) when
 * the range spans several, 1-2-5 mantissas when it spans about one, linear
 * ticks inside a decade.  Returns 0, or -1 on a bad range. */
int pl_ticks_log(double lo, double hi, pl_ticks *t);

/* Pad a data range for display: a zero or tiny range (constant data) is
 * widened around its value, others grow by frac of their span each side.
 * Non-finite input gives [0, 1].  Always leaves *lo < *hi. */
void pl_range_pad(double *lo, double *hi, double frac);

/* Format v as a short number in Pango markup ("0.02", "2.5×10<sup>−5</sup>",
 * U+2212 minus), using at most sig significant digits. */
void pl_format_number(double v, int sig, char *out, unsigned outsz);

#endif
