/* slowflow.h: slow-flow parameters + state (a, b, theta1, theta2) -> rates, Jacobians, tau histories (CVODE)
 *
 * Two first-order modulation systems for the primary resonance p = 1 + eps*sigma1,
 * K = 1 + eps*sigma2 of the damped cart-pendulum (paper eq. 32 polar form):
 *   SF_PAPER34   the paper's eq. (34) exactly as printed (the theta1' equation
 *                substituted into the b*theta2' equation); undamped in b, its
 *                Jacobian has zero trace at every steady state (docs/theory.md §3);
 *   SF_CORRECTED the corrected first-order slow flow of docs/theory.md §7 (damping c1, c2,
 *                coupling and forcing restored).
 * State u = (a, b, theta1, theta2): a, b the amplitudes of xi and of the angle
 * theta; theta1, theta2 the modified phases of (32) (the figures call the phases
 * delta = p*tau - theta1 ... and gamma; never the pendulum angle theta).
 * Time is the fast time tau; the rates are d/dtau (already multiplied by eps).
 */
#ifndef CP_SLOWFLOW_H
#define CP_SLOWFLOW_H

#include <stddef.h>

typedef enum { SF_PAPER34 = 0, SF_CORRECTED = 1 } sf_kind;

/* unscaled parameters, as in (34) and docs/theory.md §7 */
typedef struct {
  double mu;     /* mass ratio m2/(m1+m2) (1) */
  double alpha;  /* length ratio (1) */
  double K;      /* stiffness parameter, K = 1 + sigma2 (1) */
  double c1;     /* cart damping (1) */
  double c2;     /* pendulum damping (1) */
  double f;      /* forcing amplitude (1) */
  double sigma1; /* detuning p - 1 (1, unscaled) */
  double sigma2; /* detuning K - 1 (1, unscaled) */
} sf_params;

/* Human-readable label of a flow: "paper eq. (34)" / "corrected slow flow (docs/theory.md §7)". */
const char *sf_name(sf_kind k);

/* u = (a, b, theta1, theta2): amplitudes and modified phases of (32); du = d/dtau.
   Returns 0, or -1 where a or b is too close to 0 for the polar form (guard). */
int sf_rhs(sf_kind k, const sf_params *P, const double u[4], double du[4]);

/* Analytic Jacobian d(du)/du, row-major 4x4.  Returns 0, or -1 as sf_rhs. */
int sf_jac(sf_kind k, const sf_params *P, const double u[4], double J[16]);

/* Amplitude guard of the polar form: |a| or |b| below this is refused (1). */
#define SF_AMP_MIN 1e-9

/* Integrate flow k from u0 at tau[0] and store u at the n increasing times
 * tau[] into out (n x 4, row-major), CVODE BDF with the analytic Jacobian,
 * rtol 1e-10, atol 1e-12.  Guard: the polar form is singular at a = 0 or b = 0;
 * this function does not switch coordinates but fails clearly ("a -> 0 at
 * tau = ..."), keeping the samples already computed.  *nout (optional)
 * receives how many rows of out are valid.  Returns 0 or -1 + err. */
int sf_integrate(sf_kind k, const sf_params *P, const double u0[4], const double *tau, size_t n,
                 double *out, size_t *nout, char *err, size_t errsz);
/* The same with CVODE tolerances rtol, atol (sf_integrate: 1e-10, 1e-12). */
int sf_integrate_tol(sf_kind k, const sf_params *P, const double u0[4], const double *tau, size_t n, double rtol,
                     double atol, double *out, size_t *nout, char *err, size_t errsz);

/* Right-hand side of a general small ODE system y' = f(t, y) for sf_ode_solve:
 * returns 0, >0 for a recoverable failure (CVODE retries), <0 to stop. */
typedef int (*sf_ode_fn)(double t, const double *y, double *dy, void *user);
/* Optional dense Jacobian df/dy (row-major n x n) of an sf_ode_fn. */
typedef int (*sf_ode_jac_fn)(double t, const double *y, double *J, void *user);

/* Integrate y' = f(t, y) (dimension n <= 16) with CVODE BDF/Newton and a dense
 * linear solver (Jacobian from jac, or CVODE's difference quotients if NULL)
 * from y0 at t[0]; writes y at the nt increasing times t[] into out
 * (nt x n).  Every SUNDIALS return is checked; failures name the call and
 * flag ("CVode: CV_TOO_MUCH_WORK at t=37.2").  *nout (optional): valid rows.
 * Used by sf_integrate and by the tests for reference solutions. */
int sf_ode_solve(int n, sf_ode_fn f, sf_ode_jac_fn jac, void *user, const double *y0, const double *t,
                 size_t nt, double rtol, double atol, double *out, size_t *nout, char *err,
                 size_t errsz);

#endif
