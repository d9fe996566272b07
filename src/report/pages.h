/* pages.h: a case group's run state (run.h) -> its report page (report.h):
 * status and warnings, parameters, the registry's figures in page order, the
 * animation, the stability and accuracy tables, "where the paper differs",
 * provenance. */
#ifndef CP_PAGES_H
#define CP_PAGES_H

#include <stddef.h>

#include "report.h"
#include "run.h"

/* Write the group's page into rep.  0 or -1 + err. */
int pages_write_group(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz);

#endif
