/* report.h: page descriptions (plain structs) -> static HTML report folder.
 *
 * The pipeline fills a report_case per case (or case group) from its results
 * and hands it over; this module copies the files the page shows (figures,
 * frames, the case file) beside it, renders templates/ with tmpl.h and, at
 * the end, the index.  Nothing here knows SUNDIALS or the other stages.
 *
 * Layout of OUT (all links relative, so the folder can be copied or zipped):
 *   OUT/index.html, OUT/style.css, OUT/theory.html (docs/theory.md)
 *   OUT/<name>.html                one page per case or group
 *   OUT/<name>/                    its figures (png, svg, pdf, csv), the case
 *   OUT/<name>/frames/             file copy, mp4, and the animation frames
 *
 * Atomic: report_begin builds everything in OUT.tmp.<pid> beside OUT;
 * report_commit swaps it into place with one renameat2(RENAME_EXCHANGE), so a
 * crash at any moment leaves either the old or the new complete report at OUT.
 *
 *   cp_report *r = report_begin("out/paper", NULL, err, sizeof err);
 *   report_write_case(r, &page, err, sizeof err);    (once per page)
 *   report_write_index(r, &summary, err, sizeof err);
 *   report_commit(r, err, sizeof err);  report_destroy(r);
 *
 * Pages may be written from several threads at once (report_write_case,
 * report_add_failed, report_save_entry/load_entry, report_fmt, report_alloc
 * take the report's lock); begin, theory, index, commit and destroy are
 * called by one thread while no page is being written.
 */
#ifndef CP_REPORT_H
#define CP_REPORT_H

#include <stddef.h>

#include "tmpl.h"

typedef enum { REPORT_OK = 0, REPORT_WARNINGS = 1, REPORT_FAILED = 2 } report_status;

/* A key/value line (provenance, key parameters on the index). */
typedef struct {
  const char *key;
  const char *value;
} report_kv;

/* A table of text cells.  A table with ncol == 0 is omitted from the page. */
typedef struct {
  const char *title;             /* heading above it ("" or NULL: none) */
  const char *note;              /* sentence under it ("" or NULL: none) */
  int ncol, nrow;
  const char *const *head;       /* ncol column headings */
  const char *const *cells;      /* nrow x ncol, row-major */
} report_table;

/* One figure.  Paths name existing files anywhere; they are copied (hard-linked
 * when possible) into OUT/<name>/ under their base names.  NULL: not made. */
typedef struct {
  const char *title;             /* e.g. "Figure 2: ξ(τ), θ(τ) for three ω1" */
  const char *caption;           /* what is shown and what was assumed */
  const char *png;               /* shown inline (required) */
  const char *svg, *pdf, *csv;   /* linked (optional) */
  const char *section;           /* heading it is shown under (a run of equal ones: one heading); NULL none */
  int theory;                    /* the section N of docs/theory.md it rests on (linked as theory.html#sN); 0 none */
} report_figure;

/* The animation: PNG frames played in the page. */
typedef struct {
  const char *dir;               /* folder holding the frame files (NULL: no animation) */
  const char *const *files;      /* nfiles base names inside dir, in playing order */
  int nfiles;
  double fps;                    /* frames per second of playback */
  double t0, dt;                 /* time of frame 0 and between frames (unit below) */
  const char *time_unit;         /* "s" or "τ" (shown in the frame counter) */
  int width, height;             /* pixels of a frame */
  const char *mp4;               /* an encoded video of the frames, or NULL */
} report_frames;

/* Run time of one pipeline stage for this case. */
typedef struct {
  const char *stage;             /* "simulate", "analyse", ... */
  double seconds;                /* wall time; < 0: not run */
  int cached;                    /* 1: results reused from the cache */
} report_timing;

/* One page: a case or a case group. */
typedef struct {
  const char *name;              /* file-name safe: [A-Za-z0-9._=+-], not "index" */
  const char *title;
  const char *description;       /* from the case file; paragraphs split on blank lines */
  report_status status;          /* REPORT_FAILED pages show only what they have */
  const char *failure;           /* why it failed (status REPORT_FAILED) */
  const char *const *warnings;   /* shown at the top of the page */
  int nwarn;

  report_table params_physical;  /* SI parameters with units */
  report_table params_dimless;   /* dimensionless set of eq. (5) with definitions */
  report_table derived;          /* K, μα, ε-scalings, |1 − K − σ2|, linear frequencies */
  const report_figure *figures;
  int nfig;
  report_frames frames;
  report_table stability;        /* steady-state stability intervals in σ1, per flow */
  report_table mms_errors;       /* MMS reconstruction vs exact integration */
  const char *const *differs;    /* "where the paper differs": one paragraph each */
  int ndiffers;
  /* page-specific values: called with the page's template object to add
   * its own (templates/_differs.html reads "paper"); returns how many
   * paragraphs of "where the paper differs" it provides.  NULL: none. */
  int (*fill)(tmpl_value *page, const void *arg);
  const void *fill_arg;

  /* provenance */
  const char *case_file;         /* the case file, copied beside the page */
  const char *case_sha256;       /* of its bytes */
  const char *version;           /* NULL: this build's CP_VERSION */
  const char *git_commit;        /* NULL: this build's CP_GIT_COMMIT */
  const char *solver;            /* e.g. "CVODE BDF, rtol 1e-10, atol 1e-12" */
  const char *date;              /* ISO 8601; NULL: now (UTC) */
  const report_timing *timings;
  int ntiming;
  const report_kv *provenance;   /* further lines (tolerances, cache key, ...) */
  int nprov;
  int reused;                    /* 1: every result came from the cache */

  /* a parameter study: a sentence on its axes and links to its table
   * pages and CSV (hrefs relative to OUT, made by the study stage); NULL: none */
  const char *study_text;
  const char *study_href;
  const char *study_csv;

  /* index entry */
  const report_kv *key_params;   /* a few parameters shown on the index */
  int nkey;
  const char *thumbnail;         /* PNG for the index; NULL: the first figure's PNG */
} report_case;

