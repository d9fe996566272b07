/* pipeline.c: the stages in order, cases in parallel on a small thread pool. */
#include "pipeline.h"

#include <glob.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fs.h"
#include "log.h"
#include "meta.h"
#include "sim.h"
#include "version.h"

/* Mutable run state of one case (the case itself stays read-only). */
typedef struct {
  const cp_case *c;
  char dir[1200];         /* OUT/<outdir> */
  int failed;
  char err[1024];
  cp_traj traj;
  cp_sim_stats st;
  double t_sim;           /* seconds per stage */
} case_run;

typedef struct {
  const pipe_opts *o;
  case_run *runs;
  int nrun;
  atomic_int next;
} pool;

void pipeline_defaults(pipe_opts *o) {
  memset(o, 0, sizeof *o);
  o->upto = STAGE_RUN;
  snprintf(o->outdir, sizeof o->outdir, "out");
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  o->jobs = n > 0 ? (int)n : 1;
}

int pipeline_set_command(pipe_opts *o, const char *w) {
  static const struct { const char *word; cp_stage s; } T[] = {
      {"check", STAGE_CHECK}, {"simulate", STAGE_SIMULATE}, {"analyse", STAGE_ANALYSE}, {"analyze", STAGE_ANALYSE},
      {"plot", STAGE_PLOT},   {"render", STAGE_RENDER},     {"run", STAGE_RUN},
  };
  for (size_t i = 0; i < sizeof T / sizeof T[0]; i++)
    if (!strcmp(T[i].word, w)) {
      o->upto = T[i].s;
      return 0;
    }
  return -1;
}

/* simulate: trajectory.csv + meta.json */
static int stage_simulate(case_run *r) {
  double t0 = cp_now();
  if (sim_trajectory(r->c, &r->traj, &r->st, r->err, sizeof r->err) != 0) return -1;
  char path[1400];
  fs_join(path, sizeof path, r->dir, "trajectory.csv");
  if (sim_write_csv(r->c, &r->traj, path, r->err, sizeof r->err) != 0) return -1;
  fs_join(path, sizeof path, r->dir, "meta.json");
  if (meta_write(r->c, &r->st, path, r->err, sizeof r->err) != 0) return -1;
  r->t_sim = cp_now() - t0;
  log_info("sim", "%s: %zu samples, %ld steps, %ld rhs evals (%.0f per unit tau), %.3f s", r->c->name, r->traj.n,
           r->st.nsteps, r->st.nrhs, (double)r->st.nrhs / (r->c->tau1 - r->c->tau0), r->st.seconds);
  return 0;
}

static void run_case(const pipe_opts *o, case_run *r) {
  if (fs_mkdirs(r->dir, r->err, sizeof r->err) != 0) goto failed;
  if (o->upto >= STAGE_SIMULATE && stage_simulate(r) != 0) goto failed;
  return;
failed:
  r->failed = 1;
  log_error("run", "%s: %s", r->c->name, r->err);
}

static void *worker(void *arg) {
  pool *p = arg;
  for (;;) {
    int i = atomic_fetch_add(&p->next, 1);
    if (i >= p->nrun) break;
    run_case(p->o, &p->runs[i]);
  }
  return NULL;
}

/* The shipped paper cases, found beside the working directory or the source tree. */
static int default_cases(glob_t *g) {
  if (glob("cases/paper/*.yaml", 0, NULL, g) == 0) return 0;
  globfree(g);
  if (glob(CP_SOURCE_DIR "/cases/paper/*.yaml", 0, NULL, g) == 0) return 0;
  globfree(g);
  return -1;
}

int pipeline_main(pipe_opts *o, const char *const *paths, int npaths) {
  glob_t gl;
  int used_glob = 0, rc = 0;
  if (npaths == 0) {
    if (default_cases(&gl) != 0) {
      fprintf(stderr, "cartpend: no case files given and cases/paper/*.yaml not found\n");
      return 2;
    }
    used_glob = 1;
    paths = (const char *const *)gl.gl_pathv;
    npaths = (int)gl.gl_pathc;
    if (!o->outdir_given) snprintf(o->outdir, sizeof o->outdir, "out/paper");
  }

  /* load everything first: one bad file means nothing is written */
  cp_group *groups = calloc((size_t)npaths, sizeof(cp_group));
  if (!groups) return 2;
  int nrun = 0, bad = 0;
  for (int i = 0; i < npaths; i++) {
    char err[1024];
    if (case_load(paths[i], &groups[i], err, sizeof err) != 0) {
      fprintf(stderr, "%s\n", err);
      bad = 1;
      continue;
    }
    nrun += groups[i].ncase;
  }
  /* case names must be unique: each owns a folder */
  for (int i = 0; i < npaths && !bad; i++)
    for (int a = 0; a < groups[i].ncase; a++)
      for (int j = i; j < npaths; j++)
        for (int b = (j == i ? a + 1 : 0); b < groups[j].ncase; b++)
          if (!strcmp(groups[i].cases[a].outdir, groups[j].cases[b].outdir)) {
            fprintf(stderr, "%s: case '%s' has the same output folder as a case in %s\n", paths[j],
                    groups[j].cases[b].name, paths[i]);
            bad = 1;
          }
  if (bad || o->upto == STAGE_CHECK) {
    if (!bad) log_info("check", "%d case file(s), %d case(s): ok", npaths, nrun);
    rc = bad ? 2 : 0;
    goto done;
  }
  for (int i = 0; i < npaths; i++)
    for (int k = 0; k < groups[i].ncase; k++)
      for (int w = 0; w < groups[i].cases[k].nwarn; w++)
        log_warn("case", "%s: %s", groups[i].cases[k].name, groups[i].cases[k].warn[w]);

  case_run *runs = calloc((size_t)nrun, sizeof(case_run));
  if (!runs) {
    rc = 2;
    goto done;
  }
  int n = 0;
  for (int i = 0; i < npaths; i++)
    for (int k = 0; k < groups[i].ncase; k++, n++) {
      runs[n].c = &groups[i].cases[k];
      if (fs_join(runs[n].dir, sizeof runs[n].dir, o->outdir, runs[n].c->outdir) != 0) {
        fprintf(stderr, "%s: output path too long\n", paths[i]);
        rc = 2;
        free(runs);
        goto done;
      }
    }

  double t0 = cp_now();
  pool p = {o, runs, nrun, 0};
  int nthreads = o->jobs < nrun ? o->jobs : nrun;
  pthread_t th[256];
  int started = 0;
  for (int i = 0; i < nthreads; i++) {
    if (pthread_create(&th[i], NULL, worker, &p) != 0) break;
    started++;
  }
  if (started == 0) worker(&p);
  for (int i = 0; i < started; i++) pthread_join(th[i], NULL);

  int nfail = 0;
  for (int i = 0; i < nrun; i++) nfail += runs[i].failed;
  log_info("run", "%d case(s), %d failed, %.2f s, output in %s", nrun, nfail, cp_now() - t0, o->outdir);
  rc = nfail ? 1 : 0;
  for (int i = 0; i < nrun; i++) traj_free(&runs[i].traj);
  free(runs);

done:
  for (int i = 0; i < npaths; i++) group_free(&groups[i]);
  free(groups);
  if (used_glob) globfree(&gl);
  return rc;
}
