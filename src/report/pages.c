/* pages.c: a case group's run state -> report_case -> report_write_case. */
#include "pages.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "figtypes.h"
#include "fs.h"
#include "log.h"
#include "report_params.h"
#include "study.h"

/* ------------------------------------------------------------ warnings */

/* One message of one case; key: its text with every number written '#'
 * (messages that differ only in their numbers are one line of the page);
 * seq: its place in case order.  page_warnings sorts by key, then seq. */
typedef struct {
  const char *msg;
  char *key;
  int i;
  size_t seq;
} case_msg;

static int cmp_msg(const void *a, const void *b) {
  const case_msg *x = a, *y = b;
  int c = strcmp(x->key, y->key);
  return c ? c : (x->seq > y->seq) - (x->seq < y->seq);
}

/* m with each run of digits (with its decimal point) as '#'; NULL when out of memory. */
static char *msg_key(const char *m) {
  char *k = malloc(strlen(m) + 1), *o = k;
  if (!k) return NULL;
  for (const char *p = m; *p;) {
    if (*p >= '0' && *p <= '9') {
      while ((*p >= '0' && *p <= '9') || (*p == '.' && p[1] >= '0' && p[1] <= '9')) p++;
      *o++ = '#';
    } else {
      *o++ = *p++;
    }
  }
  *o = '\0';
  return k;
}

/* A run of equal messages in the sorted list, from `start`; first: its first seq. */
typedef struct {
  size_t start, first;
} msg_run;

static int cmp_run(const void *a, const void *b) {
  const msg_run *x = a, *y = b;
  return (x->first > y->first) - (x->first < y->first);
}

#define WARN_NAMES 8 /* cases named under a shared message; the rest counted */

/* Load-time, analysis and failure messages of every case; one that several
 * cases share is shown once, naming them (or "all cases"), in the order of
 * first appearance.  Sorted, not compared pairwise: a study of 10 000 cases
 * with as many distinct messages stays O(N log N). */
static int page_warnings(cp_report *rep, const group_run *gr, report_case *page) {
  const cp_group *g = gr->g;
  case_msg *all = NULL;
  msg_run *runs = NULL;
  size_t n = 0, cap = 0, nrun = 0;
  int nfail = 0, rc = -1;
  for (int i = 0; i < g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    int nmine = r->c->nwarn + (r->have_an ? r->an.nwarn : 0) + (r->failed ? 1 : 0);
    for (int k = 0; k < nmine; k++) {
      /* the failure first, then the case file's warnings, then the analysis' */
      int w = k - r->failed;
      const char *m = w < 0                ? report_fmt(rep, "failed: %s", r->err)
                      : w < r->c->nwarn    ? r->c->warn[w]
                                           : r->an.warn[w - r->c->nwarn];
      if (!m || buf_grow((void **)&all, &cap, n + 1, sizeof *all) != 0) goto done;
      all[n] = (case_msg){m, msg_key(m), i, n};
      if (!all[n++].key) goto done;
    }
    nfail += r->failed;
  }
  if (n) qsort(all, n, sizeof *all, cmp_msg);
  for (size_t j = 0; j < n; j++) nrun += j == 0 || strcmp(all[j].key, all[j - 1].key) != 0;
  runs = calloc(nrun + 1, sizeof *runs);
  const char **warns = report_alloc(rep, sizeof(char *) * (nrun + 1));
  if (!runs || !warns) goto done;
  for (size_t j = 0, q = 0; j < n; j++)
    if (j == 0 || strcmp(all[j].key, all[j - 1].key) != 0) runs[q++] = (msg_run){j, all[j].seq};
  qsort(runs, nrun, sizeof *runs, cmp_run);
  for (size_t k = 0; k < nrun; k++) {
    const case_msg *s0 = all + runs[k].start, *e = s0;
    int nwho = 0, same = 1;
    for (; e < all + n && strcmp(e->key, s0->key) == 0; e++) {
      nwho += e == s0 || e->i != e[-1].i;
      same &= strcmp(e->msg, s0->msg) == 0;
    }
    cp_str names = {0};
    if (g->ncase > 1 && nwho == g->ncase) {
      str_add(&names, "all cases: ");
    } else if (g->ncase > 1) {
      int shown = 0;
      for (const case_msg *m = s0; m < e && shown < WARN_NAMES; m++)
        /* a study's labels hold commas ("f = 0.004, p = 0.6"): then semicolons between them */
        if (m == s0 || m->i != m[-1].i)
          str_addf(&names, "%s%s", shown++ ? (strchr(gr->runs[m->i].c->label, ',') ? "; " : ", ") : "",
                   gr->runs[m->i].c->label);
      if (nwho > WARN_NAMES) str_addf(&names, " and %d more of the %d cases", nwho - WARN_NAMES, g->ncase);
      str_add(&names, ": ");
    }
    warns[k] = report_fmt(rep, "%s%s%s", str_cstr(&names), s0->msg,
                          same ? "" : " (the numbers are the first named case's; the others' differ)");
    str_free(&names);
    if (!warns[k]) goto done;
  }
  page->warnings = warns;
  page->nwarn = (int)nrun;
  page->status = nfail == g->ncase ? REPORT_FAILED : nrun ? REPORT_WARNINGS : REPORT_OK;
  if (page->status == REPORT_FAILED) page->failure = gr->runs[0].err;
  rc = 0;
done:
  for (size_t j = 0; j < n; j++) free(all[j].key);
  free(all);
  free(runs);
  return rc;
}

