/* report_int.h: what the report's files share (report.c: pages and index;
 * report_folder.c: the staging folder and its swap; report_entry.c: index
 * entries).  Not used outside src/report/. */
#ifndef CP_REPORT_INT_H
#define CP_REPORT_INT_H

#include <pthread.h>

#include "buf.h"
#include "outpath.h"
#include "report.h"

#define REPORT_MARKER CP_REPORT_MARKER /* outpath.h: marks a folder as ours, so commit may replace it */

/* One line of the index, copied from its page. */
typedef struct {
  char *name, *title, *message, *thumb; /* thumb: href relative to OUT, or NULL */
  report_status status;
  int nwarn, linked, reused;
  int nkey;
  char **keys, **values;
} report_entry;

/* Strings handed out by report_fmt. */
typedef struct arena_str {
  struct arena_str *next;
  char s[];
} arena_str;

struct cp_report {
  cp_str out;          /* final folder */
  cp_str tmp;          /* folder being filled */
  cp_str tdir;         /* templates */
  pthread_mutex_t mu;  /* entries and strings: pages are written from several threads */
  report_entry *entries;
  size_t nentry, capentry;
  arena_str *strings;
  int finished;        /* committed or aborted */
  int have_theory;     /* theory.html written (pages link to it) */
};

/* The part of path after its last '/'. */
const char *report_base_name(const char *path);

/* Record an index entry (copies every string).  0 or -1 + err. */
int report_entry_add(cp_report *r, const char *name, const char *title, report_status st, const char *message,
                     int nwarn, const char *thumb, int linked, int reused, const report_kv *keys, int nkey, char *err,
                     size_t errsz);
void report_entry_free(report_entry *e);

/* 1 when page `name` has an index entry already. */
int report_has_entry(cp_report *r, const char *name);

#endif
