/* methods.c: the run functions of the analysis registry's rows (analysis.c):
 * the computation's results -> analysis_out structs and CSV files. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_int.h"
#include "csv.h"
#include "frc.h"
#include "log.h"
#include "mms.h"
#include "shoot.h"
#include "sweep.h"

static int oom(char *err, size_t errsz, const char *what) {
  cp_errf(err, errsz, "analysis: out of memory (%s)", what);
  return -1;
}

/* ------------------------------------------------------------ CSV rows */

/* One row: lead (the row's first fields, e.g. "3," or "", as text), the n
 * numbers at full precision (csv.h), then tail (",stable,1", or NULL). */
static void row(FILE *fp, const char *lead, const double *v, int n, const char *tail) {
  fputs(lead, fp);
  for (int i = 0; i < n; i++) {
    if (i) fputc(',', fp);
    csv_num(fp, v[i]);
  }
  if (tail) fputs(tail, fp);
  fputc('\n', fp);
}

/* ------------------------------------------------------------ MMS */

int analysis_run_mms(analysis_ctx *x, char *err, size_t errsz) {
  const cp_case *c = x->c;
  const cp_traj *tr = x->traj;
  const double *tau = x->tau;
  size_t n = x->n;
  analysis_result *r = x->res;
  mms_solution m;
  char e2[256] = "";
  if (mms_init(&m, &c->par, 2, c->y0, tau[0], e2, sizeof e2) != 0) {
    analysis_warn(r, "MMS reconstruction skipped: %s", e2);
    return 0;
  }
  for (int i = 0; i < m.nwarn; i++) analysis_warn(r, "MMS: %s", m.warn[i]);
  if (c->model == CP_MODEL_FULL)
    analysis_warn(r, "MMS: the expansion (11)-(12) is of the small-angle equations (8)-(9); the trajectory compared with "
            "is of the full equations (6)-(7)");
  r->mms_tau = malloc(n * sizeof(double));
  r->mms_xi = malloc(n * sizeof(double));
  r->mms_th = malloc(n * sizeof(double));
  if (!r->mms_tau || !r->mms_xi || !r->mms_th) return oom(err, errsz, "MMS");
  r->n_mms = n;
  if (tr) r->mms_err_xi = r->mms_err_th = 0.0;
  for (size_t i = 0; i < n; i++) {
    double y[4];
    mms_eval(&m, tau[i], y);
    r->mms_tau[i] = tau[i];
    r->mms_xi[i] = y[0];
    r->mms_th[i] = y[2];
    if (tr) {
      r->mms_err_xi = fmax(r->mms_err_xi, fabs(y[0] - tr->y[4 * i]));
      r->mms_err_th = fmax(r->mms_err_th, fabs(y[2] - tr->y[4 * i + 2]));
    }
  }
  r->out[ANALYSIS_MMS].done = 1;
  if (!x->outdir) return 0;
  analysis_file f;
  FILE *fp = analysis_csv_open(
      &f, x->outdir, "mms.csv", "tau,xi_mms,theta_mms,xi_exact,theta_exact,err_xi,err_theta", err, errsz,
      "multiple-scales reconstruction, second order (paper §3, eqs. 18-27, reconstitution of A, B); A(0) = "
      "%.17g%+.17gi, B(0) = %.17g%+.17gi; exact: %s",
      m.A0[0], m.A0[1], m.B0[0], m.B0[1],
      tr ? (c->model == CP_MODEL_FULL ? "CVODE, full equations (6)-(7)" : "CVODE, small-angle equations (8)-(9)")
         : "not given");
  if (!fp) return -1;
  for (size_t i = 0; i < n; i++) {
    if (tr) {
      double xe = tr->y[4 * i], te = tr->y[4 * i + 2];
      row(fp, "", (double[]){tau[i], r->mms_xi[i], r->mms_th[i], xe, te, r->mms_xi[i] - xe, r->mms_th[i] - te}, 7,
          NULL);
    } else {
      row(fp, "", (double[]){tau[i], r->mms_xi[i], r->mms_th[i]}, 3, ",,,,");
    }
  }
  return analysis_file_commit(&f, err, errsz);
}

/* ------------------------------------------------------------ slow flows */

