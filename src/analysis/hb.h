/* hb.h: equations (6)-(7) + forcing frequency p = 1 + sigma1 -> periodic orbits by harmonic balance, Floquet multipliers, FRC branches.
 *
 * Fourier-Galerkin in the forcing phase s = p tau (period 2 pi) on the
 * mass-matrix form of the equations (no division by the mass determinant):
 *   R1 = p^2 xi'' + mu c p^2 th'' - mu s_ p^2 th'^2 + c1 p xi' + xi - f cos s
 *   R2 = mu alpha c p^2 xi'' + p^2 th'' + c2 p th' + K^2 s_ - alpha f c cos s
 * (' = d/ds, c = cos th, s_ = sin th; small-angle: c = 1, s_ = th).  Each of
 * xi(s), th(s) is a0 + sum_{k=1..H} (a_k cos ks + b_k sin ks); the residual
 * is the same truncated Fourier series of R1, R2, computed by alternating
 * frequency-time (inverse FFT to nfft samples, nonlinear terms pointwise,
 * FFT back; FFTW3).  The Jacobian is exact for that discrete residual: the
 * linearised terms a(s) du^(d) are convolutions of the sampled coefficient
 * functions' spectra with the unknowns.  R1 is linear in xi with constant
 * coefficients, so continuation runs on theta's coefficients alone (the
 * condensed problem below; xi follows harmonic by harmonic).  Stability: the
 * monodromy matrix of the variational equation of (6)-(7) along the
 * harmonic-balance orbit (half a period for symmetric orbits, RK4 on the
 * Fourier-series orbit, Richardson-extrapolated), eigenvalues = Floquet
 * multipliers, so the events of a branch are those of shoot.h's.
 * Files: hb.c (workspace, residual, Jacobians), hb_orbit.c (monodromy,
 * description), hb_frc.c (continuation, the H test).
 * Theory: docs/theory.md §9. */
#ifndef CP_HB_H
#define CP_HB_H

#include <stddef.h>

#include "cont.h"
#include "model.h"
#include "shoot.h"

/* Discretisation settings. */
typedef struct {
  int H;               /* highest harmonic (>= 1); default 23 */
  int symmetric;       /* 1 (default): odd harmonics only, the orbits with y(s + pi) = -y(s) that
                        * (6)-(7) force from rest (the equations are odd in y at s + pi); 0: all
                        * harmonics 0..H, asymmetric orbits too */
  int nfft;            /* time samples of the AFT (power of two >= 4H; 0: auto = max(32, pow2 >= 4H + 4)) */
  int stab_steps;      /* RK4 steps per period for the monodromy, Richardson-extrapolated with
                        * twice the step (rounded up to a multiple of 4; 0: default 256) */
  double newton_tol;   /* residual |R|_inf accepted (units of the forces); default 1e-10 */
} hb_opts;

/* Opaque workspace: FFTW plans and buffers for one H. */
typedef struct hb hb;

/* Defaults listed in hb_opts. */
void hb_opts_default(hb_opts *o);

/* Workspace for parameter set P (P->p ignored: each call gives p) and model.
 * Caller owns *out; free with hb_destroy.  Returns 0 or -1 + err. */
int hb_create(const cp_params *P, cp_model model, const hb_opts *o, hb **out, char *err, size_t errsz);

/* Release a workspace; accepts NULL. */
void hb_destroy(hb *h);

/* Unknowns: per variable (xi, then th) the cosine coefficients of the kept
 * harmonics (0..H, or 1, 3, .., H) then their sine coefficients (none for
 * k = 0); hb_size = 2 (2H + 1) or 2 (H + 1).  hb_harmonics: the highest. */
int hb_size(const hb *h);
int hb_harmonics(const hb *h);

/* Cosine and sine coefficient of harmonic k of variable var (0 xi, 1 th) in
 * X; both 0 for a harmonic not kept. */
void hb_coef(const hb *h, const double *X, int var, int k, double *a, double *b);

/* The parameter set (its p is that of the last call), and a new one for
 * later calls (two-parameter continuation changes f, c1, ... this way). */
const cp_params *hb_params(const hb *h);
void hb_set_params(hb *h, const cp_params *P);

/* Residual R(X; p) (hb_size values).  Returns 0, -1 on a non-finite value
 * or a singular mass matrix. */
int hb_residual(hb *h, double p, const double *X, double *R);

/* Jacobian [dR/dX | dR/dp], n x (n+1) row-major, and R at the same point. */
int hb_jacobian(hb *h, double p, const double *X, double *J, double *R);

/* State y = (xi, dxi/dtau, th, dth/dtau) at phase s of the orbit X at p. */
void hb_state(const hb *h, double p, const double *X, double s, double y[4]);

/* Coefficients of the linear (small-angle, linearised) steady response. */
void hb_linear_guess(const hb *h, double p, double *X);

/* Copy X of workspace `from` into the layout of `to` (harmonic by
 * harmonic: extra ones zero, missing ones dropped); Xto has hb_size(to). */
void hb_resize(const hb *from, const double *Xfrom, const hb *to, double *Xto);

