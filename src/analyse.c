/* analyse.c: the per-case analysis driver (MMS, slow flows, steady states, exact FRC, sweeps). */
#include "analyse.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "frc.h"
#include "meta.h"
#include "fs.h"
#include "log.h"
#include "mms.h"
#include "shoot.h"
#include "steady.h"
#include "sweep.h"

static void warn(cp_analysis_result *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(cp_analysis_result *r, const char *fmt, ...) {
  if (r->nwarn >= AN_MAX_WARN) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->warn[r->nwarn], AN_WARN_LEN, fmt, ap);
  va_end(ap);
  log_warn("analyse", "%s", r->warn[r->nwarn]);
  r->nwarn++;
}

static void branch_free(an_branch *b) {
  free(b->sigma1);
  free(b->a);
  free(b->b);
  free(b->stable);
  memset(b, 0, sizeof *b);
}

static int branch_alloc(an_branch *b, int n) {
  memset(b, 0, sizeof *b);
  size_t m = n > 0 ? (size_t)n : 1;
  b->sigma1 = malloc(m * sizeof(double));
  b->a = malloc(m * sizeof(double));
  b->b = malloc(m * sizeof(double));
  b->stable = malloc(m * sizeof(int));
  if (!b->sigma1 || !b->a || !b->b || !b->stable) {
    branch_free(b);
    return -1;
  }
  b->n = n;
  return 0;
}

void analysis_result_free(cp_analysis_result *r) {
  if (!r) return;
  free(r->mms_tau);
  free(r->mms_xi);
  free(r->mms_th);
  for (int k = 0; k < 2; k++) {
    free(r->hist[k].tau);
    free(r->hist[k].u);
    free(r->hist[k].delta);
    free(r->hist[k].gamma);
    branch_free(&r->sweep[k]);
  }
  for (int m = 0; m < AN_NMETHOD; m++) {
    for (int i = 0; i < r->method[m].nbranch; i++) branch_free(&r->method[m].br[i]);
    free(r->method[m].br);
  }
  memset(r, 0, sizeof *r);
}

/* ---- file helpers ---- */

typedef struct {
  cp_ofile o;
  int open;
} outf;

static int out_open(outf *f, const char *dir, const char *name, char *err, size_t errsz) {
  char path[1024];
  f->open = 0;
  if (fs_join(path, sizeof path, dir, name) != 0) {
    if (err) snprintf(err, errsz, "analyse: path too long: %s/%s", dir, name);
    return -1;
  }
  if (ofile_open(&f->o, path, err, errsz) != 0) return -1;
  f->open = 1;
  return 0;
}

static int out_commit(outf *f, char *err, size_t errsz) {
  f->open = 0;
  return ofile_commit(&f->o, err, errsz);
}

/* ---- parts ---- */

static sf_params sf_of_case(const cp_case *c) {
  sf_params s;
  s.mu = c->par.mu;
  s.alpha = c->par.alpha;
  s.K = c->par.K;
  s.c1 = c->par.c1;
  s.c2 = c->par.c2;
  s.f = c->par.f;
  s.sigma1 = c->par.p - 1.0;
  s.sigma2 = c->analysis.sigma2;
  return s;
}

static void peak_of(an_method *m) {
  m->peak_a = NAN;
  m->peak_sigma1 = NAN;
  for (int i = 0; i < m->nbranch; i++)
    for (int j = 0; j < m->br[i].n; j++)
      if (!(m->br[i].a[j] <= m->peak_a)) {
        m->peak_a = m->br[i].a[j];
        m->peak_sigma1 = m->br[i].sigma1[j];
      }
}

static int stable_of(st_class c) { return c == ST_STABLE ? 1 : (c == ST_NEUTRAL ? 0 : -1); }

