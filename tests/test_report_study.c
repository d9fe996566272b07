/* test_report_study.c: what a study page draws over its maps and in its
 * line figures: the two-parameter fold curves where the map's axes are
 * (p, q) (sigma1 = p - 1), the cusp of each row where one axis is q, none
 * for other axes; and at most 8 cases a line figure, first and last among
 * them (a rule of 9 fails here). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "check.h"
#include "fs.h"
#include "pages.h"
#include "study.h"

static int load(const char *yaml, cp_group *g) {
  char err[512];
  int rc = case_load_buffer("t.yaml", yaml, strlen(yaml), g, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  return rc;
}

/* Every case gets one fold curve in (sigma1, f) and one cusp at f = cusp_q(case). */
static double sig[3] = {-0.3, -0.25, -0.2}, qv[3] = {0.004, 0.006, 0.008};
static f2p_curve curve;
static f2p_cusp cusps[64];

static void fake_fold2p(group_run *gr, case_run *runs, double (*cusp_q)(const cp_case *)) {
  curve = (f2p_curve){.kind = F2P_FOLD, .param = F2P_F, .np = 3, .sigma1 = sig, .q = qv};
  for (int i = 0; i < gr->g->ncase && i < 64; i++) {
    memset(&runs[i], 0, sizeof runs[i]);
    runs[i].c = &gr->g->cases[i];
    runs[i].have_an = 1;
    cusps[i] = (f2p_cusp){.sigma1 = -0.3, .q = cusp_q(runs[i].c)};
    runs[i].an.fold2p = (f2p_result){.param = F2P_F, .ncurve = 1, .c = &curve, .ncusp = 1, .cusp = &cusps[i]};
  }
  gr->runs = runs;
}

static double cusp_by_c1(const cp_case *c) { return 0.005 + 0.1 * c->par.c1; }

/* The overlay of the study in yaml, every case given the fake fold2p
 * results; its curves stay in cv/pts (freed by the caller).  -1 when it
 * does not load. */
static int overlay_of(const char *yaml, hm_curve **cv, int *n, double **pts, char *label, size_t labelsz) {
  static case_run runs[64];
  cp_group g;
  group_run gr;
  if (load(yaml, &g) != 0) return -1;
  memset(&gr, 0, sizeof gr);
  gr.g = &g;
  fake_fold2p(&gr, runs, cusp_by_c1);
  int rc = study_overlay(&gr, NAN, cv, n, pts, label, labelsz);
  group_free(&g);
  return rc;
}

