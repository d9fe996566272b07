/* modal_run.c: the analysis stage's rows for the modal averaging (docs/theory.md §8)
 * and for every branch method's errors against the exact response. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_int.h"
#include "log.h"
#include "modal.h"
#include "modal_cmp.h"

static int class_of(md_class k) {
  return k == MD_STABLE ? ANALYSIS_STABLE : k == MD_NEUTRAL ? ANALYSIS_NEUTRAL : ANALYSIS_UNSTABLE;
}

static int write_modal_csv(const analysis_ctx *x, const md_diagram *d, char *err, size_t errsz) {
  analysis_file f;
  if (analysis_file_open(&f, x->outdir, "steady_modal.csv", err, errsz) != 0) return -1;
  FILE *fp = f.fp;
  const md_modes *m = &d->sys.modes;
  fprintf(fp, "# modal averaging (docs/theory.md §8) of the %s equations about mode %c (w = %.17g; the other mode "
              "w = %.17g slaved); amp_xi, amp_theta: first harmonics; valid = 0: theta amplitude above %g rad, beyond "
              "the cubic truncation; off_grid = 1: sigma1 is not one of the %d grid values of [%.17g, %.17g] (a point of a "
              "branch traced by continuation between them)\n",
          analysis_model_name(x->c), d->sys.r ? 'b' : 'a', m->w[d->sys.r], m->w[1 - d->sys.r], MD_THETA_MAX,
          x->c->analysis.sigma1_points, x->c->analysis.sigma1_min, x->c->analysis.sigma1_max);
  fprintf(fp, "branch,sigma1,amp_xi,amp_theta,amp_mode,w_re,w_im,phase_xi,phase_theta,trace,det,eig1_re,eig1_im,"
              "eig2_re,eig2_im,class,fold,valid,resid,off_grid\n");
  for (size_t b = 0; b < d->nbranch; b++)
    for (size_t i = 0; i < d->br[b].n; i++) {
      const md_state *s = &d->br[b].pt[i];
      fprintf(fp, "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s,%d,%d,%.3g,%d\n",
              b + 1, s->sigma1, s->amp_xi, s->amp_th, s->amp_mode, creal(s->w), cimag(s->w), s->phase_xi,
              s->phase_th, s->trace, s->det, s->eig_re[0], s->eig_im[0], s->eig_re[1], s->eig_im[1],
              analysis_class_name(class_of(s->cls)), s->fold, s->valid, s->resid,
              analysis_off_grid(&x->c->analysis, s->sigma1));
    }
  return analysis_file_commit(&f, err, errsz);
}

/* the backbone of the resonant mode up to theta amplitude MD_THETA_MAX, 101 points */
static int write_backbone_csv(const analysis_ctx *x, const md_system *s, char *err, size_t errsz) {
  analysis_file f;
  if (analysis_file_open(&f, x->outdir, "backbone_modal.csv", err, errsz) != 0) return -1;
  FILE *fp = f.fp;
  double amax = MD_THETA_MAX / fabs(s->modes.phi[s->r][1]);
  fprintf(fp, "# backbone of mode %c (free undamped oscillation of that mode alone, docs/theory.md §8): frequency "
              "p against the modal amplitude, up to theta amplitude %g rad\n",
          s->r ? 'b' : 'a', MD_THETA_MAX);
  fprintf(fp, "amp_mode,p,sigma1,amp_xi,amp_theta\n");
  for (int i = 0; i <= 100; i++) {
    double a = amax * i / 100.0, p, ax, at;
    if (md_backbone(s, a, &p, &ax, &at) != 0) break;
    fprintf(fp, "%.17g,%.17g,%.17g,%.17g,%.17g\n", a, p, p - 1.0, ax, at);
  }
  return analysis_file_commit(&f, err, errsz);
}