/* the flow's time history from the case's initial amplitudes; slowflow_<flow>.csv */
static int history(analysis_ctx *x, sf_kind k, char *err, size_t errsz) {
  const cp_case *c = x->c;
  analysis_result *r = x->res;
  const sf_params *P = &r->sf;
  const double *tau = x->tau;
  size_t n = x->n;
  analysis_history *h = &r->hist[k];
  h->tau = malloc(n * sizeof(double));
  h->u = malloc(4 * n * sizeof(double));
  h->delta = malloc(n * sizeof(double));
  h->gamma = malloc(n * sizeof(double));
  if (!h->tau || !h->u || !h->delta || !h->gamma) return oom(err, errsz, "slow-flow history");
  memcpy(h->tau, tau, n * sizeof(double));
  double u0[4];
  if (c->analysis.a0 >= 0 && c->analysis.b0 >= 0) {
    u0[0] = c->analysis.a0;
    u0[1] = c->analysis.b0;
    u0[2] = c->analysis.phase1_0;
    u0[3] = c->analysis.phase2_0;
  } else {
    mms_slowflow_ic(P, c->y0, u0);
  }
  /* the polar form is singular at a = 0 or b = 0 (a state at rest): start
   * just off it, as the forcing would within the first instant, and say so */
  const double a_floor = 1e-6;
  if (fabs(u0[0]) < a_floor || fabs(u0[1]) < a_floor) {
    analysis_warn(r, "%s: initial amplitudes a = %.3g, b = %.3g lie on the polar form's singularity; started from %g instead",
         sf_name(k), u0[0], u0[1], a_floor);
    if (fabs(u0[0]) < a_floor) u0[0] = a_floor;
    if (fabs(u0[1]) < a_floor) u0[1] = a_floor;
  }
  size_t nout = 0;
  h->ok = sf_integrate_tol(k, P, u0, tau, n, c->analysis.slowflow_rtol, c->analysis.slowflow_atol, h->u, &nout, h->err,
                           sizeof h->err) == 0;
  h->n = nout;
  if (!h->ok) analysis_warn(r, "%s", h->err);
  for (size_t i = 0; i < h->n; i++) {
    double t = tau[i] - tau[0];
    h->delta[i] = P->sigma1 * t - h->u[4 * i + 2];
    h->gamma[i] = (P->sigma1 + P->sigma2) * t - h->u[4 * i + 2] - h->u[4 * i + 3];
  }
  if (!x->outdir) return 0;
  analysis_file f;
  FILE *fp = analysis_csv_open(&f, x->outdir, k == SF_PAPER34 ? "slowflow_paper34.csv" : "slowflow_corrected.csv",
                               "tau,a,b,theta1,theta2,delta,gamma", err, errsz,
                               "%s integrated with CVODE (BDF, rtol %g, atol %g); sigma1 = %.17g, sigma2 = %.17g; "
                               "theta1, theta2: modified phases of (32); delta, gamma: the figures' phases%s%s",
                               sf_name(k), c->analysis.slowflow_rtol, c->analysis.slowflow_atol, P->sigma1, P->sigma2,
                               h->ok ? "" : "; stopped: ", h->ok ? "" : h->err);
  if (!fp) return -1;
  for (size_t i = 0; i < h->n; i++)
    row(fp, "", (double[]){tau[i], h->u[4 * i], h->u[4 * i + 1], h->u[4 * i + 2], h->u[4 * i + 3], h->delta[i],
                           h->gamma[i]}, 7, NULL);
  return analysis_file_commit(&f, err, errsz);
}

/* 1 when sigma1 is not one of the npts grid values of [smin, smax] (the
 * grid's own formula, st_diagram_paper34's, so a grid row matches exactly) */
int analysis_off_grid(const cp_analysis_opts *a, double sigma1) {
  double smin = a->sigma1_min, smax = a->sigma1_max;
  int npts = a->sigma1_points;
  if (npts < 2) return 1;
  double k = nearbyint((sigma1 - smin) / (smax - smin) * (npts - 1));
  if (!(k >= 0 && k <= npts - 1)) return 1;
  return smin + (smax - smin) * k / (npts - 1) != sigma1;
}

