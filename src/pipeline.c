/* pipeline.c: the stages in order, as a task graph on a small thread pool.
 *
 *   per case:   case_stages[]:  simulate -> analysis -> figures, then frames (a task of its own)
 *   per group:  group_stages[]: group figures -> report page -> study -> cache entry,
 *               as soon as the group's cases are done
 *   once:       index, then the report folder swapped in
 *
 * Only the order lives here; each stage is a function of its own module
 * (stages.c, figtypes.c, report/pages.c, study.c, cache_run.c) over the run
 * state of run.h; the tasks run on pool.h's workers, longest expected chain
 * first; a shard's run (shard.c) uses the same pool.
 * `cartpend run` builds everything in the report's staging folder beside OUT
 * (raw results under OUT/data/) and swaps it in at the end, so a failed or
 * interrupted run leaves the previous report untouched.  A group whose case
 * file, program and options are unchanged is reused from the previous report
 * (cache_run.h) instead of being recomputed. */
#include "pipeline.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cache_run.h"
#include "cores.h"
#include "figtypes.h"
#include "fs.h"
#include "log.h"
#include "outpath.h"
#include "pages.h"
#include "plot.h"
#include "run.h"
#include "shard.h"
#include "pool.h"
#include "study.h"
#include "trace.h"
#include "version.h"

/* ------------------------------------------------------------ the stage lists */

/* A stage of one case: runs when the command reaches `upto` and the case wants it. */
typedef struct {
  const char *name;       /* timing row and log tag */
  cp_stage upto;
  int (*wanted)(const cp_case *c);
  int (*run)(const pipe_opts *o, case_run *r);
} case_stage;

static int always(const cp_case *c) { return c != NULL; }
static int analysis_on(const cp_case *c) { return c->analysis.enabled; }
static int plot_on(const cp_case *c) { return c->plot.enabled; }
static int anim_on(const cp_case *c) { return c->anim.enabled; }

/* row i fills the timing slot i of run.h (RUN_T_*) */
static const case_stage case_stages[] = {
    {"simulate", STAGE_SIMULATE, always, stage_simulate},
    {"analysis", STAGE_ANALYSIS, analysis_on, stage_analysis},
    {"figures", STAGE_PLOT, plot_on, stage_case_figures},
    {"frames", STAGE_RENDER, anim_on, stage_frames},
};
_Static_assert(sizeof case_stages / sizeof case_stages[0] == RUN_NT, "one timing slot per case stage");

/* What a failing group stage means for the group. */
typedef enum {
  G_FAIL_GO_ON,   /* counted as a failure; the later stages still run (a page shows what there is) */
  G_FAIL_STOP,    /* counted as a failure; the later stages are skipped */
  G_WARN          /* a warning only */
} group_fail;

typedef struct {
  const char *name;
  cp_stage upto;
  int (*run)(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz);
  group_fail on_fail;
} group_stage;

static int group_figures(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz);
static int group_page(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz);
static int group_study(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz);

static const group_stage group_stages[] = {
    {"plot", STAGE_PLOT, group_figures, G_FAIL_GO_ON},
    {"report", STAGE_RUN, group_page, G_FAIL_STOP},
    {"study", STAGE_RUN, group_study, G_FAIL_GO_ON},
    {"cache", STAGE_RUN, stage_group_cache, G_WARN},
};

const char *pipeline_stage_name(int slot) { return case_stages[slot].name; }

int pipeline_stage_ran(const pipe_opts *o, int slot) { return o->upto >= case_stages[slot].upto; }

/* ------------------------------------------------------------ cases */

/* The case stages first..last-1 in order.  A case found in the result store
 * (cache_run.h) skips simulate and analysis; a fresh one is stored before
 * its figures.  A shard's case runs simulate and analysis in a private
 * folder of the store and is published there (shard.h).  The frames run as
 * a task of their own (first = RUN_T_FRAMES), after the others. */