/* copy an st_diagram into an an_method */
static int method_from_diagram(an_method *m, const st_diagram *d) {
  m->br = calloc(d->nbranch > 0 ? (size_t)d->nbranch : 1, sizeof *m->br);
  if (!m->br) return -1;
  m->nbranch = 0;
  for (int i = 0; i < d->nbranch; i++) {
    an_branch *b = &m->br[m->nbranch];
    if (branch_alloc(b, d->br[i].n) != 0) return -1;
    m->nbranch++;
    for (int j = 0; j < d->br[i].n; j++) {
      const st_point *p = &d->br[i].pt[j];
      b->sigma1[j] = p->sigma1;
      b->a[j] = p->u[0];
      b->b[j] = p->u[1];
      b->stable[j] = stable_of(p->cls);
      for (int k = 0; k < 4; k++) m->gamma_absmax[k] = fmax(m->gamma_absmax[k], fabs(p->gamma[k]));
    }
  }
  m->nfold = m->nhopf = 0;
  for (int e = 0; e < d->nevent; e++) {
    if (d->ev[e].kind == ST_EV_FOLD)
      m->nfold++;
    else
      m->nhopf++;
  }
  st_intervals_text(d, m->intervals, sizeof m->intervals);
  peak_of(m);
  return 0;
}

static int write_steady_csv(const char *dir, const char *name, const st_diagram *d, char *err, size_t errsz) {
  outf f;
  if (out_open(&f, dir, name, err, errsz) != 0) return -1;
  FILE *fp = f.o.fp;
  fprintf(fp, "# steady states of %s; stability from the analytic Jacobian, |Re lambda| <= %g ||J||_F counts as 0; "
              "Gamma1..4 of (39), RH1..4 of (40)\n", sf_name(d->kind), ST_STAB_TOL);
  fprintf(fp, "branch,sigma1,a,b,theta1,theta2,stability,fold,resid,Gamma1,Gamma2,Gamma3,Gamma4,RH1,RH2,RH3,RH4,"
              "eig1_re,eig1_im,eig2_re,eig2_im,eig3_re,eig3_im,eig4_re,eig4_im\n");
  for (int i = 0; i < d->nbranch; i++)
    for (int j = 0; j < d->br[i].n; j++) {
      const st_point *p = &d->br[i].pt[j];
      fprintf(fp, "%d,%.12g,%.12g,%.12g,%.12g,%.12g,%s,%d,%.3g", i + 1, p->sigma1, p->u[0], p->u[1], p->u[2],
              p->u[3], p->cls == ST_STABLE ? "stable" : (p->cls == ST_NEUTRAL ? "neutral" : "unstable"), p->fold,
              p->resid);
      for (int k = 0; k < 4; k++) fprintf(fp, ",%.12g", p->gamma[k]);
      for (int k = 0; k < 4; k++) fprintf(fp, ",%.12g", p->rh[k]);
      for (int k = 0; k < 4; k++) fprintf(fp, ",%.12g,%.12g", p->eig_re[k], p->eig_im[k]);
      fputc('\n', fp);
    }
  return out_commit(&f, err, errsz);
}

/* corrected flow: frc_trace branches -> st_diagram (points with a or b at the
 * polar guard are left out: their phases are undefined) */
static int corrected_diagram(const cp_case *c, const sf_params *P, st_diagram *d, cp_analysis_result *r, char *err,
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
  if (rc != 0) {
    if (err) snprintf(err, errsz, "analyse: out of memory (corrected branches)");
    return -1;
  }
  if (dropped) warn(r, "corrected flow: %d branch points with a or b below %g left out (polar phases undefined)",
                    dropped, SF_AMP_MIN);
  return st_diagram_analyse(d, err, errsz);
}

