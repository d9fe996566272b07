/* shoot.c: periodic orbits of the full equations by shooting (CVODE, the
 * flow with its variational equations), Floquet multipliers, continuation
 * in sigma1. */
#include "shoot.h"

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "linalg.h"
#include "log.h"
#include "ode.h"

#define NS 5 /* variational columns: 4 initial conditions + p */
#define TWO_PI 6.283185307179586476925286766559

struct shooter {
  cp_params P;         /* P.p set per call */
  cp_model model;
  shoot_opts o;
  ode *ode;            /* the flow alone, reused between periods */
  ode *var;            /* the flow with its variational equations (rhs_var) */
  /* the last period integrated with the variational equations and samples (the
   * corrector's Jacobian at a converged point): its monodromy matrix and
   * samples describe that orbit without integrating it again */
  int kept;
  double kept_p, kept_y0[4], kept_M[16];
  double *kept_samp;   /* nsamples x 4 */
  long nperiods;
  long nhalf;          /* of them: symmetric orbits integrated over their first half */
  char err[256];       /* last failure, for the continuation callbacks */
};

void shoot_opts_default(shoot_opts *o) {
  o->rtol = 1e-10;
  o->atol = 1e-12;
  o->max_steps = 20000;
  o->nsamples = 128;
  o->newton_tol = 1e-9;
}

void shoot_frc_opts_default(shoot_frc_opts *o) {
  o->sigma1_min = -0.1;
  o->sigma1_max = 0.1;
  o->ds0 = 2e-3;
  o->ds_max = 1e-2;
  o->max_points = 4000;
  o->turn = 0.1;
  o->ds_max_turn = 0.1;
}

long shoot_nperiods(const shooter *s) { return s ? s->nperiods : 0; }

long shoot_nhalf(const shooter *s) { return s ? s->nhalf : 0; }

const cp_params *shoot_params(const shooter *s) { return &s->P; }

/* dy/ds = f(y, tau = s/p) / p; the forcing is then f cos(s) */
static int rhs(double s, const double *y, double *d, void *user) {
  shooter *sh = user;
  double p = sh->P.p;
  if (model_rhs(&sh->P, sh->model, s / p, y, d) != 0) return 1; /* singular mass matrix: retry */
  for (int i = 0; i < 4; i++) d[i] /= p;
  return 0;
}

static int jac(double s, const double *y, double *J, void *user) {
  shooter *sh = user;
  double p = sh->P.p;
  if (model_jac(&sh->P, sh->model, s / p, y, J) != 0) return 1;
  for (int i = 0; i < 16; i++) J[i] /= p;
  return 0;
}

/* The flow and its variational equations as one system u = (y, S_0..S_4),
 * S_k = dy/dy0_k (k < 4) and S_4 = dy/dp: S_k' = (J/p) S_k, and the p one
 * adds dg/dp = -g/p (the forcing cos(s) does not depend on p at fixed s).
 * One 24-vector costs CVODE little more per step than the 4-vector alone
 * (its work per step is call overhead on tiny vectors), where CVODES's
 * forward-sensitivity machinery cost six times a plain period. */
static int rhs_var(double s, const double *u, double *du, void *user) {
  shooter *sh = user;
  double J[16], p = sh->P.p;
  if (model_rhs(&sh->P, sh->model, s / p, u, du) != 0) return 1; /* singular mass matrix: retry */
  if (model_jac(&sh->P, sh->model, s / p, u, J) != 0) return 1;
  for (int i = 0; i < 4; i++) du[i] /= p;
  for (int k = 0; k < NS; k++) {
    const double *S = u + 4 + 4 * k;
    double *D = du + 4 + 4 * k;
    for (int i = 0; i < 4; i++) {
      double acc = 0.0;
      for (int j = 0; j < 4; j++) acc += J[i * 4 + j] * S[j];
      D[i] = acc / p;
      if (k == 4) D[i] -= du[i] / p;
    }
  }
  return 0;
}

