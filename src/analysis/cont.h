/* cont.h: F(x, lambda) = 0 -> solution branches (pseudo-arclength continuation).
 *
 * One engine for every branch in cartpend: slow-flow equilibria (frc.h) and
 * periodic orbits of the full equations (shoot.h).  The caller supplies the
 * residual F: R^n x R -> R^n, optionally its Jacobian [F_x | F_lambda]
 * (forward differences otherwise) and a "test" callback returning the
 * eigenvalues (continuous spectrum: equilibria) or multipliers (discrete
 * spectrum: fixed points of a map) at a solution.  The engine steps along the
 * curve with a tangent predictor and a bordered Newton corrector, adapts the
 * step, detects and locates folds (the lambda-component of the tangent
 * changes sign) and stability changes (real eigenvalue through 0 /
 * multiplier through +1 without a fold = branch point; complex pair through
 * the imaginary axis = Hopf; through the unit circle = Neimark-Sacker;
 * multiplier through -1 = period doubling), and returns the branch as ordered
 * points plus a list of events. */
#ifndef CP_CONT_H
#define CP_CONT_H

#include <stddef.h>

/* F(x, lam) -> Fx[n].  Returns 0, or nonzero when F cannot be evaluated
 * there (the engine then shortens the step). */
typedef int (*cont_res_fn)(void *user, const double *x, double lam, double *F);

/* Jacobian [F_x | F_lambda] at (x, lam): n x (n+1), row-major
 * (J[i*(n+1)+j] = dF_i/dx_j, J[i*(n+1)+n] = dF_i/dlam).  The residual at the
 * same point may be written to F (n values) when cheap, else F is left alone
 * and the engine calls res.  Returns 0 or nonzero (as res). */
typedef int (*cont_jac_fn)(void *user, const double *x, double lam, double *J, double *F, int *F_written);

/* Spectrum at a solution point: eigenvalues or multipliers into wr[neig],
 * wi[neig]; optional per-point auxiliary outputs into aux[naux] (e.g.
 * harmonic amplitudes).  Returns 0 or nonzero. */
typedef int (*cont_test_fn)(void *user, const double *x, double lam, double *wr, double *wi, double *aux);

typedef enum {
  CONT_SPEC_NONE = 0,       /* no stability information */
  CONT_SPEC_EIGEN = 1,      /* eigenvalues: stable when every Re < -tol */
  CONT_SPEC_FLOQUET = 2     /* multipliers: stable when every |m| < 1 - tol */
} cont_spectrum;

/* The problem: dimensions and callbacks. */
typedef struct {
  int n;                    /* state dimension */
  cont_res_fn res;          /* required */
  cont_jac_fn jac;          /* NULL: forward differences of res */
  cont_test_fn test;        /* NULL: no stability or aux data */
  cont_spectrum spectrum;   /* meaning of the test's output */
  int neig;                 /* values test writes to wr, wi (<= n typical) */
  int naux;                 /* values test writes to aux */
  void *user;               /* passed to every callback */
} cont_problem;

/* Engine settings; fill with cont_opts_default, then override. */
typedef struct {
  double ds0;               /* initial arclength step (units of the (x, lam) norm) */
  double ds_min, ds_max;    /* step bounds; below ds_min the branch stops (failure) */
  double lam_min, lam_max;  /* the branch stops on leaving [lam_min, lam_max]; the last point lies on the bound */
  int max_points;           /* hard cap on stored points */
  int dir;                  /* +1: start towards increasing lam, -1: decreasing, 0: both ways, joined */
  int newton_max;           /* corrector iterations per step */
  int newton_fast;          /* converged in <= this many: grow the step */
  double tol;               /* corrector: ||F||_inf <= tol and ||dx||_inf <= tol (1 + ||x||_inf) */
  double max_turn;          /* max angle between successive tangents (rad); larger: halve the step */
  double fd_rel;            /* forward-difference step (relative) when jac == NULL */
  double lam_weight;        /* weight of lam in the arclength norm (1: plain Euclidean) */
  double stab_tol;          /* margin for stable/unstable/neutral decisions */
  int locate;               /* 1: refine event positions by secant iteration on the step */
  double locate_tol;        /* event location: |test function step| tolerance on ds */
  int detect_loop;          /* 1: stop when the branch returns to its start (isola) */
  int chord;                /* 1, for costly Jacobians (shooting): the corrector starts from the
                               Jacobians of the last two points extrapolated, updates it (Broyden)
                               and evaluates only F while F contracts >= 4x per iteration, a fresh
                               Jacobian otherwise and at the converged point (its tangent); the
                               predictor is second order (the last two tangents) */
  double turn_target;       /* > 0: the step also follows the curvature: it grows or shrinks (x0.5..2)
                               so the tangent turns about this angle (rad) per step; 0: off */
} cont_opts;