/* The run summary on the index page. */
typedef struct {
  const char *title;             /* NULL: "cartpend report" */
  const char *intro;             /* a paragraph under the title, or NULL */
  int ncases;                    /* cases run (pages may group several) */
  int nreused;                   /* of which reused from the cache */
  double seconds;                /* wall time of the whole run */
  const report_timing *timings;  /* totals per stage */
  int ntiming;
  const char *command;           /* the command line, or NULL */
  const char *date;              /* NULL: now (UTC) */
} report_summary;

/* A report being built. */
typedef struct cp_report cp_report;

/* Start a report that will replace out_dir: creates out_dir.tmp.<pid> beside it
 * (and removes leftovers of dead earlier runs).  templates_dir NULL: the
 * CARTPEND_TEMPLATES environment variable, else the source tree's templates/.
 * Returns the report (free with report_destroy) or NULL with err. */
cp_report *report_begin(const char *out_dir, const char *templates_dir, char *err, size_t errsz);

/* The folder being filled (out_dir.tmp.<pid>); stages may write into it directly. */
const char *report_staging_dir(const cp_report *r);

/* A string that lives as long as r (for filling report_case fields), or NULL
 * when out of memory. */
const char *report_fmt(cp_report *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* n zeroed bytes that live as long as r (cell arrays of tables), or NULL. */
void *report_alloc(cp_report *r, size_t n);

/* Copy the page's files and write OUT/<name>.html; records the index entry.
 * A failing page (status REPORT_FAILED) is written too, with its message.
 * Returns 0, or -1 with err (the report stays usable for other pages). */
int report_write_case(cp_report *r, const report_case *c, char *err, size_t errsz);

/* Record a page that could not be written at all (its index entry shows the
 * message as failed, with no link). */
int report_add_failed(cp_report *r, const char *name, const char *title, const char *message,
                      char *err, size_t errsz);

/* Save the index entry of page `name` (written by report_write_case or
 * report_add_failed) to path, so that a later run can reuse the page without
 * recomputing it.  Returns 0 or -1 with err. */
int report_save_entry(cp_report *r, const char *name, const char *path, char *err, size_t errsz);

/* Put the index entries in the order of names[0..n-1] (the case files'
 * order: pages written by several threads arrive in any order); entries
 * not named keep their order after them. */
void report_order(cp_report *r, const char *const *names, int n);

/* Add an index entry saved by report_save_entry, marked as reused.  The
 * page's files must already be in the staging folder (the caller links them
 * in from the previous report).  Returns 0 or -1 with err. */
int report_load_entry(cp_report *r, const char *path, char *err, size_t errsz);

/* Render the Markdown document md (NULL: docs/theory.md from
 * $CARTPEND_DOCS, the source tree or the install prefix) as OUT/theory.html
 * in templates/theory.html; pages and captions link to its sections as
 * theory.html#sN.  -1 + err when it cannot be read: every report carries it. */
int report_write_theory(cp_report *r, const char *md, char *err, size_t errsz);

/* Write OUT/index.html from the pages recorded so far, and style.css. */
int report_write_index(cp_report *r, const report_summary *s, char *err, size_t errsz);

/* Make out a folder a report run may replace (create it and its marker)
 * before anything else writes into it (cartpend run --shard); an existing
 * folder that is not a report is refused.  0 or -1 + err. */
int report_claim_folder(const char *out, char *err, size_t errsz);

/* Swap the finished folder into out_dir and remove the previous report.
 * On failure the previous report stays in place.  r is then finished. */
int report_commit(cp_report *r, char *err, size_t errsz);

/* Remove the temporary folder; out_dir is untouched.  Safe after commit. */
void report_abort(cp_report *r);

/* Abort if not committed, and free (accepts NULL). */
void report_destroy(cp_report *r);

/* Percent-encode a relative path for an href/src ('/' kept). 0, or -1 if too long. */
int report_url(char *out, size_t outsz, const char *path);

#endif
