/* model.h: dimensionless parameters -> equations of motion (paper eqs. 6-9).
 *
 * Pure functions, no SUNDIALS or GL: the right-hand side, its Jacobian, the
 * energy, and the linearised natural frequencies.  State y = (xi, xi', th, th'),
 * derivatives with respect to tau = omega1 t.  Used by the simulator, the
 * analysis (shooting, sensitivities) and the tests. */
#ifndef CP_MODEL_H
#define CP_MODEL_H

typedef enum { CP_MODEL_FULL = 0, CP_MODEL_SMALL = 1 } cp_model;

/* Dimensionless parameter set of eq. (5). */
typedef struct {
  double mu;    /* m / 2J */
  double alpha; /* 3J / m (mu*alpha = 3/2 for any physical set) */
  double K;     /* omega2 / omega1 */
  double c1;    /* b1 / (J omega1) */
  double c2;    /* b2 / (I omega1) */
  double f;     /* F* / (J l omega1^2) */
  double p;     /* Omega / omega1 */
} cp_params;

/* Right-hand side dy/dtau of eqs. (6)-(7) (full) or (8)-(9) (small-angle).
 * The 2x2 mass matrix [[1, mu c],[mu alpha c, 1]] (c = cos th, or 1) is solved
 * at every call.  Returns 0, or -1 if the mass matrix is singular. */
int model_rhs(const cp_params *P, cp_model model, double tau, const double y[4], double dy[4]);

/* Jacobian d(dy)/dy of model_rhs, row-major 4x4 (J[i*4+j] = d dy_i / d y_j). */
int model_jac(const cp_params *P, cp_model model, double tau, const double y[4], double J[16]);
/* The same with the forcing value f cos(p tau) and cos th, sin th given (full
 * model; small-angle: ignored), for callers that have them tabulated. */
int model_jac_cs(const cp_params *P, cp_model model, double force, double c, double s, const double y[4],
                 double J[16]);

/* Derivative of the right-hand side with respect to the forcing frequency p
 * (for continuation in p = 1 + sigma1 at a fixed phase tau*p). */
int model_dfdp(const cp_params *P, cp_model model, double tau, const double y[4], double d[4]);

/* Mechanical energy in units of J l^2 omega1^2 (kinetic + potential), exact
 * for the full model: E = xi'^2/2 + mu c xi' th' + th'^2/(2 alpha) + xi^2/2
 * + (K^2/alpha)(1 - cos th).  For the small-angle model the quadratic form
 * with cos th -> 1 and (K^2/alpha) th^2/2. */
double model_energy(const cp_params *P, cp_model model, const double y[4]);

/* Power input dE/dtau by damping and forcing for the full model (so that
 * E(tau) - E(0) - integral of power is a conservation check). */
double model_power(const cp_params *P, cp_model model, double tau, const double y[4]);

/* Natural frequencies (in units of omega1) of the linearised undamped system:
 * w[0] <= w[1].  Returns -1 if the linearisation is not oscillatory. */
int model_linear_freqs(const cp_params *P, double w[2]);

/* Determinant of the mass matrix at angle th (1 - mu^2 alpha cos^2 th). */
double model_mass_det(const cp_params *P, cp_model model, double th);

#endif
