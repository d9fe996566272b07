/* pipeline.c: the stages in order, cases in parallel on a small thread pool.
 *
 *   per case (worker threads):  case_stages[]:  simulate -> analysis -> figures -> frames
 *   per group (main thread):    group_stages[]: group figures -> report page -> cache entry
 *   once:                       index, then the report folder swapped in
 *
 * Only the order lives here; each stage is a function of its own module
 * (stages.c, figtypes.c, report/pages.c, study.c, cache_run.c) over the run
 * state of run.h; a shard's run (shard.c) uses the same pool.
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
#include "figtypes.h"
#include "fs.h"
#include "log.h"
#include "outpath.h"
#include "pages.h"
#include "plot.h"
#include "run.h"
#include "shard.h"
#include "study.h"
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

/* ------------------------------------------------------------ cases: the pool */

/* The case stages in order.  A case found in the result store (cache_run.h)
 * skips simulate and analysis; a fresh one is stored before its figures.
 * A shard's case runs simulate and analysis in a private folder of the
 * store and is published there (shard.h). */
static void run_case(const pipe_opts *o, case_run *r) {
  const int shard = o->shard_n > 0;
  int stored = 0;
  for (int s = 0; s < RUN_NT; s++) r->t[s] = -1;
  if (shard ? cache_case_private_dir(r) != 0 : fs_mkdirs(r->dir.s, r->err, sizeof r->err) != 0) goto failed;
  if (!shard) stored = r->stored = cache_case_take(r);
  for (int s = 0; s < RUN_NT; s++) {
    const case_stage *st = &case_stages[s];
    if (o->upto < st->upto || !st->wanted(r->c) || (shard && s > RUN_T_ANALYSIS)) continue;
    if (stored && s <= RUN_T_ANALYSIS) continue; /* taken from the store */
    if (!stored && s == RUN_T_FIGURES && r->store_new && cache_case_put(r, 0) != 0) {
      log_warn("store", "%s: %s (the next run recomputes it)", r->c->name, r->err);
      r->err[0] = '\0';
    }
    double t0 = cp_now();
    r->t_wait = 0;
    if (st->run(o, r) != 0) goto failed;
    r->t[s] = cp_now() - t0 - r->t_wait;
  }
  if (shard && cache_case_put(r, 1) != 0) goto failed;
  return;
failed:
  r->failed = 1;
  if (shard) fs_remove_tree(str_cstr(&r->dir));
  else rmdir(str_cstr(&r->dir)); /* a case that failed before writing anything leaves no empty folder */
  log_error(shard ? "shard" : "run", "%s: %s", r->c->name, r->err);
}

typedef struct {
  const pipe_opts *o;
  case_run **runs;        /* the cases to compute */
  int nrun;
  atomic_int next;
} pool;

static void *worker(void *arg) {
  pool *p = arg;
  for (;;) {
    int i = atomic_fetch_add(&p->next, 1);
    if (i >= p->nrun) break;
    run_case(p->o, p->runs[i]);
  }
  return NULL;
}

void pipeline_run_cases(const pipe_opts *o, case_run **runs, int nrun) {
  pool p = {o, runs, nrun, 0};
  int nthreads = o->jobs < nrun ? o->jobs : nrun;
  pthread_t *th = calloc((size_t)(nthreads > 0 ? nthreads : 1), sizeof *th);
  int started = 0;
  for (int i = 0; th && i < nthreads; i++) {
    if (pthread_create(&th[i], NULL, worker, &p) != 0) break;
    started++;
  }
  if (started == 0) worker(&p); /* no threads to be had: this one does it all */
  for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
  free(th);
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
  case_run *runs = NULL, **queue = NULL;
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
  if (o->shard_n > 0) {
    rc = shard_run(o, groups, npaths, nrun);
    goto done;
  }
  if (o->upto == STAGE_RUN) {
    /* two runs on one OUT: the second waits, so each swaps in a whole report */
    if (fs_lock_beside(o->outdir, err, sizeof err) == 0) rep = report_begin(o->outdir, NULL, err, sizeof err);
    /* first the theory document every page cites: without it there is no report */
    if (!rep || report_write_theory(rep, NULL, err, sizeof err) != 0) {
      fprintf(stderr, "cartpend: %s\n", err);
      rc = 3;
      goto done;
    }
  }
  runs = calloc((size_t)nrun + 1, sizeof(case_run));
  queue = calloc((size_t)nrun + 1, sizeof(case_run *));
  if (!runs || !queue || str_add(&base, rep ? report_staging_dir(rep) : o->outdir) != 0 ||
      (rep && str_add(&base, "/data") != 0) ||
      fs_confine(rep ? report_staging_dir(rep) : o->outdir) != 0) { /* no write through a link inside OUT */
    rc = 2;
    goto done;
  }

  /* reused groups are linked in; the rest queued for the workers */
  int n = 0, nreused = 0, nqueued = 0;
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
      rc = 2;
      goto done;
    }
    gr->reused = rep && !o->force && cache_group_reuse(o, rep, gr);
    if (gr->reused) {
      nreused += groups[i].ncase;
      log_info("cache", "%s: unchanged, reusing %d case(s)", groups[i].name, groups[i].ncase);
    } else {
      for (int k = 0; k < groups[i].ncase; k++) queue[nqueued++] = &gr->runs[k];
    }
  }
  pipeline_run_cases(o, queue, nqueued);

  /* the group stages, group by group */
  int nfail = 0;
  for (int i = 0; i < npaths; i++) {
    group_run *gr = &grs[i];
    if (gr->reused) continue;
    for (int k = 0; k < gr->g->ncase; k++) nfail += gr->runs[k].failed;
    for (size_t s = 0; s < sizeof group_stages / sizeof group_stages[0]; s++) {
      const group_stage *st = &group_stages[s];
      if (o->upto < st->upto || st->run(o, rep, gr, err, sizeof err) == 0) continue;
      if (st->on_fail == G_WARN) {
        log_warn(st->name, "%s: %s", gr->g->name, err);
        continue;
      }
      log_error(st->name, "%s: %s", gr->g->name, err);
      gr->failed = 1;
      nfail++;
      if (st->on_fail == G_FAIL_STOP) break;
    }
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
    if (report_write_index(rep, &s, err, sizeof err) != 0 || report_commit(rep, err, sizeof err) != 0) {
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
  free(queue);
  free(grs);
  str_free(&base);
  pipeline_cases_free(&pc);
  pl_shutdown();
  return rc;
}