static int write_steady_csv(const analysis_ctx *x, const char *name, const st_diagram *d, char *err, size_t errsz) {
  const cp_analysis_opts *a = &x->c->analysis;
  analysis_file f;
  FILE *fp = analysis_csv_open(
      &f, x->outdir, name,
      "branch,sigma1,a,b,theta1,theta2,stability,fold,resid,Gamma1,Gamma2,Gamma3,Gamma4,RH1,RH2,RH3,RH4,eig1_re,"
      "eig1_im,eig2_re,eig2_im,eig3_re,eig3_im,eig4_re,eig4_im,off_grid",
      err, errsz,
      "steady states of %s; stability from the analytic Jacobian, |Re lambda| <= %g ||J||_F counts as 0; Gamma1..4 of "
      "(39), RH1..4 of (40); off_grid = 1: sigma1 is not one of the %d grid values of [%.17g, %.17g] (%s)",
      sf_name(d->kind), ST_STAB_TOL, a->sigma1_points, a->sigma1_min, a->sigma1_max,
      d->kind == SF_PAPER34 ? "a fold located by bisection between grid values"
                            : "branches traced by continuation: their points lie between grid values");
  if (!fp) return -1;
  for (int i = 0; i < d->nbranch; i++)
    for (int j = 0; j < d->br[i].n; j++) {
      const st_point *p = &d->br[i].pt[j];
      char tail[8];
      fprintf(fp, "%d", i + 1);
      csv_nums(fp, (double[]){p->sigma1, p->u[0], p->u[1], p->u[2], p->u[3]}, 5);
      fprintf(fp, ",%s,%d,%.3g,", p->cls == ST_STABLE ? "stable" : (p->cls == ST_NEUTRAL ? "neutral" : "unstable"),
              p->fold, p->resid);
      double v[16];
      for (int k = 0; k < 4; k++)
        v[k] = p->gamma[k], v[4 + k] = p->rh[k], v[8 + 2 * k] = p->eig_re[k], v[9 + 2 * k] = p->eig_im[k];
      snprintf(tail, sizeof tail, ",%d", analysis_off_grid(a, p->sigma1));
      row(fp, "", v, 16, tail);
    }
  return analysis_file_commit(&f, err, errsz);
}

/* corrected flow: frc_trace branches -> st_diagram (points with a or b at the
 * polar guard are left out: their phases are undefined) */
static int corrected_diagram(const cp_case *c, const sf_params *P, st_diagram *d, analysis_result *r, char *err,
                             size_t errsz) {
  frc_opts o;
  frc_opts_default(&o);
  o.sigma1_min = c->analysis.sigma1_min;
  o.sigma1_max = c->analysis.sigma1_max;
  o.check_points = c->analysis.sigma1_points;
  frc_result fr;
  memset(&fr, 0, sizeof fr);
  st_diagram_init(d, SF_CORRECTED, P, o.sigma1_min, o.sigma1_max);
  if (frc_trace(P, &o, &fr, err, errsz) != 0) {
    frc_free(&fr);
    return -1;
  }
  int rc = 0, dropped = 0;
  for (int i = 0; i < fr.nbranch && rc == 0; i++) {
    const cont_branch *b = fr.br[i];
    int ib = st_diagram_new_branch(d, 0);
    if (ib < 0) {
      rc = -1;
      break;
    }
    for (int j = 0; j < b->np; j++) {
      const double *aux = b->aux + (size_t)j * (size_t)b->naux;
      st_point pt;
      memset(&pt, 0, sizeof pt);
      pt.sigma1 = b->lam[j];
      pt.u[0] = aux[FRC_AUX_A];
      pt.u[1] = aux[FRC_AUX_B];
      pt.u[2] = aux[FRC_AUX_TH1];
      pt.u[3] = aux[FRC_AUX_TH2];
      if (!(pt.u[0] >= SF_AMP_MIN && pt.u[1] >= SF_AMP_MIN)) {
        dropped++;
        continue;
      }
      if (st_diagram_push(d, ib, &pt) != 0) {
        rc = -1;
        break;
      }
    }
  }
  frc_free(&fr);
  if (rc != 0) return oom(err, errsz, "corrected branches");
  if (dropped) analysis_warn(r, "corrected flow: %d branch points with a or b below %g left out (polar phases undefined)",
                    dropped, SF_AMP_MIN);
  return st_diagram_analyse(d, err, errsz);
}

