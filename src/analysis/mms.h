/* mms.h: parameters + initial state -> the paper's multiple-scales reconstruction xi(tau), theta(tau)
 *
 * The non-resonant second-order solution of §3 for the small-angle equations
 * (8)-(9) (the model the expansion (11)-(12) is made of):
 *   xi    = xi0 + eps xi1 + eps^2 xi2,   theta = th0 + eps th1 + eps^2 th2
 * from eqs. (18), (19), (22), (23), (26), (27), written in unscaled parameters
 * (eps mu^ = mu, eps c^ = c, eps^2 f^ = f, so eps itself drops out).  A and B
 * are evolved by reconstitution, dA/dtau = eps D1 A + eps^2 D2 A from (20),
 * (24) and likewise B from (21), (25) (docs/theory.md §2):
 *   dA/dtau = -(c1/2) A - i [c1^2/8 + mu^2 alpha (1 + 2 K^2 |B|^2)/(2(K^2-1))] A
 *   dB/dtau = -(c2/2) B - i [c2^2/(8K) - mu^2 K^3 alpha (1 + |B|^2)/(2(K^2-1))] B
 * which integrate in closed form (|B|^2 = |B0|^2 e^{-c2 tau}), so no ODE
 * solver is needed.  A(tau0), B(tau0) solve the initial conditions with all
 * terms of the chosen order (Newton on the four real unknowns).
 *
 * Also: the first-order reconstruction of a resonant slow flow (both (34) and
 * the corrected flow share the phases of (32)): with A = a/2 e^{i delta},
 * B = b/2 e^{i gamma}, delta = sigma1 tau - theta1, gamma = (sigma1 + sigma2) tau
 * - theta1 - theta2,
 *   xi ~ a cos(p tau - theta1),   theta ~ b cos((K + sigma1 + sigma2) tau - theta1 - theta2).
 */
#ifndef CP_MMS_H
#define CP_MMS_H

#include <stddef.h>

#include "model.h"
#include "slowflow.h"

#define MMS_MAX_WARN 8
#define MMS_WARN_LEN 200

/* |divisor| below this draws a small-divisor warning (1). */
#define MMS_DIVISOR_WARN 0.1

/* A prepared reconstruction.  Fill with mms_init; no resources to free. */
typedef struct {
  cp_params par;          /* unscaled dimensionless parameters (p: forcing frequency) */
  int order;              /* 0, 1 or 2: highest power of eps kept in xi, theta */
  double tau0;            /* time of the initial conditions (tau) */
  double A0[2], B0[2];    /* A(tau0), B(tau0): real, imaginary parts (1) */
  double ic_resid;        /* max |reconstruction - initial state| at tau0 after Newton */
  int nwarn;
  char warn[MMS_MAX_WARN][MMS_WARN_LEN]; /* small-divisor warnings */
} mms_solution;

/* Small-divisor warnings for the non-resonant expansion: K^2 - 1, 9K^2 - 1,
 * 1 - p^2, K^2 - p^2 with |value| < thresh, each naming the divisor, its size
 * and the resonance it signals.  Writes up to maxw strings; returns the count. */
int mms_divisor_warnings(const cp_params *P, double thresh, char warn[][MMS_WARN_LEN], int maxw);

/* Prepare the order-n reconstruction (n = 0, 1, 2) for the initial state
 * y0 = (xi, xi', theta, theta') at tau0: warnings, then A(tau0), B(tau0) by
 * Newton.  Returns 0, or -1 + err (a divisor exactly zero, no convergence). */
int mms_init(mms_solution *m, const cp_params *P, int order, const double y0[4], double tau0, char *err,
             size_t errsz);

/* Reconstructed state (xi, xi', theta, theta') at tau; the derivatives are the
 * exact tau-derivatives of the reconstruction. */
void mms_eval(const mms_solution *m, double tau, double y[4]);

/* A(tau), B(tau) of the reconstitution (re, im) from A(tau0), B(tau0). */
void mms_amplitudes(const mms_solution *m, double tau, double A[2], double B[2]);

/* Slow-flow initial state u0 = (a, b, theta1, theta2) at tau = 0 from the
 * leading-order match xi = a cos(delta), xi' = -a sin(delta), theta = b cos(gamma),
 * theta' = -K b sin(gamma), theta1 = -delta, theta2 = delta - gamma. */
void mms_slowflow_ic(const sf_params *P, const double y0[4], double u0[4]);

/* First-order reconstruction (xi, theta) at tau from slow-flow state u(tau)
 * (see the header comment); p = 1 + sigma1. */
void mms_slowflow_reconstruct(const sf_params *P, double tau, const double u[4], double *xi, double *theta);

#endif