static int do_history(const cp_case *c, const sf_params *P, sf_kind k, const double *tau, size_t n,
                      const char *outdir, cp_analysis_result *r, char *err, size_t errsz) {
  an_history *h = &r->hist[k];
  h->tau = malloc(n * sizeof(double));
  h->u = malloc(4 * n * sizeof(double));
  h->delta = malloc(n * sizeof(double));
  h->gamma = malloc(n * sizeof(double));
  if (!h->tau || !h->u || !h->delta || !h->gamma) {
    if (err) snprintf(err, errsz, "analyse: out of memory (slow-flow history)");
    return -1;
  }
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
    warn(r, "%s: initial amplitudes a = %.3g, b = %.3g lie on the polar form's singularity; started from %g instead",
         sf_name(k), u0[0], u0[1], a_floor);
    if (fabs(u0[0]) < a_floor) u0[0] = a_floor;
    if (fabs(u0[1]) < a_floor) u0[1] = a_floor;
  }
  size_t nout = 0;
  h->ok = sf_integrate(k, P, u0, tau, n, h->u, &nout, h->err, sizeof h->err) == 0;
  h->n = nout;
  if (!h->ok) warn(r, "%s", h->err);
  for (size_t i = 0; i < h->n; i++) {
    double t = tau[i] - tau[0];
    h->delta[i] = P->sigma1 * t - h->u[4 * i + 2];
    h->gamma[i] = (P->sigma1 + P->sigma2) * t - h->u[4 * i + 2] - h->u[4 * i + 3];
  }
  if (!outdir) return 0;
  outf f;
  if (out_open(&f, outdir, k == SF_PAPER34 ? "slowflow_paper34.csv" : "slowflow_corrected.csv", err, errsz) != 0)
    return -1;
  FILE *fp = f.o.fp;
  fprintf(fp, "# %s integrated with CVODE (BDF, rtol 1e-10); sigma1 = %.10g, sigma2 = %.10g; theta1, theta2: modified "
              "phases of (32); delta, gamma: the figures' phases%s%s\n",
          sf_name(k), P->sigma1, P->sigma2, h->ok ? "" : "; stopped: ", h->ok ? "" : h->err);
  fprintf(fp, "tau,a,b,theta1,theta2,delta,gamma\n");
  for (size_t i = 0; i < h->n; i++)
    fprintf(fp, "%.10g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", tau[i], h->u[4 * i], h->u[4 * i + 1], h->u[4 * i + 2],
            h->u[4 * i + 3], h->delta[i], h->gamma[i]);
  return out_commit(&f, err, errsz);
}

static int do_mms(const cp_case *c, const cp_traj *tr, const double *tau, size_t n, const char *outdir,
                  cp_analysis_result *r, char *err, size_t errsz) {
  r->mms_err_xi = r->mms_err_th = NAN;
  mms_solution m;
  char e2[256] = "";
  if (mms_init(&m, &c->par, 2, c->y0, tau[0], e2, sizeof e2) != 0) {
    warn(r, "MMS reconstruction skipped: %s", e2);
    return 0;
  }
  for (int i = 0; i < m.nwarn; i++) warn(r, "MMS: %s", m.warn[i]);
  if (c->model == CP_MODEL_FULL)
    warn(r, "MMS: the expansion (11)-(12) is of the small-angle equations (8)-(9); the trajectory compared with "
            "is of the full equations (6)-(7)");
  r->mms_tau = malloc(n * sizeof(double));
  r->mms_xi = malloc(n * sizeof(double));
  r->mms_th = malloc(n * sizeof(double));
  if (!r->mms_tau || !r->mms_xi || !r->mms_th) {
    if (err) snprintf(err, errsz, "analyse: out of memory (MMS)");
    return -1;
  }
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
  if (!outdir) return 0;
  outf f;
  if (out_open(&f, outdir, "mms.csv", err, errsz) != 0) return -1;
  FILE *fp = f.o.fp;
  fprintf(fp, "# multiple-scales reconstruction, second order (paper §3, eqs. 18-27, reconstitution of A, B); A(0) = "
              "%.10g%+.10gi, B(0) = %.10g%+.10gi; exact: %s\n",
          m.A0[0], m.A0[1], m.B0[0], m.B0[1],
          tr ? (c->model == CP_MODEL_FULL ? "CVODE, full equations (6)-(7)" : "CVODE, small-angle equations (8)-(9)")
             : "not given");
  fprintf(fp, "tau,xi_mms,theta_mms,xi_exact,theta_exact,err_xi,err_theta\n");
  for (size_t i = 0; i < n; i++) {
    if (tr) {
      double xe = tr->y[4 * i], te = tr->y[4 * i + 2];
      fprintf(fp, "%.10g,%.12g,%.12g,%.12g,%.12g,%.6g,%.6g\n", tau[i], r->mms_xi[i], r->mms_th[i], xe, te,
              r->mms_xi[i] - xe, r->mms_th[i] - te);
    } else {
      fprintf(fp, "%.10g,%.12g,%.12g,,,,\n", tau[i], r->mms_xi[i], r->mms_th[i]);
    }
  }
  return out_commit(&f, err, errsz);
}

