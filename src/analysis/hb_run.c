/* hb_run.c: the analysis stage's rows for harmonic balance (hb) and the
 * two-parameter fold and Neimark-Sacker curves (fold2p): the case's values
 * into hb.h / fold2p.h, their results into the stage's structs and CSVs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_int.h"
#include "fold2p.h"
#include "hb.h"
#include "log.h"

/* the convergence test's bounds: H in [3, 37] against H + 4, amplitudes to
 * HB_H_TOL (a tenth of the 1e-6 agreement with shooting asked of it) */
enum { HB_HMIN = 3, HB_HMAX = 41 };
static const double HB_HTOL = HB_H_TOL;

static void window(const cp_case *c, shoot_frc_opts *fo) {
  shoot_frc_opts_default(fo);
  fo->sigma1_min = c->analysis.sigma1_min;
  fo->sigma1_max = c->analysis.sigma1_max;
}

/* H for case c by the convergence test (res->hb_H once chosen); 0 when none */
static int choose_H(analysis_ctx *x, hb_hchoice *hc) {
  const cp_case *c = x->c;
  shoot_frc_opts fo;
  window(c, &fo);
  char e2[256] = "";
  if (hb_choose_H(&c->par, c->model, NULL, &fo, HB_HMIN, HB_HMAX, HB_HTOL, hc, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "harmonic balance skipped: %s", e2);
    return 0;
  }
  if (!(hc->err <= HB_HTOL))
    analysis_warn(x->res, "harmonic balance: no H up to %d has first harmonics converged to %.0e (H = %d: %.2g); the "
                          "orbits swing too far for a truncated Fourier series", HB_HMAX - 4, HB_HTOL, hc->H, hc->err);
  x->res->hb_H = hc->H;
  return hc->H;
}

/* workspace and response of case c with H harmonics; 0 or -1 (warned) */
static int response(analysis_ctx *x, int H, hb **h, shoot_frc *fr) {
  const cp_case *c = x->c;
  hb_opts ho;
  hb_opts_default(&ho);
  ho.H = H;
  shoot_frc_opts fo;
  window(c, &fo);
  char e2[256] = "";
  memset(fr, 0, sizeof *fr);
  *h = NULL;
  if (hb_create(&c->par, c->model, &ho, h, e2, sizeof e2) != 0 || hb_frc_trace(*h, &fo, fr, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "harmonic balance FRC failed: %s", e2);
    hb_destroy(*h);
    *h = NULL;
    return -1;
  }
  return 0;
}

static int oom(char *err, size_t errsz, const char *what) {
  cp_errf(err, errsz, "analysis: %s: out of memory", what);
  return -1;
}

static int write_hb_csv(const analysis_ctx *x, const shoot_frc *fr, const hb_hchoice *hc, int H,
                        char *err, size_t errsz) {
  analysis_file f;
  if (analysis_file_open(&f, x->outdir, "hb_frc.csv", err, errsz) != 0) return -1;
  FILE *fp = f.fp;
  fprintf(fp, "# periodic responses of the %s equations by harmonic balance (odd harmonics up to H = %d, chosen by "
              "|amp(H) - amp(H+4)| = %.3g <= %.0e over %d probe orbits) + pseudo-arclength continuation; amplitudes: "
              "first harmonic; multipliers: Floquet, from the monodromy along the orbit\n",
          analysis_model_name(x->c), H, hc->err, HB_HTOL, hc->nprobe);
  fprintf(fp, "branch,sigma1,amp_xi,amp_theta,phase_xi,phase_theta,ptp_xi,ptp_theta,stable,max_abs_multiplier\n");
  for (int i = 0; i < fr->nbranch; i++) {
    const cont_branch *b = fr->br[i];
    for (int j = 0; j < b->np; j++) {
      const double *aux = b->aux + (size_t)j * (size_t)b->naux;
      double mm = 0.0;
      for (int k = 0; k < b->neig; k++) {
        size_t q = (size_t)j * (size_t)b->neig + (size_t)k;
        mm = fmax(mm, hypot(b->wr[q], b->wi[q]));
      }
      fprintf(fp, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%.17g\n", i + 1, b->lam[j], aux[SHOOT_AUX_AMP_XI],
              aux[SHOOT_AUX_AMP_TH], aux[SHOOT_AUX_PHASE_XI], aux[SHOOT_AUX_PHASE_TH], aux[SHOOT_AUX_PTP_XI],
              aux[SHOOT_AUX_PTP_TH], b->stable[j], mm);
    }
  }
  return analysis_file_commit(&f, err, errsz);
}