int shoot_create(const cp_params *P, cp_model model, const shoot_opts *o, shooter **out, char *err, size_t errsz) {
  *out = NULL;
  shooter *s = calloc(1, sizeof(*s));
  if (!s) {
    cp_errf(err, errsz, "shoot_create: out of memory");
    return -1;
  }
  s->P = *P;
  s->P.p = 1.0;
  s->model = model;
  if (o)
    s->o = *o;
  else
    shoot_opts_default(&s->o);
  if (s->o.nsamples < 8) s->o.nsamples = 8;
  s->kept_samp = malloc(sizeof(double) * (size_t)s->o.nsamples * 4);
  if (!s->kept_samp) {
    cp_errf(err, errsz, "shoot_create: out of memory");
    free(s);
    return -1;
  }
  /* Adams: the equations are not stiff; Newton with the analytic Jacobian
   * for the flow, functional iteration for the 24-dimensional system */
  ode_opts oo;
  ode_opts_default(&oo);
  oo.method = ODE_ADAMS;
  oo.iter = ODE_NEWTON;
  oo.rtol = s->o.rtol;
  oo.atol = s->o.atol;
  oo.max_steps = s->o.max_steps;
  oo.tname = "s";
  static const double zero[4 + 4 * NS] = {0};
  if (ode_create(4, rhs, jac, s, &oo, 0.0, zero, &s->ode, err, errsz) != 0) {
    shoot_destroy(s);
    return -1;
  }
  oo.iter = ODE_FIXED_POINT;
  if (ode_create(4 + 4 * NS, rhs_var, NULL, s, &oo, 0.0, zero, &s->var, err, errsz) != 0) {
    shoot_destroy(s);
    return -1;
  }
  *out = s;
  return 0;
}

int shoot_clone(const shooter *s, shooter **out, char *err, size_t errsz) {
  return shoot_create(&s->P, s->model, &s->o, out, err, errsz);
}

void shoot_destroy(shooter *s) {
  if (!s) return;
  ode_destroy(s->ode);
  ode_destroy(s->var);
  free(s->kept_samp);
  free(s);
}

/* The orbit's second half from its first, when it is symmetric.  The
 * equations are invariant under y -> -y with the forcing shifted by pi, so
 * with H(y) = -y(pi; y) the period map is P = H o H.  Where y(pi) = -y0 to
 * within tol (a symmetric periodic orbit), the half period gives the whole
 * one: Phi = dy(pi)/dy0 and q = dy(pi)/dp at y0 make M = Phi^2,
 * dP/dp = (Phi - I) q and P(y0) = w - Phi (w - y0) with w = H(y0) (error
 * O(|w - y0|^2)), the second half's samples -(the first's).  u: the state
 * and its variational columns at s = pi.  Returns 1 when taken, else 0. */
static int second_half(const double *u, const double y0[4], double tol, double yT[4], double *M, double *dydp,
                       double *samp, int ns) {
  double w[4], Phi[16], d = 0.0, sc = 0.0;
  for (int i = 0; i < 4; i++) {
    w[i] = -u[i];
    d = fmax(d, fabs(w[i] - y0[i]));
    sc = fmax(sc, fabs(y0[i]));
  }
  if (!(d <= tol * (1.0 + sc))) return 0;
  for (int k = 0; k < 4; k++)
    for (int i = 0; i < 4; i++) Phi[i * 4 + k] = u[4 + 4 * k + i];
  for (int i = 0; i < 4; i++) {
    yT[i] = w[i];
    for (int j = 0; j < 4; j++) yT[i] -= Phi[i * 4 + j] * (w[j] - y0[j]);
  }
  for (int i = 0; M && i < 4; i++)
    for (int j = 0; j < 4; j++) {
      double acc = 0.0;
      for (int k = 0; k < 4; k++) acc += Phi[i * 4 + k] * Phi[k * 4 + j];
      M[i * 4 + j] = acc;
    }
  const double *q = u + 4 + 4 * 4;
  for (int i = 0; dydp && i < 4; i++) {
    dydp[i] = -q[i];
    for (int j = 0; j < 4; j++) dydp[i] += Phi[i * 4 + j] * q[j];
  }
  for (int k = ns / 2; samp && k < ns; k++)
    for (int i = 0; i < 4; i++) samp[k * 4 + i] = -samp[(k - ns / 2) * 4 + i];
  return 1;
}

