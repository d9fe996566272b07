/* modal.h: dimensionless parameters -> normal modes of the coupled linear system,
 * the averaged slow flow of one resonant mode, all its steady states, backbone,
 * folds and stability (docs/theory.md §8).
 *
 * The equations (6)-(7) (or (8)-(9)) in Lagrangian form (row 2 divided by alpha)
 *   M0 q'' + D q' + S q = F cos(p tau) + N(q, q', q''),   q = (xi, theta),
 *   M0 = [1, mu; mu, 1/alpha],  S = diag(1, K^2/alpha),  D = diag(c1, c2/alpha),
 *   F = f (1, 1),
 * with N the cubic remainder of cos theta, sin theta, theta'^2 sin theta and of
 * the forcing's cos theta.  The normal modes Phi (S phi = w^2 M0 phi,
 * Phi^T M0 Phi = I) diagonalise the undamped linear part at the *coupled*
 * frequencies w_a < w_b, whatever mu alpha is (3/2 for every physical set).
 *
 * First-order averaging for primary resonance p ~ w_r of mode r: with
 * q = Re(Q e^{i p tau}), Q = Phi_r w + Phi_s w_s, the other mode s slaved to its
 * forced linear response w_s = z0 + z1 w (damping coupling kept), and the
 * cubic terms averaged over the period with both modes' harmonics (the cross
 * terms kept), the slow flow is
 *   w' = (i / (2p)) E(w, conj w),
 *   E = e0 + e1 w + e2 conj(w) + e3 w^2 + e4 |w|^2 + e5 |w|^2 w,
 * complex coefficients in closed form (md_coef).  Its steady states E = 0 are
 * the roots of one complex quintic (md_states), so none is missed.
 *
 * Pure functions, no SUNDIALS: only LAPACK through linalg.h. */
#ifndef CP_MODAL_H
#define CP_MODAL_H

#include <complex.h>
#include <stddef.h>

#include "model.h"

/* Normal modes of the linearised undamped system (units of omega1). */
typedef struct {
  double w[2];       /* natural frequencies w_a < w_b */
  double phi[2][2];  /* phi[k] = (xi, theta) components of mode k, phi^T M0 phi = 1, theta component > 0 */
  double damp[2][2]; /* modal damping Phi^T D Phi */
  double g[2];       /* modal forcing per unit f: Phi^T (1, 1) */
} md_modes;

/* Modes of P.  Returns 0, or -1 + err (mass matrix singular, no oscillation). */
int md_modes_compute(const cp_params *P, md_modes *m, char *err, size_t errsz);

/* The cubic remainder N (Lagrangian form, truncated at third order) at
 * position q, velocity v, acceleration acc and forcing value fc = f cos(p tau):
 * full model N1 = mu (th^2 th''/2 + th'^2 th),
 *            N2 = mu th^2 xi''/2 + (K^2/alpha) th^3/6 - fc th^2/2;
 * small-angle N1 = mu th'^2 th, N2 = 0. */
void md_cubic_phys(const cp_params *P, cp_model model, const double q[2], const double v[2],
                   const double acc[2], double fc, double N[2]);

/* A resonant-mode problem: the parameters, the model, the modes, which mode. */
typedef struct {
  cp_params par;     /* p ignored: every call gives p */
  cp_model model;
  md_modes modes;
  int r;             /* resonant mode: 0 (a, lower) or 1 (b, upper) */
  int two_mode;      /* 1 (md_system_init's default): steady states solve both modes' averaged
                      * equations (md_E2), the slaved reduction's roots only as starting points;
                      * 0: the slaved reduction E(w) = 0 alone */
} md_system;

/* Prepare: modes, resonant mode r.  Returns 0 or -1 + err. */
int md_system_init(md_system *s, const cp_params *P, cp_model model, int r, char *err, size_t errsz);

/* The mode whose frequency lies nearest to the forcing window [p_lo, p_hi]. */
int md_nearest_mode(const md_modes *m, double p_lo, double p_hi);

/* Coefficients of E at forcing frequency p (monomials 1, w, conj w, w^2, |w|^2, |w|^2 w)
 * and the slaved mode's linear response w_s = z0 + z1 w. */
typedef struct {
  double p;
  double complex e[6];     /* E's coefficients */
  double complex z0, z1;   /* slaved mode */
  double complex Ds;       /* its linear operator w_s^2 - p^2 + i p d_ss */
  double complex n[2][6];  /* first harmonics of N1, N2 (md_cubic_phys) on the same monomials */
} md_coef;