/* ------------------------------------------------------------ figures */

/* " Cases shown: ..." when a group has more cases than its figures draw. */
static const char *shown_note(cp_report *rep, const cp_group *g) {
  if (g->ncase <= STUDY_MAX_CURVES) return "";
  cp_str s = {0};
  const char *t = study_shown_text(g, &s) == 0 ? report_fmt(rep, " %s", s.s) : NULL;
  str_free(&s);
  return t ? t : "";
}

/* base.ext if that file was made, else NULL (formats not asked for) */
static const char *with_ext(cp_report *rep, const char *base, const char *ext) {
  const char *p = report_fmt(rep, "%s.%s", base, ext);
  return p && fs_exists(p) ? p : NULL;
}

/* The page's title of a made figure: the row's, and what it reproduces. */
static const char *fig_title(cp_report *rep, const fig_made *f, const cp_case *c) {
  const fig_type *t = f->type;
  const char *paper = t->paper ? t->paper(c) : "";
  if (paper[0]) return report_fmt(rep, "%s — reproduces the paper's %s", t->title, paper);
  if (t->scope == FIG_CASE) return report_fmt(rep, "%s — %s", t->title, c->label);
  for (size_t q = 0; !strncmp(t->id, "map_", 4) && q < n_study_quantities; q++)
    if (!strcmp(t->id + 4, study_quantities[q].id)) return report_fmt(rep, "%s: %s", t->title, study_quantities[q].title);
  return report_fmt(rep, "%s", t->title);
}

static void add_figure(cp_report *rep, report_figure *figs, int *nfig, const fig_made *f, const cp_group *g,
                       const cp_case *c) {
  report_figure *rf = &figs[*nfig];
  rf->title = fig_title(rep, f, c);
  /* a group's line figure draws at most STUDY_MAX_CURVES of its cases: say which */
  int subset = f->type->scope == FIG_GROUP && strncmp(f->type->id, "map_", 4) != 0;
  rf->caption = report_fmt(rep, "%s%s", str_cstr(&f->caption), subset ? shown_note(rep, g) : "");
  rf->png = with_ext(rep, f->base.s, "png");
  rf->svg = with_ext(rep, f->base.s, "svg");
  rf->pdf = with_ext(rep, f->base.s, "pdf");
  rf->csv = with_ext(rep, f->base.s, "csv");
  rf->section = f->type->section;
  rf->theory = f->type->theory;
  if (rf->png) (*nfig)++; /* a page shows a figure inline only as PNG */
}

/* The registry's figures in its order (case rows: case by case); the index
 * thumbnail is the first FIG_THUMB row the case file says it reproduces. */