typedef enum {
  CONT_EV_FOLD = 0,         /* limit point in lam (tangent's lam-component through 0) */
  CONT_EV_BRANCH = 1,       /* real eigenvalue through 0 / multiplier through +1 without fold */
  CONT_EV_HOPF = 2,         /* complex pair through the imaginary axis (equilibria) */
  CONT_EV_NS = 3,           /* complex pair through the unit circle (Neimark-Sacker) */
  CONT_EV_PD = 4            /* multiplier through -1 (period doubling) */
} cont_event_kind;

/* One detected event. */
typedef struct {
  cont_event_kind kind;
  int index;                /* lies between branch points index and index+1 */
  double lam;               /* located parameter */
  double *x;                /* located state (n), owned by the branch */
  double omega;             /* Hopf: imaginary part of the critical pair; NS: angle (rad); else 0 */
  int located;              /* 1: refined to locate_tol; 0: linear interpolation only */
} cont_event;

typedef enum {
  CONT_STOP_BOUND = 0,      /* left [lam_min, lam_max] (normal end) */
  CONT_STOP_MAXPTS = 1,     /* max_points reached */
  CONT_STOP_LOOP = 2,       /* returned to the start: closed curve */
  CONT_STOP_FAIL = 3        /* step fell below ds_min */
} cont_stop;

/* A traced branch: np points ordered along the curve. */
typedef struct {
  int n, neig, naux;
  int np, cap;
  double *lam;              /* np: parameter */
  double *x;                /* np x n: state */
  double *s;                /* np: arclength from the first point */
  double *tlam;             /* np: lam-component of the unit tangent (sign change = fold) */
  int *nunst;               /* np: eigenvalues with Re > tol / multipliers |m| > 1 + tol (-1: no test) */
  int *stable;              /* np: 1 asymptotically stable, 0 neutral (marginal within tol), -1 unstable, -2 unknown */
  double *wr, *wi;          /* np x neig: eigenvalues / multipliers */
  double *aux;              /* np x naux */
  int nev, evcap;
  cont_event *ev;           /* nev events, ordered along the branch */
  cont_stop stop[2];        /* why each end stopped (stop[1] unused unless dir == 0) */
  long nres, njac, ntest;   /* callback counts */
} cont_branch;

/* Defaults: ds0 1e-2, ds in [1e-8, 5e-2], lam in [-1e300, 1e300], 2000 points,
 * dir +1, 8 Newton iterations (fast <= 3), tol 1e-10, max_turn 0.3 rad,
 * fd_rel 1e-7, lam_weight 1, stab_tol 1e-9, locate on (1e-9), loop detection on,
 * chord off, turn_target 0 (off). */
void cont_opts_default(cont_opts *o);

/* Newton at fixed lam on F(x, lam) = 0 (x updated in place), to o->tol.
 * Returns 0 when converged, -1 otherwise with the reason in err. */
int cont_newton(const cont_problem *pb, const cont_opts *o, double *x, double lam, int *iters,
                char *err, size_t errsz);

/* Trace the branch through the solution (x0, lam0) (corrected first with
 * cont_newton).  Caller owns *out; free with cont_branch_destroy.  Returns 0
 * (the branch may still have stopped early: see stop[]) or -1 with err when
 * not even the first point converges or memory runs out. */
int cont_trace(const cont_problem *pb, const cont_opts *o, const double *x0, double lam0,
               cont_branch **out, char *err, size_t errsz);

/* Release a branch and its events; accepts NULL. */
void cont_branch_destroy(cont_branch *b);

/* Stability class from a spectrum (as cont_branch.stable): 1, 0, -1. */
int cont_classify(cont_spectrum sp, int neig, const double *wr, const double *wi, double tol, int *nunst);

/* Forward-difference Jacobian [F_x | F_lambda] of pb->res (n x (n+1)). */
int cont_jac_fd(const cont_problem *pb, const double *x, double lam, double rel, double *J);

/* "fold", "branch point", "Hopf", "Neimark-Sacker", "period doubling". */
const char *cont_event_name(cont_event_kind k);

/* "bound", "max points", "closed loop", "step failure". */
const char *cont_stop_name(cont_stop s);

#endif