/* shoot_flow; sym_tol > 0 (with M and an even sample count): a symmetric
 * orbit's second half from its first (second_half), else the whole period
 * as with sym_tol = 0 (the same steps: the check is at a sample time). */
static int flow(shooter *s, double p, const double y0[4], double yT[4], double *M, double *dydp, double *samp,
                double sym_tol, char *err, size_t errsz) {
  int want_sens = (M || dydp);
  if (!(p > 0.0) || !isfinite(p)) {
    cp_errf(err, errsz, "shoot_flow: forcing frequency p=%g not positive", p);
    return -1;
  }
  s->P.p = p;
  /* the variational part starts at the identity in y0 and zero in p */
  double u[4 + 4 * NS] = {0};
  memcpy(u, y0, sizeof(double) * 4);
  for (int k = 0; k < 4; k++) u[4 + 4 * k + k] = 1.0;
  ode *o = want_sens ? s->var : s->ode;
  if (ode_restart(o, 0.0, u, err, errsz) != 0) return -1;
  if (ode_stop_at(o, TWO_PI, err, errsz) != 0) return -1;
  s->nperiods++;
  int ns = samp ? s->o.nsamples : 1, half = sym_tol > 0.0 && want_sens && samp && ns % 2 == 0;
  double t = 0.0;
  if (samp)
    for (int i = 0; i < 4; i++) samp[i] = y0[i];
  for (int k = 1; k <= ns; k++) {
    double tout = (k == ns) ? TWO_PI : TWO_PI * k / ns;
    if (ode_advance(o, tout, u, &t, err, errsz) != 0) return -1;
    if (samp && k < ns)
      for (int i = 0; i < 4; i++) samp[k * 4 + i] = u[i];
    if (half && 2 * k == ns && second_half(u, y0, sym_tol, yT, M, dydp, samp, ns)) {
      s->nhalf++;
      return 0;
    }
  }
  for (int i = 0; i < 4; i++) yT[i] = u[i];
  for (int k = 0; want_sens && k < NS; k++)
    for (int i = 0; i < 4; i++) {
      if (k < 4 && M) M[i * 4 + k] = u[4 + 4 * k + i];
      if (k == 4 && dydp) dydp[i] = u[4 + 4 * k + i];
    }
  return 0;
}

int shoot_flow(shooter *s, double p, const double y0[4], double yT[4], double *M, double *dydp, double *samp,
               char *err, size_t errsz) {
  return flow(s, p, y0, yT, M, dydp, samp, 0.0, err, errsz);
}

void shoot_linear_guess(const cp_params *P, double p, double y0[4]) {
  /* (-p^2 M0 + i p C + S) Q = (f, alpha f), x = Re(Q e^{i p tau}) */
  double complex a11 = -p * p + I * p * P->c1 + 1.0, a12 = -p * p * P->mu;
  double complex a21 = -p * p * P->mu * P->alpha, a22 = -p * p + I * p * P->c2 + P->K * P->K;
  double complex det = a11 * a22 - a12 * a21;
  double complex q1 = (a22 * P->f - a12 * P->alpha * P->f) / det;
  double complex q2 = (a11 * P->alpha * P->f - a21 * P->f) / det;
  y0[0] = creal(q1);
  y0[1] = -p * cimag(q1);
  y0[2] = creal(q2);
  y0[3] = -p * cimag(q2);
}

/* One period from y0 at p with the variational equations and samples, kept (see struct
 * shooter); dydp may be NULL. */
static int flow_kept(shooter *s, double p, const double y0[4], double yT[4], double *dydp, char *err,
                     size_t errsz) {
  s->kept = 0;
  /* symmetric to the Newton tolerance: the orbit's first half suffices */
  if (flow(s, p, y0, yT, s->kept_M, dydp, s->kept_samp, s->o.newton_tol, err, errsz) != 0) return -1;
  s->kept = 1;
  s->kept_p = p;
  memcpy(s->kept_y0, y0, sizeof s->kept_y0);
  return 0;
}

