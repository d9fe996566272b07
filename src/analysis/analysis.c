/* analysis.c: the analysis stage — its registry of methods, the driver that
 * runs them, their shared result helpers and summary.json.
 *
 * How to add a method (e.g. harmonic balance):
 *  1. the computation in its own file, src/analysis/<name>.c/.h, knowing
 *     nothing of cases or files (arrays and parameters in, arrays out);
 *  2. ANALYSIS_<NAME> in analysis_id (analysis.h), before ANALYSIS_NMETHOD;
 *  3. its run function `int analysis_run_<name>(analysis_ctx *x, char *err,
 *     size_t errsz)`, declared in analysis_int.h and written beside the
 *     computation or in methods.c: call the computation with x->c's values,
 *     fill x->res->out[ANALYSIS_<NAME>] (branches with stability per point,
 *     events; then analysis_out_finish for the intervals and the peak; set
 *     .done and .label), write its CSV into x->outdir (analysis_file_open,
 *     a '#' label line first), and turn a failure of the method itself into
 *     analysis_warn (return -1 only when a file cannot be written);
 *  4. its row in analysis_methods[] below, in running order; flag
 *     ANALYSIS_BRANCHES if its branches are steady states or orbits (the
 *     report's stability table and peak columns then show it, no other edit);
 *  5. the .c file in cmake/analysis.cmake (cp_slowflow or cp_exact by what it needs).
 * summary.json lists every method under "methods" by its key.  A figure of its
 * results is a row of the figure registry (src/figtypes.c). */
#include "analysis.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis_int.h"
#include "log.h"
#include "meta.h"

static int always(const cp_case *c) { return c != NULL; }
static int exact_on(const cp_case *c) { return c->analysis.exact; }
static int sweeps_on(const cp_case *c) { return c->analysis.sweeps; }
static int hb_on(const cp_case *c) { return c->analysis.hb; }
static int wide_on(const cp_case *c) { return c->analysis.exact && c->analysis.wide; }
static int fold2p_on(const cp_case *c) { return c->analysis.fold2p[0] != '\0'; }
static int exact_at_on(const cp_case *c) { return c->analysis.n_exact_at > 0; }
static int events_on(const cp_case *c) { return c->analysis.exact || c->analysis.hb || fold2p_on(c); }

const analysis_method analysis_methods[ANALYSIS_NMETHOD] = {
    {ANALYSIS_MMS, "mms", "multiple scales, second order", "MMS", 0, always, analysis_run_mms, "mms.csv"},
    {ANALYSIS_PAPER34, "paper34", "paper eq. (34)", "(34)", ANALYSIS_BRANCHES, always, analysis_run_paper34,
     "slowflow_paper34.csv, steady_paper34.csv"},
    {ANALYSIS_CORRECTED, "corrected", "corrected slow flow (theory §7)", "corrected", ANALYSIS_BRANCHES, always,
     analysis_run_corrected, "slowflow_corrected.csv, steady_corrected.csv"},
    {ANALYSIS_MODAL, "modal", "modal averaging (theory §8)", "modal", ANALYSIS_BRANCHES, always, analysis_run_modal,
     "steady_modal.csv, backbone_modal.csv"},
    {ANALYSIS_EXACT, "exact", "exact (shooting, full equations)", "exact", ANALYSIS_BRANCHES, exact_on,
     analysis_run_exact, "exact_frc.csv"},
    {ANALYSIS_SWEEPS, "sweeps", "up/down sweeps in time", "sweeps", 0, sweeps_on, analysis_run_sweeps,
     "sweep_up.csv, sweep_down.csv"},
    {ANALYSIS_HB, "hb", "harmonic balance (full equations)", "HB", ANALYSIS_BRANCHES, hb_on, analysis_run_hb,
     "hb_frc.csv"},
    {ANALYSIS_WIDE, "wide", "exact over both coupled modes (harmonic balance)", "wide", 0, wide_on, analysis_run_wide,
     "exact_wide.csv"},
    {ANALYSIS_FOLD2P, "fold2p", "fold and Neimark-Sacker curves (harmonic balance)", "fold2p", 0, fold2p_on,
     analysis_run_fold2p, "folds_2p.csv, ns_2p.csv"},
    {ANALYSIS_EXACT_AT, "exact_at", "exact orbits at chosen sigma1", "exact_at", 0, exact_at_on, analysis_run_exact_at,
     "exact_at.csv, exact_at_orbits.csv"},
    {ANALYSIS_EVENTS, "events", "bifurcation events of every method", "events", 0, events_on, analysis_run_events,
     "events.csv"},
    {ANALYSIS_ACCURACY, "accuracy", "errors against the exact response", "accuracy", 0, exact_on,
     analysis_run_accuracy, "summary.json (err_vs_exact of each method)"},
};