int main(void) {
  cp_group g;
  hm_curve *cv = NULL;
  double *pts = NULL;
  int n = 0;
  char label[160];

  /* (f, c1), fold2p in f: one curve through each c1 row's cusp, in c1 order */
  CHECK(overlay_of("parameters: {mu: 0.1, alpha: 15, K: 0.9, c2: 0.04, p: 0.7, f: [0.002, 0.006, 0.01], c1: [0.07, 0.03]}\n"
                   "analysis: {enabled: false}\n",
                   &cv, &n, &pts, label, sizeof label) == 0);
  CHECK(n == 1 && cv && cv[0].n == 2);
  if (n == 1 && cv[0].n == 2) {
    CHECK(cv[0].y[0] == 0.03 && cv[0].y[1] == 0.07); /* rows sorted */
    CHECK(fabs(cv[0].x[0] - (0.005 + 0.003)) < 1e-15 && fabs(cv[0].x[1] - (0.005 + 0.007)) < 1e-15);
  }
  CHECK_STR_CONTAINS(label, "cusp of the fold curve in (σ₁, f): hysteresis on its larger-f side");
  free(cv);
  free(pts);

  /* (p, f): the fold curves themselves, x = 1 + sigma1 */
  CHECK(overlay_of("parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, p: [0.7, 0.75, 0.8], f: [0.004, 0.008]}\n"
                   "analysis: {enabled: false}\n",
                   &cv, &n, &pts, label, sizeof label) == 0);
  CHECK(n == 1 && cv && cv[0].n == 3);
  for (int k = 0; n == 1 && k < 3; k++) CHECK(cv[0].x[k] == 1.0 + sig[k] && cv[0].y[k] == qv[k]);
  CHECK_STR_CONTAINS(label, "fold curves in (σ₁ = p − 1, f)");
  free(cv);
  free(pts);

  /* (c1, K): the curves are not in these axes, nothing is drawn */
  CHECK(overlay_of("parameters: {mu: 0.1, alpha: 15, c2: 0.04, p: 0.7, f: 0.005, c1: [0.03, 0.05], K: [0.85, 0.9]}\n"
                   "analysis: {enabled: false}\n",
                   &cv, &n, &pts, label, sizeof label) == 0);
  CHECK(n == 0 && label[0] == '\0');
  free(cv);
  free(pts);

  /* line figures: 8 of 9 cases (the first and the last), all of 8 */
  if (load("parameters: {mu: 0.1, alpha: 15, K: 0.9, c2: 0.04, p: 0.7, c1: 0.05, f: [1, 2, 3, 4, 5, 6, 7, 8, 9]}\n", &g) ==
      0) {
    int shown = 0;
    for (int i = 0; i < g.ncase; i++) shown += study_curve_shown(&g, i);
    CHECK(shown == STUDY_MAX_CURVES && STUDY_MAX_CURVES == 8);
    CHECK(study_curve_shown(&g, 0) && study_curve_shown(&g, 8));
    cp_str t = {0};
    CHECK(study_shown_text(&g, &t) == 0);
    CHECK_STR_CONTAINS(str_cstr(&t), "8 of 9 cases shown");
    CHECK_STR_CONTAINS(str_cstr(&t), "first and last included");
    str_free(&t);
    group_free(&g);
  }
  if (load("parameters: {mu: 0.1, alpha: 15, K: 0.9, c2: 0.04, p: 0.7, c1: 0.05, f: [1, 2, 3, 4, 5, 6, 7, 8]}\n", &g) == 0) {
    for (int i = 0; i < g.ncase; i++) CHECK(study_curve_shown(&g, i));
    group_free(&g);
  }
  /* a study page's warnings: messages that differ only in their numbers
   * are one line naming at most 8 cases; 40 cases, one message in all, one
   * in every other case with a count of its own: two lines */
  if (load("parameters: {mu: 0.1, alpha: 15, K: 0.9, c2: 0.04, c1: 0.05, p: [0.6, 0.7, 0.8, 0.9],\n"
           "  f: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]}\nanalysis: {enabled: false}\n",
           &g) == 0) {
    static case_run wr[40];
    group_run gw;
    memset(&gw, 0, sizeof gw);
    gw.g = &g;
    gw.runs = wr;
    for (int i = 0; i < g.ncase; i++) {
      memset(&wr[i], 0, sizeof wr[i]);
      wr[i].c = &g.cases[i];
      wr[i].have_an = 1;
      wr[i].an.nwarn = i % 2 == 0 ? 2 : 1; /* the second message: every other case, its count its own */
      snprintf(wr[i].an.warn[0], sizeof wr[i].an.warn[0], "the same for every case");
      snprintf(wr[i].an.warn[1], sizeof wr[i].an.warn[1], "modal averaging: %d steady state(s) left out", 100 + i);
    }
    char out[512], err[512], path[600], yaml[600];
    snprintf(out, sizeof out, "%s/test_report_study.%ld", CP_BINARY_DIR, (long)getpid());
    /* the page copies its case file: one on disk */
    snprintf(yaml, sizeof yaml, "%s.yaml", out);
    CHECK_MSG(fs_write_atomic(yaml, "name: t\n", 8, err, sizeof err) == 0, "%s", err);
    snprintf(g.path, sizeof g.path, "%s", yaml);
    cp_report *rep = report_begin(out, CP_SOURCE_DIR "/templates", err, sizeof err);
    CHECK_MSG(rep != NULL, "%s", err);
    pipe_opts o;
    pipeline_defaults(&o);
    if (rep) {
      CHECK_MSG(pages_write_group(&o, rep, &gw, err, sizeof err) == 0, "%s", err);
      snprintf(path, sizeof path, "%s/%s.html", report_staging_dir(rep), g.name);
      char *html = NULL;
      size_t len = 0;
      CHECK_MSG(fs_read_all(path, &html, &len, err, sizeof err) == 0, "%s", err);
      if (html) {
        int nli = 0;
        for (const char *q = strstr(html, "<li>"); q; q = strstr(q + 1, "<li>")) nli++;
        CHECK_MSG(nli == 2, "%d warning lines, not 2", nli); /* no player, no other list on this page */
        CHECK_STR_CONTAINS(html, "all cases: the same for every case");
        CHECK_STR_CONTAINS(html, "<li>p = 0.6, f = 1; p = 0.6, f = 3; p = 0.6, f = 5; p = 0.6, f = 7; p = 0.6, f = 9; "
                                 "p = 0.7, f = 1; p = 0.7, f = 3; p = 0.7, f = 5 and 12 more of the 40 cases: modal "
                                 "averaging: 100 steady state(s) left out (the numbers are the first named case&#39;s; "
                                 "the others&#39; differ)</li>");
      }
      free(html);
      report_destroy(rep);
    }
    unlink(yaml);
    group_free(&g);
  }
  CHECK_DONE();
}