/* The condensed problem.  R1 is linear in xi with constant coefficients, so
 * xi's coefficients follow from theta's T (m = hb_size / 2 values, the theta
 * block of X) harmonic by harmonic: X(T) solves the R1 rows exactly, and the
 * residual left is R2(X(T)) (m values) with Jacobian J_tt - J_tx D^-1 J_xt
 * (and the p column likewise), D the 2x2 blocks of R1 in xi.  Half the
 * unknowns: an eighth of the LU work per Newton step.  hb_expand: X(T) at p
 * (hb_size values). */
int hb_residual_red(hb *h, double p, const double *T, double *R);
int hb_jacobian_red(hb *h, double p, const double *T, double *J, double *R);
void hb_expand(hb *h, double p, const double *T, double *X);

/* Smallest |D_k| / (1 + k^2 p^2) over the kept harmonics at p (c1 = 0 and
 * p = 1/k: 0), and whether it stays above 1e-3 over [p_lo, p_hi], where the
 * condensed problem is as well conditioned as the full one. */
double hb_condense_margin(const hb *h, double p);
int hb_condensable(const hb *h, double p_lo, double p_hi);

/* Monodromy matrix of (6)-(7) linearised along the orbit X at p (row-major
 * 4x4, state y of model.h).  Returns 0 or -1. */
int hb_monodromy(hb *h, double p, const double *X, double M[16]);

/* Describe the orbit X at p as shoot_describe does (multipliers, first
 * harmonics, peak-to-peak over nfft samples, mean th, y0 at s = 0). */
int hb_describe(hb *h, double p, const double *X, shoot_orbit *orb, char *err, size_t errsz);

/* Newton at fixed p from the guess X (updated in place), then describe.
 * Returns 0 or -1 + err. */
int hb_orbit_solve(hb *h, double p, double *X, shoot_orbit *orb, char *err, size_t errsz);

/* The continuation problem for cont.h: x = X, lam = sigma1, F = R, analytic
 * Jacobian, test = Floquet multipliers and SHOOT_NAUX aux values (the layout
 * of shooting branches).  h must outlive its use. */
void hb_problem(hb *h, cont_problem *pb);

/* The same for the condensed problem: x = T (m values), F = R2(X(T)). */
void hb_problem_red(hb *h, cont_problem *pb);

/* Continuation settings matched to harmonic balance (tolerance, stability
 * margin, event location), for callers that trace their own branches. */
void hb_cont_opts(const hb *h, cont_opts *co);

/* Frequency response over [o->sigma1_min, o->sigma1_max] through folds, as
 * shoot_frc_trace (from the lower end upwards, and from the upper end down
 * when the first branch does not reach it); out->nperiods counts monodromy
 * integrations.  Branches: lam = sigma1, x = X, multipliers, SHOOT_AUX_*.
 * Free with shoot_frc_free.  Returns 0 or -1 + err. */
int hb_frc_trace(hb *h, const shoot_frc_opts *o, shoot_frc *out, char *err, size_t errsz);

/* The convergence test's default tolerance on the first-harmonic amplitudes:
 * a tenth of the 1e-6 agreement with shooting asked of harmonic balance. */
#define HB_H_TOL 1e-7

/* Convergence test for H: the result of hb_choose_H. */
typedef struct {
  int H;               /* chosen */
  double err;          /* max |amplitude(H) - amplitude(H + 4)| over the probes (xi and th) */
  double tail;         /* largest |c_H| / |c_1| over the probes at the chosen H */
  int nprobe;          /* probe orbits used */
  double amp_max;      /* largest th amplitude among the probes */
} hb_hchoice;

/* The smallest H in [Hmin, Hmax - 4] (odd when base->symmetric) whose
 * first-harmonic amplitudes agree with those at H + 4 to tol at every probe.
 * Once per curve and cheap (a few percent of a traced curve): a pilot FRC
 * over o's window without multipliers at H = 7 (more where it fails) with
 * twice o's steps, up to 9 of its orbits spread along the branches as probes
 * (the largest th amplitude first), each re-solved by Newton at each H from
 * its last solution; H climbs on the largest swing alone until it passes,
 * then every probe must pass (one whose Newton fails, near a fold, is left
 * out and not counted in nprobe; the largest swing never is).  base: the other settings (NULL: defaults); Hmax <= 255.
 * Returns 0 (res filled; err > tol when none qualifies, res->H then the
 * largest tried) or -1 + err. */
int hb_choose_H(const cp_params *P, cp_model model, const hb_opts *base, const shoot_frc_opts *o, int Hmin,
                int Hmax, double tol, hb_hchoice *res, char *err, size_t errsz);

/* The event ev of the harmonic-balance branch br (traced with h) located
 * again by shooting (s, same parameters): Newton from the branch point just
 * before it, then a short continuation (up to 40 points, steps up to 1e-2)
 * in the branch's direction.  Returns sigma1 of the first event of the same
 * kind, or NaN. */
double hb_event_shoot(shooter *s, hb *h, const cont_branch *br, const cont_event *ev);

#endif
