/* frc.h: corrected slow flow (docs/theory.md §7) + sigma1 range -> equilibrium branches with stability, folds, Hopf points.
 *
 * The polar slow flow u = (a, b, theta1, theta2) is singular at a = 0 and
 * b = 0, so the branches are continued in Cartesian coordinates
 *   Z1 = a e^{i theta1} = P1 + i Q1,   Z2 = b e^{i (theta1 + theta2)} = P2 + i Q2,
 * in which the corrected flow is smooth everywhere:
 *   Z1' = (-c1/2 + i sigma1) Z1 + i (mu K^2/2) (1 + |Z2|^2/4) Z2 + i f/2
 *   Z2' = (-c2/2 + i (sigma1 + sigma2)) Z2 + i (alpha mu/(2K)) Z1 + i alpha f/(2K)
 * (this is the polar flow of slowflow.h under the change of variables, checked
 * in test_frc; the (a, theta1, theta2) -> (-a, theta1 + pi, theta2 + pi) and
 * (b, theta2) -> (-b, theta2 + pi) symmetries of the polar form collapse to one
 * Cartesian point, so a > 0, b > 0 comes for free and b -> 0 is a regular point).
 * Eliminating Z1 from the equilibrium equations gives Z2 (g0 + g1 |Z2|^2) = C,
 * hence a cubic in b^2: at most three equilibria per sigma1, all found as
 * polynomial roots.  That cubic is the completeness certificate for the
 * continuation (see frc_trace). */
#ifndef CP_FRC_H
#define CP_FRC_H

#include <stddef.h>

#include "cont.h"
#include "slowflow.h"

/* Layout of cont_branch.aux for slow-flow branches (x holds P1, Q1, P2, Q2). */
enum {
  FRC_AUX_A = 0,   /* amplitude a = |Z1| (1) */
  FRC_AUX_B,       /* amplitude b = |Z2| (rad) */
  FRC_AUX_TH1,     /* modified phase theta1 = arg Z1 (rad, (-pi, pi]) */
  FRC_AUX_TH2,     /* modified phase theta2 = arg Z2 - arg Z1 (rad, (-pi, pi]) */
  FRC_AUX_RES,     /* max |sf_rhs(SF_CORRECTED)| at the point (polar residual; NaN if b or a ~ 0) */
  FRC_NAUX
};

/* Settings. */
typedef struct {
  double sigma1_min, sigma1_max; /* range of sigma1 */
  int check_points;   /* sigma1 samples where the cubic's roots must all lie on a branch (default 201) */
  int seed_sigma1;    /* sigma1 values of the polar multistart (default 5) */
  int seed_grid;      /* seeds per polar coordinate: seed_grid^4 per sigma1 (default 4) */
  double ds_max;      /* continuation step bound (default 5e-3) */
  double stab_tol;    /* |Re lambda| below this counts as neutral (default 1e-9) */
} frc_opts;

/* Result: branches ordered along themselves (lam = sigma1, x = Cartesian
 * state, wr/wi = Jacobian eigenvalues, aux = FRC_AUX_*), caller owns. */
typedef struct {
  int nbranch;
  cont_branch **br;
  int max_count;      /* most equilibria at any checked sigma1 */
  int nseeds;         /* Newton seeds tried by the multistart */
  int added_by_check; /* branches started from a cubic root no branch covered */
  double seconds;     /* wall time */
} frc_result;

void frc_opts_default(frc_opts *o);

/* Corrected flow in Cartesian coordinates z = (P1, Q1, P2, Q2) at P->sigma1. */
void frc_rhs(const sf_params *P, const double z[4], double dz[4]);

/* Its Jacobian dz'/dz (4x4 row-major) and, if dsig non-NULL, dz'/dsigma1 (4). */
void frc_jac(const sf_params *P, const double z[4], double J[16], double *dsig);

/* Polar <-> Cartesian: u = (a, b, theta1, theta2). */
void frc_to_polar(const double z[4], double u[4]);
void frc_to_cart(const double u[4], double z[4]);

/* All equilibria at P->sigma1 from the cubic in b^2, each polished by Newton
 * on frc_rhs; up to 3 into z (3 x 4), count returned, or -1 (degenerate:
 * c1 = sigma1 = 0, or root finding failed). */
int frc_equilibria(const sf_params *P, double z[3][4]);

/* Trace every equilibrium branch over [sigma1_min, sigma1_max] (P->sigma1
 * ignored).  Completeness: (1) continuation from the unique small-amplitude
 * state at both ends; (2) a polar multistart (seed_grid^4 seeds at
 * seed_sigma1 values, Newton-polished) traced both ways when new; (3) at
 * check_points sigma1 values every root of the cubic must lie on a traced
 * branch, else a branch is started from it.  Since the cubic gives all
 * equilibria, a branch missed by (1)-(2) that crosses any checked sigma1 is
 * caught by (3); only an isola narrower than the check spacing could escape.
 * Returns 0 or -1 + err.  Free with frc_free. */
int frc_trace(const sf_params *P, const frc_opts *o, frc_result *out, char *err, size_t errsz);

/* Number of branch crossings of sigma1 (points where a branch passes it). */
int frc_count_at(const frc_result *r, double sigma1);

/* Release the branches (accepts an empty result). */
void frc_free(frc_result *r);

#endif
