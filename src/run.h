/* run.h: the mutable state of one run of the pipeline: per case and per
 * case group, shared by the stages (stages.c, figtypes.c, report/pages.c).
 * The cases themselves (cp_case, cp_group) stay read-only. */
#ifndef CP_RUN_H
#define CP_RUN_H

#include "analysis.h"
#include "anim.h"
#include "buf.h"
#include "case.h"
#include "pipeline.h"
#include "sim.h"

/* Stage slots of the timing table (the order of pipeline.c's stage list). */
enum { RUN_T_SIMULATE, RUN_T_ANALYSIS, RUN_T_FIGURES, RUN_T_FRAMES, RUN_NT };

struct fig_type;

/* A figure a stage made. */
typedef struct {
  const struct fig_type *type;  /* its row of the figure registry */
  int ci;                       /* case index in the group (case-scope rows), else -1 */
  cp_str base;                  /* path without extension */
  cp_str caption;               /* the row's caption template, filled in */
} fig_made;

/* A growable list of made figures. */
typedef struct {
  fig_made *f;
  size_t n, cap;
} fig_list;

/* Mutable run state of one case. */
typedef struct {
  const cp_case *c;
  int first_in_group;       /* renders the group's animation */
  cp_str dir;               /* where this case's files go */
  int failed;
  int stored;               /* simulate and analysis taken from the result store */
  char err[1024];
  cp_traj traj;
  cp_sim_stats st;
  analysis_result an;
  int have_an;
  long nframes;             /* frames written (0: none) */
  int have_mp4;             /* animation.mp4 made (ffmpeg installed) */
  cp_anim_stats anst;
  fig_list figs;            /* case-scope figures (the still, MMS vs exact) */
  int have_still;           /* the still was written */
  double t[RUN_NT];         /* seconds per stage, < 0: not run */
  double t_wait;            /* part of the running stage spent waiting for a lock */
  char key[65];             /* result store key (results.h) */
  const char *store_old;    /* root whose .results may hold this case (OUT), or NULL */
  const char *store_new;    /* root whose .results receives it (the staging folder; OUT for a shard) */
} case_run;

/* Mutable run state of one case group (one case file, one report page). */
typedef struct {
  const cp_group *g;
  case_run *runs;           /* g->ncase of them */
  cp_str dir;               /* group figures */
  fig_list figs;            /* group-scope figures */
  int reused;               /* taken from the previous report */
  int failed;               /* every case failed, or the page could not be made */
  double t_figs;
} group_run;

/* The timing table's row names and whether the command ran that stage (pipeline.c). */
const char *pipeline_stage_name(int slot);
int pipeline_stage_ran(const pipe_opts *o, int slot);

/* Run the case stages of runs[0..n-1] on the pool (o->jobs worker threads;
 * a shard's cases stop after the analysis, into the result store). */
void pipeline_run_cases(const pipe_opts *o, case_run **runs, int n);

/* Add a figure to a list; NULL when out of memory. */
fig_made *fig_list_add(fig_list *l, const struct fig_type *t, int ci);
void fig_list_free(fig_list *l);

/* The case stages (stages.c): each returns 0, or -1 with r->err. */
int stage_simulate(const pipe_opts *o, case_run *r);
int stage_analysis(const pipe_opts *o, case_run *r);
int stage_frames(const pipe_opts *o, case_run *r);

/* 1 when the case's frames stage draws with GL (frames or the still), so
 * runs as a task of its own, one at a time (pipeline.c); 0 when it only
 * checks its options. */
int stage_frames_renders(const pipe_opts *o, const cp_case *c);

#endif