void md_coef_at(const md_system *s, double p, md_coef *c);

/* E(w) and its derivatives dE/dw, dE/d(conj w). */
double complex md_E(const md_coef *c, double complex w);
void md_dE(const md_coef *c, double complex w, double complex *Ew, double complex *Ewb);

/* Both modes' averaged first-harmonic equations at p (docs/theory.md §8, "both
 * modes"): with Q = Phi_r w + Phi_s v and Nhat the first harmonics of the cubic
 * remainder on it (every cross term of the two modes),
 *   E[0] = (w_r^2 - p^2 + i p d_rr) w + i p d_rs v - f g_r - Phi_r^T Nhat,
 *   E[1] = (w_s^2 - p^2 + i p d_ss) v + i p d_sr w - f g_s - Phi_s^T Nhat;
 * scale[2] (optional): the sums of the terms' moduli. */
void md_E2(const md_system *s, double p, double complex w, double complex v, double complex E[2], double scale[2]);

/* The 4x4 real Jacobian of (Re E0, Im E0, Re E1, Im E1) in (Re w, Im w, Re v,
 * Im v), by central differences (E2 is a cubic polynomial: the difference error
 * is h^2 times its third derivatives, far below what Newton and the stability
 * test need). */
void md_E2_jac(const md_system *s, double p, double complex w, double complex v, double J[16]);

/* Newton on md_E2 = 0 from (w, v) (updated).  J (optional) receives the 4x4
 * real Jacobian of (Re E0, Im E0, Re E1, Im E1) in (Re w, Im w, Re v, Im v).
 * Returns 0 when |E| <= 1e-12 of the terms' size, -1 otherwise. */
int md_polish2(const md_system *s, double p, double complex *w, double complex *v, double J[16]);

/* Slow flow w' = (i/(2p)) E in real coordinates x = (Re w, Im w): rates dx and,
 * if J non-NULL, the 2x2 Jacobian (row-major). */
void md_rhs(const md_coef *c, const double x[2], double dx[2], double J[4]);

/* Internal-resonance warnings: w_b near 3 w_a (one-to-three) and w_a near w_b
 * (one-to-one), each with |ratio - n| / n below thresh; also p_lo..p_hi
 * reaching the other mode.  Writes up to maxw lines of wlen chars; returns the count. */
int md_warnings(const md_system *s, double p_lo, double p_hi, double thresh, char *warn, size_t wlen, int maxw);

/* Stability class of a slow-flow steady state. */
typedef enum { MD_STABLE = 0, MD_NEUTRAL = 1, MD_UNSTABLE = 2 } md_class;
const char *md_class_name(md_class k);

/* One steady state of the averaged flow, with what a user reads off it. */
typedef struct {
  double sigma1;            /* p - 1 */
  double complex w;         /* resonant modal amplitude (complex) */
  double complex ws;        /* the other mode's (two_mode: solved with w; else the slaved response) */
  int two_mode;             /* 1: (w, ws) solve md_E2 = 0; 0: w solves the slaved E = 0 */
  double amp_mode;          /* |w| */
  double amp_xi, amp_th;    /* first-harmonic amplitudes of xi and theta (slaved mode and its cubic response included) */
  double phase_xi, phase_th;/* x ~ amp cos(p tau - phase) (rad), as shoot.h */
  double trace, det;        /* of the 2x2 slow-flow Jacobian */
  double eig_re[2], eig_im[2];
  double resid;             /* |E| / (sum of the terms' moduli); two_mode: the larger of md_E2's */
  md_class cls;
  int fold;                 /* 1: a located fold (det = 0) */
  int valid;                /* amp_th <= MD_THETA_MAX: inside the cubic truncation's range */
} md_state;

/* Largest theta amplitude (rad) at which the cubic truncation of sin theta and
 * cos theta is trusted (relative error of sin theta there: 1/120 ~ 0.8 %);
 * states beyond are kept but flagged (valid = 0) and left out of peaks. */
#define MD_THETA_MAX 1.0

/* All steady states at p: roots of the complex quintic obtained by eliminating
 * conj w (the real 10x10 embedding of its companion matrix, LAPACK), each
 * polished by Newton on the real 2x2 system, duplicates merged, described.
 * out needs room for 5 (MD_MAX_STATES); *n receives the count, sorted by
 * |w|.  Returns 0, or -1 + err (degenerate polynomial). */
#define MD_MAX_STATES 5
int md_states(const md_system *s, double p, md_state *out, int *n, char *err, size_t errsz);

