/* steady.h: slow-flow parameters + sigma1 range -> steady states, their stability, ordered branches
 *
 * Steady states of the paper's (34): sin theta1 = 0, cos theta2 = 0 and, with
 * s1 = cos theta1, s2 = sin theta2 (each +-1), the corrected (35)-(36) of
 * docs/theory.md §3
 *   f s1 + a P(b) = 0,        P(b) = 2 sigma1 + c1^2/4 + mu^2 alpha (2 + K^2 b^2)/(2(K^2-1))
 *   alpha mu a (c2 - K^2 c1) s2 / (2(K^2-1)) = b Q(b),
 *                             Q(b) = mu^2 alpha K^4 (b^2+4)/(8(K^2-1)) - c2^2/8 - (sigma1+sigma2)
 * Eliminating a = -f s1 / P(b) leaves b Q(b) P(b) + s C = 0 with s = s1 s2 and
 * C = alpha mu f (c2 - K^2 c1)/(2(K^2-1)): a quintic, odd apart from its
 * constant.  Its b < 0 roots for s are the b > 0 roots for -s (symmetry
 * (b, theta2) -> (-b, theta2 + pi)), so the b > 0 roots of both quintics,
 * with s1 chosen to make a > 0, are one representative of every symmetry
 * class: at most five states per sigma1.
 *
 * Stability of any steady state (either flow): the analytic 4x4 Jacobian, its
 * characteristic polynomial lambda^4 + G1 lambda^3 + G2 lambda^2 + G3 lambda + G4
 * (Gamma1..Gamma4 of eq. 39, by Faddeev-LeVerrier), the eigenvalues (LAPACK) and
 * the Routh-Hurwitz quantities of (40).  For (34) G1 = G3 = 0 at every steady
 * state (docs/theory.md §3), so the states are at best neutrally stable; the values are
 * kept and reported, not hidden.
 */
#ifndef CP_STEADY_H
#define CP_STEADY_H

#include <stddef.h>

#include "slowflow.h"

/* Relative tolerance of the classification: |Re lambda| <= ST_STAB_TOL * ||J||_F
 * counts as zero (on the imaginary axis). */
#define ST_STAB_TOL 1e-8

typedef enum { ST_STABLE = 0, ST_NEUTRAL = 1, ST_UNSTABLE = 2 } st_class;

/* One steady state with its linear stability. */
typedef struct {
  double sigma1;               /* detuning p - 1 (1) */
  double u[4];                 /* a, b (1); theta1, theta2 (rad) */
  double gamma[4];             /* Gamma1..Gamma4 of (39) (1/tau^k) */
  double rh[4];                /* (40): G1, G1 G2 - G3, G3 (G1 G2 - G3) - G4 G1^2, G4 */
  double eig_re[4], eig_im[4]; /* Jacobian eigenvalues (1/tau) */
  double resid;                /* relative residual of the steady-state equations (1) */
  int fold;                    /* 1: this point is a located fold (saddle-node) */
  st_class cls;
} st_point;

/* One branch: points ordered along the curve (it may fold back in sigma1). */
typedef struct {
  int n, cap;
  st_point *pt;                /* n, owned */
  int sign;                    /* (34): s = s1 s2 of its quintic; 0 for other flows */
} st_branch;

typedef enum {
  ST_EV_FOLD = 0,              /* saddle-node: a real eigenvalue through 0 (G4 = 0) */
  ST_EV_HOPF = 1,              /* a complex pair through the imaginary axis */
  ST_EV_COLLISION = 2          /* (34) only: two imaginary pairs collide (Hamiltonian-Hopf) */
} st_event_kind;

/* A located bifurcation on a branch. */
typedef struct {
  st_event_kind kind;
  int branch;                  /* index into st_diagram.br */
  int index;                   /* between pt[index] and pt[index+1] (folds: at pt[index]) */
  double sigma1;               /* location (1) */
  double u[4];                 /* state there */
  st_class before, after;      /* classes either side, in branch order */
} st_event;

/* All branches of one flow over a sigma1 range.  Create with st_diagram_init,
 * free with st_diagram_free. */
typedef struct {
  sf_kind kind;
  sf_params P;                 /* parameters (sigma1 varies along the branches) */
  int nbranch, capb;
  st_branch *br;               /* nbranch, owned */
  int nevent, cape;
  st_event *ev;                /* nevent, owned */
  double smin, smax;           /* sigma1 range */
} st_diagram;