static int do_exact(const cp_case *c, const char *outdir, cp_analysis_result *r, char *err, size_t errsz) {
  shooter *s = NULL;
  shoot_opts so;
  shoot_opts_default(&so);
  char e2[256] = "";
  if (shoot_create(&c->par, c->model, &so, &s, e2, sizeof e2) != 0) {
    warn(r, "exact FRC skipped: %s", e2);
    return 0;
  }
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = c->analysis.sigma1_min;
  fo.sigma1_max = c->analysis.sigma1_max;
  shoot_frc fr;
  memset(&fr, 0, sizeof fr);
  int rc = 0;
  if (shoot_frc_trace(s, &fo, &fr, e2, sizeof e2) != 0) {
    warn(r, "exact FRC failed: %s", e2);
    goto sweeps;
  }
  an_method *m = &r->method[AN_EXACT];
  m->label = "exact (shooting, full equations)";
  m->br = calloc(fr.nbranch > 0 ? (size_t)fr.nbranch : 1, sizeof *m->br);
  if (!m->br) goto oom;
  size_t len = 0;
  m->intervals[0] = '\0';
  for (int i = 0; i < fr.nbranch; i++) {
    const cont_branch *b = fr.br[i];
    if (branch_alloc(&m->br[m->nbranch], b->np) != 0) goto oom;
    an_branch *ab = &m->br[m->nbranch++];
    for (int j = 0; j < b->np; j++) {
      const double *aux = b->aux + (size_t)j * (size_t)b->naux;
      ab->sigma1[j] = b->lam[j];
      ab->a[j] = aux[SHOOT_AUX_AMP_XI];
      ab->b[j] = aux[SHOOT_AUX_AMP_TH];
      ab->stable[j] = b->stable[j] == -2 ? -1 : b->stable[j];
    }
    /* stability intervals along the branch, from the Floquet multipliers */
    {
      static const char *cls[3] = {"unstable", "neutrally stable", "asymptotically stable"};
      int w = snprintf(m->intervals + len, len < sizeof m->intervals ? sizeof m->intervals - len : 0,
                       "branch %d (%d orbits):", i + 1, ab->n);
      if (w > 0) len += (size_t)w;
      int j0 = 0;
      for (int j = 1; j <= ab->n; j++) {
        if (j < ab->n && ab->stable[j] == ab->stable[j0]) continue;
        double lo = fmin(ab->sigma1[j0], ab->sigma1[j - 1]), hi = fmax(ab->sigma1[j0], ab->sigma1[j - 1]);
        if (j < ab->n) hi = fmax(hi, ab->sigma1[j]), lo = fmin(lo, ab->sigma1[j]);
        w = snprintf(m->intervals + len, len < sizeof m->intervals ? sizeof m->intervals - len : 0, " %s [%.6g, %.6g]%s",
                     cls[ab->stable[j0] + 1], lo, hi, j < ab->n ? ";" : "\n");
        if (w > 0) len += (size_t)w;
        j0 = j;
      }
    }
    for (int e = 0; e < b->nev; e++) {
      if (b->ev[e].kind == CONT_EV_FOLD)
        m->nfold++;
      else
        m->nhopf++;
      int w = snprintf(m->intervals + len, len < sizeof m->intervals ? sizeof m->intervals - len : 0,
                       "%s at sigma1 = %.8g on branch %d\n", cont_event_name(b->ev[e].kind), b->ev[e].lam, i + 1);
      if (w > 0) len += (size_t)w;
    }
  }
  peak_of(m);
  r->have_exact = 1;
  if (outdir) {
    outf f;
    if (out_open(&f, outdir, "exact_frc.csv", err, errsz) != 0) goto fail;
    FILE *fp = f.o.fp;
    fprintf(fp, "# exact periodic responses of the %s equations by shooting + pseudo-arclength continuation; "
                "amplitudes: first harmonic at the forcing frequency; multipliers: Floquet\n",
            c->model == CP_MODEL_FULL ? "full (6)-(7)" : "small-angle (8)-(9)");
    fprintf(fp, "branch,sigma1,amp_xi,amp_theta,ptp_xi,ptp_theta,stable,max_abs_multiplier\n");
    for (int i = 0; i < fr.nbranch; i++) {
      const cont_branch *b = fr.br[i];
      for (int j = 0; j < b->np; j++) {
        const double *aux = b->aux + (size_t)j * (size_t)b->naux;
        double mm = 0.0;
        for (int k = 0; k < b->neig; k++)
          mm = fmax(mm, hypot(b->wr[(size_t)j * (size_t)b->neig + (size_t)k], b->wi[(size_t)j * (size_t)b->neig + (size_t)k]));
        fprintf(fp, "%d,%.12g,%.12g,%.12g,%.12g,%.12g,%d,%.12g\n", i + 1, b->lam[j], aux[SHOOT_AUX_AMP_XI],
                aux[SHOOT_AUX_AMP_TH], aux[SHOOT_AUX_PTP_XI], aux[SHOOT_AUX_PTP_TH], b->stable[j], mm);
      }
    }
    if (out_commit(&f, err, errsz) != 0) goto fail;
  }
sweeps:
  if (c->analysis.sweeps) {
    sweep_opts wo;
    sweep_opts_default(&wo);
    wo.sigma1_min = c->analysis.sigma1_min;
    wo.sigma1_max = c->analysis.sigma1_max;
    /* a sweep settles each sigma1 in time (slow when damping is light): its
     * own point count, no finer than the case's sigma1 grid */
    wo.npoints = c->analysis.sweep_points;
    if (c->analysis.sigma1_points >= 2 && c->analysis.sigma1_points < wo.npoints) wo.npoints = c->analysis.sigma1_points;
    for (int d = 0; d < 2; d++) {
      sweep_result *sw = NULL;
      if (sweep_run(s, &wo, d == 0 ? 1 : -1, NULL, &sw, e2, sizeof e2) != 0) {
        warn(r, "sweep %s failed: %s", d == 0 ? "up" : "down", e2);
        continue;
      }
      an_branch *ab = &r->sweep[d];
      if (branch_alloc(ab, sw->n) != 0) {
        sweep_destroy(sw);
        goto oom;
      }
      for (int j = 0; j < sw->n; j++) {
        ab->sigma1[j] = sw->sigma1[j];
        ab->a[j] = sw->amp_xi[j];
        ab->b[j] = sw->amp_th[j];
        ab->stable[j] = sw->max_mult[j] < 1.0 ? 1 : -1;
      }
      int nc = 0;
      for (int j = 0; j < sw->n; j++) nc += !sw->converged[j];
      if (nc) warn(r, "sweep %s: %d of %d sigma1 values did not settle (quasi-periodic or slow)", d == 0 ? "up" : "down",
                   nc, sw->n);
      if (outdir) {
        outf f;
        if (out_open(&f, outdir, d == 0 ? "sweep_up.csv" : "sweep_down.csv", err, errsz) != 0) {
          sweep_destroy(sw);
          goto fail;
        }
        FILE *fp = f.o.fp;
        fprintf(fp, "# %s-sweep in time of the %s equations (state carried over between sigma1 values)\n",
                d == 0 ? "up" : "down", c->model == CP_MODEL_FULL ? "full (6)-(7)" : "small-angle (8)-(9)");
        fprintf(fp, "sigma1,amp_xi,amp_theta,ptp_xi,ptp_theta,max_abs_multiplier,periods,converged\n");
        for (int j = 0; j < sw->n; j++)
          fprintf(fp, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%d,%d\n", sw->sigma1[j], sw->amp_xi[j], sw->amp_th[j],
                  sw->ptp_xi[j], sw->ptp_th[j], sw->max_mult[j], sw->periods[j], sw->converged[j]);
        if (out_commit(&f, err, errsz) != 0) {
          sweep_destroy(sw);
          goto fail;
        }
      }
      sweep_destroy(sw);
    }
  }
  goto done;
oom:
  if (err) snprintf(err, errsz, "analyse: out of memory (exact FRC)");
fail:
  rc = -1;
done:
  shoot_frc_free(&fr);
  shoot_destroy(s);
  return rc;
}

