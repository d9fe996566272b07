/* frc.c: equilibrium branches of the corrected slow flow by continuation in
 * sigma1 (Cartesian coordinates), multistart, and the cubic certificate. */
#include "frc.h"

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "linalg.h"
#include "log.h"

void frc_opts_default(frc_opts *o) {
  o->sigma1_min = -0.1;
  o->sigma1_max = 0.1;
  o->check_points = 201;
  o->seed_sigma1 = 5;
  o->seed_grid = 4;
  o->ds_max = 5e-3;
  o->stab_tol = 1e-9;
}

void frc_rhs(const sf_params *P, const double z[4], double dz[4]) {
  double K = P->K, g = 0.5 * P->mu * K * K * (1.0 + 0.25 * (z[2] * z[2] + z[3] * z[3]));
  double h = P->alpha * P->mu / (2.0 * K), e = P->alpha * P->f / (2.0 * K), s2 = P->sigma1 + P->sigma2;
  dz[0] = -0.5 * P->c1 * z[0] - P->sigma1 * z[1] - g * z[3];
  dz[1] = -0.5 * P->c1 * z[1] + P->sigma1 * z[0] + g * z[2] + 0.5 * P->f;
  dz[2] = -0.5 * P->c2 * z[2] - s2 * z[3] - h * z[1];
  dz[3] = -0.5 * P->c2 * z[3] + s2 * z[2] + h * z[0] + e;
}

void frc_jac(const sf_params *P, const double z[4], double J[16], double *dsig) {
  double K = P->K, G0 = 0.5 * P->mu * K * K;
  double g = G0 * (1.0 + 0.25 * (z[2] * z[2] + z[3] * z[3]));
  double gP = 0.5 * G0 * z[2], gQ = 0.5 * G0 * z[3]; /* dg/dP2, dg/dQ2 */
  double h = P->alpha * P->mu / (2.0 * K), s2 = P->sigma1 + P->sigma2, c1 = 0.5 * P->c1, c2 = 0.5 * P->c2;
  double Jl[16] = {-c1, -P->sigma1, -z[3] * gP, -g - z[3] * gQ,
                   P->sigma1, -c1, g + z[2] * gP, z[2] * gQ,
                   0.0, -h, -c2, -s2,
                   h, 0.0, s2, -c2};
  memcpy(J, Jl, sizeof Jl);
  if (dsig) {
    dsig[0] = -z[1];
    dsig[1] = z[0];
    dsig[2] = -z[3];
    dsig[3] = z[2];
  }
}

void frc_to_polar(const double z[4], double u[4]) {
  u[0] = hypot(z[0], z[1]);
  u[1] = hypot(z[2], z[3]);
  double t1 = atan2(z[1], z[0]), t12 = atan2(z[3], z[2]);
  u[2] = t1;
  u[3] = remainder(t12 - t1, 2.0 * M_PI);
}

void frc_to_cart(const double u[4], double z[4]) {
  z[0] = u[0] * cos(u[2]);
  z[1] = u[0] * sin(u[2]);
  z[2] = u[1] * cos(u[2] + u[3]);
  z[3] = u[1] * sin(u[2] + u[3]);
}

/* Newton on frc_rhs at fixed sigma1; returns 0 when |F| <= 1e-14 scale. */
static int polish(const sf_params *P, double z[4]) {
  double F[4], J[16];
  for (int it = 0; it < 8; it++) {
    frc_rhs(P, z, F);
    double fn = fmax(fmax(fabs(F[0]), fabs(F[1])), fmax(fabs(F[2]), fabs(F[3])));
    if (fn <= 1e-15 * (1.0 + P->f)) return 0;
    frc_jac(P, z, J, NULL);
    if (la_solve(4, J, F) != 0) return -1;
    for (int i = 0; i < 4; i++) z[i] -= F[i];
  }
  frc_rhs(P, z, F);
  double fn = fmax(fmax(fabs(F[0]), fabs(F[1])), fmax(fabs(F[2]), fabs(F[3])));
  return fn <= 1e-12 ? 0 : -1;
}