/* paper34: the time history, then every steady state from (34)'s quintic */
int analysis_run_paper34(analysis_ctx *x, char *err, size_t errsz) {
  const cp_case *c = x->c;
  analysis_out *m = &x->res->out[ANALYSIS_PAPER34];
  st_diagram d;
  st_diagram_init(&d, SF_PAPER34, &x->res->sf, c->analysis.sigma1_min, c->analysis.sigma1_max);
  int rc = -1;
  if (history(x, SF_PAPER34, err, errsz) != 0) goto done;
  if (st_diagram_paper34(&x->res->sf, c->analysis.sigma1_min, c->analysis.sigma1_max, c->analysis.sigma1_points, &d,
                         err, errsz) != 0)
    goto done;
  if (analysis_out_from_diagram(m, &d) != 0) {
    oom(err, errsz, "branches");
    goto done;
  }
  m->done = 1;
  snprintf(m->how, sizeof m->how, "the paper's (34): all roots of its quintic");
  rc = x->outdir ? write_steady_csv(x, "steady_paper34.csv", &d, err, errsz) : 0;
done:
  st_diagram_free(&d);
  return rc;
}

/* corrected: the time history, then the branches by continuation (a failure
 * of the continuation is a warning) */
int analysis_run_corrected(analysis_ctx *x, char *err, size_t errsz) {
  const cp_case *c = x->c;
  analysis_out *m = &x->res->out[ANALYSIS_CORRECTED];
  st_diagram d;
  st_diagram_init(&d, SF_CORRECTED, &x->res->sf, c->analysis.sigma1_min, c->analysis.sigma1_max);
  int rc = -1;
  char e2[256] = "";
  if (history(x, SF_CORRECTED, err, errsz) != 0) goto done;
  rc = 0;
  if (corrected_diagram(c, &x->res->sf, &d, x->res, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "corrected-flow steady states failed: %s", e2);
    goto done;
  }
  rc = -1;
  if (analysis_out_from_diagram(m, &d) != 0) {
    oom(err, errsz, "branches");
    goto done;
  }
  m->done = 1;
  snprintf(m->how, sizeof m->how, "corrected slow flow (docs/theory.md §7): continuation, cubic's roots as certificate");
  rc = x->outdir ? write_steady_csv(x, "steady_corrected.csv", &d, err, errsz) : 0;
done:
  st_diagram_free(&d);
  return rc;
}

/* ------------------------------------------------------------ exact response and sweeps */

void analysis_shoot_opts(const cp_case *c, shoot_opts *o) {
  shoot_opts_default(o);
  o->rtol = c->analysis.shoot_rtol;
  o->atol = c->analysis.shoot_atol;
  o->newton_tol = c->analysis.shoot_tol;
  o->nsamples = c->analysis.shoot_samples;
}

/* A shooter for the case's equations, or NULL after a warning naming what is skipped. */
static shooter *case_shooter(analysis_ctx *x, const char *what) {
  shooter *s = NULL;
  shoot_opts so;
  analysis_shoot_opts(x->c, &so);
  char e2[256] = "";
  if (shoot_create(&x->c->par, x->c->model, &so, &s, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "%s skipped: %s", what, e2);
    return NULL;
  }
  return s;
}

