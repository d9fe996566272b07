/* meta.h: case + solver statistics -> meta.json (parameters in both forms,
 * derived K and eps-scalings, tolerances, statistics, version). */
#ifndef CP_META_H
#define CP_META_H

#include <stdio.h>

#include "case.h"
#include "sim.h"

/* Write meta.json atomically.  st may be NULL (no statistics); tr (may be
 * NULL) is the simulated trajectory, whose energy drift meta.json gives
 * when the case conserves energy (meta_energy_drift). */
int meta_write(const cp_case *c, const cp_sim_stats *st, const cp_traj *tr, const char *path, char *err, size_t errsz);

/* The conserved energy E of (6)-(7) (model_energy; docs/theory.md §1) along
 * a trajectory of an unforced undamped case of the full model: E at the
 * first sample into *e0, the largest and the final |E - E0| / |E0| into
 * *max_rel, *final_rel.  Returns 1 when the case conserves E (full model,
 * c1 = c2 = f = 0, E0 > 0, at least one sample), else 0 and why in *why
 * (static text).  docs/theory.md §11. */
int meta_energy_drift(const cp_case *c, const cp_traj *tr, double *e0, double *max_rel, double *final_rel,
                      const char **why);

/* JSON helpers: a quoted, escaped string; a number (null if not finite). */
void json_string(FILE *fp, const char *s);
void json_number(FILE *fp, double v);

#endif