int frc_equilibria(const sf_params *P, double z[3][4]) {
  double complex L1 = -0.5 * P->c1 + I * P->sigma1, L2 = -0.5 * P->c2 + I * (P->sigma1 + P->sigma2);
  if (cabs(L1) < 1e-15) return -1;
  double K = P->K, G0 = 0.5 * P->mu * K * K, h = P->alpha * P->mu / (2.0 * K), e = P->alpha * P->f / (2.0 * K);
  /* Z2 (g0 + g1 b^2) = C after eliminating Z1 */
  double complex g0 = L2 + h * G0 / L1, g1 = h * G0 / (4.0 * L1), C = -(h * P->f / (2.0 * L1) + I * e);
  double c[4] = {-creal(C * conj(C)), creal(g0 * conj(g0)), 2.0 * creal(g0 * conj(g1)), creal(g1 * conj(g1))};
  double roots[3];
  int nr = la_poly_real_roots(3, c, 1e-7, roots);
  if (nr < 0) return -1;
  int count = 0;
  for (int k = 0; k < nr; k++) {
    double r2 = roots[k];
    if (r2 < -1e-14) continue;
    if (r2 < 0.0) r2 = 0.0;
    double complex Z2 = C / (g0 + g1 * r2);
    double complex Z1 = -(I * G0 * (1.0 + 0.25 * r2) * Z2 + 0.5 * I * P->f) / L1;
    double w[4] = {creal(Z1), cimag(Z1), creal(Z2), cimag(Z2)};
    if (polish(P, w) != 0) continue;
    /* a nearly double root (close to a fold) can come back twice */
    int dup = 0;
    for (int j = 0; j < count; j++) {
      double d = 0.0;
      for (int i = 0; i < 4; i++) d = fmax(d, fabs(w[i] - z[j][i]));
      if (d < 1e-9 * (1.0 + fabs(w[2]) + fabs(w[3]))) dup = 1;
    }
    if (!dup && count < 3) memcpy(z[count++], w, sizeof w);
  }
  return count;
}

/* ---- continuation callbacks ---------------------------------------------- */

static int cb_res(void *user, const double *x, double lam, double *F) {
  sf_params P = *(const sf_params *)user;
  P.sigma1 = lam;
  frc_rhs(&P, x, F);
  return 0;
}

static int cb_jac(void *user, const double *x, double lam, double *J, double *F, int *fw) {
  sf_params P = *(const sf_params *)user;
  P.sigma1 = lam;
  double Jx[16], ds[4];
  frc_jac(&P, x, Jx, ds);
  for (int i = 0; i < 4; i++) {
    for (int j = 0; j < 4; j++) J[i * 5 + j] = Jx[i * 4 + j];
    J[i * 5 + 4] = ds[i];
  }
  frc_rhs(&P, x, F);
  *fw = 1;
  return 0;
}

static int cb_test(void *user, const double *x, double lam, double *wr, double *wi, double *aux) {
  sf_params P = *(const sf_params *)user;
  P.sigma1 = lam;
  double J[16], u[4], du[4];
  frc_jac(&P, x, J, NULL);
  if (la_eig(4, J, wr, wi) != 0) return -1;
  frc_to_polar(x, u);
  for (int i = 0; i < 4; i++) aux[i] = u[i];
  /* the same point in the polar flow of slowflow.h: residual as a cross-check */
  if (sf_rhs(SF_CORRECTED, &P, u, du) == 0)
    aux[FRC_AUX_RES] = fmax(fmax(fabs(du[0]), fabs(du[1])), fmax(fabs(du[2]), fabs(du[3])));
  else
    aux[FRC_AUX_RES] = NAN;
  return 0;
}

static void frc_problem(sf_params *P, cont_problem *pb) {
  pb->n = 4;
  pb->res = cb_res;
  pb->jac = cb_jac;
  pb->test = cb_test;
  pb->spectrum = CONT_SPEC_EIGEN;
  pb->neig = 4;
  pb->naux = FRC_NAUX;
  pb->user = P;
}

/* ---- branch bookkeeping --------------------------------------------------- */

