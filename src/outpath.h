/* outpath.h: loaded case groups + OUT -> checked output places, before
 * anything is written: every group owns one page, every case one folder
 * (compared as normalised paths, sorted: O(N log N)), and OUT can take a
 * report. */
#ifndef CP_OUTPATH_H
#define CP_OUTPATH_H

#include <stddef.h>

#include "case.h"

/* The marker file of a cartpend report folder (a folder holding it may be
 * replaced as a whole). */
#define CP_REPORT_MARKER ".cartpend-report"

/* Page names distinct across groups; case folders neither equal nor nested
 * (one inside another).  0, or -1 with "file:line:col: message" in err for
 * the first collision (and how many more). */
int outpath_check_groups(const cp_group *groups, int ngroups, char *err, size_t errsz);

/* OUT usable: not an existing non-folder; with whole_report (cartpend run)
 * also missing, empty or a cartpend report (holding CP_REPORT_MARKER).
 * 0, or -1 with a message in err (exit status 3). */
int outpath_check_out(const char *out, int whole_report, char *err, size_t errsz);

#endif
