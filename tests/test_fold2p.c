/* test_fold2p.c: fold and Neimark-Sacker curves of the hysteresis example in (sigma1, f).
 *
 * - the curves are traced from the response at f = 0.012; where they cross
 *   f = 0.01 (refined on the curve's own system) they give the folds and
 *   NS points of the response at f = 0.01 found by shooting (to 1e-6);
 * - both folds of the hysteresis loop lie on one curve, which has one cusp
 *   at f_c: the response has two folds at 1.1 f_c and none at 0.9 f_c;
 * - folds_2p.csv / ns_2p.csv: header, one row per point and per cusp,
 *   numbers that read back exactly (%.17g);
 * - parameter names round-trip; an unknown one is refused;
 * - the analysis stage's hb and fold2p rows (the example's keys): hb_frc.csv,
 *   folds_2p.csv, ns_2p.csv and the result structs the figure reads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "analysis.h"
#include "case.h"
#include "check.h"
#include "fold2p.h"
#include "fs.h"
#include "log.h"

static int count_folds(const shoot_frc *fr) {
  int k = 0;
  for (int b = 0; b < fr->nbranch; b++)
    for (int e = 0; e < fr->br[b]->nev; e++) k += fr->br[b]->ev[e].kind == CONT_EV_FOLD;
  return k;
}

/* the harmonic-balance response at forcing f (fo's window) */
static int response(const cp_params *P0, int H, double f, const shoot_frc_opts *fo, hb **h, shoot_frc *fr) {
  cp_params P = *P0;
  P.f = f;
  hb_opts ho;
  hb_opts_default(&ho);
  ho.H = H;
  char err[256];
  if (hb_create(&P, CP_MODEL_FULL, &ho, h, err, sizeof err) != 0) return -1;
  if (hb_frc_trace(*h, fo, fr, err, sizeof err) != 0) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  return 0;
}