static int page_figures(cp_report *rep, const group_run *gr, report_case *page) {
  const cp_group *g = gr->g;
  size_t nmade = gr->figs.n;
  for (int i = 0; i < g->ncase; i++) nmade += gr->runs[i].figs.n;
  report_figure *figs = report_alloc(rep, sizeof *figs * (nmade + 1));
  if (!figs) return -1;
  int nfig = 0;
  for (size_t t = 0; t < n_fig_types; t++) {
    const fig_type *ft = &fig_types[t];
    int before = nfig;
    for (int i = 0; i < (ft->scope == FIG_CASE ? g->ncase : 1); i++) {
      const fig_list *l = ft->scope == FIG_CASE ? &gr->runs[i].figs : &gr->figs;
      const cp_case *c = ft->scope == FIG_CASE ? gr->runs[i].c : &g->cases[0];
      for (size_t k = 0; k < l->n; k++)
        if (l->f[k].type == ft) add_figure(rep, figs, &nfig, &l->f[k], g, c);
    }
    if ((ft->flags & FIG_THUMB) && !page->thumbnail && nfig > before && ft->paper && ft->paper(&g->cases[0])[0])
      page->thumbnail = figs[before].png;
  }
  /* a study's index card shows its first map rather than a line figure */
  for (int k = 0; study_is(g) && k < nfig && !page->thumbnail; k++)
    if (figs[k].section && !strcmp(figs[k].section, "Study maps")) page->thumbnail = figs[k].png;
  page->figures = figs;
  page->nfig = nfig;
  return 0;
}

/* ------------------------------------------------------------ animation */

/* The player shows the first case that rendered frames (animation.cases);
 * the frames of any other selected case stay in its data folder. */
static int page_frames(cp_report *rep, const group_run *gr, report_case *page) {
  int first = 0;
  while (first + 1 < gr->g->ncase && gr->runs[first].nframes <= 0) first++;
  const case_run *ra = &gr->runs[first];
  if (ra->nframes <= 0) return 0;
  const char **files = report_alloc(rep, sizeof(char *) * (size_t)ra->nframes);
  if (!files) return -1;
  for (long i = 0; i < ra->nframes; i++) {
    char name[64];
    if (anim_frame_name(name, sizeof name, i) != 0 || !(files[i] = report_fmt(rep, "%s", name))) return -1;
  }
  report_frames *fr = &page->frames;
  fr->dir = report_fmt(rep, "%s/frames", ra->dir.s);
  fr->files = files;
  fr->nfiles = (int)ra->nframes;
  fr->fps = ra->c->anim.fps;
  fr->t0 = ra->c->anim.t_start;
  fr->dt = 1.0 / ra->c->anim.fps;
  fr->time_unit = ra->c->anim.time_in_tau ? "τ" : "s";
  fr->width = ra->c->anim.width;
  fr->height = ra->c->anim.height;
  if (ra->have_mp4) fr->mp4 = report_fmt(rep, "%s/animation.mp4", ra->dir.s);
  return fr->dir ? 0 : -1;
}

/* ------------------------------------------------------------ tables */

