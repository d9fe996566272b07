/* figtypes.h: the figure registry — one table row per figure type of the report.
 *
 * A row says what the figure is (id, title, caption template, page section,
 * the paper figure it reproduces, the theory section it cites), which scope
 * it draws (one per case, or one per case group overlaying the group's
 * cases) and the function that draws it from the run state (run.h) with the
 * plotting functions of figures.h, writing <base>.png/svg/pdf and the
 * plotted data as <base>.csv.  File names come from fig_file alone.
 *
 * To add a figure type: write its draw function in figtypes.c (gather the
 * arrays, call a figures.h function or a new one there, set the caption's
 * values with fig_var) and add its row to fig_types[] in figtypes.c, in the
 * order the page shows the figures.  Nothing else names it. */
#ifndef CP_FIGTYPES_H
#define CP_FIGTYPES_H

#include <stddef.h>

#include "figures.h"
#include "run.h"

typedef enum {
  FIG_CASE,   /* one figure per case (file fig_<id>_<case>, in the case's folder) */
  FIG_GROUP   /* one figure per group, overlaying its cases (file fig_<id>, in the group's folder) */
} fig_scope;

/* row flags */
enum {
  FIG_THUMB = 1 /* the index thumbnail of a group whose case file says it reproduces this figure */
};

/* Values a draw function gives its caption template: {name} -> value. */
typedef struct {
  struct fig_var_ *v;
  size_t n, cap;
} fig_vars;

/* What a draw function gets. */
typedef struct {
  const fig_opts *fo;
  const group_run *gr;        /* the group (FIG_GROUP rows; its cases are done), else NULL */
  const case_run *r;          /* the case (FIG_CASE rows; drawn in its worker thread), else NULL */
  const char *const *labels;  /* FIG_GROUP: legend markup of the group's cases (case i at i) */
  const char *base;           /* output path without extension (from fig_file) */
  fig_vars *vars;             /* set the caption template's values here */
} fig_job;

typedef struct fig_type {
  const char *id;             /* file stem fig_<id>; also the row's name in messages */
  const char *file;           /* file stem instead of fig_<id> (the still), or NULL */
  fig_scope scope;
  /* 0 drawn, 1 nothing to draw for this case/group, -1 error.  NULL: the
   * figure is made by another stage (the still: stage_frames) */
  int (*draw)(const fig_job *j, char *err, size_t errsz);
  const char *title;          /* "— reproduces the paper's <paper>" or (case rows) "— <case label>" is appended */
  const char *caption;        /* template: {name} is replaced by the draw function's fig_var values */
  const char *section;        /* heading of the page section it is shown under */
  const char *(*paper)(const cp_case *c); /* the paper figure it reproduces per the case file ("" none), or NULL */
  int theory;                 /* the section of docs/theory.md it rests on (linked on the page), 0 none */
  unsigned flags;             /* FIG_THUMB */
} fig_type;

/* The registry, in page order (n_fig_types rows). */
extern const fig_type fig_types[];
extern const size_t n_fig_types;

/* The still (drawn by the renderer in stage_frames). */
extern const fig_type *const fig_type_model;

/* <dir>/<stem> for row t and case c (case rows: fig_<id>_<case name>). 0 or -1 (out of memory). */
int fig_file(cp_str *out, const fig_type *t, const char *dir, const cp_case *c);

/* Set a caption value; 0 or -1 (out of memory). */
int fig_var(fig_vars *v, const char *name, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
void fig_vars_free(fig_vars *v);

/* Fill f->caption from its row's template and v.  -1 + err for a {name}
 * the draw function did not set (a bug in the row, said loudly). */
int fig_caption(fig_made *f, const fig_vars *v, char *err, size_t errsz);

/* The figure stages: the case-scope rows of one case (worker threads), the
 * group-scope rows of one group (after its cases).  0 or -1 + err. */
int stage_case_figures(const pipe_opts *o, case_run *r);
int stage_group_figures(const pipe_opts *o, group_run *gr, char *err, size_t errsz);

/* Figure options of case c under the command line's overrides. */
int fig_options(const pipe_opts *o, const cp_case *c, fig_opts *fo, char *err, size_t errsz);

#endif