/* First harmonics, peak-to-peak and mean of one period's ns samples into orb. */
static void harmonics(const double *samp, int ns, shoot_orbit *orb) {
  /* first harmonic by the periodic trapezoid rule (spectrally accurate) */
  double complex cx = 0.0, ct = 0.0;
  double xmin = INFINITY, xmax = -INFINITY, tmin = INFINITY, tmax = -INFINITY, tmean = 0.0;
  for (int k = 0; k < ns; k++) {
    double sk = TWO_PI * k / ns, xi = samp[k * 4], th = samp[k * 4 + 2];
    double complex e = cexp(-I * sk);
    cx += xi * e;
    ct += th * e;
    xmin = fmin(xmin, xi);
    xmax = fmax(xmax, xi);
    tmin = fmin(tmin, th);
    tmax = fmax(tmax, th);
    tmean += th;
  }
  cx *= 2.0 / ns;
  ct *= 2.0 / ns;
  orb->amp_xi = cabs(cx);
  orb->amp_th = cabs(ct);
  orb->phase_xi = -carg(cx);
  orb->phase_th = -carg(ct);
  orb->ptp_xi = xmax - xmin;
  orb->ptp_th = tmax - tmin;
  orb->mean_th = tmean / ns;
}

int shoot_describe(shooter *s, double p, const double y0[4], shoot_orbit *orb, char *err, size_t errsz) {
  int rc = 0;
  /* the same period as the one kept: same numbers, no second integration */
  if (!(s->kept && s->kept_p == p && memcmp(s->kept_y0, y0, sizeof s->kept_y0) == 0)) {
    double yT[4];
    rc = flow_kept(s, p, y0, yT, NULL, err, errsz);
  }
  if (rc == 0) {
    memcpy(orb->M, s->kept_M, sizeof orb->M);
    orb->sigma1 = p - 1.0;
    memcpy(orb->y0, y0, sizeof(double) * 4);
    if (la_eig(4, orb->M, orb->mult_re, orb->mult_im) != 0) {
      cp_errf(err, errsz, "la_eig: monodromy eigenvalues failed (p=%g)", p);
      rc = -1;
    }
  }
  if (rc == 0) {
    harmonics(s->kept_samp, s->o.nsamples, orb);
    orb->stable = cont_classify(CONT_SPEC_FLOQUET, 4, orb->mult_re, orb->mult_im, 1e-7, NULL);
  }
  return rc;
}

int shoot_harmonics(shooter *s, double p, const double y0[4], double yT[4], shoot_orbit *orb, char *err,
                    size_t errsz) {
  double *samp = malloc(sizeof(double) * (size_t)s->o.nsamples * 4);
  if (!samp) {
    cp_errf(err, errsz, "shoot_harmonics: out of memory");
    return -1;
  }
  int rc = shoot_flow(s, p, y0, yT, NULL, NULL, samp, err, errsz);
  if (rc == 0) {
    memset(orb, 0, sizeof *orb);
    orb->sigma1 = p - 1.0;
    memcpy(orb->y0, y0, sizeof(double) * 4);
    harmonics(samp, s->o.nsamples, orb);
    orb->stable = -2;
  }
  free(samp);
  return rc;
}

/* ---- continuation callbacks --------------------------------------------- */

static int cb_res(void *user, const double *x, double lam, double *F) {
  shooter *s = user;
  double yT[4];
  if (shoot_flow(s, 1.0 + lam, x, yT, NULL, NULL, NULL, s->err, sizeof s->err) != 0) return -1;
  for (int i = 0; i < 4; i++) F[i] = yT[i] - x[i];
  return 0;
}

static int cb_jac(void *user, const double *x, double lam, double *J, double *F, int *fw) {
  shooter *s = user;
  double yT[4], dp[4];
  /* kept: at a converged point the test callback describes this same period */
  if (flow_kept(s, 1.0 + lam, x, yT, dp, s->err, sizeof s->err) != 0) return -1;
  const double *M = s->kept_M;
  for (int i = 0; i < 4; i++) {
    for (int j = 0; j < 4; j++) J[i * 5 + j] = M[i * 4 + j] - (i == j ? 1.0 : 0.0);
    J[i * 5 + 4] = dp[i]; /* d/dsigma1 = d/dp */
    F[i] = yT[i] - x[i];
  }
  *fw = 1;
  return 0;
}

