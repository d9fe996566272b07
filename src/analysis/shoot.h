/* shoot.h: full equations (6)-(7) + forcing frequency p = 1 + sigma1 -> periodic orbits, Floquet multipliers, exact FRC branches.
 *
 * Time is rescaled by s = p tau so the forcing period is always 2 pi:
 * dy/ds = g(y, s; p) = f(y, tau = s/p)/p with the forcing f cos(s).  The
 * state stays y = (xi, dxi/dtau, th, dth/dtau).  One period of the flow map
 * y0 -> y(2 pi) is integrated with CVODE, alone or together with its
 * variational equations (from model_jac, in the error test): the monodromy
 * matrix M = dy(2 pi)/dy0 and dy(2 pi)/dp.  A periodic orbit solves
 * y(2 pi) - y0 = 0 (Newton, or continuation in sigma1 with cont.h); its
 * Floquet multipliers are the eigenvalues of M. */
#ifndef CP_SHOOT_H
#define CP_SHOOT_H

#include <stddef.h>

#include "cont.h"
#include "model.h"

/* Integration settings. */
typedef struct {
  double rtol, atol;   /* CVODE tolerances (state and variational equations); default 1e-10, 1e-12 */
  long max_steps;      /* CVODE mxstep per period; default 20000 */
  int nsamples;        /* samples per period for harmonics and peak-to-peak (>= 8); default 128 */
  double newton_tol;   /* |y(2 pi) - y0|_inf accepted as periodic; default 1e-9 */
} shoot_opts;

/* One periodic orbit, described. */
typedef struct {
  double sigma1;             /* p - 1 */
  double y0[4];              /* state at s = 0 (forcing phase 0) */
  double mult_re[4], mult_im[4]; /* Floquet multipliers (eigenvalues of M) */
  double M[16];              /* monodromy matrix, row-major */
  double amp_xi, amp_th;     /* first-harmonic amplitudes at frequency p: |c1| of xi, th (1, rad) */
  double phase_xi, phase_th; /* their phases: x ~ amp cos(s - phase) (rad) */
  double ptp_xi, ptp_th;     /* peak-to-peak over the sampled period (1, rad) */
  double mean_th;            /* period mean of th (rad; 0 for symmetric orbits) */
  int stable;                /* 1 all |m| < 1, 0 marginal, -1 unstable */
} shoot_orbit;

/* Layout of cont_branch.aux for shooting branches. */
enum {
  SHOOT_AUX_AMP_XI = 0, SHOOT_AUX_AMP_TH, SHOOT_AUX_PTP_XI, SHOOT_AUX_PTP_TH,
  SHOOT_AUX_PHASE_XI, SHOOT_AUX_PHASE_TH, SHOOT_AUX_MEAN_TH, SHOOT_NAUX
};

/* Opaque integrator (CVODE memory reused between periods). */
typedef struct shooter shooter;

/* Defaults listed in shoot_opts. */
void shoot_opts_default(shoot_opts *o);

/* Create a shooter for parameter set P (P->p ignored: each call gives p)
 * and model.  Caller owns *out; free with shoot_destroy.  Returns 0 or -1 +
 * err naming the failing SUNDIALS call. */
int shoot_create(const cp_params *P, cp_model model, const shoot_opts *o, shooter **out, char *err, size_t errsz);

/* A new shooter with s's parameters, model and options (for another
 * thread: a shooter is not shared between threads).  As shoot_create. */
int shoot_clone(const shooter *s, shooter **out, char *err, size_t errsz);

/* Release a shooter; accepts NULL. */
void shoot_destroy(shooter *s);

/* One period of the flow map at p: y0 -> yT.  With M (16) non-NULL also the
 * monodromy matrix, with dydp (4) non-NULL also dyT/dp (variational equations).
 * With samp (nsamples x 4) non-NULL the state at s = 2 pi k / nsamples,
 * k = 0..nsamples-1.  Returns 0 or -1 + err ("CVode: CV_TOO_MUCH_WORK ..."). */
int shoot_flow(shooter *s, double p, const double y0[4], double yT[4], double *M, double *dydp, double *samp,
               char *err, size_t errsz);

/* Periodic orbit at p by Newton on y(2 pi) - y0 = 0 from the guess y0
 * (updated in place); fills *orb (multipliers, harmonics).  Returns 0 or -1 + err. */