/* "asymptotically stable" / "neutrally stable" / "unstable". */
const char *st_class_name(st_class c);
/* "fold" / "hopf" / "collision". */
const char *st_event_name(st_event_kind k);

/* Coefficients c[0..5] (c[i] multiplies b^i) of the quintic b Q P + s C of
 * (34)'s steady states at P->sigma1 for sign s = +1 or -1. */
void st_quintic(const sf_params *P, int s, double c[6]);

/* Number of distinct real roots of c[0] + ... + c[deg] x^deg in (lo, hi]
 * (hi may be +INFINITY, lo -INFINITY) by a Sturm sequence; -1 if deg < 1. */
int st_sturm_count(int deg, const double *c, double lo, double hi);

/* Characteristic polynomial of the row-major 4x4 J by Faddeev-LeVerrier:
 * det(lambda I - J) = lambda^4 + g[0] lambda^3 + g[1] lambda^2 + g[2] lambda + g[3]. */
void st_charpoly(const double J[16], double g[4]);

/* Stability of the steady state pt->u of flow k at pt->sigma1 (other
 * parameters from P): fills gamma, rh, eig_*, cls and resid (max over the
 * four rates of |du_i| / (sum of |terms|), from sf_rhs).  Returns 0, or -1 +
 * err if the Jacobian or the eigenvalues cannot be computed. */
int st_stability(sf_kind k, const sf_params *P, st_point *pt, char *err, size_t errsz);

/* Newton on the four steady-state equations sf_rhs(k) = 0 at fixed sigma1 =
 * P->sigma1 with the analytic Jacobian, from u (updated in place); stops at a
 * step below 1e-14 relative.  Returns 0, or -1 + err (singular, no convergence). */
int st_newton4(sf_kind k, const sf_params *P, double u[4], char *err, size_t errsz);

/* All steady states of (34) at P->sigma1 with a > 0, b > 0: quintic roots
 * (companion-matrix eigenvalues, la_poly_real_roots), each polished by a
 * Newton iteration on the two equations in (a, b) above (a hand Newton: two
 * unknowns, analytic 2x2 Jacobian, called ~1000 times per diagram, where a
 * KINSOL context would cost more than the solve), with stability.  out needs
 * room for 10 points; *n receives the count.  Returns 0 or -1 + err. */
int st_paper34_states(const sf_params *P, st_point *out, int *n, char *err, size_t errsz);

/* Prepare an empty diagram for flow k. */
void st_diagram_init(st_diagram *d, sf_kind k, const sf_params *P, double smin, double smax);
/* Release a diagram's arrays (accepts NULL and an initialised empty diagram). */
void st_diagram_free(st_diagram *d);
/* Start a new branch; returns its index, or -1 (out of memory). */
int st_diagram_new_branch(st_diagram *d, int sign);
/* Append a point to branch ib; returns 0 or -1 (out of memory). */
int st_diagram_push(st_diagram *d, int ib, const st_point *pt);

/* (34)'s steady-state branches over npts sigma1 values in [smin, smax]: the
 * quintic roots at each grid value, connected by continuity; where the root
 * count changes, the fold is located by bisection in sigma1 (to 1e-12), the
 * two merging roots' series are joined through it, so every branch is one
 * ordered series through its folds.  Then st_diagram_analyse.  Returns 0 or
 * -1 + err. */
int st_diagram_paper34(const sf_params *P, double smin, double smax, int npts, st_diagram *d, char *err,
                       size_t errsz);

/* Stability of every point (st_stability), folds (sigma1 reverses along the
 * branch; located at the vertex of a parabola through the three points, or
 * the point flagged fold) and changes of class between neighbours located
 * by bisection (Newton at intermediate sigma1, 40 halvings), classified as
 * fold / hopf / collision from the eigenvalue nearest the imaginary axis.
 * Replaces d->ev.  Returns 0 or -1 + err. */
int st_diagram_analyse(st_diagram *d, char *err, size_t errsz);

/* Human-readable sigma1 intervals of each class along each branch, one line
 * per branch ("branch 1 (s=+1): neutrally stable [-0.1, -0.052]; ..."),
 * followed by the events.  Returns the length written (truncated to n). */
size_t st_intervals_text(const st_diagram *d, char *buf, size_t n);

#endif