static void json_method(FILE *fp, const an_method *m, const st_diagram *d) {
  fprintf(fp, "{\"label\": ");
  json_string(fp, m->label ? m->label : "");
  fprintf(fp, ", \"branches\": %d, \"folds\": %d, \"hopf\": %d, \"peak_a\": ", m->nbranch, m->nfold, m->nhopf);
  json_number(fp, m->peak_a);
  fprintf(fp, ", \"peak_sigma1\": ");
  json_number(fp, m->peak_sigma1);
  fprintf(fp, ", \"intervals_text\": ");
  json_string(fp, m->intervals);
  if (d) {
    /* class runs per branch and the events */
    fprintf(fp, ", \"intervals\": [");
    int first = 1;
    for (int ib = 0; ib < d->nbranch; ib++) {
      const st_branch *b = &d->br[ib];
      if (b->n == 0) continue;
      double start = b->pt[0].sigma1;
      st_class cur = b->pt[0].cls;
      for (int i = 0; i < b->n; i++) {
        int last = (i + 1 == b->n);
        if (!last && b->pt[i + 1].cls == cur) continue;
        double at = b->pt[i].sigma1;
        if (!last) {
          at = b->pt[i + 1].sigma1;
          for (int e = 0; e < d->nevent; e++)
            if (d->ev[e].branch == ib && (d->ev[e].index == i || d->ev[e].index == i + 1)) at = d->ev[e].sigma1;
        }
        fprintf(fp, "%s{\"branch\": %d, \"class\": \"%s\", \"sigma1_from\": ", first ? "" : ", ", ib + 1,
                st_class_name(cur));
        json_number(fp, start);
        fprintf(fp, ", \"sigma1_to\": ");
        json_number(fp, at);
        fputc('}', fp);
        first = 0;
        if (!last) {
          start = at;
          cur = b->pt[i + 1].cls;
        }
      }
    }
    fprintf(fp, "], \"events\": [");
    for (int e = 0; e < d->nevent; e++) {
      fprintf(fp, "%s{\"kind\": \"%s\", \"branch\": %d, \"sigma1\": ", e ? ", " : "", st_event_name(d->ev[e].kind),
              d->ev[e].branch + 1);
      json_number(fp, d->ev[e].sigma1);
      fprintf(fp, ", \"a\": ");
      json_number(fp, d->ev[e].u[0]);
      fprintf(fp, ", \"b\": ");
      json_number(fp, d->ev[e].u[1]);
      fprintf(fp, ", \"before\": \"%s\", \"after\": \"%s\"}", st_class_name(d->ev[e].before),
              st_class_name(d->ev[e].after));
    }
    fputc(']', fp);
  }
  fputc('}', fp);
}