void frc_free(frc_result *r) {
  if (!r) return;
  for (int i = 0; i < r->nbranch; i++) cont_branch_destroy(r->br[i]);
  free(r->br);
  r->br = NULL;
  r->nbranch = 0;
}

/* distance from (z, s) to the segment between points i, i+1 of b */
static double seg_dist(const cont_branch *b, int i, const double z[4], double s, double *len) {
  const double *x0 = b->x + (size_t)i * 4, *x1 = x0 + 4;
  double d[5], v[5];
  for (int k = 0; k < 4; k++) {
    d[k] = x1[k] - x0[k];
    v[k] = z[k] - x0[k];
  }
  d[4] = b->lam[i + 1] - b->lam[i];
  v[4] = s - b->lam[i];
  double dd = 0.0, dv = 0.0;
  for (int k = 0; k < 5; k++) {
    dd += d[k] * d[k];
    dv += d[k] * v[k];
  }
  double t = dd > 0.0 ? fmin(1.0, fmax(0.0, dv / dd)) : 0.0, r = 0.0;
  for (int k = 0; k < 5; k++) r += (v[k] - t * d[k]) * (v[k] - t * d[k]);
  *len = sqrt(dd);
  return sqrt(r);
}

/* 1 if (z, sigma1) lies on a traced branch: within a quarter of a segment's
 * length of its chord (the chord-to-arc gap is below L max_turn / 8 ~ 0.04 L). */
static int covered(const frc_result *r, const double z[4], double s) {
  for (int k = 0; k < r->nbranch; k++) {
    const cont_branch *b = r->br[k];
    for (int i = 0; i + 1 < b->np; i++) {
      if (s < fmin(b->lam[i], b->lam[i + 1]) - 1e-3 || s > fmax(b->lam[i], b->lam[i + 1]) + 1e-3) continue;
      double len, d = seg_dist(b, i, z, s, &len);
      if (d <= 0.25 * len + 1e-9) return 1;
    }
    if (b->np == 1) {
      double d = fabs(b->lam[0] - s);
      for (int i = 0; i < 4; i++) d = fmax(d, fabs(b->x[i] - z[i]));
      if (d < 1e-9) return 1;
    }
  }
  return 0;
}

int frc_count_at(const frc_result *r, double s) {
  int c = 0;
  for (int k = 0; k < r->nbranch; k++) {
    const cont_branch *b = r->br[k];
    for (int i = 0; i + 1 < b->np; i++) {
      double l0 = b->lam[i], l1 = b->lam[i + 1];
      int last = (i + 2 == b->np);
      if ((l0 <= s && s < l1) || (l1 <= s && s < l0) || (last && s == l1)) c++;
    }
  }
  return c;
}

static int add_branch(frc_result *r, size_t *cap, cont_branch *b) {
  if (buf_grow((void **)&r->br, cap, (size_t)r->nbranch + 1, sizeof *r->br) != 0) return -1;
  r->br[r->nbranch++] = b;
  return 0;
}

/* trace from (z, s) in direction dir and keep the branch */
static int trace_from(sf_params *P, const cont_opts *co0, const double z[4], double s, int dir, frc_result *r,
                      size_t *brcap, char *err, size_t errsz) {
  cont_problem pb;
  frc_problem(P, &pb);
  cont_opts co = *co0;
  co.dir = dir;
  cont_branch *b = NULL;
  if (cont_trace(&pb, &co, z, s, &b, err, errsz) != 0) return -1;
  if (add_branch(r, brcap, b) != 0) {
    cont_branch_destroy(b);
    cp_errf(err, errsz, "frc_trace: out of memory");
    return -1;
  }
  return 0;
}

/* the smallest-b equilibrium at s (the small-amplitude state far from resonance) */
static int small_state(const sf_params *P0, double s, double z[4], int *count) {
  sf_params P = *P0;
  P.sigma1 = s;
  double e[3][4];
  int n = frc_equilibria(&P, e);
  *count = n;
  if (n <= 0) return -1;
  int best = 0;
  for (int k = 1; k < n; k++)
    if (hypot(e[k][2], e[k][3]) < hypot(e[best][2], e[best][3])) best = k;
  memcpy(z, e[best], sizeof(double) * 4);
  return 0;
}