static int write_exact_csv(const analysis_ctx *x, const shoot_frc *fr, char *err, size_t errsz) {
  const cp_analysis_opts *a = &x->c->analysis;
  analysis_file f;
  FILE *fp = analysis_csv_open(
      &f, x->outdir, "exact_frc.csv",
      "branch,sigma1,amp_xi,amp_theta,ptp_xi,ptp_theta,stable,max_abs_multiplier,phase_xi,phase_theta,mean_theta,"
      "period_tau,xi0,xi_dot0,theta0,theta_dot0,mult1_re,mult1_im,mult2_re,mult2_im,mult3_re,mult3_im,mult4_re,"
      "mult4_im",
      err, errsz,
      "exact periodic responses of the %s equations by shooting + pseudo-arclength continuation (CVODE rtol %g, atol "
      "%g; periodic to %g; %d samples per period); amplitudes: first harmonic at the forcing frequency, x ~ amp cos(p "
      "tau - phase); multipliers: Floquet; xi0..theta_dot0: the orbit's state at forcing phase 0 (tau = 0 mod "
      "period_tau = 2 pi/(1 + sigma1))",
      analysis_model_name(x->c), a->shoot_rtol, a->shoot_atol, a->shoot_tol, a->shoot_samples);
  if (!fp) return -1;
  for (int i = 0; i < fr->nbranch; i++) {
    const cont_branch *b = fr->br[i];
    for (int j = 0; j < b->np; j++) {
      const double *aux = b->aux + (size_t)j * (size_t)b->naux;
      const double *wr = b->wr + (size_t)j * (size_t)b->neig, *wi = b->wi + (size_t)j * (size_t)b->neig;
      double mm = 0.0, v[16];
      for (int k = 0; k < b->neig; k++) mm = fmax(mm, hypot(wr[k], wi[k]));
      fprintf(fp, "%d", i + 1);
      csv_nums(fp, (double[]){b->lam[j], aux[SHOOT_AUX_AMP_XI], aux[SHOOT_AUX_AMP_TH], aux[SHOOT_AUX_PTP_XI],
                              aux[SHOOT_AUX_PTP_TH]}, 5);
      fprintf(fp, ",%d", b->stable[j]);
      for (int k = 0; k < 4; k++) v[2 * k] = k < b->neig ? wr[k] : NAN, v[2 * k + 1] = k < b->neig ? wi[k] : NAN;
      csv_nums(fp, (double[]){mm, aux[SHOOT_AUX_PHASE_XI], aux[SHOOT_AUX_PHASE_TH], aux[SHOOT_AUX_MEAN_TH],
                              2.0 * M_PI / (1.0 + b->lam[j])}, 5);
      csv_nums(fp, b->x + (size_t)j * (size_t)b->n, 4);
      row(fp, ",", v, 8, NULL);
    }
  }
  return analysis_file_commit(&f, err, errsz);
}

/* the exact orbit through a located event's state: one shooting period with
 * the variational equations (analysis_events_describe) */
static int shoot_event_orbit(void *user, double p, const double *x, shoot_orbit *orb) {
  char e2[256];
  return shoot_describe(user, p, x, orb, e2, sizeof e2);
}

/* exact: periodic orbits by shooting + continuation, stability from the Floquet multipliers */
int analysis_run_exact(analysis_ctx *x, char *err, size_t errsz) {
  const cp_case *c = x->c;
  analysis_out *m = &x->res->out[ANALYSIS_EXACT];
  shooter *s = case_shooter(x, "exact FRC");
  if (!s) return 0;
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = c->analysis.sigma1_min;
  fo.sigma1_max = c->analysis.sigma1_max;
  shoot_frc fr;
  memset(&fr, 0, sizeof fr);
  int rc = 0;
  char e2[256] = "";
  if (shoot_frc_trace(s, &fo, &fr, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "exact FRC failed: %s", e2);
    goto done;
  }
  m->smin = fo.sigma1_min;
  m->smax = fo.sigma1_max;
  for (int i = 0; i < fr.nbranch; i++)
    log_debug("analysis", "exact branch %d: %d points, %d events, %ld residuals, %ld Jacobians, %ld periods in all",
              i + 1, fr.br[i]->np, fr.br[i]->nev, fr.br[i]->nres, fr.br[i]->njac, fr.nperiods);
  rc = -1;
  if (analysis_out_from_orbits(m, &fr, NULL, NULL) != 0) goto nomem;
  if (analysis_events_describe(m, &fr, shoot_event_orbit, s) != 0) goto nomem;
  for (int e = 0; e < m->nevent; e++)
    if (!m->evorb[e].ok)
      analysis_warn(x->res, "exact: the %s orbit at sigma1 = %.8g could not be described (events.csv: nan)",
                    m->ev[e].kind, m->ev[e].sigma1);
  m->done = 1;
  snprintf(m->how, sizeof m->how, "shooting + pseudo-arclength continuation (CVODE rtol %.2g)", c->analysis.shoot_rtol);
  rc = x->outdir ? write_exact_csv(x, &fr, err, errsz) : 0;
  if (rc == 0 && c->analysis.n_exact_at > 0) rc = analysis_exact_at_write(x, s, &fr, err, errsz);
  goto done;
nomem:
  rc = oom(err, errsz, "exact FRC");
done:
  shoot_frc_free(&fr);
  shoot_destroy(s);
  return rc;
}