static int cb_test(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  shooter *s = user;
  shoot_orbit orb;
  if (shoot_describe(s, 1.0 + lam, x, &orb, s->err, sizeof s->err) != 0) return -1;
  for (int i = 0; i < 4; i++) {
    wr[i] = orb.mult_re[i];
    wi[i] = orb.mult_im[i];
  }
  aux[SHOOT_AUX_AMP_XI] = orb.amp_xi;
  aux[SHOOT_AUX_AMP_TH] = orb.amp_th;
  aux[SHOOT_AUX_PTP_XI] = orb.ptp_xi;
  aux[SHOOT_AUX_PTP_TH] = orb.ptp_th;
  aux[SHOOT_AUX_PHASE_XI] = orb.phase_xi;
  aux[SHOOT_AUX_PHASE_TH] = orb.phase_th;
  aux[SHOOT_AUX_MEAN_TH] = orb.mean_th;
  return 0;
}

void shoot_problem(shooter *s, cont_problem *pb) {
  pb->n = 4;
  pb->res = cb_res;
  pb->jac = cb_jac;
  pb->test = cb_test;
  pb->spectrum = CONT_SPEC_FLOQUET;
  pb->neig = 4;
  pb->naux = SHOOT_NAUX;
  pb->user = s;
}

static void shoot_cont_opts(const shooter *s, cont_opts *co) {
  cont_opts_default(co);
  co->tol = s->o.newton_tol;
  co->stab_tol = 1e-7; /* multipliers carry the integration error (rtol) */
  co->locate_tol = 1e-8;
}

int shoot_orbit_solve(shooter *s, double p, double y0[4], shoot_orbit *orb, char *err, size_t errsz) {
  cont_problem pb;
  cont_opts co;
  shoot_problem(s, &pb);
  shoot_cont_opts(s, &co);
  co.newton_max = 20;
  int it = 0;
  s->err[0] = '\0';
  if (cont_newton(&pb, &co, y0, p - 1.0, &it, err, errsz) != 0) {
    if (s->err[0]) cp_errf(err, errsz, "shoot_orbit_solve: %s", s->err);
    return -1;
  }
  return shoot_describe(s, p, y0, orb, err, errsz);
}

int shoot_orbit_refine(shooter *s, double p, double y0[4], const double Mg[16], shoot_orbit *orb, double *dydp,
                       char *err, size_t errsz) {
  double J[16], y[4], yT[4], F[4], Fo[4], dx[4] = {0}, ybest[4], tol = s->o.newton_tol, best = INFINITY;
  for (int i = 0; i < 16; i++) J[i] = Mg[i] - (i % 5 == 0 ? 1.0 : 0.0);
  memcpy(y, y0, sizeof y);
  memcpy(ybest, y0, sizeof ybest);
  for (int it = 0; it < 16; it++) {
    if (shoot_flow(s, p, y, yT, NULL, NULL, NULL, err, errsz) != 0) return -1;
    double fn = 0.0;
    for (int i = 0; i < 4; i++) F[i] = yT[i] - y[i], fn = fmax(fn, fabs(F[i]));
    if (!isfinite(fn) || fn > 0.5 * best) break; /* no longer contracting: the integration's noise, or a bad guess */
    best = fn;
    memcpy(ybest, y, sizeof ybest);
    /* a plain period is cheap: iterate well below the tolerance (full Newton lands there too) */
    if (fn <= 0.01 * tol) break;
    if (it > 0) { /* Broyden: J dx = F - Fo from here on */
      double dd = 0.0, r[4];
      for (int i = 0; i < 4; i++) dd += dx[i] * dx[i];
      for (int i = 0; i < 4; i++) {
        r[i] = F[i] - Fo[i];
        for (int j = 0; j < 4; j++) r[i] -= J[i * 4 + j] * dx[j];
      }
      for (int i = 0; dd > 0.0 && i < 4; i++)
        for (int j = 0; j < 4; j++) J[i * 4 + j] += r[i] * dx[j] / dd;
    }
    for (int i = 0; i < 4; i++) dx[i] = -F[i], Fo[i] = F[i];
    if (la_solve(4, J, dx) != 0) break;
    for (int i = 0; i < 4; i++) y[i] += dx[i];
  }
  int ok = best <= tol;
  if (ok) {
    /* the described period (with the variational equations) is also the check */
    if (flow_kept(s, p, ybest, yT, dydp, err, errsz) != 0) return -1;
    double fn = 0.0;
    for (int i = 0; i < 4; i++) fn = fmax(fn, fabs(yT[i] - ybest[i]));
    ok = fn <= tol;
  }
  if (!ok) {
    for (int i = 0; dydp && i < 4; i++) dydp[i] = NAN;
    return shoot_orbit_solve(s, p, y0, orb, err, errsz);
  }
  memcpy(y0, ybest, sizeof ybest);
  return shoot_describe(s, p, y0, orb, err, errsz);
}

