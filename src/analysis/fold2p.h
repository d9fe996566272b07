/* fold2p.h: folds and Neimark-Sacker points of a harmonic-balance frequency response + a second parameter -> their curves in (sigma1, q), cusps, CSV.
 *
 * Fold curves: a minimally augmented system on harmonic balance.  The
 * unknowns are the orbit's coefficients X and sigma1, the continuation
 * parameter is q (f, c1, c2, K, mu or alpha); the equations are R(X; sigma1,
 * q) = 0 and g = 0, where g is the last component of the solution of the
 * bordered system [[R_X, b], [c^T, 0]] (v, g) = (0, 1): g vanishes exactly
 * where R_X is singular, i.e. at a fold of the response in sigma1.  Its
 * gradient is -w^T (R_X)_z v (w from the transposed system), by central
 * differences of R_X along v.  The borders b, c are the left and right null
 * vectors of R_X, refreshed at every accepted point.  A cusp is where the
 * curve turns in q and in sigma1 at once (two folds meet and vanish).
 *
 * Neimark-Sacker curves: the scalar Re prod_{i<j}(m_i m_j - 1) of the
 * Floquet multipliers (zero when a pair lies on the unit circle) as a
 * function of (sigma1, q), the orbit solved by harmonic balance at each
 * evaluation (the orbit is regular there, R_X invertible).  A point where the
 * critical pair is real (m, 1/m) is a neutral saddle, not a bifurcation, and
 * is flagged; the curve usually turns into one where it meets a fold curve.
 * Theory: docs/theory.md §10. */
#ifndef CP_FOLD2P_H
#define CP_FOLD2P_H

#include <stddef.h>

#include "cont.h"
#include "hb.h"
#include "shoot.h"

/* The second parameter. */
typedef enum { F2P_F = 0, F2P_C1, F2P_C2, F2P_K, F2P_MU, F2P_ALPHA, F2P_NPARAM } f2p_param;

/* "f", "c1", "c2", "K", "mu", "alpha". */
const char *f2p_param_name(f2p_param q);

/* The parameter named s (as f2p_param_name); 0, or -1 if unknown. */
int f2p_param_parse(const char *s, f2p_param *out);

/* Value of q in P / P with q set to v. */
double f2p_get(const cp_params *P, f2p_param q);
void f2p_set(cp_params *P, f2p_param q, double v);

/* Tracing settings; fill with f2p_opts_default, then set q_min, q_max. */
typedef struct {
  double q_min, q_max;            /* the curves stop on leaving [q_min, q_max] */
  double sigma1_min, sigma1_max;  /* ... or this sigma1 window (where the step then fails) */
  double ds_max;                  /* arclength step in (X, sigma1, q / q_scale) */
  double q_scale;                 /* q per unit arclength; 0: 5 |q| at the start (ds_max moves q by 5 %) */
  int max_points;                 /* per curve */
  double tail_max;                /* a curve ends where |c_H| / |c_1| of its orbit exceeds this */
} f2p_opts;

/* Defaults: q and sigma1 unbounded (set q_min, q_max), ds_max 1e-2,
 * q_scale 0, 600 points per curve, tail_max 1e-5. */
void f2p_opts_default(f2p_opts *o);

typedef enum { F2P_FOLD = 0, F2P_NS = 1 } f2p_kind;

/* One curve, points ordered along it. */
typedef struct {
  f2p_kind kind;
  f2p_param param;
  int np;
  double *sigma1, *q;             /* np: the two parameters */
  double *amp_xi, *amp_th;        /* np: first-harmonic amplitudes of the critical orbit */
  double *angle;                  /* np: NS: argument of the critical pair (rad); fold: 0 */
  int *neutral;                   /* np: NS curves: 1 where the critical pair is real (neutral saddle) */
  cont_stop stop[2];              /* why each end stopped */
  cont_branch *br;                /* the continued branch (fold: x = (X, sigma1); NS: x = sigma1, aux
                                   * F2P_AUX_X.. = X), lam = q; for f2p_crossings */
} f2p_curve;

/* A cusp of a fold curve (two folds merge). */
typedef struct {
  double sigma1, q, amp_xi, amp_th;
  int curve;                      /* index into f2p_result.c */
} f2p_cusp;

/* All curves of one response. */
typedef struct {
  f2p_param param;
  int ncurve;
  f2p_curve *c;
  int ncusp;
  f2p_cusp *cusp;
  size_t cuspcap;                 /* allocated cusp entries */
  double seconds;                 /* wall time */
} f2p_result;

/* Trace the fold curve through the fold event ev of an FRC branch of h (ev->x
 * = X, ev->lam = sigma1) in both directions; h's parameters give q's start
 * value and are restored on return.  Cusps found on it are appended to res
 * (may be NULL).  Caller owns *out (free with f2p_curve_free).  0 or -1 + err. */
int fold2p_trace(hb *h, f2p_param q, const cont_event *ev, const f2p_opts *o, f2p_curve *out, f2p_result *res,
                 int curve_index, char *err, size_t errsz);

/* The Neimark-Sacker curve through the NS event ev, likewise. */
int ns2p_trace(hb *h, f2p_param q, const cont_event *ev, const f2p_opts *o, f2p_curve *out, char *err,
               size_t errsz);

/* Every fold and NS event of the branches of fr (traced with h) continued in
 * q; an event already on a traced curve (both folds of one hysteresis loop
 * lie on the fold curve through its cusp) is not traced again.  Caller owns
 * out; free with f2p_free.  0 or -1 + err. */
int fold2p_all(hb *h, const shoot_frc *fr, f2p_param q, const f2p_opts *o, f2p_result *out, char *err,
               size_t errsz);

/* Where curve c crosses q = qv: each crossing of its points refined by
 * Newton on the curve's own system at q fixed to qv (h: the workspace that
 * traced it).  Up to max sigma1 values into sigma1; returns the count or -1
 * + err. */
int f2p_crossings(hb *h, const f2p_curve *c, double qv, double *sigma1, int max, char *err, size_t errsz);

void f2p_curve_free(f2p_curve *c);
void f2p_free(f2p_result *r);

/* folds_2p.csv (fold curves, then cusp rows) or ns_2p.csv (NS curves) in
 * dir, written atomically, every number %.17g.  Columns: curve, kind
 * ("fold", "cusp", "ns", "neutral_saddle"), sigma1, <q name>, amp_xi,
 * amp_theta, angle.  0 or -1 + err. */
int fold2p_write_csv(const f2p_result *r, f2p_kind kind, const char *dir, char *err, size_t errsz);

#endif