static void run_case(const pipe_opts *o, case_run *r, int first, int last) {
  const int shard = o->shard_n > 0;
  int stored = r->stored;
  if (first == 0) {
    for (int s = 0; s < RUN_NT; s++) r->t[s] = -1;
    if (shard ? cache_case_private_dir(r) != 0 : fs_mkdirs(r->dir.s, r->err, sizeof r->err) != 0) goto failed;
    if (!shard) {
      trace_span ts;
      trace_begin(&ts, "store take", r->c->name);
      stored = r->stored = cache_case_take(r);
      trace_end(&ts);
    }
  } else if (r->failed) {
    return; /* said when it failed */
  }
  for (int s = first; s < last; s++) {
    const case_stage *st = &case_stages[s];
    if (o->upto < st->upto || !st->wanted(r->c) || (shard && s > RUN_T_ANALYSIS)) continue;
    if (stored && s <= RUN_T_ANALYSIS) continue; /* taken from the store */
    trace_span ts;
    if (!stored && s == RUN_T_FIGURES && r->store_new) {
      trace_begin(&ts, "store put", r->c->name);
      if (cache_case_put(r, 0) != 0) {
        log_warn("store", "%s: %s (the next run recomputes it)", r->c->name, r->err);
        r->err[0] = '\0';
      }
      trace_end(&ts);
    }
    double t0 = cp_now();
    r->t_wait = 0;
    trace_begin(&ts, st->name, r->c->name);
    int bad = st->run(o, r) != 0;
    trace_end(&ts);
    if (bad) goto failed;
    r->t[s] = cp_now() - t0 - r->t_wait;
  }
  if (shard && first == 0) {
    trace_span ts;
    trace_begin(&ts, "store put", r->c->name);
    int bad = cache_case_put(r, 1) != 0;
    trace_end(&ts);
    if (bad) goto failed;
  }
  return;
failed:
  r->failed = 1;
  if (shard) fs_remove_tree(str_cstr(&r->dir));
  else rmdir(str_cstr(&r->dir)); /* a case that failed before writing anything leaves no empty folder */
  log_error(shard ? "shard" : "run", "%s: %s", r->c->name, r->err);
}

/* ------------------------------------------------------------ the task graph
 *
 *   case:    simulate -> analysis -> figures     (any two at once)
 *   frames:  after its case                      (one at a time: GL)
 *   group:   after every task of its cases: group figures -> page -> study -> cache
 *
 * on the workers of pool.h, longest expected chain first.  A group's page
 * is written as soon as its cases are done, while other cases still compute;
 * only the index and the swap of the report folder wait for everything. */

typedef struct {
  const pipe_opts *o;
  cp_report *rep;
  case_run *r;          /* case and frames tasks */
  group_run *gr;        /* group task */
  int nfail;            /* group task: stages that failed */
} task_arg;

static void task_case(void *arg) {
  task_arg *a = arg;
  run_case(a->o, a->r, 0, RUN_T_FRAMES);
}

static void task_case_all(void *arg) {
  task_arg *a = arg;
  run_case(a->o, a->r, 0, RUN_NT);
}

static void task_frames(void *arg) {
  task_arg *a = arg;
  run_case(a->o, a->r, RUN_T_FRAMES, RUN_NT);
}

static void task_group(void *arg);

/* Expected seconds of a case's stages before the frames, and of its frames
 * (a rough model of the shipped cases' costs on one core: only the ratios
 * steer the order, so the fig10/fig12 cases with the exact response and the
 * sweeps start first). */
static double cost_case(const cp_case *c) {
  double samples = c->dtau > 0 ? (c->tau1 - c->tau0) / c->dtau : 1.0;
  double t = 0.01 + 2.5e-6 * samples;
  const cp_analysis_opts *an = &c->analysis;
  if (an->enabled) {
    t += 0.2;
    if (an->exact) t += 4e-3 * an->sigma1_points + (an->accuracy_slopes ? 0.1 : 0) + (an->wide ? 0.1 : 0);
    if (an->sweeps) t += 2.5e-6 * 2.0 * an->sweep_points * samples;
  }
  if (c->plot.enabled) t += 0.2;
  return t;
}