/* Fill amplitudes, phases, Jacobian, eigenvalues, class and residual of st
 * from st->w at p = 1 + st->sigma1. */
void md_describe(const md_system *s, md_state *st);

/* Backbone (free undamped oscillation of mode r alone) at modal amplitude a:
 * frequency p and the amplitudes of xi and theta.  Returns 0, or -1 where the
 * backbone does not exist (frequency squared <= 0). */
int md_backbone(const md_system *s, double a, double *p, double *amp_xi, double *amp_th);

/* An event on a branch. */
typedef enum { MD_EV_FOLD = 0, MD_EV_HOPF = 1 } md_event_kind;
typedef struct {
  md_event_kind kind;
  int branch, index;        /* near pt[index] of that branch */
  double sigma1;
  md_state st;
} md_event;

/* One branch: points ordered along the curve (it may fold back in sigma1). */
typedef struct {
  size_t n, cap;
  md_state *pt;
} md_branch;

/* All branches of the averaged flow of one mode over [smin, smax]. */
typedef struct {
  md_system sys;
  double smin, smax;
  size_t nbranch, capb;
  md_branch *br;
  size_t nevent, cape;
  md_event *ev;
  int max_count;            /* most states at one sigma1 */
} md_diagram;

/* Steady-state branches over npts sigma1 values in [smin, smax] (p = 1 + sigma1):
 * all roots at each grid value; an interval whose root count changes is
 * bisected to the fold (to 1e-10 in sigma1) and the merging pair joined there,
 * so every branch is one ordered series through its folds.  Hopf points (trace
 * through 0 with det > 0) located by bisection.  Free with md_diagram_free.
 * Returns 0 or -1 + err. */
int md_diagram_trace(const md_system *s, double smin, double smax, int npts, md_diagram *d, char *err,
                     size_t errsz);
void md_diagram_free(md_diagram *d);

/* The branches of both modes' averaged equations md_E2 = 0 over [smin, smax]
 * (src/analysis/modal_two.c): pseudo-arclength continuation (cont.h) in
 * (w, v, sigma1) through folds, the fold and Hopf points located by the
 * engine; the states from md_states (the slaved reduction's quintic roots,
 * each polished on both modes) at npts grid values are the starting points
 * and the completeness certificate (each must lie on a traced branch, else
 * a branch is traced from it).  Stability: the slow flow of w with v
 * following quasi-statically (md_describe).  Free with md_diagram_free. */
int md_diagram_trace2(const md_system *s, double smin, double smax, int npts, md_diagram *d, char *err,
                      size_t errsz);

/* md_diagram_trace2 when s->two_mode, else md_diagram_trace (the slaved reduction). */
int md_trace(const md_system *s, double smin, double smax, int npts, md_diagram *d, char *err, size_t errsz);

/* Largest amp_xi (which = 0) or amp_th (which = 1) over the valid states of all branches, and its sigma1. */
double md_diagram_peak(const md_diagram *d, int which, double *sigma1);

/* ---- comparing frequency responses (any method against a reference) ---- */

/* One plotted curve: n points (sigma1, amplitude), ordered along the curve. */
typedef struct {
  size_t n;
  const double *sigma1, *amp;
} md_line;

/* Largest amplitude over the lines, and where (sigma1). */
double md_lines_peak(const md_line *L, int nl, double *at);

/* Largest relative amplitude error of the lines m against the reference lines
 * ref: at each reference point (sigma1, A), the nearest amplitude among the
 * m-lines' crossings of sigma1 (linear interpolation), |A_m - A| / A; a
 * reference point that no m-line crosses counts as error 1.  *at (optional)
 * receives the sigma1 of the largest error. */
double md_lines_max_relerr(const md_line *m, int nm, const md_line *ref, int nref, double *at);

/* Largest over the reference folds of the distance to the nearest method fold
 * (INFINITY if the method has none while the reference has some, 0 if neither). */
double md_fold_error(const double *fm, int nfm, const double *fref, int nfref);

/* The next run of valid states of B at or after *i: [*i, *j), returns 1; 0 when none is left. */
int md_next_run(const md_branch *B, size_t *i, size_t *j);

/* The modal diagram's valid states as lines of amp_xi (which = 0) or amp_th (1),
 * one line per run of valid points: arrays allocated into *buf (free with
 * free()), at most maxl lines into L, count returned (-1: out of memory). */
int md_diagram_lines(const md_diagram *d, int which, md_line *L, int maxl, double **buf);

#endif