void shoot_frc_free(shoot_frc *out) {
  if (!out) return;
  for (int i = 0; i < out->nbranch; i++) cont_branch_destroy(out->br[i]);
  free(out->br);
  out->br = NULL;
  out->nbranch = 0;
}

static int frc_add(shoot_frc *out, size_t *cap, cont_branch *b) {
  if (buf_grow((void **)&out->br, cap, (size_t)out->nbranch + 1, sizeof *out->br) != 0) return -1;
  out->br[out->nbranch++] = b;
  return 0;
}

/* Integrate whole forcing periods from y until the once-per-period state
 * stops changing (relative 1e-6) or 400 periods pass; y is updated. */
static int settle(shooter *s, double p, double y[4]) {
  char e[256];
  for (int k = 0; k < 400; k++) {
    double yT[4], d = 0, sc = 0;
    if (shoot_flow(s, p, y, yT, NULL, NULL, NULL, e, sizeof e) != 0) return -1;
    for (int i = 0; i < 4; i++) {
      d = fmax(d, fabs(yT[i] - y[i]));
      sc = fmax(sc, fabs(yT[i]));
      y[i] = yT[i];
    }
    if (!isfinite(d)) return -1;
    if (d <= 1e-6 * (1.0 + sc)) return 0;
  }
  return 0; /* not settled, but closer: Newton decides */
}

