/* shard.c: deterministic, cost-balanced split of the cases over N shards. */
#include "shard.h"

#include <stdlib.h>
#include <string.h>

#include "log.h"

int shard_parse(const char *s, int *i, int *n, char *err, size_t errsz) {
  char *end;
  long a = strtol(s, &end, 10);
  if (end == s || *end != '/') goto bad;
  const char *q = end + 1;
  long b = strtol(q, &end, 10);
  if (end == q || *end != '\0' || b < 1 || b > SHARD_MAX || a < 1 || a > b) goto bad;
  *i = (int)a;
  *n = (int)b;
  return 0;
bad:
  cp_errf(err, errsz, "--shard '%s': expected I/N with 1 <= I <= N <= %d", s, SHARD_MAX);
  return -1;
}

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
