/* model.c: the paper's equations of motion (6)-(7) and (8)-(9). */
#include "model.h"

#include <math.h>

/* Generalised forces and accelerations share this decomposition:
 *   [1      mu c] [xi'']   [r1]
 *   [mu a c    1] [th''] = [r2]
 * with c = cos th (full) or 1 (small-angle). */
typedef struct {
  double c, s;        /* cos th, sin th (small-angle: 1, th) */
  double r1, r2;      /* right-hand sides */
  double D;           /* determinant 1 - mu^2 alpha c^2 */
} parts;

/* force = f cos(p tau); c, s = cos th, sin th (full model; ignored for small-angle) */
static int split_cs(const cp_params *P, cp_model model, double force, double c, double s, const double y[4],
                    parts *q) {
  double th = y[2], thd = y[3];
  if (model == CP_MODEL_FULL) {
    q->c = c;
    q->s = s;
    q->r1 = force - P->c1 * y[1] - y[0] + P->mu * thd * thd * q->s;
    q->r2 = P->alpha * force * q->c - P->c2 * thd - P->K * P->K * q->s;
  } else {
    q->c = 1.0;
    q->s = th;
    q->r1 = force - P->c1 * y[1] - y[0] + P->mu * thd * thd * th;
    q->r2 = P->alpha * force - P->c2 * thd - P->K * P->K * th;
  }
  q->D = 1.0 - P->mu * P->mu * P->alpha * q->c * q->c;
  /* mu^2 alpha c^2 -> 1 makes the mass matrix singular (rejected by case_load). */
  return (q->D > 1e-12) ? 0 : -1;
}

static int split(const cp_params *P, cp_model model, double tau, const double y[4], parts *q) {
  int full = model == CP_MODEL_FULL;
  return split_cs(P, model, P->f * cos(P->p * tau), full ? cos(y[2]) : 1.0, full ? sin(y[2]) : y[2], y, q);
}

double model_mass_det(const cp_params *P, cp_model model, double th) {
  double c = (model == CP_MODEL_FULL) ? cos(th) : 1.0;
  return 1.0 - P->mu * P->mu * P->alpha * c * c;
}

int model_rhs(const cp_params *P, cp_model model, double tau, const double y[4], double dy[4]) {
  parts q;
  if (split(P, model, tau, y, &q) != 0) return -1;
  dy[0] = y[1];
  dy[1] = (q.r1 - P->mu * q.c * q.r2) / q.D;
  dy[2] = y[3];
  dy[3] = (q.r2 - P->mu * P->alpha * q.c * q.r1) / q.D;
  return 0;
}

int model_jac(const cp_params *P, cp_model model, double tau, const double y[4], double J[16]) {
  int full = model == CP_MODEL_FULL;
  return model_jac_cs(P, model, P->f * cos(P->p * tau), full ? cos(y[2]) : 1.0, full ? sin(y[2]) : y[2], y, J);
}

int model_jac_cs(const cp_params *P, cp_model model, double force, double c, double s, const double y[4],
                 double J[16]) {
  parts q;
  if (split_cs(P, model, force, c, s, y, &q) != 0) return -1;
  double mu = P->mu, al = P->alpha, K2 = P->K * P->K;
  double thd = y[3];
  int full = (model == CP_MODEL_FULL);

  /* partial derivatives of r1, r2 with respect to (xi, xi', th, th') */
  double dr1[4] = {-1.0, -P->c1, 0.0, 0.0};
  double dr2[4] = {0.0, 0.0, 0.0, -P->c2};
  if (full) {
    dr1[2] = mu * thd * thd * q.c;
    dr1[3] = 2.0 * mu * thd * q.s;
    dr2[2] = -al * force * q.s - K2 * q.c;
  } else {
    dr1[2] = mu * thd * thd;
    dr1[3] = 2.0 * mu * thd * y[2];
    dr2[2] = -K2;
  }
  double a1 = (q.r1 - mu * q.c * q.r2) / q.D;
  double a2 = (q.r2 - mu * al * q.c * q.r1) / q.D;

  for (int i = 0; i < 16; i++) J[i] = 0.0;
  J[0 * 4 + 1] = 1.0;
  J[2 * 4 + 3] = 1.0;
  for (int j = 0; j < 4; j++) {
    double dn1 = dr1[j] - mu * q.c * dr2[j];
    double dn2 = dr2[j] - mu * al * q.c * dr1[j];
    if (full && j == 2) {
      /* c = cos th also varies: dc/dth = -s, dD/dth = 2 mu^2 alpha c s */
      double dD = 2.0 * mu * mu * al * q.c * q.s;
      dn1 += mu * q.s * q.r2;
      dn2 += mu * al * q.s * q.r1;
      J[1 * 4 + j] = (dn1 - a1 * dD) / q.D;
      J[3 * 4 + j] = (dn2 - a2 * dD) / q.D;
    } else {
      J[1 * 4 + j] = dn1 / q.D;
      J[3 * 4 + j] = dn2 / q.D;
    }
  }
  return 0;
}

