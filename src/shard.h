/* shard.h: cases -> the I-th of N parts of them (cartpend run --shard I/N).
 *
 * Every shard computes the same split from the same case files, so N
 * processes on N machines agree on who does what without talking to each
 * other.  The split balances an estimate of each case's cost (longest
 * first onto the least-loaded part), ties broken by case order.  The
 * shard's own run (shard_run) computes only its part, on the pipeline's
 * pool. */
#ifndef CP_SHARD_H
#define CP_SHARD_H

#include <stddef.h>

#include "case.h"
#include "pipeline.h"

#define SHARD_MAX 100000

/* Parse "I/N" (1 <= I <= N <= SHARD_MAX).  0 or -1 + err. */
int shard_parse(const char *s, int *i, int *n, char *err, size_t errsz);

/* Expected cost of a case in arbitrary units: integration samples, plus the
 * exact response (shooting per sigma1 point) and the time sweeps when on. */
double shard_cost(const cp_case *c);

/* owner[k] in 0..n-1 for each of m cases with costs cost[k]: longest
 * processing time first, deterministic.  0, or -1 when out of memory. */
int shard_assign(const double *cost, size_t m, int n, int *owner);

/* cartpend run --shard I/N: this shard's part of the groups' nrun cases,
 * each simulated and analysed into a private folder of OUT/.results and
 * published there (results.h); no figures, no pages.  Cases already in the
 * store are skipped, so a stopped shard can simply be run again.  Returns
 * the exit status (README). */
int shard_run(const pipe_opts *o, cp_group *groups, int ngroup, int nrun);

#endif