/* ------------------------------------------------------------ shared helpers */

void analysis_warn(analysis_result *r, const char *fmt, ...) {
  if (r->nwarn >= ANALYSIS_MAX_WARN) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->warn[r->nwarn], ANALYSIS_WARN_LEN, fmt, ap);
  va_end(ap);
  log_warn("analysis", "%s", r->warn[r->nwarn]);
  r->nwarn++;
}

int analysis_file_open(analysis_file *f, const char *dir, const char *name, char *err, size_t errsz) {
  cp_str p = {0};
  int rc = str_path(&p, dir, name);
  if (rc != 0)
    cp_errf(err, errsz, "analysis: out of memory");
  else
    rc = ofile_open(&f->o, p.s, err, errsz);
  str_free(&p);
  f->fp = rc == 0 ? f->o.fp : NULL;
  return rc;
}

int analysis_file_commit(analysis_file *f, char *err, size_t errsz) { return ofile_commit(&f->o, err, errsz); }

const char *analysis_model_name(const cp_case *c) {
  return c->model == CP_MODEL_FULL ? "full (6)-(7)" : "small-angle (8)-(9)";
}

const char *analysis_class_name(int cls) {
  return cls == ANALYSIS_STABLE     ? "asymptotically stable"
         : cls == ANALYSIS_NEUTRAL  ? "neutrally stable"
         : cls == ANALYSIS_UNSTABLE ? "unstable"
                                    : "unknown";
}

static void branch_free(analysis_branch *b) {
  free(b->sigma1);
  free(b->a);
  free(b->b);
  free(b->stable);
  memset(b, 0, sizeof *b);
}