static double cost_frames(const cp_case *c) {
  const cp_anim_opts *a = &c->anim;
  double n = a->fps > 0 && a->t_end > a->t_start ? (a->t_end - a->t_start) * a->fps + 1 : 0;
  if (!case_sel_has(a->cases, c->index, c->ngroup)) n = 0;
  return 0.05 + 5e-3 * n * (double)a->width * (double)a->height / (640.0 * 360.0);
}

/* Fill the tasks of cases runs[0..n-1] into t/args from index *nt on; their
 * last task unblocks task `then` (-1: none).  Returns the number added. */
static int add_case_tasks(const pipe_opts *o, cp_report *rep, case_run **runs, int n, int then, pool_task *t,
                          task_arg *args, int *nt) {
  int added = 0;
  for (int i = 0; i < n; i++) {
    case_run *r = runs[i];
    /* frames that draw nothing (options checked only) stay in the case's task */
    int frames = o->shard_n == 0 && o->upto >= case_stages[RUN_T_FRAMES].upto &&
                 case_stages[RUN_T_FRAMES].wanted(r->c) && stage_frames_renders(o, r->c);
    int k = (*nt)++;
    args[k] = (task_arg){o, rep, r, NULL, 0};
    t[k] = (pool_task){frames ? task_case : task_case_all, &args[k], cost_case(r->c), 0, then, 0, 0, 0};
    added++;
    if (frames) {
      int f = (*nt)++;
      t[k].then = f;
      args[f] = args[k];
      t[f] = (pool_task){task_frames, &args[f], cost_frames(r->c), 1, then, 0, 0, 0};
      added++;
    }
  }
  return added;
}

void pipeline_run_cases(const pipe_opts *o, case_run **runs, int nrun) {
  pool_task *t = calloc((size_t)(2 * nrun + 1), sizeof *t);
  task_arg *args = calloc((size_t)(2 * nrun + 1), sizeof *args);
  int nt = 0;
  if (!t || !args) {
    /* no memory for the graph: the cases one after the other, here */
    for (int i = 0; i < nrun; i++) run_case(o, runs[i], 0, RUN_NT);
  } else {
    add_case_tasks(o, NULL, runs, nrun, -1, t, args, &nt);
    pool_run(t, nt, o->jobs);
  }
  free(t);
  free(args);
}

/* ------------------------------------------------------------ groups */

static int group_figures(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz) {
  (void)rep;
  return stage_group_figures(o, gr, err, errsz);
}

static int group_page(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz) {
  if (pages_write_group(o, rep, gr, err, errsz) == 0) return 0;
  /* the index still lists the group, as failed */
  char e2[512];
  if (report_add_failed(rep, gr->g->name, gr->g->cases[0].title, err, e2, sizeof e2) != 0)
    log_error("report", "%s", e2);
  return -1;
}

/* A study's study.csv and table pages, in the group's page folder. */
static int group_study(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz) {
  (void)o;
  cp_str dir = {0};
  if (str_path(&dir, report_staging_dir(rep), gr->g->name) != 0) {
    cp_errf(err, errsz, "study: out of memory");
    return -1;
  }
  int rc = study_write_table(gr, dir.s, 500, err, errsz);
  str_free(&dir);
  return rc < 0 ? -1 : 0;
}

