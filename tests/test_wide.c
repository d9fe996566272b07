/* test_wide.c: the analysis stage's wide row (src/analysis/wide.c).
 *
 * - the window of the paper's Figs 12-13 case (K = 0.84) holds both coupled
 *   linear frequencies (the lower at 0.795 omega1, outside [-0.1, 0.1]) with
 *   half their gap on either side, and the case's window;
 * - its response (harmonic balance) has the folds of the exact response by
 *   shooting over the same window, to 1e-6 in sigma1 where shooting located
 *   them (the lower mode's included), inside shooting's bracket where it
 *   could only interpolate, and the row's own shooting check (amplitudes to
 *   1e-6) raises no warning;
 * - exact_wide.csv: a '#' label line, the header, one row per point, numbers
 *   that read back exactly;
 * - wide: false, a case window already holding both frequencies, and
 *   wide_range behave as documented (case_keys.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis_int.h"
#include "case.h"
#include "check.h"
#include "fs.h"
#include "log.h"

/* Run the wide row alone on case c (into dir, may be NULL). */
static int run_wide(const cp_case *c, const char *dir, analysis_result *res) {
  char err[512] = "";
  memset(res, 0, sizeof *res);
  analysis_ctx x = {c, NULL, NULL, 0, dir, res};
  int rc = analysis_run_wide(&x, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  return rc;
}

int main(void) {
  cp_log_level = 0; /* the row's progress line */
  char err[512];
  cp_group g;
  CHECK_MSG(case_load(CP_SOURCE_DIR "/cases/paper/fig12.yaml", &g, err, sizeof err) == 0, "%s", err);
  if (g.ncase < 2) CHECK_DONE();
  cp_case c = g.cases[1]; /* c1 = 0.04 */
  double w[2];
  CHECK(model_linear_freqs(&c.par, w) == 0);
  CHECK_MSG(fabs(w[0] - 0.795) < 5e-3 && w[0] - 1.0 < c.analysis.sigma1_min, "w_a = %g", w[0]);

  /* the window */
  double lo, hi, m = 0.5 * (w[1] - w[0]);
  CHECK(analysis_wide_window(&c, &lo, &hi) == 1);
  CHECK_MSG(fabs(lo - (w[0] - 1.0 - m)) < 1e-15 && fabs(hi - (w[1] - 1.0 + m)) < 1e-15, "[%g, %g]", lo, hi);
  CHECK(lo <= c.analysis.sigma1_min && hi >= c.analysis.sigma1_max);

  /* the response against shooting over the same window */
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/test_wide_out", CP_BINARY_DIR);
  fs_remove_tree(dir);
  CHECK_MSG(fs_mkdirs(dir, err, sizeof err) == 0, "%s", err);
  analysis_result res;
  run_wide(&c, dir, &res);
  const analysis_out *wo = &res.out[ANALYSIS_WIDE];
  /* the lower end moved down while the lower mode's loop was open there */
  CHECK_MSG(wo->done && wo->nbranch == 1 && wo->smin <= lo && wo->smin >= 0.5 * w[0] - 1.0 && wo->smax == hi,
            "window [%g, %g], %d branch(es)", wo->smin, wo->smax, wo->nbranch);
  lo = wo->smin;
  CHECK_MSG(res.nwarn == 0, "warning: %s", res.nwarn ? res.warn[0] : "");
  shoot_opts so;
  analysis_shoot_opts(&c, &so);
  shooter *s = NULL;
  CHECK_MSG(shoot_create(&c.par, c.model, &so, &s, err, sizeof err) == 0, "%s", err);
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = lo;
  fo.sigma1_max = hi;
  shoot_frc fr = {0};
  CHECK_MSG(s && shoot_frc_trace(s, &fo, &fr, err, sizeof err) == 0, "%s", err);
  int nf = 0, nlow = 0, nloc = 0;
  for (int b = 0; b < fr.nbranch; b++)
    for (int e = 0; e < fr.br[b]->nev; e++) {
      const cont_event *ev = &fr.br[b]->ev[e];
      if (ev->kind != CONT_EV_FOLD) continue;
      nf++;
      nlow += ev->lam < w[0] - 1.0 + m;
      double best = INFINITY;
      for (int k = 0; k < wo->nevent; k++)
        if (!strcmp(wo->ev[k].kind, "fold")) best = fmin(best, fabs(wo->ev[k].sigma1 - ev->lam));
      /* a fold the shooting continuation only interpolated (its corrector
       * failed there) is good to its bracket: the wide fold must lie in it */
      const double *lam = fr.br[b]->lam;
      double tol = ev->located ? 1e-6 : fabs(lam[ev->index + 1] - lam[ev->index]) + 1e-6;
      CHECK_MSG(best <= tol, "shooting fold at %.10f (located %d): nearest wide fold %.3g away", ev->lam, ev->located,
                best);
      nloc += ev->located;
    }
  CHECK_MSG(nf == wo->nfold && nf >= 1, "%d folds by shooting, %d by the wide row", nf, wo->nfold);
  CHECK_MSG(nlow >= 1, "no fold near the lower mode");
  CHECK_MSG(nloc >= 1, "no fold located by shooting to compare with");
  shoot_frc_free(&fr);
  shoot_destroy(s);

  /* exact_wide.csv */
  char path[1100], *csv = NULL;
  size_t n = 0;
  snprintf(path, sizeof path, "%s/exact_wide.csv", dir);
  CHECK_MSG(fs_read_all(path, &csv, &n, err, sizeof err) == 0, "%s", err);
  if (csv) {
    CHECK(csv[0] == '#');
    const char *hdr = strchr(csv, '\n');
    static const char head[] = "branch,sigma1,amp_xi,amp_theta,phase_xi,phase_theta,stable,max_abs_multiplier\n";
    CHECK(hdr && !strncmp(hdr + 1, head, sizeof head - 1));
    int rows = 0, np = 0, exact = 1;
    for (const char *p = hdr ? strchr(hdr + 1, '\n') : NULL; p && p[1]; p = strchr(p + 1, '\n')) {
      int b;
      double sg;
      if (sscanf(p + 1, "%d,%lf", &b, &sg) != 2 || b < 1 || b > wo->nbranch) break;
      int j = 0;
      for (int q = 0; q < b - 1; q++) j += wo->br[q].n;
      if (rows - j >= 0 && rows - j < wo->br[b - 1].n) exact &= wo->br[b - 1].sigma1[rows - j] == sg;
      rows++;
    }
    for (int q = 0; q < wo->nbranch; q++) np += wo->br[q].n;
    CHECK_MSG(rows == np, "%d rows, %d points", rows, np);
    CHECK_MSG(exact, "sigma1 does not read back exactly");
  }
  free(csv);
  analysis_result_free(&res);

  /* off; a window already holding both; an explicit window */
  cp_case off = c;
  off.analysis.wide = 0;
  CHECK(analysis_methods[ANALYSIS_WIDE].wanted(&off) == 0 && analysis_methods[ANALYSIS_WIDE].wanted(&c) == 1);
  cp_case both = c;
  both.analysis.sigma1_min = -0.3, both.analysis.sigma1_max = 0.2;
  CHECK(analysis_wide_window(&both, &lo, &hi) == 0);
  run_wide(&both, NULL, &res);
  CHECK(!res.out[ANALYSIS_WIDE].done);
  analysis_result_free(&res);
  cp_case set = both;
  set.analysis.wide_range[0] = -0.12, set.analysis.wide_range[1] = -0.02;
  CHECK(analysis_wide_window(&set, &lo, &hi) == 1 && lo == -0.12 && hi == -0.02);
  run_wide(&set, NULL, &res);
  CHECK(res.out[ANALYSIS_WIDE].done && res.out[ANALYSIS_WIDE].smin == -0.12 && res.out[ANALYSIS_WIDE].nfold == 0);
  analysis_result_free(&res);

  /* the key rows: a reversed window is refused at load time with the key named */
  static const char bad[] = "parameters: {mu: 0.1, alpha: 15, K: 0.9}\nanalysis: {wide_range: [0.2, -0.3]}\n";
  cp_group gb;
  CHECK(case_load_buffer("bad.yaml", bad, sizeof bad - 1, &gb, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "bad.yaml:2:");
  CHECK_STR_CONTAINS(err, "wide_range");
  group_free(&g);
  CHECK_DONE();
}