int model_dfdp(const cp_params *P, cp_model model, double tau, const double y[4], double d[4]) {
  parts q;
  if (split(P, model, tau, y, &q) != 0) return -1;
  double dforce = -P->f * tau * sin(P->p * tau);
  double dr1 = dforce;
  double dr2 = P->alpha * dforce * q.c;
  d[0] = 0.0;
  d[1] = (dr1 - P->mu * q.c * dr2) / q.D;
  d[2] = 0.0;
  d[3] = (dr2 - P->mu * P->alpha * q.c * dr1) / q.D;
  return 0;
}

double model_energy(const cp_params *P, cp_model model, const double y[4]) {
  double c = (model == CP_MODEL_FULL) ? cos(y[2]) : 1.0;
  double kin = 0.5 * y[1] * y[1] + P->mu * c * y[1] * y[3] + y[3] * y[3] / (2.0 * P->alpha);
  double pot = 0.5 * y[0] * y[0];
  if (model == CP_MODEL_FULL)
    pot += P->K * P->K / P->alpha * (1.0 - cos(y[2]));
  else
    pot += P->K * P->K / P->alpha * 0.5 * y[2] * y[2];
  return kin + pot;
}

double model_power(const cp_params *P, cp_model model, double tau, const double y[4]) {
  double force = P->f * cos(P->p * tau);
  double qx = force - P->c1 * y[1];
  if (model == CP_MODEL_FULL) {
    double qth = (force * P->alpha * cos(y[2]) - P->c2 * y[3]) / P->alpha;
    return qx * y[1] + qth * y[3];
  }
  /* small-angle: the kept mu th'^2 th term is not derived from a potential
   * (docs/theory.md §6), so it appears as a power term mu th th'^2 xi'. */
  double qth = (force * P->alpha - P->c2 * y[3]) / P->alpha;
  return qx * y[1] + qth * y[3] + P->mu * y[2] * y[3] * y[3] * y[1];
}

int model_linear_freqs(const cp_params *P, double w[2]) {
  /* det(S - w^2 M0) = 0 with M0 = [[1, mu],[mu alpha, 1]], S = diag(1, K^2):
   * (1 - mu^2 alpha) w^4 - (1 + K^2) w^2 + K^2 = 0 */
  double a = 1.0 - P->mu * P->mu * P->alpha;
  double b = -(1.0 + P->K * P->K);
  double c = P->K * P->K;
  double disc = b * b - 4.0 * a * c;
  if (a <= 0.0 || disc < 0.0) return -1;
  double sq = sqrt(disc);
  /* stable form of the quadratic roots */
  double qq = -0.5 * (b - sq);
  double x1 = qq / a, x2 = c / qq;
  if (x1 <= 0.0 || x2 <= 0.0) return -1;
  double lo = x1 < x2 ? x1 : x2, hi = x1 < x2 ? x2 : x1;
  w[0] = sqrt(lo);
  w[1] = sqrt(hi);
  return 0;
}
