/* test_report_fixture.h: synthetic results -> a realistic sample report
 * (cairo-drawn PNG/SVG/PDF figures, CSV data, animation frames, a case file),
 * shared by the report tests, the browser test and the screenshots. */
#ifndef CP_TEST_REPORT_FIXTURE_H
#define CP_TEST_REPORT_FIXTURE_H

#include <stddef.h>

#include "report.h"

/* Draw the sample assets into asset_dir (created): figures, nframes frames of
 * w x h pixels, a case file.  Returns 0 or -1 with err naming the cairo call. */
int fixture_assets(const char *asset_dir, int nframes, int w, int h, char *err, size_t errsz);

/* Write the sample pages (a full case, a title with markup, a failed case, a
 * case that never rendered) and the index into r.  variant changes the text
 * so two runs give different reports.  Returns 0 or -1 with err. */
int fixture_pages(cp_report *r, const char *asset_dir, int variant, char *err, size_t errsz);

/* Write the sample index (run summary of variant) into r. */
int fixture_index(cp_report *r, int variant, char *err, size_t errsz);

/* Begin, fill, index and commit a sample report at out_dir from asset_dir. */
int fixture_report(const char *out_dir, const char *asset_dir, int variant, char *err, size_t errsz);

/* Free the font caches cairo keeps (call once, at the end of main). */
void fixture_cleanup(void);

#endif
