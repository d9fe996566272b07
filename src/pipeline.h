/* pipeline.h: case files -> outputs of every stage (simulate, analysis,
 * frames, figures, report), cases in parallel. */
#ifndef CP_PIPELINE_H
#define CP_PIPELINE_H

#include <glob.h>

#include "case.h"

typedef enum { STAGE_CHECK = 0, STAGE_SIMULATE, STAGE_ANALYSIS, STAGE_PLOT, STAGE_RENDER, STAGE_RUN } cp_stage;

/* Run-wide options from the command line (override the case files); the
 * strings are the caller's (argv) and outlive the run. */
typedef struct {
  cp_stage upto;          /* last stage to run */
  const char *outdir;
  int outdir_given;
  int jobs;               /* worker threads */
  const char *formats;    /* "" = from the case */
  double dpi;             /* 0 = from the case */
  double width_mm;        /* figure width; 0 = from the case */
  const char *backend;    /* "" = from the case */
  int no_frames;
  int force;              /* ignore the result cache */
  int shard_i, shard_n;   /* --shard I/N: compute and store only part I of N (0: all) */
} pipe_opts;

/* The options before the command line overrides them (cli.c, as the two below). */
void pipeline_defaults(pipe_opts *o);

/* Set o->upto from a command word; -1 if unknown. */
int pipeline_set_command(pipe_opts *o, const char *word);

/* The case files of a command, loaded and checked (pipeline_load). */
typedef struct {
  const char *const *paths; /* the files: the caller's, or the paper cases found */
  int npaths;
  int paper;                /* no files given: the shipped paper cases (gl holds them) */
  glob_t gl;
  cp_group *groups;         /* npaths of them */
  int nrun;                 /* cases over every group */
} pipe_cases;

/* Load every case file (no files: the shipped paper cases, and OUT out/paper
 * unless given) and check them against the options and OUT, as `check` and
 * every other command first do; exit status 0, or 2 (a file invalid) / 3
 * (OUT cannot take the output) after saying why.  Caller frees pc with
 * pipeline_cases_free, whatever the status. */
int pipeline_load(pipe_opts *o, const char *const *paths, int npaths, pipe_cases *pc);
void pipeline_cases_free(pipe_cases *pc);

/* Load every case file (all must be valid, else exit status 2 and nothing
 * is written), run the stages, return the process exit status. */
int pipeline_main(pipe_opts *o, const char *const *paths, int npaths);

#endif