int frc_trace(const sf_params *P0, const frc_opts *o, frc_result *out, char *err, size_t errsz) {
  memset(out, 0, sizeof(*out));
  size_t brcap = 0; /* of out->br */
  double t0 = cp_now();
  sf_params P = *P0;
  cont_opts co;
  cont_opts_default(&co);
  co.lam_min = o->sigma1_min;
  co.lam_max = o->sigma1_max;
  co.ds_max = o->ds_max;
  co.ds0 = 0.5 * o->ds_max;
  co.tol = 1e-13 * (1.0 + fabs(P.f)) + 1e-14;
  co.stab_tol = o->stab_tol;
  co.locate_tol = 1e-11;
  co.max_points = 20000;

  /* 1. from the small-amplitude state at each end */
  double zlo[4], zhi[4];
  int nlo, nhi;
  if (small_state(&P, o->sigma1_min, zlo, &nlo) != 0 || small_state(&P, o->sigma1_max, zhi, &nhi) != 0) {
    cp_errf(err, errsz, "frc_trace: no equilibrium at the ends of [%g, %g] (degenerate c1 = sigma1 = 0?)",
            o->sigma1_min, o->sigma1_max);
    return -1;
  }
  if (nlo > 1 || nhi > 1)
    log_warn("analysis", "corrected slow flow: %d / %d equilibria at the range ends: the end states are not unique",
             nlo, nhi);
  if (trace_from(&P, &co, zlo, o->sigma1_min, +1, out, &brcap, err, errsz) != 0) goto fail;
  if (!covered(out, zhi, o->sigma1_max) && trace_from(&P, &co, zhi, o->sigma1_max, -1, out, &brcap, err, errsz) != 0)
    goto fail;

  /* 2. polar multistart: a, b log-spaced, phases spread over the circle */
  cont_problem pb;
  frc_problem(&P, &pb);
  cont_opts cn = co;
  cn.newton_max = 40;
  cn.tol = 1e-12;
  int g = o->seed_grid > 1 ? o->seed_grid : 2;
  for (int is = 0; is < o->seed_sigma1; is++) {
    double s = o->sigma1_min + (o->sigma1_max - o->sigma1_min) * (is + 0.5) / o->seed_sigma1;
    for (int ia = 0; ia < g; ia++)
      for (int ib = 0; ib < g; ib++)
        for (int i1 = 0; i1 < g; i1++)
          for (int i2 = 0; i2 < g; i2++) {
            double u[4] = {2.0 * pow(10.0, -3.0 + 3.0 * ia / (g - 1)), 2.0 * pow(10.0, -3.0 + 3.0 * ib / (g - 1)),
                           2.0 * M_PI * (i1 + 0.25) / g, 2.0 * M_PI * (i2 + 0.5) / g};
            double z[4];
            frc_to_cart(u, z);
            out->nseeds++;
            int it;
            if (cont_newton(&pb, &cn, z, s, &it, NULL, 0) != 0) continue;
            if (covered(out, z, s)) continue;
            if (trace_from(&P, &co, z, s, 0, out, &brcap, err, errsz) != 0) goto fail;
          }
  }

  /* 3. certificate: every root of the cubic on the check grid lies on a branch */
  int nc = o->check_points > 1 ? o->check_points : 2;
  for (int ic = 0; ic < nc; ic++) {
    double s = o->sigma1_min + (o->sigma1_max - o->sigma1_min) * ic / (nc - 1);
    sf_params Ps = P;
    Ps.sigma1 = s;
    double e[3][4];
    int n = frc_equilibria(&Ps, e);
    if (n > out->max_count) out->max_count = n;
    for (int k = 0; k < n; k++) {
      if (covered(out, e[k], s)) continue;
      out->added_by_check++;
      if (trace_from(&P, &co, e[k], s, 0, out, &brcap, err, errsz) != 0) goto fail;
    }
  }
  out->seconds = cp_now() - t0;
  return 0;
fail:
  frc_free(out);
  return -1;
}