/* stability intervals per case and method (the registry's methods with branches) */
static int page_stability(cp_report *rep, const group_run *gr, report_case *page) {
  const cp_group *g = gr->g;
  int ncol = 3, nrow = 0;
  const char **cells = report_alloc(rep, sizeof(char *) * (size_t)(g->ncase * ANALYSIS_NMETHOD * ncol + 1));
  static const char *head[3] = {"case", "method", "stability in σ₁ (intervals, folds, Hopf points)"};
  if (!cells) return -1;
  for (int i = 0; i < g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (!study_curve_shown(g, i)) continue; /* the study table has every case */
    for (int m = 0; r->have_an && m < ANALYSIS_NMETHOD; m++) {
      const analysis_out *am = &r->an.out[m];
      if (!(analysis_methods[m].flags & ANALYSIS_BRANCHES) || !am->done) continue;
      cp_str t = {0};
      int bad = am->nbranch == 0 ? str_add(&t, "no steady state in range") : analysis_intervals_text(am, &t);
      if (!bad && m == ANALYSIS_PAPER34 && am->nbranch > 0)
        /* the zero-trace structure of (34), shown rather than hidden */
        bad = str_addf(&t, "Γ₁ = Γ₃ = 0 at every state (max |Γ₁| = %.2g, max |Γ₃| = %.2g, against max |Γ₂| = %.2g, "
                           "max |Γ₄| = %.2g): eigenvalues in ± pairs, never asymptotically stable.",
                       am->gamma_absmax[0], am->gamma_absmax[2], am->gamma_absmax[1], am->gamma_absmax[3]);
      cells[nrow * ncol + 0] = r->c->label;
      cells[nrow * ncol + 1] = analysis_methods[m].label;
      cells[nrow * ncol + 2] = bad ? NULL : report_fmt(rep, "%s", t.s);
      str_free(&t);
      if (!cells[nrow * ncol + 2]) return -1;
      nrow++;
    }
  }
  if (nrow)
    page->stability = (report_table){"Steady states and their stability",
                                     report_fmt(rep, "σ₁ range of the case; classification from the eigenvalues of each steady state "
                                     "(tolerance |Re λ| ≤ 1e-8·‖J‖), exact orbits from their Floquet multipliers.%s",
                                     shown_note(rep, g)),
                                     ncol, nrow, head, cells};
  return 0;
}

/* the accuracy row's slopes in f (analysis.accuracy_slopes), or "" */
static const char *slopes_text(cp_report *rep, const analysis_out *am) {
  if (!(am->slope_f[0] > 0.0)) return "";
  const char *sf = isnan(am->slope_fold) ? "" : report_fmt(rep, ", fold %.2f", am->slope_fold);
  return report_fmt(rep, "; slopes in f (%.2g … %.2g): peak %.2f%s", am->slope_f[0], am->slope_f[1], am->slope_peak_a,
                    sf ? sf : "");
}

/* MMS errors, and the resonance peak of every method with branches */

static int page_accuracy(cp_report *rep, const group_run *gr, report_case *page) {
  const cp_group *g = gr->g;
  int meth[ANALYSIS_NMETHOD], nm = 0;
  for (int m = 0; m < ANALYSIS_NMETHOD; m++)
    if (analysis_methods[m].flags & ANALYSIS_BRANCHES) meth[nm++] = m;
  int ncol = 3 + nm, nrow = 0;
  const char **head = report_alloc(rep, sizeof(char *) * (size_t)ncol);
  const char **cells = report_alloc(rep, sizeof(char *) * (size_t)(g->ncase * ncol + 1));
  if (!head || !cells) return -1;
  head[0] = "case";
  head[1] = "max |ξ_MMS − ξ|";
  head[2] = "max |θ_MMS − θ| (rad)";
  for (int k = 0; k < nm; k++)
    if (!(head[3 + k] = report_fmt(rep, "peak a, %s (σ₁)", analysis_methods[meth[k]].short_label))) return -1;
  for (int i = 0; i < g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (!r->have_an || !study_curve_shown(g, i)) continue;
    const analysis_result *a = &r->an;
    const char **row = cells + nrow * ncol;
    row[0] = r->c->label;
    row[1] = a->n_mms ? report_fmt(rep, "%.3g", a->mms_err_xi) : "not computed";
    row[2] = a->n_mms ? report_fmt(rep, "%.3g", a->mms_err_th) : "not computed";
    for (int k = 0; k < nm; k++) {
      const analysis_out *am = &a->out[meth[k]];
      row[3 + k] = !am->done || am->nbranch == 0 ? "—"
                   : !am->have_err ? report_fmt(rep, "%.4g (%.4g)", am->peak_a, am->peak_sigma1)
                                   : report_fmt(rep, "%.4g (%.4g); vs exact: peak %.3g\u00a0%%, window %.3g\u00a0%%%s%s", am->peak_a,
                                                am->peak_sigma1, 100 * am->err_peak_a, 100 * am->err_window_a,
                                                isnan(am->err_fold) ? "" : report_fmt(rep, ", fold Δσ₁ %.3g", am->err_fold),
                                                slopes_text(rep, am));
    }
    nrow++;
  }
  if (nrow)
    page->mms_errors = (report_table){"Asymptotics against the exact answer",
                                      report_fmt(rep, "%s%s", "MMS errors over the whole integration window; peak amplitude of ξ on any branch "
                                      "in the σ₁ range, and where; against the exact response (where computed): the "
                                      "relative error of that peak, the largest relative error of a over the window, "
                                      "and the largest distance of an exact fold to the method's nearest; with "
                                      "analysis.accuracy_slopes, the log-log slopes of the peak and fold errors "
                                      "against f over four rescaled sets (f ~ q, dampings ~ q^(2/3); theory: 4/3 "
                                      "for the modal averaging) (theory §8).", shown_note(rep, g)),
                                      ncol, nrow, head, cells};
  return 0;
}