static void check_csv(const f2p_result *r) {
  char dir[] = "/tmp/test_fold2p.XXXXXX", err[256];
  CHECK(mkdtemp(dir) != NULL);
  CHECK_MSG(fold2p_write_csv(r, F2P_FOLD, dir, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(fold2p_write_csv(r, F2P_NS, dir, err, sizeof err) == 0, "%s", err);
  for (int k = 0; k < 2; k++) {
    char path[512], line[512];
    snprintf(path, sizeof path, "%s/%s", dir, k ? "ns_2p.csv" : "folds_2p.csv");
    FILE *fp = fopen(path, "r");
    CHECK(fp != NULL);
    if (!fp) continue;
    int rows = 0, want = 0, first = 1;
    CHECK(fgets(line, sizeof line, fp) && line[0] == '#');
    CHECK(fgets(line, sizeof line, fp) && strcmp(line, "curve,kind,sigma1,f,amp_xi,amp_theta,angle\n") == 0);
    const f2p_curve *c0 = NULL;
    for (int c = 0; c < r->ncurve; c++)
      if ((int)r->c[c].kind == k) {
        want += r->c[c].np;
        if (!c0) c0 = &r->c[c];
      }
    if (k == 0) want += r->ncusp;
    while (fgets(line, sizeof line, fp)) {
      int curve;
      char kind[32];
      double s, q;
      CHECK(sscanf(line, "%d,%31[^,],%lf,%lf", &curve, kind, &s, &q) == 4);
      if (first && c0) {
        CHECK(s == c0->sigma1[0] && q == c0->q[0]); /* %.17g reads back exactly */
        first = 0;
      }
      rows++;
    }
    CHECK_MSG(rows == want, "%s: %d rows, want %d", path, rows, want);
    fclose(fp);
    remove(path);
  }
  rmdir(dir);
}

/* lines of dir/name (-1: cannot be read) */
static int lines_of(const char *dir, const char *name) {
  char path[512], line[4096];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *fp = fopen(path, "r");
  if (!fp) return -1;
  int n = 0;
  while (fgets(line, sizeof line, fp)) n++;
  fclose(fp);
  remove(path);
  return n;
}

/* the registry rows on the shipped example (its hb and fold2p keys), the
 * slow ones (shooting, sweeps) left out */
static void check_stage(const cp_case *c0, int H) {
  cp_case c = *c0;
  cp_log_level = 0; /* the stage's progress lines */
  CHECK(c.analysis.hb == 1 && strcmp(c.analysis.fold2p, "f") == 0);
  c.analysis.exact = 0;
  c.analysis.sweeps = 0;
  char dir[] = "/tmp/test_fold2p_stage.XXXXXX", err[512];
  CHECK(mkdtemp(dir) != NULL);
  analysis_result res;
  memset(&res, 0, sizeof res);
  CHECK_MSG(analysis_run(&c, NULL, dir, &res, err, sizeof err) == 0, "%s", err);
  const analysis_out *m = &res.out[ANALYSIS_HB];
  CHECK(m->done && m->nbranch >= 1 && m->nevent == 4 && res.hb_H == H);
  CHECK_STR_CONTAINS(m->how, "harmonic balance, odd harmonics up to H = "); /* what a study says computed it */
  CHECK(res.out[ANALYSIS_FOLD2P].done && res.fold2p.ncurve == 2 && res.fold2p.ncusp == 1);
  int pts = 0, f2 = 0, n2 = 0;
  for (int b = 0; b < m->nbranch; b++) pts += m->br[b].n;
  for (int k = 0; k < res.fold2p.ncurve; k++) *(res.fold2p.c[k].kind == F2P_FOLD ? &f2 : &n2) += res.fold2p.c[k].np;
  CHECK_MSG(lines_of(dir, "hb_frc.csv") == pts + 2, "hb_frc.csv: label, header and %d points", pts);
  CHECK(lines_of(dir, "folds_2p.csv") == f2 + res.fold2p.ncusp + 2);
  CHECK(lines_of(dir, "ns_2p.csv") == n2 + 2);
  for (int w = 0; w < res.nwarn; w++) CHECK_MSG(strstr(res.warn[w], "harmonic balance") == NULL, "%s", res.warn[w]);
  analysis_result_free(&res);
  CHECK(fs_remove_tree(dir) == 0); /* and the other methods' files */
}

int main(void) {
  char path[512], err[512];
  snprintf(path, sizeof path, "%s/cases/examples/hysteresis.yaml", CP_SOURCE_DIR);
  cp_group g;
  CHECK_MSG(case_load(path, &g, err, sizeof err) == 0, "%s", err);
  if (g.ncase < 1) CHECK_DONE();
  const cp_params P = g.cases[0].par;
  CHECK(fabs(P.f - 0.01) < 1e-15);
  shoot_frc_opts fo;
  shoot_frc_opts_default(&fo);
  fo.sigma1_min = g.cases[0].analysis.sigma1_min;
  fo.sigma1_max = g.cases[0].analysis.sigma1_max;
  hb_hchoice hc;
  CHECK_MSG(hb_choose_H(&P, CP_MODEL_FULL, NULL, &fo, 3, 41, HB_H_TOL, &hc, err, sizeof err) == 0, "%s", err);

  /* reference: the response at f = 0.01, its events located by shooting */
  hb *h10 = NULL, *h12 = NULL;
  shoot_frc fr10 = {0}, fr12 = {0};
  shooter *s = NULL;
  CHECK(response(&P, hc.H, 0.01, &fo, &h10, &fr10) == 0);
  CHECK_MSG(shoot_create(&P, CP_MODEL_FULL, NULL, &s, err, sizeof err) == 0, "%s", err);
  double ref[2][4];
  int nref[2] = {0, 0};
  for (int b = 0; s && b < fr10.nbranch; b++)
    for (int e = 0; e < fr10.br[b]->nev; e++) {
      const cont_event *ev = &fr10.br[b]->ev[e];
      int k = ev->kind == CONT_EV_FOLD ? 0 : ev->kind == CONT_EV_NS ? 1 : -1;
      if (k < 0 || nref[k] >= 4) continue;
      ref[k][nref[k]++] = hb_event_shoot(s, h10, fr10.br[b], ev);
    }
  CHECK(nref[0] == 2 && nref[1] == 2);

  /* curves from the response at f = 0.012 */
  CHECK(response(&P, hc.H, 0.012, &fo, &h12, &fr12) == 0);
  CHECK(count_folds(&fr12) == 2);
  f2p_opts o;
  f2p_opts_default(&o);
  o.q_min = 0.002;
  o.q_max = 0.03;
  f2p_result r = {0};
  CHECK_MSG(fold2p_all(h12, &fr12, F2P_F, &o, &r, err, sizeof err) == 0, "%s", err);
  printf("%d curves, %d cusp(s) in %.0f ms\n", r.ncurve, r.ncusp, r.seconds * 1e3);
  int nfold = 0, nns = 0;
  for (int c = 0; c < r.ncurve; c++) {
    const f2p_curve *cv = &r.c[c];
    int k = cv->kind == F2P_FOLD ? 0 : 1;
    if (k)
      nns++;
    else
      nfold++;
    double sg[8];
    int nc = f2p_crossings(h12, cv, 0.01, sg, 8, err, sizeof err);
    CHECK_MSG(nc == nref[k], "%s curve %d: %d crossings of f = 0.01 (%s), want %d", k ? "NS" : "fold", c, nc,
              nc < 0 ? err : "", nref[k]);
    for (int i = 0; i < nc; i++) {
      double best = INFINITY;
      for (int j = 0; j < nref[k]; j++) best = fmin(best, fabs(sg[i] - ref[k][j]));
      CHECK_MSG(best <= 1e-6, "%s curve at f = 0.01: sigma1 = %.10f, nearest shooting event off by %.3g",
                k ? "NS" : "fold", sg[i], best);
      printf("%s curve crosses f = 0.01 at sigma1 = %.10f (shooting: off by %.2g)\n", k ? "NS" : "fold", sg[i], best);
    }
    /* curves keep the parameter in range and carry amplitudes */
    for (int i = 0; i < cv->np; i++) CHECK(cv->q[i] >= o.q_min - 1e-12 && cv->q[i] <= o.q_max + 1e-12 && cv->amp_th[i] > 0.0);
  }
  CHECK_MSG(nfold == 1 && nns == 1, "one fold curve through both folds, one NS curve through both NS points: %d, %d",
            nfold, nns);

  /* the cusp: two folds just above it, none just below */
  CHECK(r.ncusp == 1);
  if (r.ncusp == 1) {
    double fc = r.cusp[0].q, sc = r.cusp[0].sigma1;
    printf("cusp at sigma1 = %.8f, f = %.8f\n", sc, fc);
    shoot_frc_opts fw = fo;
    fw.sigma1_min = sc - 0.12;
    fw.sigma1_max = sc + 0.12;
    fw.ds_max = 2e-3;
    for (int k = 0; k < 2; k++) {
      hb *hh = NULL;
      shoot_frc ff = {0};
      CHECK(response(&P, hc.H, fc * (k ? 0.9 : 1.1), &fw, &hh, &ff) == 0);
      CHECK_MSG(count_folds(&ff) == (k ? 0 : 2), "f = %g f_c: %d folds", k ? 0.9 : 1.1, count_folds(&ff));
      shoot_frc_free(&ff);
      hb_destroy(hh);
    }
  }
  check_csv(&r);

  f2p_param q;
  for (int i = 0; i < F2P_NPARAM; i++) CHECK(f2p_param_parse(f2p_param_name((f2p_param)i), &q) == 0 && (int)q == i);
  CHECK(f2p_param_parse("omega", &q) != 0);
  cp_params Pq = P;
  f2p_set(&Pq, F2P_K, 0.8);
  CHECK(Pq.K == 0.8 && f2p_get(&Pq, F2P_K) == 0.8 && f2p_get(&Pq, F2P_C2) == P.c2);

  check_stage(&g.cases[0], hc.H);

  f2p_free(&r);
  shoot_frc_free(&fr10);
  shoot_frc_free(&fr12);
  hb_destroy(h10);
  hb_destroy(h12);
  shoot_destroy(s);
  group_free(&g);
  CHECK_DONE();
}