/* The group stages in order, on a worker once every task of its cases is done. */
static void task_group(void *arg) {
  task_arg *a = arg;
  group_run *gr = a->gr;
  char err[1024];
  for (size_t s = 0; s < sizeof group_stages / sizeof group_stages[0]; s++) {
    const group_stage *st = &group_stages[s];
    if (a->o->upto < st->upto) continue;
    trace_span ts;
    trace_begin(&ts, st->name, gr->g->name);
    int bad = st->run(a->o, a->rep, gr, err, sizeof err) != 0;
    trace_end(&ts);
    if (!bad) continue;
    if (st->on_fail == G_WARN) {
      log_warn(st->name, "%s: %s", gr->g->name, err);
      continue;
    }
    log_error(st->name, "%s: %s", gr->g->name, err);
    gr->failed = 1;
    a->nfail++;
    if (st->on_fail == G_FAIL_STOP) break;
  }
}

/* Expected seconds of a group's stages: its figures, when drawn. */
static double cost_group(const cp_group *g) { return g->ncase > 0 && g->cases[0].plot.enabled ? 0.8 : 0.05; }

/* Every case of the groups not reused and every group stage, on the pool;
 * the index lists the pages in the order of the case files whatever order
 * they were written in.  Returns the failures: cases and group stages;
 * -1 when out of memory before anything ran. */
static int run_all(const pipe_opts *o, cp_report *rep, group_run *grs, int ngroup, int nrun) {
  pool_task *t = calloc((size_t)(2 * nrun + ngroup + 1), sizeof *t);
  task_arg *args = calloc((size_t)(2 * nrun + ngroup + 1), sizeof *args);
  const char **names = calloc((size_t)ngroup + 1, sizeof *names);
  case_run **cases = calloc((size_t)nrun + 1, sizeof *cases);
  int nt = 0, nfail = -1;
  if (!t || !args || !names || !cases) goto done;
  for (int i = 0; i < ngroup; i++) {
    group_run *gr = &grs[i];
    names[i] = gr->g->name;
    if (gr->reused) continue;
    int g = nt++;
    args[g] = (task_arg){o, rep, NULL, gr, 0};
    t[g] = (pool_task){task_group, &args[g], cost_group(gr->g), 0, -1, 0, 0, 0};
    for (int k = 0; k < gr->g->ncase; k++) cases[k] = &gr->runs[k];
    add_case_tasks(o, rep, cases, gr->g->ncase, g, t, args, &nt);
  }
  pool_run(t, nt, o->jobs);
  if (rep) report_order(rep, names, ngroup);
  nfail = 0;
  for (int i = 0; i < nt; i++)
    if (t[i].run == task_group) {
      nfail += args[i].nfail;
      for (int k = 0; k < args[i].gr->g->ncase; k++) nfail += args[i].gr->runs[k].failed;
    }
done:
  free(t);
  free(args);
  free(names);
  free(cases);
  return nfail;
}

/* The reuse check of one group (cache_run.h). */
static void task_reuse(void *arg) {
  task_arg *a = arg;
  trace_span ts;
  trace_begin(&ts, "reuse check", a->gr->g->name);
  a->gr->reused = cache_group_reuse(a->o, a->rep, a->gr);
  trace_end(&ts);
}

/* Which groups are unchanged since the previous report, their checks side by
 * side on the pool: each verifies and links its files (a warm run is little
 * else).  Sets gr->reused. */
static void reuse_groups(const pipe_opts *o, cp_report *rep, group_run *grs, int ngroup) {
  pool_task *t = calloc((size_t)ngroup + 1, sizeof *t);
  task_arg *args = calloc((size_t)ngroup + 1, sizeof *args);
  for (int i = 0; i < ngroup; i++) {
    if (t && args) {
      args[i] = (task_arg){o, rep, NULL, &grs[i], 0};
      t[i] = (pool_task){task_reuse, &args[i], (double)grs[i].g->ncase, 0, -1, 0, 0, 0};
    } else {
      grs[i].reused = cache_group_reuse(o, rep, &grs[i]); /* no memory for tasks: one after the other */
    }
  }
  if (t && args) pool_run(t, ngroup, o->jobs);
  free(t);
  free(args);
}

