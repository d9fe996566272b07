/* report_params.h: cp_case (one case or a group) -> the parameter tables and
 * index key values of its report page (report.h structs).
 *
 * Kept apart from report.c so that cp_report needs nothing but cp_util; this
 * part reads case.h and links cp_core (case_scalings). */
#ifndef CP_REPORT_PARAMS_H
#define CP_REPORT_PARAMS_H

#include <stddef.h>

#include "case.h"
#include "report.h"

/* More cases than this are summarised in one value column. */
#define REPORT_PARAMS_MAX_COLS 8

/* Fill page->params_physical, params_dimless and derived for n cases shown
 * side by side (one value column per case; n = 1 for a single case; more
 * than REPORT_PARAMS_MAX_COLS: one column holding the value all cases share,
 * or "varies: <first case's> … <last case's>"), and
 * page->key_params for the index.  Physical values in SI with units (table
 * omitted when no case is physical), the dimensionless set of eq. (5) with
 * definitions, and the derived K, mu*alpha, eps-scalings, |1 - K - sigma2|,
 * linear natural frequencies and the expansions' small divisors.  All
 * strings live in r.  Returns 0, or -1 with err when out of memory. */
int report_params_fill(cp_report *r, const cp_case *cases, int n, report_case *page, char *err,
                       size_t errsz);

#endif