/* ------------------------------------------------------------ where the paper differs */

/* The values of templates/_differs.html ("where the paper differs"): this
 * group's numbers; the prose is the template's.  Returns the paragraphs given. */
static int differs_fill(tmpl_value *page, const void *arg) {
  const group_run *gr = arg;
  const cp_case *c0 = &gr->g->cases[0];
  cp_scalings sc;
  case_scalings(c0, &sc);
  int any_an = 0, any_mms = 0, n = 0;
  double worst_xi = 0;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (!r->have_an) continue;
    any_an = 1;
    if (r->an.n_mms > 0 && isfinite(r->an.mms_err_xi)) {
      any_mms = 1;
      worst_xi = fmax(worst_xi, r->an.mms_err_xi);
    }
  }
  tmpl_value *p = tv_child(page, "paper");
  tv_bool(p, "claim", 0);
  if (c0->paper_claim[0]) {
    /* what (34) gives, case by case, beside the claim */
    tmpl_value *claim = tv_child(p, "claim"), *cases = tv_list(claim, "cases");
    tv_str(claim, "text", c0->paper_claim);
    for (int i = 0; i < gr->g->ncase; i++) {
      const case_run *r = &gr->runs[i];
      const analysis_out *m = &r->an.out[ANALYSIS_PAPER34];
      if (!r->have_an || !m->done) continue;
      tmpl_value *it = tv_push(cases), *iv = tv_list(it, "intervals"), *ev = tv_list(it, "events");
      tv_str(it, "label", r->c->label);
      for (int k = 0; k < m->ninterval; k++) {
        tmpl_value *o = tv_push(iv);
        tv_strf(o, "branch", "%d", m->iv[k].branch + 1);
        tv_str(o, "class", analysis_class_name(m->iv[k].cls));
        tv_strf(o, "from", "%.6g", fmin(m->iv[k].from, m->iv[k].to));
        tv_strf(o, "to", "%.6g", fmax(m->iv[k].from, m->iv[k].to));
        tv_bool(o, "folded", m->iv[k].from > m->iv[k].to);
        tv_bool(o, "last", k + 1 == m->ninterval);
      }
      for (int e = 0; e < m->nevent; e++) {
        tmpl_value *o = tv_push(ev);
        tv_str(o, "kind", m->ev[e].kind);
        tv_strf(o, "sigma1", "%.6g", m->ev[e].sigma1);
        tv_strf(o, "branch", "%d", m->ev[e].branch + 1);
      }
    }
    n++;
  }
  tv_bool(p, "zero_trace", any_an);
  tv_bool(p, "physical", 0);
  if (c0->physical) {
    tmpl_value *ph = tv_child(p, "physical");
    tv_strf(ph, "w1", "%.4f", sc.w_lin[0]);
    tv_strf(ph, "w2", "%.4f", sc.w_lin[1]);
    tv_strf(ph, "K", "%.4f", c0->par.K);
    n++;
  }
  tv_bool(p, "mismatch", 0);
  if (any_an && sc.sigma2_mismatch > 1e-3) {
    tmpl_value *mm = tv_child(p, "mismatch");
    tv_strf(mm, "one_minus_K", "%.4f", 1.0 - c0->par.K);
    tv_strf(mm, "sigma2", "%g", c0->analysis.sigma2);
    tv_strf(mm, "value", "%.4f", sc.sigma2_mismatch);
    n++;
  }
  tv_bool(p, "mms", 0);
  if (any_mms) {
    tv_strf(tv_child(p, "mms"), "worst", "%.3g", worst_xi);
    n++;
  }
  tv_bool(p, "misprints", any_an);
  return n + 2 * any_an;
}