static int write_summary(const cp_case *c, const char *outdir, const cp_analysis_result *r, const st_diagram *dp,
                         const st_diagram *dc, char *err, size_t errsz) {
  outf f;
  if (out_open(&f, outdir, "summary.json", err, errsz) != 0) return -1;
  FILE *fp = f.o.fp;
  fprintf(fp, "{\n  \"case\": ");
  json_string(fp, c->name);
  fprintf(fp, ",\n  \"params\": {\"mu\": %.10g, \"alpha\": %.10g, \"K\": %.10g, \"c1\": %.10g, \"c2\": %.10g, \"f\": %.10g, "
              "\"p\": %.10g, \"sigma1\": %.10g, \"sigma2\": %.10g, \"sigma2_mismatch\": %.10g, \"eps\": %.10g},\n",
          c->par.mu, c->par.alpha, c->par.K, c->par.c1, c->par.c2, c->par.f, c->par.p, r->sf.sigma1, r->sf.sigma2,
          fabs(1.0 - c->par.K - r->sf.sigma2), r->eps);
  fprintf(fp, "  \"sigma1_range\": [%.10g, %.10g],\n", c->analysis.sigma1_min, c->analysis.sigma1_max);
  fprintf(fp, "  \"mms\": {\"order\": 2, \"samples\": %zu, \"max_abs_err_xi\": ", r->n_mms);
  json_number(fp, r->mms_err_xi);
  fprintf(fp, ", \"max_abs_err_theta\": ");
  json_number(fp, r->mms_err_th);
  fprintf(fp, "},\n  \"slowflow\": {");
  for (int k = 0; k < 2; k++) {
    const an_history *h = &r->hist[k];
    fprintf(fp, "%s\"%s\": {\"label\": ", k ? ", " : "", k == SF_PAPER34 ? "paper34" : "corrected");
    json_string(fp, sf_name((sf_kind)k));
    fprintf(fp, ", \"samples\": %zu, \"complete\": %s, \"error\": ", h->n, h->ok ? "true" : "false");
    json_string(fp, h->ok ? "" : h->err);
    fprintf(fp, "}");
  }
  fprintf(fp, "},\n  \"steady\": {\"paper34\": ");
  json_method(fp, &r->method[AN_PAPER34], dp);
  fprintf(fp, ",\n    \"corrected\": ");
  if (r->method[AN_CORRECTED].label)
    json_method(fp, &r->method[AN_CORRECTED], dc);
  else
    fputs("null", fp);
  fprintf(fp, "},\n  \"exact\": ");
  if (r->have_exact)
    json_method(fp, &r->method[AN_EXACT], NULL);
  else
    fputs("null", fp);
  fprintf(fp, ",\n  \"sweeps\": {\"up\": %d, \"down\": %d},\n  \"warnings\": [", r->sweep[0].n, r->sweep[1].n);
  for (int i = 0; i < r->nwarn; i++) {
    if (i) fputs(", ", fp);
    json_string(fp, r->warn[i]);
  }
  fprintf(fp, "],\n  \"seconds\": %.4g\n}\n", r->seconds);
  return out_commit(&f, err, errsz);
}