/* ------------------------------------------------------------ main */

/* Stage totals over every case and group (the index, the last log line). */
static void stage_totals(const pipe_opts *o, const case_run *runs, int nrun, const group_run *grs, int ngroup,
                         report_timing tot[RUN_NT]) {
  for (int s = 0; s < RUN_NT; s++) {
    tot[s] = (report_timing){case_stages[s].name, pipeline_stage_ran(o, s) ? 0 : -1, 0};
    for (int i = 0; i < nrun && tot[s].seconds >= 0; i++) tot[s].seconds += fmax(runs[i].t[s], 0);
  }
  for (int i = 0; i < ngroup && tot[RUN_T_FIGURES].seconds >= 0; i++) tot[RUN_T_FIGURES].seconds += grs[i].t_figs;
}

int pipeline_main(pipe_opts *o, const char *const *paths, int npaths) {
  /* load everything first: one bad file means nothing is written (cli.c) */
  pipe_cases pc;
  int rc = pipeline_load(o, paths, npaths, &pc), nrun = pc.nrun, used_glob = pc.paper;
  npaths = pc.npaths;
  cp_group *groups = pc.groups;
  group_run *grs = calloc((size_t)npaths + 1, sizeof(group_run));
  case_run *runs = NULL;
  cp_report *rep = NULL;
  cp_str base = {0};
  char err[1024];
  if (!grs) rc = 2;
  if (rc != 0 || o->upto == STAGE_CHECK) goto done;
  for (int i = 0; i < npaths; i++)
    for (int k = 0; k < groups[i].ncase; k++)
      for (int w = 0; w < groups[i].cases[k].nwarn; w++)
        log_warn("case", "%s: %s", groups[i].cases[k].name, groups[i].cases[k].warn[w]);

  double t0 = cp_now();
  /* the timeline (CARTPEND_TRACE=FILE): written at the end, whatever the outcome */
  if (trace_start(getenv("CARTPEND_TRACE"), o->jobs, err, sizeof err) != 0) {
    fprintf(stderr, "cartpend: CARTPEND_TRACE: %s\n", err);
    rc = 3;
    goto done;
  }
  cores_init(o->jobs); /* -j N: the cores the workers and their helper threads share (cores.h) */
  if (o->shard_n > 0) {
    rc = shard_run(o, groups, npaths, nrun);
    goto done;
  }
  if (o->upto == STAGE_RUN) {
    /* two runs on one OUT: the second waits, so each swaps in a whole report */
    if (fs_lock_beside(o->outdir, err, sizeof err) == 0) rep = report_begin(o->outdir, NULL, err, sizeof err);
    /* first the theory document every page cites: without it there is no report */
    trace_span ts;
    trace_begin(&ts, "theory", NULL);
    int bad = !rep || report_write_theory(rep, NULL, err, sizeof err) != 0;
    trace_end(&ts);
    if (bad) {
      fprintf(stderr, "cartpend: %s\n", err);
      rc = 3;
      goto done;
    }
  }
  runs = calloc((size_t)nrun + 1, sizeof(case_run));
  if (!runs || str_add(&base, rep ? report_staging_dir(rep) : o->outdir) != 0 ||
      (rep && str_add(&base, "/data") != 0) ||
      fs_confine(rep ? report_staging_dir(rep) : o->outdir) != 0) { /* no write through a link inside OUT */
    rc = 2;
    goto done;
  }

  /* reused groups are linked in; the rest computed on the workers */
  int n = 0, nreused = 0, nqueued = 0;
  trace_span tset;
  trace_begin(&tset, "setup", NULL); /* folders and result-store keys of every case */
  for (int i = 0; i < npaths; i++) {
    group_run *gr = &grs[i];
    gr->g = &groups[i];
    gr->runs = runs + n;
    int nomem = str_addf(&gr->dir, "%s/%s/figures", base.s, groups[i].name) != 0;
    for (int k = 0; k < groups[i].ncase; k++, n++) {
      case_run *r = &runs[n];
      r->c = &groups[i].cases[k];
      r->first_in_group = k == 0;
      nomem |= str_path(&r->dir, base.s, r->c->outdir) != 0;
      if (rep) {
        /* per-case results: a shard's or the previous report's, when current */
        cache_case_setup(r, &groups[i], o->force ? NULL : o->outdir, report_staging_dir(rep));
      }
    }
    if (nomem) {
      trace_end(&tset);
      rc = 2;
      goto done;
    }
  }
  trace_end(&tset);
  if (rep && !o->force) reuse_groups(o, rep, grs, npaths);
  for (int i = 0; i < npaths; i++) {
    if (grs[i].reused) {
      nreused += groups[i].ncase;
      log_info("cache", "%s: unchanged, reusing %d case(s)", groups[i].name, groups[i].ncase);
    } else {
      nqueued += groups[i].ncase;
    }
  }
  int nfail = run_all(o, rep, grs, npaths, nqueued);
  if (nfail < 0) {
    rc = 2;
    goto done;
  }

  report_timing tot[RUN_NT];
  stage_totals(o, runs, nrun, grs, npaths, tot);
  if (rep) {
    report_summary s = {
        .title = used_glob ? "cartpend — the paper's figures reproduced" : NULL,
        .intro = used_glob ? "Each page reproduces figures of “Resonance in the Cart-Pendulum System — An Asymptotic "
                             "Approach” from the case files in cases/paper/, with the values the paper leaves out "
                             "stated, and puts the paper's asymptotic answers beside the exact numerical ones."
                           : NULL,
        .ncases = nrun,
        .nreused = nreused,
        .seconds = cp_now() - t0,
        .timings = tot,
        .ntiming = RUN_NT,
    };
    trace_span ts;
    trace_begin(&ts, "index + commit", NULL);
    int bad = report_write_index(rep, &s, err, sizeof err) != 0 || report_commit(rep, err, sizeof err) != 0;
    trace_end(&ts);
    if (bad) {
      log_error("report", "%s", err);
      rc = 3;
      goto done;
    }
  }
  log_info("run", "stage totals (summed over workers): simulate %.2f s, analysis %.2f s, figures %.2f s, frames %.2f s",
           fmax(tot[RUN_T_SIMULATE].seconds, 0), fmax(tot[RUN_T_ANALYSIS].seconds, 0),
           fmax(tot[RUN_T_FIGURES].seconds, 0), fmax(tot[RUN_T_FRAMES].seconds, 0));
  int nstored = 0;
  for (int i = 0; i < nrun; i++) nstored += runs[i].stored;
  log_info("run", "%d case(s): %d computed, %d from the result store, %d reused, %d failed; %.2f s; output in %s",
           nrun, nrun - nreused - nstored, nstored, nreused, nfail, cp_now() - t0, o->outdir);
  if (rep) log_info("run", "report: %s/index.html", o->outdir);
  /* a file that could not be written is exit 3, whichever command (README) */
  rc = fs_output_failed(NULL, 0) ? 3 : nfail ? 1 : 0;

done:
  if (trace_finish(NULL, err, sizeof err) != 0) {
    fprintf(stderr, "cartpend: CARTPEND_TRACE: %s\n", err);
    if (rc == 0) rc = 3;
  }
  report_destroy(rep);
  for (int i = 0; runs && i < nrun; i++) {
    traj_free(&runs[i].traj);
    analysis_result_free(&runs[i].an);
    fig_list_free(&runs[i].figs);
    str_free(&runs[i].dir);
  }
  for (int i = 0; grs && i < npaths; i++) {
    fig_list_free(&grs[i].figs);
    str_free(&grs[i].dir);
  }
  free(runs);
  free(grs);
  str_free(&base);
  pipeline_cases_free(&pc);
  pl_shutdown();
  return rc;
}