/* every HB event has a shooting event of the same kind within 1e-6 (and the counts agree) */
static void check_against_exact(analysis_ctx *x, const analysis_out *m, int H) {
  const analysis_out *ex = &x->res->out[ANALYSIS_EXACT];
  if (!ex->done) return;
  double worst = 0.0;
  const char *wk = "";
  for (int e = 0; e < m->nevent; e++) {
    double best = INFINITY;
    for (int k = 0; k < ex->nevent; k++)
      if (strcmp(ex->ev[k].kind, m->ev[e].kind) == 0) best = fmin(best, fabs(ex->ev[k].sigma1 - m->ev[e].sigma1));
    if (best > worst) worst = best, wk = m->ev[e].kind;
  }
  if (m->nevent != ex->nevent || worst > 1e-6)
    analysis_warn(x->res, "harmonic balance (H = %d) and shooting disagree: %d and %d events, worst %s off by %.3g in "
                          "sigma1", H, m->nevent, ex->nevent, wk, worst);
  else
    log_info("analysis", "%s: harmonic balance (H = %d) events = shooting's to %.2g in sigma1", x->c->name, H, worst);
}

int analysis_out_from_orbits(analysis_out *m, const shoot_frc *fr, int (*amps)(void *, const double *, double *, double *),
                             void *user) {
  int rc = -1, *idx = NULL;
  size_t cap_ev = 0, cap_idx = 0;
  if (analysis_out_branches(m, fr->nbranch) != 0) return -1;
  for (int i = 0; i < fr->nbranch; i++) {
    const cont_branch *b = fr->br[i];
    analysis_branch *ab = &m->br[m->nbranch];
    if (analysis_branch_alloc(ab, b->np) != 0) goto done;
    m->nbranch++;
    for (int j = 0; j < b->np; j++) {
      const double *aux = b->aux + (size_t)j * (size_t)b->naux;
      ab->sigma1[j] = b->lam[j];
      ab->a[j] = aux[SHOOT_AUX_AMP_XI];
      ab->b[j] = aux[SHOOT_AUX_AMP_TH];
      ab->stable[j] = b->stable[j] == -2 ? ANALYSIS_UNSTABLE : b->stable[j];
    }
    for (int e = 0; e < b->nev; e++) {
      size_t need = (size_t)m->nevent + 1;
      if (buf_grow((void **)&m->ev, &cap_ev, need, sizeof *m->ev) != 0 ||
          buf_grow((void **)&idx, &cap_idx, need, sizeof *idx) != 0)
        goto done;
      const cont_event *ev = &b->ev[e];
      double a = NAN, bb = NAN;
      if (amps && amps(user, ev->x, &a, &bb) != 0) a = bb = NAN;
      m->ev[m->nevent] = (analysis_event){cont_event_name(ev->kind), i, ev->lam, a, bb, ANALYSIS_UNKNOWN, ANALYSIS_UNKNOWN};
      idx[m->nevent++] = ev->index;
    }
  }
  rc = analysis_out_finish(m, idx);
done:
  free(idx);
  return rc;
}

/* first-harmonic amplitudes of an event's orbit X */
int hb_event_amps(void *user, const double *X, double *a, double *b) {
  const hb *h = user;
  double c, s;
  hb_coef(h, X, 0, 1, &c, &s);
  *a = hypot(c, s);
  hb_coef(h, X, 1, 1, &c, &s);
  *b = hypot(c, s);
  return 0;
}

