/* meta.h: case + solver statistics -> meta.json (parameters in both forms,
 * derived K and eps-scalings, tolerances, statistics, version). */
#ifndef CP_META_H
#define CP_META_H

#include <stdio.h>

#include "case.h"
#include "sim.h"

/* Write meta.json atomically.  st may be NULL (no statistics). */
int meta_write(const cp_case *c, const cp_sim_stats *st, const char *path, char *err, size_t errsz);

/* JSON helpers: a quoted, escaped string; a number (null if not finite). */
void json_string(FILE *fp, const char *s);
void json_number(FILE *fp, double v);

#endif
