/* ode.h: y' = f(t, y) -> y at requested t: the one SUNDIALS CVODE set-up.
 *
 * Every integration in cartpend goes through here: the simulation (sim.c),
 * the slow flows (analysis/slowflow.c) and the periodic orbits by shooting
 * (analysis/shoot.c).  This file owns the SUNDIALS objects, checks every
 * return, words every failure one way ("CVode: CV_TOO_MUCH_WORK at
 * tau=37.2"), routes CVODE's own printing to the debug log (callers report
 * failures themselves) and reads the solver statistics.
 *
 * Typical use: ode_opts_default + overrides, ode_create, then ode_advance to
 * each output time (CVODE's interpolant: dense output), ode_stats_get,
 * ode_destroy.  ode_restart starts a new integration with the same
 * solver (shooting integrates one period per call, its monodromy matrix
 * from the variational equations appended to the state). */
#ifndef CP_ODE_H
#define CP_ODE_H

#include <stddef.h>

/* Right-hand side: dy = f(t, y).  Returns 0; > 0 a recoverable failure
 * (CVODE retries with a smaller step); < 0 stop (ode_advance returns -2). */
typedef int (*ode_rhs_fn)(double t, const double *y, double *dy, void *user);

/* Jacobian df/dy at (t, y), row-major n x n.  Returns as ode_rhs_fn. */
typedef int (*ode_jac_fn)(double t, const double *y, double *J, void *user);

typedef enum { ODE_ADAMS = 0, ODE_BDF = 1 } ode_method;

typedef enum {
  ODE_FIXED_POINT = 0,  /* functional iteration: no Jacobian (non-stiff) */
  ODE_NEWTON = 1        /* Newton with a dense direct solver: jac, or CVODE's difference quotients */
} ode_iter;

typedef struct {
  ode_method method;    /* default ODE_ADAMS */
  ode_iter iter;        /* default ODE_FIXED_POINT */
  double rtol, atol;    /* scalar tolerances; default 1e-10, 1e-12 */
  long max_steps;       /* CVODE mxstep between outputs; default 500000 */
  const char *tname;    /* the independent variable's name in error text; default "t" */
} ode_opts;

/* Solver statistics since the last ode_create or ode_restart. */
typedef struct {
  long nsteps;          /* internal steps */
  long nrhs;            /* right-hand-side evaluations (incl. those for difference-quotient Jacobians) */
  long njac;            /* Jacobian evaluations (Newton only) */
  long netf;            /* error test failures */
  long nncf;            /* nonlinear convergence failures */
  double hlast;         /* last step size */
} ode_stats;

typedef struct ode ode;

/* Defaults as listed in ode_opts. */
void ode_opts_default(ode_opts *o);

/* A solver for y' = f(t, y), y in R^n (1 <= n <= 24), from y(t0) = y0,
 * with jac (NULL allowed) for Newton.  Caller owns *out; free with
 * ode_destroy.  Returns 0 or -1 + err naming the failing call. */
int ode_create(int n, ode_rhs_fn f, ode_jac_fn jac, void *user, const ode_opts *o, double t0, const double *y0,
               ode **out, char *err, size_t errsz);

/* Release a solver; accepts NULL. */
void ode_destroy(ode *s);

/* Start again from y(t0) = y0 (same solver, fresh history).  Returns 0 or -1 + err. */
int ode_restart(ode *s, double t0, const double *y0, char *err, size_t errsz);

/* Do not step past tstop (until it is reached once).  Returns 0 or -1 + err. */
int ode_stop_at(ode *s, double tstop, char *err, size_t errsz);

/* Integrate to tout and write y(tout) (n) from CVODE's interpolant, *t the
 * time reached.  Returns 0; -1 + err ("CVode: CV_TOO_MUCH_WORK at
 * tau=37.2"; also a non-finite state); -2 + err when f returned < 0. */
int ode_advance(ode *s, double tout, double *y, double *t, char *err, size_t errsz);

/* Statistics (zero for entries CVODE does not report). */
void ode_stats_get(const ode *s, ode_stats *st);

/* The error text of every integration: "<call>: <CVODE flag name> at <tname>=<t>". */
void ode_errf(char *err, size_t errsz, const char *call, int flag, const char *tname, double t);

#endif
