/* test_analysis.c: the analysis stage (its registry of methods) on a dimensionless near-resonant case:
 * every product file is written with its label line, summary.json carries
 * the branch counts, intervals and errors, the result arrays agree with the
 * files, small divisors are warned about, and (with the exact FRC on) the
 * corrected flow's resonance peak lies near the exact one while (34)'s
 * branches differ. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "check.h"
#include "fs.h"
#include "mms.h"

static void setup(cp_case *c) {
  case_defaults(c);
  snprintf(c->name, sizeof c->name, "test-analysis");
  c->given = CP_GIVEN_DIMLESS;
  c->model = CP_MODEL_SMALL;
  cp_params P = {0.02, 1.0, 0.97, 0.01, 0.01, 0.004, 1.02};
  c->par = P;
  c->y0[0] = 0.05;
  c->y0[1] = 0.0;
  c->y0[2] = 0.02;
  c->y0[3] = 0.0;
  c->tau0 = 0.0;
  c->tau1 = 200.0;
  c->dtau = 0.5;
  c->analysis.sigma1_min = -0.1;
  c->analysis.sigma1_max = 0.1;
  c->analysis.sigma1_points = 101;
  c->analysis.sigma2 = 0.03;
  c->analysis.exact = 0;
  c->analysis.sweeps = 0;
}

static char *slurp(const char *dir, const char *name) {
  char path[1024], err[256];
  char *data = NULL;
  size_t n = 0;
  if (fs_join(path, sizeof path, dir, name) != 0) return NULL;
  if (fs_read_all(path, &data, &n, err, sizeof err) != 0) return NULL;
  return data;
}

int main(void) {
  char err[512] = "", dir[1024];
  snprintf(dir, sizeof dir, "%s/test_analysis_out", CP_BINARY_DIR);
  fs_remove_tree(dir);
  cp_case c;
  setup(&c);
  cp_traj tr;
  memset(&tr, 0, sizeof tr);
  cp_sim_stats st;
  CHECK_MSG(sim_trajectory(&c, &tr, &st, err, sizeof err) == 0, "%s", err);

  analysis_result r;
  int rc = analysis_run(&c, &tr, dir, &r, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  /* p = 1.02 is near the primary resonance: the MMS says so */
  int divwarn = 0;
  for (int i = 0; i < r.nwarn; i++) divwarn += strstr(r.warn[i], "1 - p^2 = -0.0404") != NULL;
  CHECK(divwarn == 1);
  CHECK(r.n_mms == tr.n);
  CHECK(isfinite(r.mms_err_xi) && r.mms_err_xi > 0);
  /* both slow flows integrated over the whole window */
  CHECK(r.hist[SF_PAPER34].ok && r.hist[SF_PAPER34].n == tr.n);
  CHECK(r.hist[SF_CORRECTED].ok && r.hist[SF_CORRECTED].n == tr.n);
  /* the corrected flow's reconstruction beats (34)'s against the trajectory */
  {
    double e34 = 0, ec = 0;
    for (size_t i = 0; i < tr.n; i++) {
      double xi, th;
      mms_slowflow_reconstruct(&r.sf, tr.tau[i], r.hist[SF_CORRECTED].u + 4 * i, &xi, &th);
      ec = fmax(ec, fabs(xi - tr.y[4 * i]));
      mms_slowflow_reconstruct(&r.sf, tr.tau[i], r.hist[SF_PAPER34].u + 4 * i, &xi, &th);
      e34 = fmax(e34, fabs(xi - tr.y[4 * i]));
    }
    printf("reconstruction error vs trajectory: corrected %.3g, (34) %.3g; MMS order 2 %.3g\n", ec, e34, r.mms_err_xi);
    CHECK(ec < e34);
  }
  CHECK(r.out[ANALYSIS_PAPER34].nbranch >= 1);
  CHECK(r.out[ANALYSIS_CORRECTED].nbranch >= 1);
  for (int m = ANALYSIS_PAPER34; m <= ANALYSIS_CORRECTED; m++) {
    const analysis_out *o = &r.out[m];
    CHECK(o->done);
    for (int i = 0; i < o->nbranch; i++)
      for (int j = 0; j < o->br[i].n; j++) {
        CHECK(o->br[i].a[j] > 0 && o->br[i].b[j] > 0);
        CHECK(m != ANALYSIS_PAPER34 || o->br[i].stable[j] != ANALYSIS_STABLE); /* (34): never asymptotically stable */
      }
    /* the intervals tile every branch in order, each of one class, ending at its last point */
    int k = 0;
    for (int i = 0; i < o->nbranch; i++) {
      const analysis_branch *b = &o->br[i];
      if (b->n == 0) continue;
      CHECK(k < o->ninterval && o->iv[k].branch == i && o->iv[k].from == b->sigma1[0]);
      while (k + 1 < o->ninterval && o->iv[k + 1].branch == i) {
        CHECK(o->iv[k + 1].from == o->iv[k].to && o->iv[k + 1].cls != o->iv[k].cls);
        k++;
      }
      CHECK(k < o->ninterval && o->iv[k].to == b->sigma1[b->n - 1]);
      k++;
    }
    CHECK(k == o->ninterval);
    int nf = 0;
    for (int e = 0; e < o->nevent; e++) nf += !strcmp(o->ev[e].kind, "fold");
    CHECK(nf == o->nfold && o->nevent - nf == o->nhopf);
    cp_str t = {0};
    CHECK(analysis_intervals_text(o, &t) == 0);
    printf("%s", str_cstr(&t));
    str_free(&t);
  }
  /* the registry: one row per method, in id order, each named */
  for (int m = 0; m < ANALYSIS_NMETHOD; m++)
    CHECK(analysis_methods[m].id == (analysis_id)m && analysis_methods[m].key && analysis_methods[m].run);

  /* files with label lines */
  const char *files[] = {"mms.csv", "slowflow_paper34.csv", "slowflow_corrected.csv", "steady_paper34.csv",
                         "steady_corrected.csv", "summary.json"};
  const char *labels[] = {"multiple-scales", "paper eq. (34)", "corrected slow flow", "paper eq. (34)",
                          "corrected slow flow", "\"methods\""};
  for (int i = 0; i < 6; i++) {
    char *txt = slurp(dir, files[i]);
    CHECK_MSG(txt != NULL, "%s missing", files[i]);
    if (!txt) continue;
    CHECK_STR_CONTAINS(txt, labels[i]);
    if (i < 5) CHECK(txt[0] == '#');
    if (i == 0) {
      /* one header, one label, one row per sample */
      size_t lines = 0;
      for (char *p = txt; *p; p++) lines += *p == '\n';
      CHECK(lines == tr.n + 2);
    }
    if (i == 5) {
      CHECK_STR_CONTAINS(txt, "\"max_abs_err_xi\": ");
      CHECK_STR_CONTAINS(txt, "\"intervals\": [");
      CHECK_STR_CONTAINS(txt, "\"warnings\": [");
      char want[64];
      snprintf(want, sizeof want, "\"branches\": %d", r.out[ANALYSIS_PAPER34].nbranch);
      CHECK_STR_CONTAINS(txt, want);
    }
    free(txt);
  }
  analysis_result_free(&r);
  analysis_result_free(NULL);

  /* with the exact FRC and sweeps on a narrower window */
  c.analysis.exact = 1;
  c.analysis.sweeps = 1;
  c.analysis.sigma1_min = -0.06;
  c.analysis.sigma1_max = 0.06;
  c.analysis.sigma1_points = 25;
  rc = analysis_run(&c, &tr, dir, &r, err, sizeof err);
  CHECK_MSG(rc == 0, "%s", err);
  CHECK(r.out[ANALYSIS_EXACT].done);
  for (int i = 0; i < r.nwarn; i++) printf("warning: %s\n", r.warn[i]);
  if (r.out[ANALYSIS_EXACT].done) {
    printf("resonance peak a: exact %.5g at %.5g; corrected %.5g at %.5g; (34) %.5g at %.5g\n",
           r.out[ANALYSIS_EXACT].peak_a, r.out[ANALYSIS_EXACT].peak_sigma1, r.out[ANALYSIS_CORRECTED].peak_a,
           r.out[ANALYSIS_CORRECTED].peak_sigma1, r.out[ANALYSIS_PAPER34].peak_a, r.out[ANALYSIS_PAPER34].peak_sigma1);
    /* mu alpha = 0.02: the corrected first-order flow is close to the truth */
    CHECK_NEAR(r.out[ANALYSIS_CORRECTED].peak_a, r.out[ANALYSIS_EXACT].peak_a, 0.2 * r.out[ANALYSIS_EXACT].peak_a);
    CHECK_NEAR(r.out[ANALYSIS_CORRECTED].peak_sigma1, r.out[ANALYSIS_EXACT].peak_sigma1, 0.01);
    char *txt = slurp(dir, "exact_frc.csv");
    CHECK(txt && strstr(txt, "shooting"));
    free(txt);
  }
  CHECK(r.out[ANALYSIS_SWEEPS].done && r.out[ANALYSIS_SWEEPS].nbranch == 2);
  CHECK(r.out[ANALYSIS_SWEEPS].br[0].n > 0 && r.out[ANALYSIS_SWEEPS].br[1].n > 0);
  analysis_result_free(&r);
  traj_free(&tr);
  fs_remove_tree(dir);
  CHECK_DONE();
}