int shoot_orbit_solve(shooter *s, double p, double y0[4], shoot_orbit *orb, char *err, size_t errsz);

/* Periodic orbit at p from a close guess y0 (updated in place) and a guess
 * Mg of its monodromy matrix (a neighbouring orbit's): quasi-Newton on plain
 * periods (Broyden updates of Mg - I) to 1/100 of the Newton tolerance, or
 * as far as the integration's noise lets it below the tolerance, then one period with the variational equations that checks the residual
 * and describes the orbit into *orb (and dy(2 pi)/dp into dydp[4] if not
 * NULL).  Where that iteration does not contract or its end fails the check,
 * shoot_orbit_solve from y0 (dydp then NaN).  Returns 0 or -1 + err. */
int shoot_orbit_refine(shooter *s, double p, double y0[4], const double Mg[16], shoot_orbit *orb, double *dydp,
                       char *err, size_t errsz);

/* Describe the orbit through y0 at p (assumed periodic): monodromy,
 * multipliers, harmonics, peak-to-peak.  Returns 0 or -1 + err. */
int shoot_describe(shooter *s, double p, const double y0[4], shoot_orbit *orb, char *err, size_t errsz);

/* The harmonics and peak-to-peak of the period from y0 at p (not assumed
 * periodic), its end state into yT; no monodromy (orb's M and multipliers
 * zero, stable -2): one period without the variational equations.
 * Returns 0 or -1 + err. */
int shoot_harmonics(shooter *s, double p, const double y0[4], double yT[4], shoot_orbit *orb, char *err,
                    size_t errsz);

/* Initial state of the linear (small-angle, linearised) steady response at p:
 * a good Newton start far from resonance. */
void shoot_linear_guess(const cp_params *P, double p, double y0[4]);

/* The continuation problem for cont.h: x = y0, lam = sigma1, F = y(2 pi) - y0,
 * Jacobian [M - I | dy/dp], test = Floquet multipliers and SHOOT_NAUX aux values.
 * The problem refers to s, which must outlive its use. */
void shoot_problem(shooter *s, cont_problem *pb);

/* Options of the exact frequency response. */
typedef struct {
  double sigma1_min, sigma1_max; /* range of p - 1 */
  double ds0, ds_max;            /* arclength steps (norm of (y0, sigma1)): first, largest */
  int max_points;                /* per branch */
  /* > 0: adaptive steps in shoot_frc_trace: as long as the corrector
   * converges fast and the tangent turns about `turn` (rad) per step, up to
   * ds_max_turn (ds_max is then unused); 0: steps up to ds_max */
  double turn, ds_max_turn;
} shoot_frc_opts;

/* Exact FRC branches (caller owns; free with shoot_frc_free). */
typedef struct {
  int nbranch;
  cont_branch **br;              /* each: lam = sigma1, x = y0, wr/wi = multipliers, aux = SHOOT_AUX_* */
  double seconds;                /* wall time */
  long nperiods;                 /* integrated periods (flow maps) */
} shoot_frc;

/* Defaults: sigma1 in [-0.1, 0.1], ds0 2e-3, ds_max 1e-2, 4000 points, turn 0.1 rad, ds_max_turn 0.1. */
void shoot_frc_opts_default(shoot_frc_opts *o);

/* Trace the periodic orbits over [sigma1_min, sigma1_max] through folds:
 * start at sigma1_min from the linear response (Newton), continue upwards;
 * if that branch does not end at sigma1_max on the small-amplitude state
 * found there from the linear response, trace a second branch from
 * sigma1_max downwards.  Returns 0 or -1 + err. */
int shoot_frc_trace(shooter *s, const shoot_frc_opts *o, shoot_frc *out, char *err, size_t errsz);

/* Release the branches of out (accepts an empty result). */
void shoot_frc_free(shoot_frc *out);

/* Periods integrated so far by this shooter (for benchmarks). */
long shoot_nperiods(const shooter *s);

/* Of them, periods with the variational equations of a symmetric orbit
 * (y(s + pi) = -y(s)) taken from its first half (the monodromy matrix of the
 * corrector, shoot_describe and shoot_orbit_refine; shoot_flow integrates
 * whole periods). */
long shoot_nhalf(const shooter *s);

/* The shooter's parameter set (its p is that of the last call). */
const cp_params *shoot_params(const shooter *s);

#endif