/* the diagram's valid runs of states as branches, its folds and Hopf points as events */
static int out_from_modal(analysis_out *m, const md_diagram *d, int *ninvalid) {
  int nrun = 0;
  *ninvalid = 0;
  for (size_t b = 0; b < d->nbranch; b++)
    for (size_t i = 0; i < d->br[b].n; i++) {
      if (!d->br[b].pt[i].valid) (*ninvalid)++;
      if (d->br[b].pt[i].valid && (i == 0 || !d->br[b].pt[i - 1].valid)) nrun++;
    }
  if (analysis_out_branches(m, nrun) != 0) return -1;
  m->smin = d->smin;
  m->smax = d->smax;
  m->ev = calloc(d->nevent + 1, sizeof *m->ev);
  int *idx = calloc(d->nevent + 1, sizeof *idx);
  if (!m->ev || !idx) {
    free(idx);
    return -1;
  }
  for (size_t b = 0; b < d->nbranch; b++) {
    const md_branch *B = &d->br[b];
    for (size_t i = 0, j; md_next_run(B, &i, &j); i = j) {
      analysis_branch *ab = &m->br[m->nbranch];
      if (analysis_branch_alloc(ab, (int)(j - i)) != 0) {
        free(idx);
        return -1;
      }
      for (size_t k = i; k < j; k++) {
        ab->sigma1[k - i] = B->pt[k].sigma1;
        ab->a[k - i] = B->pt[k].amp_xi;
        ab->b[k - i] = B->pt[k].amp_th;
        ab->stable[k - i] = class_of(B->pt[k].cls);
      }
      /* the diagram's events on this run */
      for (size_t e = 0; e < d->nevent; e++) {
        const md_event *v = &d->ev[e];
        if (v->branch != (int)b || v->index < (int)i || v->index >= (int)j) continue;
        int k = v->index - (int)i;
        int before = ab->stable[k > 0 ? k - 1 : k], after = ab->stable[k + 1 < ab->n ? k + 1 : k];
        m->ev[m->nevent] = (analysis_event){v->kind == MD_EV_FOLD ? "fold" : "hopf", m->nbranch, v->sigma1,
                                            v->st.amp_xi, v->st.amp_th, before, after};
        idx[m->nevent++] = k;
      }
      m->nbranch++;
    }
  }
  int rc = analysis_out_finish(m, idx);
  free(idx);
  return rc;
}

/* modal: the averaged flow of the mode nearest the window, all its steady states */
int analysis_run_modal(analysis_ctx *x, char *err, size_t errsz) {
  const cp_case *c = x->c;
  analysis_out *m = &x->res->out[ANALYSIS_MODAL];
  double smin = c->analysis.sigma1_min, smax = c->analysis.sigma1_max;
  md_system s;
  char e2[256] = "";
  if (md_system_init(&s, &c->par, c->model, 0, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "modal averaging skipped: %s", e2);
    return 0;
  }
  s.r = md_nearest_mode(&s.modes, 1.0 + smin, 1.0 + smax);
  char w[4][ANALYSIS_WARN_LEN];
  int nw = md_warnings(&s, 1.0 + smin, 1.0 + smax, 0.05, &w[0][0], sizeof w[0], 4);
  for (int i = 0; i < nw; i++) analysis_warn(x->res, "%s", w[i]);
  md_diagram d;
  if (md_trace(&s, smin, smax, c->analysis.sigma1_points, &d, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "modal averaging failed: %s", e2);
    return 0;
  }
  int rc = -1, ninvalid;
  if (out_from_modal(m, &d, &ninvalid) != 0) {
    cp_errf(err, errsz, "analysis: out of memory (modal branches)");
    goto done;
  }
  if (ninvalid > 0)
    analysis_warn(x->res,
                  "modal averaging: %d steady state(s) with theta amplitude above %g rad left out of the branches "
                  "(beyond the cubic truncation; kept in steady_modal.csv with valid = 0)",
                  ninvalid, MD_THETA_MAX);
  m->done = 1;
  snprintf(m->how, sizeof m->how, "modal averaging, both modes, resonant mode %c (w = %.5g)", s.r ? 'b' : 'a',
           s.modes.w[s.r]);
  rc = x->outdir ? (write_modal_csv(x, &d, err, errsz) != 0 || write_backbone_csv(x, &s, err, errsz) != 0 ? -1 : 0) : 0;
done:
  md_diagram_free(&d);
  return rc;
}