int shoot_frc_trace(shooter *s, const shoot_frc_opts *o, shoot_frc *out, char *err, size_t errsz) {
  memset(out, 0, sizeof(*out));
  size_t brcap = 0; /* of out->br */
  double t0 = cp_now();
  long np0 = s->nperiods;
  cont_problem pb;
  cont_opts co;
  shoot_problem(s, &pb);
  shoot_cont_opts(s, &co);
  co.lam_min = o->sigma1_min;
  co.lam_max = o->sigma1_max;
  co.ds0 = o->ds0;
  co.ds_max = o->ds_max;
  co.max_points = o->max_points;
  co.detect_loop = 0;
  /* a Jacobian is a period with the variational equations: the corrector iterates on
   * the residual alone (a period without) while that converges fast */
  co.chord = 1;
  co.newton_max = 10;
  co.newton_fast = 4;
  if (o->turn > 0.0) {
    co.turn_target = o->turn;
    co.ds_max = o->ds_max_turn;
  }

  /* the small-amplitude state at either end, polished from the linear response */
  double ylo[4], yhi[4];
  shoot_linear_guess(&s->P, 1.0 + o->sigma1_min, ylo);
  shoot_linear_guess(&s->P, 1.0 + o->sigma1_max, yhi);
  int it;
  s->err[0] = '\0';
  /* end states: more Newton iterations than a continuation step gets.  An end
   * sitting on a resonance peak may not converge from the linear guess; the
   * branch traced from the other end then covers it. */
  cont_opts cn = co;
  cn.newton_max = 30;
  char e_hi[512] = "", e_lo[512] = "";
  int ok_hi = cont_newton(&pb, &cn, yhi, o->sigma1_max, &it, e_hi, sizeof e_hi) == 0;
  int ok_lo = cont_newton(&pb, &cn, ylo, o->sigma1_min, &it, e_lo, sizeof e_lo) == 0;
  /* strongly forced: the linear guess is too far off; let the transient
   * decay in time (Poincare map), then Newton again */
  if (!ok_hi) {
    shoot_linear_guess(&s->P, 1.0 + o->sigma1_max, yhi);
    ok_hi = settle(s, 1.0 + o->sigma1_max, yhi) == 0 &&
            cont_newton(&pb, &cn, yhi, o->sigma1_max, &it, e_hi, sizeof e_hi) == 0;
  }
  if (!ok_lo) {
    shoot_linear_guess(&s->P, 1.0 + o->sigma1_min, ylo);
    ok_lo = settle(s, 1.0 + o->sigma1_min, ylo) == 0 &&
            cont_newton(&pb, &cn, ylo, o->sigma1_min, &it, e_lo, sizeof e_lo) == 0;
  }
  if (!ok_hi && !ok_lo) {
    cp_errf(err, errsz, "shoot_frc_trace: no periodic orbit at either end of the range: %s%s%s",
            s->err[0] ? s->err : e_lo, s->err[0] ? "" : "; ", s->err[0] ? "" : e_hi);
    return -1;
  }
  if (!ok_lo) log_warn("analysis", "exact FRC: no orbit from the linear guess at sigma1 = %g (%s); tracing from %g",
                       o->sigma1_min, e_lo, o->sigma1_max);
  if (!ok_hi) log_warn("analysis", "exact FRC: no orbit from the linear guess at sigma1 = %g (%s); tracing from %g",
                       o->sigma1_max, e_hi, o->sigma1_min);

  cont_branch *b = NULL;
  int reached = 0;
  if (ok_lo) {
    co.dir = 1;
    if (cont_trace(&pb, &co, ylo, o->sigma1_min, &b, err, errsz) != 0 || frc_add(out, &brcap, b) != 0) {
      if (b) cp_errf(err, errsz, "shoot_frc_trace: out of memory");
      else if (s->err[0]) cp_errf(err, errsz, "shoot_frc_trace: %s", s->err);
      cont_branch_destroy(b);
      shoot_frc_free(out);
      return -1;
    }
    /* did the branch from below reach the upper end (its small-amplitude state, if known)? */
    const double *xe = b->x + (size_t)(b->np - 1) * 4;
    double d = 0.0, sc = 0.0;
    for (int i = 0; i < 4; i++) {
      /* theta = theta + 2 pi is the same state (an orbit that went over the top) */
      double di = i == 2 ? remainder(xe[i] - yhi[i], 2.0 * M_PI) : xe[i] - yhi[i];
      d = fmax(d, fabs(di));
      sc = fmax(sc, fabs(yhi[i]));
    }
    /* the same orbit up to Newton and continuation tolerances */
    reached = fabs(b->lam[b->np - 1] - o->sigma1_max) < 1e-9 && (!ok_hi || d <= 1e-5 * (1.0 + sc));
    log_debug("analysis", "exact FRC: branch end sigma1 = %.15g (range end %.15g), |x - x_end| = %.3g",
              b->lam[b->np - 1], o->sigma1_max, d);
    if (!reached && b->stop[0] == CONT_STOP_FAIL)
      log_warn("analysis", "exact FRC: branch from sigma1=%g stopped at %g (%s)", o->sigma1_min, b->lam[b->np - 1],
               s->err);
  }
  if (!reached && ok_hi) {
    cont_branch *b2 = NULL;
    co.dir = -1;
    if (cont_trace(&pb, &co, yhi, o->sigma1_max, &b2, err, errsz) != 0 || frc_add(out, &brcap, b2) != 0) {
      cont_branch_destroy(b2);
      shoot_frc_free(out);
      return -1;
    }
  }
  out->seconds = cp_now() - t0;
  out->nperiods = s->nperiods - np0;
  return 0;
}