int analysis_branch_alloc(analysis_branch *b, int n) {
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

int analysis_out_branches(analysis_out *m, int nbranch) {
  m->br = calloc(nbranch > 0 ? (size_t)nbranch : 1, sizeof *m->br);
  return m->br ? 0 : -1;
}

static void out_free(analysis_out *m) {
  for (int i = 0; i < m->nbranch; i++) branch_free(&m->br[i]);
  free(m->br);
  free(m->iv);
  free(m->ev);
  free(m->evorb);
  memset(m, 0, sizeof *m);
}

void analysis_result_free(analysis_result *r) {
  if (!r) return;
  free(r->mms_tau);
  free(r->mms_xi);
  free(r->mms_th);
  for (int k = 0; k < 2; k++) {
    free(r->hist[k].tau);
    free(r->hist[k].u);
    free(r->hist[k].delta);
    free(r->hist[k].gamma);
  }
  for (int m = 0; m < ANALYSIS_NMETHOD; m++) out_free(&r->out[m]);
  f2p_free(&r->fold2p);
  memset(r, 0, sizeof *r);
}

int analysis_out_finish(analysis_out *m, const int *ev_index) {
  size_t cap = 0;
  m->ninterval = 0;
  m->peak_a = m->peak_sigma1 = NAN;
  for (int ib = 0; ib < m->nbranch; ib++) {
    const analysis_branch *b = &m->br[ib];
    for (int j = 0; j < b->n; j++)
      if (!(b->a[j] <= m->peak_a)) m->peak_a = b->a[j], m->peak_sigma1 = b->sigma1[j];
    if (b->n == 0) continue;
    double start = b->sigma1[0];
    for (int i = 0; i < b->n; i++) {
      int last = i + 1 == b->n;
      if (!last && b->stable[i + 1] == b->stable[i]) continue;
      /* the class boundary: an event located there, else the next point */
      double at = b->sigma1[i];
      if (!last) {
        at = b->sigma1[i + 1];
        for (int e = 0; ev_index && e < m->nevent; e++)
          if (m->ev[e].branch == ib && (ev_index[e] == i || ev_index[e] == i + 1)) at = m->ev[e].sigma1;
      }
      size_t need = (size_t)m->ninterval + 1;
      if (buf_grow((void **)&m->iv, &cap, need, sizeof *m->iv) != 0) return -1;
      m->iv[m->ninterval++] = (analysis_interval){ib, b->stable[i], start, at};
      start = at;
    }
  }
  m->nfold = m->nhopf = 0;
  for (int e = 0; e < m->nevent; e++) {
    if (!strcmp(m->ev[e].kind, "fold"))
      m->nfold++;
    else
      m->nhopf++;
  }
  return 0;
}

static int class_of(st_class c) {
  return c == ST_STABLE ? ANALYSIS_STABLE : c == ST_NEUTRAL ? ANALYSIS_NEUTRAL : ANALYSIS_UNSTABLE;
}

int analysis_out_from_diagram(analysis_out *m, const st_diagram *d) {
  if (analysis_out_branches(m, d->nbranch) != 0) return -1;
  m->smin = d->smin;
  m->smax = d->smax;
  m->have_gamma = 1;
  for (int i = 0; i < d->nbranch; i++) {
    analysis_branch *b = &m->br[m->nbranch];
    if (analysis_branch_alloc(b, d->br[i].n) != 0) return -1;
    m->nbranch++;
    b->sign = d->br[i].sign;
    for (int j = 0; j < d->br[i].n; j++) {
      const st_point *p = &d->br[i].pt[j];
      b->sigma1[j] = p->sigma1;
      b->a[j] = p->u[0];
      b->b[j] = p->u[1];
      b->stable[j] = class_of(p->cls);
      for (int k = 0; k < 4; k++) m->gamma_absmax[k] = fmax(m->gamma_absmax[k], fabs(p->gamma[k]));
    }
  }
  m->ev = calloc(d->nevent > 0 ? (size_t)d->nevent : 1, sizeof *m->ev);
  int *idx = calloc(d->nevent > 0 ? (size_t)d->nevent : 1, sizeof *idx);
  if (!m->ev || !idx) {
    free(idx);
    return -1;
  }
  for (int e = 0; e < d->nevent; e++) {
    const st_event *v = &d->ev[e];
    m->ev[e] = (analysis_event){st_event_name(v->kind), v->branch, v->sigma1, v->u[0], v->u[1], class_of(v->before),
                                class_of(v->after)};
    idx[e] = v->index;
  }
  m->nevent = d->nevent;
  int rc = analysis_out_finish(m, idx);
  free(idx);
  return rc;
}

int analysis_intervals_text(const analysis_out *m, cp_str *out) {
  int rc = str_addf(out, "%s: %d branch(es) for sigma1 in [%g, %g]\n", m->label ? m->label : "", m->nbranch, m->smin,
                    m->smax);
  for (int ib = 0; ib < m->nbranch && rc == 0; ib++) {
    const analysis_branch *b = &m->br[ib];
    if (b->n == 0) continue;
    rc = b->sign ? str_addf(out, "branch %d (s=%+d, %d points):", ib + 1, b->sign, b->n)
                 : str_addf(out, "branch %d (%d points):", ib + 1, b->n);
    const char *sep = "";
    for (int i = 0; i < m->ninterval && rc == 0; i++) {
      const analysis_interval *v = &m->iv[i];
      if (v->branch != ib) continue;
      /* intervals in increasing sigma1; a part traversed backwards (past a fold) says so */
      rc = str_addf(out, "%s %s [%.6g, %.6g]%s", sep, analysis_class_name(v->cls), fmin(v->from, v->to),
                    fmax(v->from, v->to), v->from > v->to ? " (folded back)" : "");
      sep = ";";
    }
    if (rc == 0) rc = str_add(out, "\n");
  }
  for (int e = 0; e < m->nevent && rc == 0; e++) {
    const analysis_event *v = &m->ev[e];
    rc = str_addf(out, "%s at sigma1 = %.8g on branch %d", v->kind, v->sigma1, v->branch + 1);
    if (rc == 0 && isfinite(v->a)) rc = str_addf(out, " (a = %.6g, b = %.6g)", v->a, v->b);
    if (rc == 0 && v->before != ANALYSIS_UNKNOWN)
      rc = str_addf(out, ": %s -> %s", analysis_class_name(v->before), analysis_class_name(v->after));
    if (rc == 0) rc = str_add(out, "\n");
  }
  return rc;
}

/* ------------------------------------------------------------ summary.json */

static const char *class_key(int cls) {
  return cls == ANALYSIS_STABLE ? "stable" : cls == ANALYSIS_NEUTRAL ? "neutral" : "unstable";
}

static void json_out(FILE *fp, const analysis_out *m) {
  cp_str text = {0};
  analysis_intervals_text(m, &text);
  fprintf(fp, "{\"label\": ");
  json_string(fp, m->label ? m->label : "");
  fprintf(fp, ", \"branches\": %d, \"folds\": %d, \"hopf\": %d, \"peak_a\": ", m->nbranch, m->nfold, m->nhopf);
  json_number(fp, m->peak_a);
  fprintf(fp, ", \"peak_sigma1\": ");
  json_number(fp, m->peak_sigma1);
  if (m->have_err) {
    fprintf(fp, ", \"err_vs_exact\": {\"peak_a\": ");
    json_number(fp, m->err_peak_a);
    fprintf(fp, ", \"window_a\": ");
    json_number(fp, m->err_window_a);
    fprintf(fp, ", \"fold_sigma1\": ");
    json_number(fp, m->err_fold);
    if (m->slope_f[0] > 0.0) { /* analysis.accuracy_slopes */
      fprintf(fp, ", \"slope_peak_a\": ");
      json_number(fp, m->slope_peak_a);
      fprintf(fp, ", \"slope_fold\": ");
      json_number(fp, m->slope_fold);
      fprintf(fp, ", \"slope_f\": [");
      json_number(fp, m->slope_f[0]);
      fprintf(fp, ", ");
      json_number(fp, m->slope_f[1]);
      fputc(']', fp);
    }
    fputc('}', fp);
  }
  if (m->how[0]) {
    fprintf(fp, ", \"how\": ");
    json_string(fp, m->how);
  }
  fprintf(fp, ", \"intervals_text\": ");
  json_string(fp, str_cstr(&text));
  str_free(&text);
  fprintf(fp, ", \"intervals\": [");
  for (int i = 0; i < m->ninterval; i++) {
    fprintf(fp, "%s{\"branch\": %d, \"class\": \"%s\", \"sigma1_from\": ", i ? ", " : "", m->iv[i].branch + 1,
            class_key(m->iv[i].cls));
    json_number(fp, m->iv[i].from);
    fprintf(fp, ", \"sigma1_to\": ");
    json_number(fp, m->iv[i].to);
    fputc('}', fp);
  }
  fprintf(fp, "], \"events\": [");
  for (int e = 0; e < m->nevent; e++) {
    const analysis_event *v = &m->ev[e];
    fprintf(fp, "%s{\"kind\": ", e ? ", " : "");
    json_string(fp, v->kind);
    fprintf(fp, ", \"branch\": %d, \"sigma1\": ", v->branch + 1);
    json_number(fp, v->sigma1);
    fprintf(fp, ", \"a\": ");
    json_number(fp, v->a);
    fprintf(fp, ", \"b\": ");
    json_number(fp, v->b);
    if (v->before != ANALYSIS_UNKNOWN)
      fprintf(fp, ", \"before\": \"%s\", \"after\": \"%s\"", class_key(v->before), class_key(v->after));
    fputc('}', fp);
  }
  fprintf(fp, "]}");
}

static int write_summary(const cp_case *c, const char *outdir, const analysis_result *r, char *err, size_t errsz) {
  analysis_file f;
  if (analysis_file_open(&f, outdir, "summary.json", err, errsz) != 0) return -1;
  FILE *fp = f.fp;
  fprintf(fp, "{\n  \"case\": ");
  json_string(fp, c->name);
  fprintf(fp, ",\n  \"params\": {\"mu\": %.17g, \"alpha\": %.17g, \"K\": %.17g, \"c1\": %.17g, \"c2\": %.17g, \"f\": %.17g, "
              "\"p\": %.17g, \"sigma1\": %.17g, \"sigma2\": %.17g, \"sigma2_mismatch\": %.17g, \"eps\": %.17g},\n",
          c->par.mu, c->par.alpha, c->par.K, c->par.c1, c->par.c2, c->par.f, c->par.p, r->sf.sigma1, r->sf.sigma2,
          fabs(1.0 - c->par.K - r->sf.sigma2), r->eps);
  fprintf(fp, "  \"sigma1_range\": [%.17g, %.17g],\n", c->analysis.sigma1_min, c->analysis.sigma1_max);
  fprintf(fp, "  \"mms\": {\"order\": 2, \"samples\": %zu, \"max_abs_err_xi\": ", r->n_mms);
  json_number(fp, r->mms_err_xi);
  fprintf(fp, ", \"max_abs_err_theta\": ");
  json_number(fp, r->mms_err_th);
  fprintf(fp, "},\n  \"slowflow\": {");
  for (int k = 0; k < 2; k++) {
    const analysis_history *h = &r->hist[k];
    fprintf(fp, "%s\"%s\": {\"label\": ", k ? ", " : "", k == SF_PAPER34 ? "paper34" : "corrected");
    json_string(fp, sf_name((sf_kind)k));
    fprintf(fp, ", \"samples\": %zu, \"complete\": %s, \"error\": ", h->n, h->ok ? "true" : "false");
    json_string(fp, h->ok ? "" : h->err);
    fprintf(fp, "}");
  }
  /* every method with branches by its key (null: not computed) */
  fprintf(fp, "},\n  \"methods\": {");
  int first = 1;
  for (int m = 0; m < ANALYSIS_NMETHOD; m++) {
    if (!(analysis_methods[m].flags & ANALYSIS_BRANCHES)) continue;
    fprintf(fp, "%s\n    \"%s\": ", first ? "" : ",", analysis_methods[m].key);
    if (r->out[m].done)
      json_out(fp, &r->out[m]);
    else
      fputs("null", fp);
    first = 0;
  }
  const analysis_out *sw = &r->out[ANALYSIS_SWEEPS];
  fprintf(fp, "},\n  \"sweeps\": {\"up\": %d, \"down\": %d},\n  \"warnings\": [", sw->nbranch > 0 ? sw->br[0].n : 0,
          sw->nbranch > 1 ? sw->br[1].n : 0);
  for (int i = 0; i < r->nwarn; i++) {
    if (i) fputs(", ", fp);
    json_string(fp, r->warn[i]);
  }
  fprintf(fp, "],\n  \"seconds\": %.4g\n}\n", r->seconds);
  return analysis_file_commit(&f, err, errsz);
}

/* ------------------------------------------------------------ the driver */

/* the process's CPU seconds (all threads: with one case at a time, -j 1, the method's own) */
static double cpu_now(void) {
  struct timespec ts;
  return clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts) == 0 ? (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec : NAN;
}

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

int analysis_run(const cp_case *c, const cp_traj *traj, const char *outdir, analysis_result *res, char *err,
                 size_t errsz) {
  double t0 = cp_now();
  memset(res, 0, sizeof *res);
  res->sf = sf_of_case(c);
  res->eps = c->analysis.eps > 0 ? c->analysis.eps : c->par.mu;
  res->mms_err_xi = res->mms_err_th = NAN;
  double *grid = NULL;
  int rc = -1;
  if (outdir && fs_mkdirs(outdir, err, errsz) != 0) goto done;

  /* the tau samples: the trajectory's, else [tau0, tau1] step dtau */
  analysis_ctx x = {c, traj && traj->n > 0 ? traj : NULL, NULL, 0, outdir, res};
  if (x.traj) {
    x.tau = traj->tau;
    x.n = traj->n;
  } else {
    x.n = (size_t)floor((c->tau1 - c->tau0) / c->dtau + 1e-9) + 1;
    if (x.n < 2) x.n = 2;
    grid = malloc(x.n * sizeof *grid);
    if (!grid) {
      cp_errf(err, errsz, "analysis: out of memory");
      goto done;
    }
    for (size_t i = 0; i < x.n; i++) grid[i] = (i + 1 == x.n) ? c->tau1 : c->tau0 + (double)i * c->dtau;
    x.tau = grid;
  }
  double fs = fabs(1.0 - c->par.K - c->analysis.sigma2);
  if (fs > 0.01)
    analysis_warn(res, "(28) assumes 1 = K + sigma2, but 1 - K = %.4g while sigma2 = %.4g (mismatch %.4g): sigma2 is "
                       "treated as free, as in the paper", 1.0 - c->par.K, c->analysis.sigma2, fs);

  for (int m = 0; m < ANALYSIS_NMETHOD; m++) res->out[m].label = analysis_methods[m].label;
  for (int m = 0; m < ANALYSIS_NMETHOD; m++) {
    const analysis_method *am = &analysis_methods[m];
    if (!am->wanted(c)) continue;
    log_info("analysis", "%s: %s", c->name, am->label);
    double tm = cp_now(), cm = cpu_now();
    if (am->run(&x, err, errsz) != 0) goto done;
    log_debug("analysis", "%s: %s took %.3f s (process CPU %.3f s)", c->name, am->key, cp_now() - tm, cpu_now() - cm);
  }
  res->seconds = cp_now() - t0;
  if (outdir && write_summary(c, outdir, res, err, errsz) != 0) goto done;
  rc = 0;
done:
  res->seconds = cp_now() - t0;
  free(grid);
  return rc;
}