int analysis_run_hb(analysis_ctx *x, char *err, size_t errsz) {
  analysis_out *m = &x->res->out[ANALYSIS_HB];
  hb_hchoice hc;
  int H = choose_H(x, &hc);
  hb *h = NULL;
  shoot_frc fr;
  if (H == 0 || response(x, H, &h, &fr) != 0) return 0;
  int rc = 0;
  m->smin = x->c->analysis.sigma1_min;
  m->smax = x->c->analysis.sigma1_max;
  if (analysis_out_from_orbits(m, &fr, hb_event_amps, h) != 0 || analysis_hb_events_describe(m, &fr, h) != 0) {
    rc = oom(err, errsz, "harmonic balance");
  } else {
    m->done = 1;
    snprintf(m->how, sizeof m->how, "harmonic balance, odd harmonics up to H = %d (|amp(H) - amp(H+4)| = %.2g)", H,
             hc.err);
    check_against_exact(x, m, H);
    if (x->outdir) rc = write_hb_csv(x, &fr, &hc, H, err, errsz);
  }
  shoot_frc_free(&fr);
  hb_destroy(h);
  return rc;
}

int analysis_run_fold2p(analysis_ctx *x, char *err, size_t errsz) {
  const cp_case *c = x->c;
  analysis_out *m = &x->res->out[ANALYSIS_FOLD2P];
  f2p_param q;
  if (f2p_param_parse(c->analysis.fold2p, &q) != 0) {
    analysis_warn(x->res, "fold2p: unknown parameter '%s'", c->analysis.fold2p);
    return 0;
  }
  double q0 = f2p_get(&c->par, q), lo = c->analysis.fold2p_range[0], hi = c->analysis.fold2p_range[1];
  if (lo == 0.0 && hi == 0.0) lo = 0.25 * q0, hi = 3.0 * q0;
  if (!(lo < hi) || q0 < lo || q0 > hi) {
    analysis_warn(x->res, "fold2p: the range [%g, %g] of %s must contain the case's value %g", fmin(lo, hi),
                  fmax(lo, hi), c->analysis.fold2p, q0);
    return 0;
  }
  hb_hchoice hc;
  int H = x->res->hb_H ? x->res->hb_H : choose_H(x, &hc);
  hb *h = NULL;
  shoot_frc fr;
  if (H == 0 || response(x, H, &h, &fr) != 0) return 0;
  f2p_opts o;
  f2p_opts_default(&o);
  o.q_min = lo;
  o.q_max = hi;
  /* the curves may leave the case's window; follow them a window's width beyond it */
  double w = c->analysis.sigma1_max - c->analysis.sigma1_min;
  o.sigma1_min = c->analysis.sigma1_min - w;
  o.sigma1_max = c->analysis.sigma1_max + w;
  char e2[256] = "";
  int rc = 0;
  if (fold2p_all(h, &fr, q, &o, &x->res->fold2p, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "fold2p failed: %s", e2);
    goto done;
  }
  const f2p_result *r = &x->res->fold2p;
  int nf = 0;
  for (int i = 0; i < r->ncurve; i++) nf += r->c[i].kind == F2P_FOLD;
  log_info("analysis", "%s: %d fold curve(s), %d Neimark-Sacker curve(s), %d cusp(s) in (sigma1, %s), %.2f s", c->name,
           nf, r->ncurve - nf, r->ncusp, f2p_param_name(q), r->seconds);
  m->smin = c->analysis.sigma1_min;
  m->smax = c->analysis.sigma1_max;
  m->done = 1;
  if (x->outdir)
    rc = fold2p_write_csv(r, F2P_FOLD, x->outdir, err, errsz) != 0 || fold2p_write_csv(r, F2P_NS, x->outdir, err, errsz) != 0
             ? -1
             : 0;
done:
  shoot_frc_free(&fr);
  hb_destroy(h);
  return rc;
}