static int write_sweep_csv(const analysis_ctx *x, int d, const sweep_result *sw, char *err, size_t errsz) {
  analysis_file f;
  FILE *fp = analysis_csv_open(
      &f, x->outdir, d == 0 ? "sweep_up.csv" : "sweep_down.csv",
      "sigma1,amp_xi,amp_theta,ptp_xi,ptp_theta,max_abs_multiplier,periods,converged", err, errsz,
      "%s-sweep in time of the %s equations (state carried over between sigma1 values; where not converged, the "
      "amplitudes are the largest over the last periods of the modulated motion)",
      d == 0 ? "up" : "down", analysis_model_name(x->c));
  if (!fp) return -1;
  for (int j = 0; j < sw->n; j++) {
    char tail[32];
    snprintf(tail, sizeof tail, ",%d,%d", sw->periods[j], sw->converged[j]);
    row(fp, "", (double[]){sw->sigma1[j], sw->amp_xi[j], sw->amp_th[j], sw->ptp_xi[j], sw->ptp_th[j], sw->max_mult[j]},
        6, tail);
  }
  return analysis_file_commit(&f, err, errsz);
}

/* sweeps: up ([0]) and down ([1]) in time, the state carried over between sigma1 values */
int analysis_run_sweeps(analysis_ctx *x, char *err, size_t errsz) {
  const cp_case *c = x->c;
  analysis_out *m = &x->res->out[ANALYSIS_SWEEPS];
  shooter *s = case_shooter(x, "sweeps");
  if (!s) return 0;
  sweep_opts wo;
  sweep_opts_default(&wo);
  wo.sigma1_min = m->smin = c->analysis.sigma1_min;
  wo.sigma1_max = m->smax = c->analysis.sigma1_max;
  /* a sweep settles each sigma1 in time (slow when damping is light): its
   * own point count, no finer than the case's sigma1 grid */
  wo.npoints = c->analysis.sweep_points;
  if (c->analysis.sigma1_points >= 2 && c->analysis.sigma1_points < wo.npoints) wo.npoints = c->analysis.sigma1_points;
  int rc = 0;
  if (analysis_out_branches(m, 2) != 0) {
    shoot_destroy(s);
    return oom(err, errsz, "sweeps");
  }
  m->nbranch = 2;
  /* up and down at once, on both cores */
  sweep_result *both[2] = {NULL, NULL};
  char eb[2][256] = {"", ""};
  sweep_run_both(s, &wo, &both[0], &both[1], eb[0], eb[1], sizeof eb[0]);
  for (int d = 0; d < 2 && rc == 0; d++) {
    sweep_result *sw = both[d];
    both[d] = NULL;
    if (!sw) {
      analysis_warn(x->res, "sweep %s failed: %s", d == 0 ? "up" : "down", eb[d]);
      continue;
    }
    analysis_branch *ab = &m->br[d];
    if (analysis_branch_alloc(ab, sw->n) != 0) {
      rc = oom(err, errsz, "sweeps");
    } else {
      int nc = 0;
      for (int j = 0; j < sw->n; j++) {
        ab->sigma1[j] = sw->sigma1[j];
        ab->a[j] = sw->amp_xi[j];
        ab->b[j] = sw->amp_th[j];
        /* not settled (modulated or slow): no orbit to classify (the figures draw it open) */
        ab->stable[j] = !sw->converged[j] ? ANALYSIS_UNKNOWN : sw->max_mult[j] < 1.0 ? ANALYSIS_STABLE : ANALYSIS_UNSTABLE;
        nc += !sw->converged[j];
      }
      if (nc)
        analysis_warn(x->res, "sweep %s: %d of %d sigma1 values did not settle (quasi-periodic or slow)",
                      d == 0 ? "up" : "down", nc, sw->n);
      if (x->outdir) rc = write_sweep_csv(x, d, sw, err, errsz);
    }
    sweep_destroy(sw);
  }
  sweep_destroy(both[1]); /* left over when the up-sweep's output failed */
  if (rc == 0 && analysis_out_finish(m, NULL) != 0) rc = oom(err, errsz, "sweeps");
  m->done = rc == 0;
  shoot_destroy(s);
  return rc;
}
