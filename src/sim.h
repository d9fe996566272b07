/* sim.h: case -> trajectory (SUNDIALS CVODE, dense output at requested tau).
 *
 * Integrates the case's model (full eqs. 6-7 or small-angle 8-9) with CVODE
 * (Adams by default, BDF selectable) and returns the state at exactly the
 * requested times, taken from CVODE's interpolant (CV_NORMAL with tout). */
#ifndef CP_SIM_H
#define CP_SIM_H

#include <stddef.h>

#include "case.h"

/* Solver statistics of one integration. */
typedef struct {
  long nsteps;       /* internal steps */
  long nrhs;         /* right-hand-side evaluations (incl. for Jacobians) */
  long njac;         /* Jacobian evaluations */
  long netf;         /* error test failures */
  long nncf;         /* nonlinear convergence failures */
  double hlast;      /* last step size */
  double seconds;    /* wall time */
} cp_sim_stats;

/* Trajectory samples; caller owns, free with traj_free. */
typedef struct {
  size_t n;
  double *tau;       /* n */
  double *y;         /* n x 4: xi, xi', th, th' */
} cp_traj;

/* State at the n increasing times tau_out[] (tau_out[0] >= c->tau0) into
 * y_out (n x 4).  Every CVODE return is checked; a failure reports e.g.
 * "CVode: CV_TOO_MUCH_WORK at tau=37.2" and returns -1. */
int sim_run(const cp_case *c, const double *tau_out, size_t n, double *y_out,
            cp_sim_stats *st, char *err, size_t errsz);

/* Integrate over [tau0, tau1] with outputs every dtau (the last exactly at tau1). */
int sim_trajectory(const cp_case *c, cp_traj *tr, cp_sim_stats *st, char *err, size_t errsz);

void traj_free(cp_traj *tr);

/* Write the trajectory CSV (tau,xi,xi_dot,theta,theta_dot[,t,X]) atomically. */
int sim_write_csv(const cp_case *c, const cp_traj *tr, const char *path, char *err, size_t errsz);

#endif
