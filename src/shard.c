/* shard.c: deterministic, cost-balanced split of the cases over N shards,
 * and a shard's run: its part of the cases into the result store. */
#include "shard.h"

#include <stdlib.h>
#include <string.h>

#include "cache_run.h"
#include "fs.h"
#include "log.h"
#include "report.h"
#include "results.h"
#include "run.h"

double shard_cost(const cp_case *c) {
  double samples = c->dtau > 0 ? (c->tau1 - c->tau0) / c->dtau : 1.0;
  double cost = 1.0 + samples;
  if (c->analysis.enabled) {
    cost += 2.0 * c->analysis.sigma1_points;
    /* measured: an exact response costs ~100x a 4000-sample trajectory per point */
    if (c->analysis.exact) cost += 4000.0 * c->analysis.sigma1_points;
    if (c->analysis.sweeps) cost += 2.0 * c->analysis.sweep_points * samples;
  }
  return cost;
}

typedef struct {
  double cost;
  size_t k;
} item;

static int by_cost(const void *pa, const void *pb) {
  const item *a = pa, *b = pb;
  if (a->cost != b->cost) return a->cost > b->cost ? -1 : 1;
  return a->k < b->k ? -1 : a->k > b->k;
}

int shard_assign(const double *cost, size_t m, int n, int *owner) {
  if (m == 0) return 0;
  item *it = malloc(m * sizeof *it);
  double *load = calloc((size_t)n, sizeof *load);
  if (!it || !load) {
    free(it);
    free(load);
    return -1;
  }
  for (size_t k = 0; k < m; k++) it[k] = (item){cost[k] > 0 ? cost[k] : 0.0, k};
  qsort(it, m, sizeof *it, by_cost);
  /* each case onto the least-loaded shard; a linear scan is fine for N up
   * to a few thousand shards (m * N comparisons) */
  for (size_t j = 0; j < m; j++) {
    int best = 0;
    for (int s = 1; s < n; s++)
      if (load[s] < load[best]) best = s;
    load[best] += it[j].cost;
    owner[it[j].k] = best;
  }
  free(it);
  free(load);
  return 0;
}

/* ------------------------------------------------------------ a shard's run */

int shard_run(const pipe_opts *o, cp_group *groups, int ngroup, int nrun) {
  char err[512];
  int rc = 0;
  double *cost = calloc((size_t)nrun + 1, sizeof *cost);
  int *owner = calloc((size_t)nrun + 1, sizeof *owner);
  case_run *runs = calloc((size_t)nrun + 1, sizeof *runs);
  case_run **queue = calloc((size_t)nrun + 1, sizeof *queue);
  cp_str store = {0};
  if (!cost || !owner || !runs || !queue || str_addf(&store, "%s/" RES_DIR, o->outdir) != 0 ||
      fs_confine(o->outdir) != 0) { /* no write through a link inside OUT */
    rc = 2;
    goto done;
  }
  int n = 0;
  for (int i = 0; i < ngroup; i++)
    for (int k = 0; k < groups[i].ncase; k++) cost[n++] = shard_cost(&groups[i].cases[k]);
  if (shard_assign(cost, (size_t)nrun, o->shard_n, owner) != 0) {
    rc = 2;
    goto done;
  }
  /* OUT may not exist yet: claim it as a report folder so the report run may replace it */
  if (report_claim_folder(o->outdir, err, sizeof err) != 0 || fs_mkdirs(str_cstr(&store), err, sizeof err) != 0) {
    log_error("shard", "%s", err);
    rc = 3;
    goto done;
  }
  int mine = 0, nq = 0, have = 0;
  n = 0;
  for (int i = 0; i < ngroup; i++)
    for (int k = 0; k < groups[i].ncase; k++, n++) {
      if (owner[n] != o->shard_i - 1) continue;
      mine++;
      case_run *r = &runs[n];
      r->c = &groups[i].cases[k];
      cache_case_setup(r, &groups[i], NULL, o->outdir);
      cp_str ent = {0};
      int exists = res_entry_path(&ent, o->outdir, r->key) == 0 && fs_exists(str_cstr(&ent));
      str_free(&ent);
      if (exists) have++;
      else queue[nq++] = r;
    }
  pipeline_run_cases(o, queue, nq);
  int nfail = 0;
  for (int q = 0; q < nq; q++) nfail += queue[q]->failed;
  log_info("shard", "%d/%d: %d of %d case(s) are this shard's: %d computed, %d already stored, %d failed",
           o->shard_i, o->shard_n, mine, nrun, nq - nfail, have, nfail);
  rc = fs_output_failed(NULL, 0) ? 3 : nfail ? 1 : 0; /* a file that could not be written: 3 (README) */
done:
  if (runs)
    for (int i = 0; i < nrun; i++) {
      traj_free(&runs[i].traj);
      analysis_result_free(&runs[i].an);
      str_free(&runs[i].dir);
    }
  free(runs);
  free(queue);
  free(cost);
  free(owner);
  str_free(&store);
  return rc;
}
