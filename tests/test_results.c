/* test_results: the shard split (every case once, deterministic, balanced
 * within one case's cost) and the result store (a computed case survives
 * result.bin bit for bit; truncated, foreign or corrupt files are a miss;
 * two shards publishing the same case keep the first). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "analysis.h"
#include "case.h"
#include "check.h"
#include "fs.h"
#include "results.h"
#include "shard.h"
#include "sim.h"

static void test_parse(void) {
  char err[160];
  int i = 0, n = 0;
  CHECK(shard_parse("3/4", &i, &n, err, sizeof err) == 0 && i == 3 && n == 4);
  CHECK(shard_parse("1/1", &i, &n, err, sizeof err) == 0 && i == 1 && n == 1);
  const char *bad[] = {"0/4", "5/4", "4", "a/b", "1/0", "1/4x", "", "/4", "2/200000"};
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    CHECK_MSG(shard_parse(bad[k], &i, &n, err, sizeof err) == -1, "'%s' accepted", bad[k]);
    CHECK_STR_CONTAINS(err, "I/N");
  }
}

static void test_assign(void) {
  enum { M = 1000, N = 7 };
  double cost[M];
  int own[M], own2[M];
  unsigned s = 12345;
  double cmax = 0;
  for (int k = 0; k < M; k++) {
    s = s * 1103515245u + 12345u;
    cost[k] = 1.0 + (s >> 16) % 1000;
    if (cost[k] > cmax) cmax = cost[k];
  }
  CHECK(shard_assign(cost, M, N, own) == 0);
  CHECK(shard_assign(cost, M, N, own2) == 0);
  CHECK(memcmp(own, own2, sizeof own) == 0); /* every shard computes the same split */
  double load[N] = {0};
  int ok = 1;
  for (int k = 0; k < M; k++) {
    if (own[k] < 0 || own[k] >= N) ok = 0;
    else load[own[k]] += cost[k];
  }
  CHECK(ok);
  double lo = INFINITY, hi = 0;
  for (int j = 0; j < N; j++) lo = fmin(lo, load[j]), hi = fmax(hi, load[j]);
  CHECK_MSG(hi - lo <= cmax, "loads %g..%g, largest case %g", lo, hi, cmax);
  /* equal costs: counts differ by at most one; more shards than cases: each case once */
  double one[10];
  int o10[10], cnt[4] = {0};
  for (int k = 0; k < 10; k++) one[k] = 1.0;
  CHECK(shard_assign(one, 10, 4, o10) == 0);
  for (int k = 0; k < 10; k++) cnt[o10[k]]++;
  CHECK(cnt[0] == 3 && cnt[1] == 3 && cnt[2] == 2 && cnt[3] == 2);
  int o3[3];
  CHECK(shard_assign(one, 3, 50, o3) == 0 && o3[0] != o3[1] && o3[1] != o3[2] && o3[0] != o3[2]);
}

static int same(const void *a, const void *b, size_t n) {
  if (n == 0) return 1;
  return a && b && memcmp(a, b, n) == 0;
}

static int same_branch(const analysis_branch *a, const analysis_branch *b) {
  size_t n = (size_t)a->n;
  return a->n == b->n && same(a->sigma1, b->sigma1, n * 8) && same(a->a, b->a, n * 8) &&
         same(a->b, b->b, n * 8) && (!a->stable || same(a->stable, b->stable, n * sizeof(int)));
}

