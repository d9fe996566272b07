/* cli.c: command line -> run-wide options and checked cases.
 *
 * The part of the pipeline the front end (main.c) runs itself: option
 * defaults, command words, the --shard value, and the step every command
 * begins with, loading and checking the case files (`check` ends there).
 * It needs the case loader only, no stage library, so `cartpend check` and
 * `--version` start without opening the engine module (engine.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "log.h"
#include "outpath.h"
#include "pipeline.h"
#include "shard.h"
#include "version.h"

void pipeline_defaults(pipe_opts *o) {
  memset(o, 0, sizeof *o);
  o->upto = STAGE_RUN;
  o->outdir = "out";
  o->formats = "";
  o->backend = "";
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  o->jobs = n > 0 ? (int)n : 1;
}

int pipeline_set_command(pipe_opts *o, const char *w) {
  static const struct { const char *word; cp_stage s; } T[] = {
      {"check", STAGE_CHECK}, {"simulate", STAGE_SIMULATE}, {"analyse", STAGE_ANALYSIS}, {"analyze", STAGE_ANALYSIS},
      {"plot", STAGE_PLOT},   {"render", STAGE_RENDER},     {"run", STAGE_RUN},
  };
  for (size_t i = 0; i < sizeof T / sizeof T[0]; i++)
    if (!strcmp(T[i].word, w)) {
      o->upto = T[i].s;
      return 0;
    }
  return -1;
}

int shard_parse(const char *s, int *i, int *n, char *err, size_t errsz) {
  char *end;
  long a = strtol(s, &end, 10);
  if (end == s || *end != '/') goto bad;
  const char *q = end + 1;
  long b = strtol(q, &end, 10);
  if (end == q || *end != '\0' || b < 1 || b > SHARD_MAX || a < 1 || a > b) goto bad;
  *i = (int)a;
  *n = (int)b;
  return 0;
bad:
  cp_errf(err, errsz, "--shard '%s': expected I/N with 1 <= I <= N <= %d", s, SHARD_MAX);
  return -1;
}

/* The shipped paper cases, found beside the working directory or the source tree. */
static int default_cases(glob_t *g) {
  if (glob("cases/paper/*.yaml", 0, NULL, g) == 0) return 0;
  globfree(g);
  if (glob(CP_SOURCE_DIR "/cases/paper/*.yaml", 0, NULL, g) == 0) return 0;
  globfree(g);
  return -1;
}

/* Load every case file; 0, or 2 (nothing may be written) after saying why. */
static int load_all(const char *const *paths, int npaths, cp_group *groups, int *nrun) {
  int bad = 0;
  *nrun = 0;
  for (int i = 0; i < npaths; i++) {
    char err[1024];
    if (case_load(paths[i], &groups[i], err, sizeof err) != 0) {
      fprintf(stderr, "%s\n", err);
      bad = 1;
      continue;
    }
    *nrun += groups[i].ncase;
  }
  /* every case owns a folder, every group a page (outpath.c: sorted, O(N log N)) */
  char oerr[1024];
  if (!bad && outpath_check_groups(groups, npaths, oerr, sizeof oerr) != 0) fprintf(stderr, "%s\n", oerr), bad = 1;
  return bad ? 2 : 0;
}

int pipeline_load(pipe_opts *o, const char *const *paths, int npaths, pipe_cases *pc) {
  memset(pc, 0, sizeof *pc);
  if (npaths == 0) {
    if (default_cases(&pc->gl) != 0) {
      fprintf(stderr, "cartpend: no case files given and cases/paper/*.yaml not found\n");
      return 2;
    }
    pc->paper = 1;
    paths = (const char *const *)pc->gl.gl_pathv;
    npaths = (int)pc->gl.gl_pathc;
    if (!o->outdir_given) o->outdir = "out/paper";
  }
  pc->paths = paths;
  pc->npaths = npaths;
  if (!(pc->groups = calloc((size_t)npaths, sizeof(cp_group)))) return 2;
  char err[1024];
  int rc = load_all(paths, npaths, pc->groups, &pc->nrun);
  if (rc == 0 && case_check_options(pc->groups, npaths, o->formats, o->dpi, o->width_mm, o->backend, err, sizeof err) != 0) fprintf(stderr, "cartpend: %s\n", err), rc = 2; /* what run would refuse */
  if (rc == 0 && outpath_check_out(o->outdir, o->upto == STAGE_RUN || (o->upto == STAGE_CHECK && o->outdir_given), err, sizeof err) != 0) fprintf(stderr, "cartpend: %s\n", err), rc = 3; /* OUT can take the output */
  if (rc == 0 && o->upto == STAGE_CHECK) log_info("check", "%d case file(s), %d case(s): ok", npaths, pc->nrun);
  return rc;
}

void pipeline_cases_free(pipe_cases *pc) {
  for (int i = 0; pc->groups && i < pc->npaths; i++) group_free(&pc->groups[i]);
  free(pc->groups);
  pc->groups = NULL;
  if (pc->paper) globfree(&pc->gl);
  pc->paper = 0;
}