/* ------------------------------------------------------------ provenance */

static int page_provenance(const pipe_opts *o, cp_report *rep, const group_run *gr, report_case *page) {
  const cp_group *g = gr->g;
  const cp_case *c0 = &g->cases[0];
  page->case_file = g->path;
  page->case_sha256 = g->sha256;
  page->solver = report_fmt(rep, "SUNDIALS CVODE %s, rtol %g, atol %g, τ ∈ [%g, %g], Δτ = %g",
                            c0->method == CP_METHOD_BDF ? "BDF + Newton" : "Adams + fixed point", c0->rtol, c0->atol,
                            c0->tau0, c0->tau1, c0->dtau);
  report_timing *tm = report_alloc(rep, sizeof(report_timing) * RUN_NT);
  if (!tm) return -1;
  for (int s = 0; s < RUN_NT; s++) {
    tm[s] = (report_timing){pipeline_stage_name(s), pipeline_stage_ran(o, s) ? 0 : -1, 0};
    for (int i = 0; i < g->ncase && tm[s].seconds >= 0; i++) tm[s].seconds += fmax(gr->runs[i].t[s], 0);
  }
  if (tm[RUN_T_FIGURES].seconds >= 0) tm[RUN_T_FIGURES].seconds += gr->t_figs;
  page->timings = tm;
  page->ntiming = RUN_NT;
  int rd = 0; /* the first case that rendered anything */
  while (rd + 1 < g->ncase && !(gr->runs[rd].nframes > 0 || gr->runs[rd].have_still)) rd++;
  if (gr->runs[rd].nframes > 0 || gr->runs[rd].have_still) {
    report_kv *kv = report_alloc(rep, sizeof(report_kv) * 2);
    if (!kv) return -1;
    kv[0] = (report_kv){"renderer",
                        report_fmt(rep, "%s back end", gr->runs[rd].anst.backend[0] ? gr->runs[rd].anst.backend : "GL")};
    page->provenance = kv;
    page->nprov = 1;
  }
  return 0;
}

int pages_write_group(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz) {
  const cp_group *g = gr->g;
  const cp_case *c0 = &g->cases[0];
  report_case page;
  memset(&page, 0, sizeof page);
  page.name = g->name;
  page.title = c0->title[0] ? c0->title : g->name;
  page.description = c0->description;
  if (page_warnings(rep, gr, &page) != 0 || page_figures(rep, gr, &page) != 0 || page_frames(rep, gr, &page) != 0 ||
      page_stability(rep, gr, &page) != 0 || page_accuracy(rep, gr, &page) != 0 ||
      page_provenance(o, rep, gr, &page) != 0) {
    cp_errf(err, errsz, "report: out of memory");
    return -1;
  }
  if (report_params_fill(rep, g->cases, g->ncase, &page, err, errsz) != 0) return -1;
  if (study_has_table(g)) {
    cp_str t = {0};
    page.study_text = study_axes_text(g, &t) == 0 ? report_fmt(rep, "%s", t.s) : NULL;
    str_free(&t);
    page.study_href = report_fmt(rep, "%s/study.html", g->name);
    page.study_csv = report_fmt(rep, "%s/study.csv", g->name);
    if (!page.study_text || !page.study_href || !page.study_csv) {
      cp_errf(err, errsz, "report: out of memory");
      return -1;
    }
  }
  page.fill = differs_fill;
  page.fill_arg = gr;
  return report_write_case(rep, &page, err, errsz);
}