int analyse_case(const cp_case *c, const cp_traj *exact_traj, const char *outdir, cp_analysis_result *res,
                 char *err, size_t errsz) {
  double t0 = cp_now();
  memset(res, 0, sizeof *res);
  res->sf = sf_of_case(c);
  res->eps = c->analysis.eps > 0 ? c->analysis.eps : c->par.mu;
  res->method[AN_PAPER34].label = sf_name(SF_PAPER34);
  st_diagram dp, dc;
  st_diagram_init(&dp, SF_PAPER34, &res->sf, c->analysis.sigma1_min, c->analysis.sigma1_max);
  st_diagram_init(&dc, SF_CORRECTED, &res->sf, c->analysis.sigma1_min, c->analysis.sigma1_max);
  double *grid = NULL;
  int rc = -1;
  if (outdir && fs_mkdirs(outdir, err, errsz) != 0) goto done;

  /* the tau samples: the trajectory's, else [tau0, tau1] step dtau */
  const double *tau;
  size_t n;
  if (exact_traj && exact_traj->n > 0) {
    tau = exact_traj->tau;
    n = exact_traj->n;
  } else {
    n = (size_t)floor((c->tau1 - c->tau0) / c->dtau + 1e-9) + 1;
    if (n < 2) n = 2;
    grid = malloc(n * sizeof *grid);
    if (!grid) {
      if (err) snprintf(err, errsz, "analyse: out of memory");
      goto done;
    }
    for (size_t i = 0; i < n; i++) grid[i] = (i + 1 == n) ? c->tau1 : c->tau0 + (double)i * c->dtau;
    tau = grid;
  }
  double fs = fabs(1.0 - c->par.K - c->analysis.sigma2);
  if (fs > 0.01)
    warn(res, "(28) assumes 1 = K + sigma2, but 1 - K = %.4g while sigma2 = %.4g (mismatch %.4g): sigma2 is treated "
              "as free, as in the paper", 1.0 - c->par.K, c->analysis.sigma2, fs);

  log_info("analyse", "%s: MMS reconstruction at %zu samples", c->name, n);
  if (do_mms(c, exact_traj && exact_traj->n > 0 ? exact_traj : NULL, tau, n, outdir, res, err, errsz) != 0) goto done;
  for (int k = 0; k < 2; k++)
    if (do_history(c, &res->sf, (sf_kind)k, tau, n, outdir, res, err, errsz) != 0) goto done;

  /* steady states: (34) from its quintic */
  if (st_diagram_paper34(&res->sf, c->analysis.sigma1_min, c->analysis.sigma1_max, c->analysis.sigma1_points, &dp,
                         err, errsz) != 0)
    goto done;
  if (method_from_diagram(&res->method[AN_PAPER34], &dp) != 0) {
    if (err) snprintf(err, errsz, "analyse: out of memory (branches)");
    goto done;
  }
  res->method[AN_PAPER34].label = sf_name(SF_PAPER34);
  if (outdir && write_steady_csv(outdir, "steady_paper34.csv", &dp, err, errsz) != 0) goto done;

  /* corrected flow: continuation (Engineer B's frc) */
  {
    char e2[256] = "";
    if (corrected_diagram(c, &res->sf, &dc, res, e2, sizeof e2) != 0) {
      warn(res, "corrected-flow steady states failed: %s", e2);
    } else {
      if (method_from_diagram(&res->method[AN_CORRECTED], &dc) != 0) {
        if (err) snprintf(err, errsz, "analyse: out of memory (branches)");
        goto done;
      }
      res->method[AN_CORRECTED].label = sf_name(SF_CORRECTED);
      if (outdir && write_steady_csv(outdir, "steady_corrected.csv", &dc, err, errsz) != 0) goto done;
    }
  }

  if (c->analysis.exact) {
    log_info("analyse", "%s: exact frequency response by shooting", c->name);
    if (do_exact(c, outdir, res, err, errsz) != 0) goto done;
  }
  res->seconds = cp_now() - t0;
  if (outdir && write_summary(c, outdir, res, &dp, &dc, err, errsz) != 0) goto done;
  rc = 0;
done:
  res->seconds = cp_now() - t0;
  st_diagram_free(&dp);
  st_diagram_free(&dc);
  free(grid);
  return rc;
}