/* a method's branches as lines of a (at most 64) and its folds' sigma1 (at most 64) */
static void lines_of(const analysis_out *m, md_line L[64], int *nl, double folds[64], int *nf) {
  *nl = m->nbranch < 64 ? m->nbranch : 64;
  *nf = 0;
  for (int i = 0; i < *nl; i++) L[i] = (md_line){(size_t)m->br[i].n, m->br[i].sigma1, m->br[i].a};
  for (int e = 0; e < m->nevent && *nf < 64; e++)
    if (!strcmp(m->ev[e].kind, "fold")) folds[(*nf)++] = m->ev[e].sigma1;
}

/* accuracy: every branch method's peak, window and fold errors against the exact response */
int analysis_run_accuracy(analysis_ctx *x, char *err, size_t errsz) {
  (void)err;
  (void)errsz;
  const analysis_out *ex = &x->res->out[ANALYSIS_EXACT];
  if (!ex->done || ex->nbranch == 0) return 0;
  md_line le[64], lm[64];
  double fe[64], fm[64];
  int nle, nfe, nlm, nfm;
  lines_of(ex, le, &nle, fe, &nfe);
  double pe = md_lines_peak(le, nle, NULL);
  for (int k = 0; k < ANALYSIS_NMETHOD; k++) {
    analysis_out *m = &x->res->out[k];
    if (k == ANALYSIS_EXACT || !(analysis_methods[k].flags & ANALYSIS_BRANCHES) || !m->done || m->nbranch == 0)
      continue;
    lines_of(m, lm, &nlm, fm, &nfm);
    m->err_peak_a = pe > 0.0 ? fabs(md_lines_peak(lm, nlm, NULL) - pe) / pe : NAN;
    m->err_window_a = md_lines_max_relerr(lm, nlm, le, nle, NULL);
    m->err_fold = nfe > 0 ? md_fold_error(fm, nfm, fe, nfe) : NAN;
    m->have_err = 1;
  }
  if (!x->c->analysis.accuracy_slopes) return 0;
  /* the slopes in f of modal, (34) and the corrected flow, each against its own
   * exact responses along the distinguished limit (modal_cmp.h) */
  const cp_case *c = x->c;
  static const int id[MC_NMETH] = {[MC_MODAL] = ANALYSIS_MODAL, [MC_PAPER34] = ANALYSIS_PAPER34,
                                   [MC_CORR] = ANALYSIS_CORRECTED};
  md_line lb[64];
  for (int i = 0; i < nle; i++) lb[i] = (md_line){(size_t)ex->br[i].n, ex->br[i].sigma1, ex->br[i].b};
  double sa[MC_NMETH], sf[MC_NMETH], fr[2] = {0.0, 0.0}, t0 = cp_now();
  char e2[256] = "";
  if (mc_slopes(&c->par, c->model, c->analysis.sigma2, c->analysis.sigma1_min, c->analysis.sigma1_max,
                c->analysis.sigma1_points, md_lines_peak(lb, nle, NULL), sa, sf, fr, NULL, e2, sizeof e2) != 0) {
    analysis_warn(x->res, "accuracy slopes skipped: %s", e2);
    return 0;
  }
  for (int k = 0; k < MC_NMETH; k++) {
    analysis_out *m = &x->res->out[id[k]];
    m->slope_peak_a = sa[k];
    m->slope_fold = sf[k];
    m->slope_f[0] = fr[0];
    m->slope_f[1] = fr[1];
  }
  log_info("analysis", "%s: accuracy slopes in f (%.3g ... %.3g): modal peak %.3g, fold %.3g (%.1f s)", c->name, fr[0],
           fr[1], sa[MC_MODAL], sf[MC_MODAL], cp_now() - t0);
  return 0;
}