static void test_roundtrip(const char *dir) {
  char err[1024], path[1200];
  snprintf(path, sizeof path, "%s/case.yaml", dir);
  const char *yaml =
      "name: rt\nmodel: full\n"
      "parameters: {mu: 0.1, alpha: 15, K: 0.9, c1: 0.05, c2: 0.04, f: 0.005, p: 0.7}\n"
      "initial: {xi: 0.01, theta: 0.01}\ntime: {tau_end: 40, dtau: 0.1}\n"
      "analysis: {exact: false, sigma1_min: -0.45, sigma1_max: -0.2, sigma1_points: 21, sigma2: 0.1}\n";
  CHECK(fs_write_atomic(path, yaml, strlen(yaml), err, sizeof err) == 0);
  cp_group g;
  memset(&g, 0, sizeof g);
  if (case_load(path, &g, err, sizeof err) != 0) {
    CHECK_MSG(0, "%s", err);
    return;
  }
  const cp_case *c = &g.cases[0];
  cp_traj t = {0};
  cp_sim_stats st;
  analysis_result an;
  memset(&an, 0, sizeof an);
  CHECK_MSG(sim_trajectory(c, &t, &st, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(analysis_run(c, &t, NULL, &an, err, sizeof err) == 0, "%s", err);
  snprintf(path, sizeof path, "%s/result.bin", dir);
  CHECK_MSG(res_save(path, &t, &st, &an, 1, err, sizeof err) == 0, "%s", err);
  cp_traj t2;
  cp_sim_stats st2;
  analysis_result an2;
  int have = 0;
  CHECK(res_load(path, &t2, &st2, &an2, &have) == 1 && have == 1);
  CHECK(t2.n == t.n && same(t2.tau, t.tau, t.n * 8) && same(t2.y, t.y, 4 * t.n * 8));
  CHECK(st2.nsteps == st.nsteps && st2.nrhs == st.nrhs && st2.hlast == st.hlast);
  CHECK(memcmp(&an2.sf, &an.sf, sizeof an.sf) == 0 && an2.eps == an.eps);
  CHECK(an2.n_mms == an.n_mms && same(an2.mms_xi, an.mms_xi, an.n_mms * 8) &&
        same(an2.mms_th, an.mms_th, an.n_mms * 8));
  CHECK(an2.mms_err_xi == an.mms_err_xi || (isnan(an2.mms_err_xi) && isnan(an.mms_err_xi)));
  for (int k = 0; k < 2; k++) {
    CHECK(an2.hist[k].n == an.hist[k].n && same(an2.hist[k].u, an.hist[k].u, 4 * an.hist[k].n * 8));
    CHECK(an2.hist[k].ok == an.hist[k].ok && strcmp(an2.hist[k].err, an.hist[k].err) == 0);
  }
  int branches = 0;
  for (int m = 0; m < ANALYSIS_NMETHOD; m++) {
    const analysis_out *x = &an.out[m], *y = &an2.out[m];
    CHECK(x->done == y->done && x->nbranch == y->nbranch && x->ninterval == y->ninterval &&
          x->nevent == y->nevent && x->nfold == y->nfold);
    CHECK((!x->label && !y->label) || (x->label && y->label && !strcmp(x->label, y->label)));
    for (int b = 0; b < x->nbranch && b < y->nbranch; b++, branches++)
      CHECK(same_branch(&x->br[b], &y->br[b]) && x->br[b].sign == y->br[b].sign);
    if (x->ninterval == y->ninterval) CHECK(same(x->iv, y->iv, (size_t)x->ninterval * sizeof *x->iv));
    for (int e = 0; e < x->nevent && e < y->nevent; e++)
      CHECK(!strcmp(x->ev[e].kind, y->ev[e].kind) && x->ev[e].sigma1 == y->ev[e].sigma1);
    CHECK(x->peak_a == y->peak_a || isnan(x->peak_a));
    CHECK(x->have_err == y->have_err && memcmp(&x->err_peak_a, &y->err_peak_a, 3 * sizeof(double)) == 0);
  }
  CHECK(branches > 0); /* the test compared real branches */
  CHECK(an2.nwarn == an.nwarn);
  traj_free(&t2);
  analysis_result_free(&an2);
  /* a truncated or corrupted file is a miss, and leaves nothing allocated */
  char *data = NULL;
  size_t n = 0;
  CHECK(fs_read_all(path, &data, &n, err, sizeof err) == 0);
  char bad[1200];
  snprintf(bad, sizeof bad, "%s/bad.bin", dir);
  size_t cuts[3] = {n - 1, n / 2, 10};
  for (int k = 0; k < 3; k++) {
    CHECK(fs_write_atomic(bad, data, cuts[k], err, sizeof err) == 0);
    CHECK(res_load(bad, &t2, &st2, &an2, &have) == 0 && have == 0 && t2.tau == NULL);
  }
  data[20] ^= 0x55; /* the byte-order word */
  CHECK(fs_write_atomic(bad, data, n, err, sizeof err) == 0);
  CHECK(res_load(bad, &t2, &st2, &an2, &have) == 0);
  snprintf(bad, sizeof bad, "%s/missing.bin", dir);
  CHECK(res_load(bad, &t2, &st2, &an2, &have) == 0);
  free(data);
  /* the key: stable, and different for another case name or file */
  char k1[65], k2[65], k3[65];
  res_case_key("prog", &g, c, k1);
  res_case_key("prog", &g, c, k2);
  res_case_key("prog2", &g, c, k3);
  CHECK(strcmp(k1, k2) == 0 && strcmp(k1, k3) != 0 && strlen(k1) == 64);
  /* keyed by the case's own resolved values, not the file's bytes: what
   * the simulation or analysis reads changes it, pictures and pages do not */
  cp_case e = *c;
  char k4[65];
  e.par.f = nextafter(e.par.f, 1.0); /* one ulp of a parameter */
  res_case_key("prog", &g, &e, k4);
  CHECK(strcmp(k1, k4) != 0);
  e = *c;
  e.analysis.sigma1_points++;
  res_case_key("prog", &g, &e, k4);
  CHECK(strcmp(k1, k4) != 0);
  e = *c;
  e.rtol *= 0.5;
  res_case_key("prog", &g, &e, k4);
  CHECK(strcmp(k1, k4) != 0);
  e = *c;
  e.name[0] = e.name[0] == 'x' ? 'y' : 'x';
  res_case_key("prog", &g, &e, k4);
  CHECK(strcmp(k1, k4) != 0);
  e = *c;
  e.plot.dpi = 77;
  e.anim.fps = 3;
  snprintf(e.title, sizeof e.title, "another title");
  snprintf(g.sha256, sizeof g.sha256, "%064d", 7); /* another file's bytes */
  res_case_key("prog", &g, &e, k4);
  CHECK(strcmp(k1, k4) == 0);
  traj_free(&t);
  analysis_result_free(&an);
  group_free(&g);
}

/* Two shards finish the same case: the first rename wins, the second
 * copy is dropped without an error, and the entry is the first's. */
static void test_publish(const char *dir) {
  char err[512];
  cp_str a = {0}, b = {0}, fin = {0}, f = {0};
  CHECK(res_tmp_path(&a, dir) == 0 && res_tmp_path(&b, dir) == 0 && strcmp(str_cstr(&a), str_cstr(&b)) != 0);
  CHECK(res_entry_path(&fin, dir, "k") == 0);
  CHECK(fs_mkdirs(str_cstr(&a), err, sizeof err) == 0 && fs_mkdirs(str_cstr(&b), err, sizeof err) == 0);
  str_path(&f, str_cstr(&a), "who");
  CHECK(fs_write_atomic(str_cstr(&f), "first", 5, err, sizeof err) == 0);
  str_clear(&f);
  str_path(&f, str_cstr(&b), "who");
  CHECK(fs_write_atomic(str_cstr(&f), "second", 6, err, sizeof err) == 0);
  CHECK(res_publish(str_cstr(&a), str_cstr(&fin), err, sizeof err) == 0);
  CHECK(res_publish(str_cstr(&b), str_cstr(&fin), err, sizeof err) == 0);
  CHECK(!fs_exists(str_cstr(&a)) && !fs_exists(str_cstr(&b)));
  str_clear(&f);
  str_path(&f, str_cstr(&fin), "who");
  char *d = NULL;
  size_t n = 0;
  CHECK(fs_read_all(str_cstr(&f), &d, &n, err, sizeof err) == 0 && n == 5 && memcmp(d, "first", 5) == 0);
  free(d);
  str_free(&a);
  str_free(&b);
  str_free(&fin);
  str_free(&f);
}

int main(void) {
  char dir[1024], err[512];
  snprintf(dir, sizeof dir, "%s/test_results_out", CP_BINARY_DIR);
  fs_remove_tree(dir);
  CHECK_MSG(fs_mkdirs(dir, err, sizeof err) == 0, "%s", err);
  test_parse();
  test_assign();
  test_roundtrip(dir);
  test_publish(dir);
  CHECK_DONE();
}
