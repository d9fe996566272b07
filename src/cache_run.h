/* cache_run.h: the result cache as a run uses it (cache_run.c), over the
 * run state of run.h.
 *
 *   per case:  the result store OUT/.results/<key> (results.h) holds its
 *              simulation and analysis; a case found there skips those stages.
 *   per group: a cache entry (cache.h) holds its page, page folder and its
 *              cases' data; an unchanged group is linked in from the
 *              previous report instead of being recomputed. */
#ifndef CP_CACHE_RUN_H
#define CP_CACHE_RUN_H

#include <stddef.h>

#include "report.h"
#include "run.h"

/* Set the case's store key and roots: store_old may hold it (NULL: not
 * looked up), store_new receives it. */
void cache_case_setup(case_run *r, const cp_group *g, const char *store_old, const char *store_new);

/* The case's results from r->store_old: its files linked into r->dir and
 * into r->store_new, the arrays loaded.  1 when taken, 0 when it must be
 * computed (an unusable entry is said so). */
int cache_case_take(case_run *r);

/* Put the freshly computed case into r->store_new: its files (linked, or
 * r->dir itself when in_place, a shard's private folder) and result.bin,
 * published by one rename.  0 or -1 + r->err. */
int cache_case_put(case_run *r, int in_place);

/* A shard's case folder: a fresh private folder of r->store_new, made. */
int cache_case_private_dir(case_run *r);

/* Take the group over from the previous report (o->outdir) into rep's
 * staging folder, its cases' stored results included (their keys set):
 * 1 reused, 0 recompute. */
int cache_group_reuse(const pipe_opts *o, cp_report *rep, group_run *gr);

/* The group stage "cache": the group's index entry and, when no case
 * failed, its cache entry in the staging folder.  0 or -1 + err. */
int stage_group_cache(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz);

#endif
