/* pipeline.c: the stages in order, cases in parallel on a small thread pool.
 *
 *   per case (worker threads):  simulate -> analyse -> frames -> MMS figure
 *   per group (main thread):    group figures -> report page
 *   once:                       index, then the report folder swapped in
 *
 * `cartpend run` builds everything in the report's staging folder beside OUT
 * (raw results under OUT/data/) and swaps it in at the end, so a failed or
 * interrupted run leaves the previous report untouched.  A group whose case
 * file, program version and options are unchanged is reused from the
 * previous report by hard links instead of being recomputed. */
#include "pipeline.h"

#include <glob.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "analyse.h"
#include "anim.h"
#include "figures.h"
#include "fs.h"
#include "log.h"
#include "meta.h"
#include "plot.h"
#include "report.h"
#include "report_params.h"
#include "results.h"
#include "shard.h"
#include "sim.h"
#include "version.h"

#define MAX_FIGS 12

/* A figure a stage made (base path without extension). */
typedef struct {
  char base[1300];
  char title[256];
  char caption[3200];
} fig_made;

/* Mutable run state of one case (the case itself stays read-only). */
typedef struct {
  const cp_case *c;
  int first_in_group;     /* renders the group's animation */
  char dir[1200];         /* where this case's files go */
  int failed;
  char err[1024];
  cp_traj traj;
  cp_sim_stats st;
  cp_analysis_result an;
  int have_an;
  long nframes;           /* frames written (0: none) */
  int have_mp4;           /* animation.mp4 made (ffmpeg installed) */
  cp_anim_stats anst;
  int have_still;
  fig_made fig_cmp;       /* MMS vs exact, when made */
  int have_cmp;
  double t_sim, t_an, t_frames, t_figs; /* seconds per stage, < 0: not run */
  char key[65];           /* result store key (results.h) */
  const char *store_old;  /* root whose .results may hold this case (OUT), or NULL */
  const char *store_new;  /* root whose .results receives it (the staging folder, or OUT for a shard) */
} case_run;

typedef struct {
  const pipe_opts *o;
  case_run **runs;        /* the cases to compute */
  int nrun;
  atomic_int next;
} pool;

/* GL contexts and llvmpipe's threads: one animation at a time */
static pthread_mutex_t render_lock = PTHREAD_MUTEX_INITIALIZER;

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

static int fig_options(const pipe_opts *o, const cp_case *c, fig_opts *fo, char *err, size_t errsz) {
  fig_opts_default(fo);
  return fig_opts_from(o->formats[0] ? o->formats : c->plot.formats, o->width_mm > 0 ? o->width_mm : c->plot.width_mm,
                       o->width_mm > 0 ? 0.0 : c->plot.height_mm,
                       c->plot.font_pt, o->dpi > 0 ? o->dpi : c->plot.dpi, fo, err, errsz);
}

/* Pango markup needs &, <, > escaped in labels taken from case files. */
static void markup_escape(char *out, size_t n, const char *s) {
  size_t k = 0;
  for (; *s && k + 6 < n; s++) {
    const char *rep = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;" : NULL;
    if (rep) {
      size_t l = strlen(rep);
      memcpy(out + k, rep, l);
      k += l;
    } else {
      out[k++] = *s;
    }
  }
  out[k] = '\0';
}

/* ------------------------------------------------------------ case stages */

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

/* analyse: asymptotics, slow flows, steady states, exact response */
static int stage_analyse(case_run *r) {
  double t0 = cp_now();
  if (analyse_case(r->c, &r->traj, r->dir, &r->an, r->err, sizeof r->err) != 0) return -1;
  r->have_an = 1;
  r->t_an = cp_now() - t0;
  log_info("analyse", "%s: branches (34) %d, corrected %d, exact %d; %.2f s", r->c->name,
           r->an.method[AN_PAPER34].nbranch, r->an.method[AN_CORRECTED].nbranch,
           r->an.have_exact ? r->an.method[AN_EXACT].nbranch : 0, r->t_an);
  return 0;
}

/* The picture's state at the times tau[] (n of them), from CVODE's dense output. */
static int frame_states(case_run *r, const double *tau, long n, cp_frame *fr) {
  const cp_case *c = r->c;
  double *y = malloc(sizeof(double) * 4 * (size_t)n);
  if (!y) {
    snprintf(r->err, sizeof r->err, "frames: out of memory");
    return -1;
  }
  if (sim_run(c, tau, (size_t)n, y, NULL, r->err, sizeof r->err) != 0) {
    free(y);
    return -1;
  }
  /* physical cases in metres and newtons; dimensionless ones with l = 1 */
  double l = c->physical ? c->phys.l : 1.0;
  double F = c->physical ? c->phys.F : c->par.f;
  for (long i = 0; i < n; i++) {
    double t = tau[i];
    fr[i].X_m = y[4 * i] * l;
    fr[i].xi = y[4 * i];
    fr[i].theta = y[4 * i + 2];
    fr[i].force_N = F * cos(c->par.p * t);
    fr[i].force_max_N = fabs(F);
    fr[i].tau = t;
    fr[i].t_s = c->physical ? t / c->phys.omega1 : t;
    fr[i].label = c->label;
  }
  free(y);
  return 0;
}

/* frames: the group's animation (first case only) and the still */
static int stage_frames(const pipe_opts *o, case_run *r) {
  const cp_case *c = r->c;
  const cp_anim_opts *ao = &c->anim;
  cp_anim_opts a = *ao;
  if (o->backend[0]) snprintf(a.backend, sizeof a.backend, "%s", o->backend);
  if (!a.time_in_tau && !c->physical) {
    snprintf(r->err, sizeof r->err, "animation: time_unit 'seconds' needs physical parameters (use 'tau')");
    return -1;
  }
  double w1 = c->physical ? c->phys.omega1 : 1.0;
  double unit = a.time_in_tau ? 1.0 : w1; /* tau per window unit */
  cp_scene scene;
  render_scene_defaults(&scene, c->physical ? c->phys.l : 1.0);
  scene.x_scale = a.x_scale;
  int rc = -1;
  cp_frame *fr = NULL;
  double *tau = NULL;
  pthread_mutex_lock(&render_lock);
  double t0 = cp_now(); /* not counting the wait for another case's frames */
  if (r->first_in_group && !o->no_frames) {
    long n = anim_frame_count(&a, c->tau0 / unit, c->tau1 / unit, r->err, sizeof r->err);
    if (n < 0) goto done;
    char fdir[1300];
    fs_join(fdir, sizeof fdir, r->dir, "frames");
    if (anim_check(&a, n, r->dir, r->err, sizeof r->err) != 0) goto done;
    fr = calloc((size_t)n, sizeof *fr);
    tau = malloc(sizeof(double) * (size_t)n);
    if (!fr || !tau) {
      snprintf(r->err, sizeof r->err, "frames: out of memory for %ld frames", n);
      goto done;
    }
    for (long i = 0; i < n; i++) tau[i] = fmin(anim_frame_time(&a, i) * unit, c->tau1);
    if (frame_states(r, tau, n, fr) != 0) goto done;
    if (anim_write_frames(&a, &scene, fr, n, fdir, &r->anst, r->err, sizeof r->err) != 0) goto done;
    r->nframes = n;
    /* a video as well where ffmpeg is installed (never required) */
    char mp4[1300], verr[512];
    fs_join(mp4, sizeof mp4, r->dir, "animation.mp4");
    int v = anim_make_video(fdir, a.fps, mp4, verr, sizeof verr);
    if (v == 0)
      r->have_mp4 = 1;
    else if (v < 0)
      log_warn("render", "%s: %s", c->name, verr);
    else
      log_debug("render", "%s: %s", c->name, verr);
  }
  if (a.still_at >= 0) {
    cp_frame f1;
    double ts = a.still_at * unit;
    if (ts < c->tau0 || ts > c->tau1) {
      snprintf(r->err, sizeof r->err, "animation: still_at = %g lies outside the simulated range", a.still_at);
      goto done;
    }
    if (frame_states(r, &ts, 1, &f1) != 0) goto done;
    char path[1300];
    fs_join(path, sizeof path, r->dir, "still.png");
    /* a figure: parts labelled as in the paper's Fig. 1, no running numbers */
    if (anim_write_labelled_still(&a, &scene, &f1, path, r->err, sizeof r->err) != 0) goto done;
    r->have_still = 1;
  }
  rc = 0;
done:
  pthread_mutex_unlock(&render_lock);
  free(fr);
  free(tau);
  r->t_frames = cp_now() - t0;
  return rc;
}

/* the per-case figure: MMS reconstruction against the integration */
static int stage_case_figures(const pipe_opts *o, case_run *r) {
  double t0 = cp_now();
  if (!r->have_an || r->an.n_mms == 0 || r->an.n_mms != r->traj.n) return 0;
  fig_opts fo;
  if (fig_options(o, r->c, &fo, r->err, sizeof r->err) != 0) return -1;
  size_t n = r->traj.n;
  double *xi = malloc(sizeof(double) * n), *th = malloc(sizeof(double) * n);
  if (!xi || !th) {
    free(xi);
    free(th);
    snprintf(r->err, sizeof r->err, "figures: out of memory");
    return -1;
  }
  for (size_t i = 0; i < n; i++) xi[i] = r->traj.y[4 * i], th[i] = r->traj.y[4 * i + 2];
  char label[300], esc[200];
  markup_escape(esc, sizeof esc, r->c->label);
  snprintf(label, sizeof label, "%s: second-order multiple scales vs numerical integration", esc);
  fig_compare_data d = {label, n, r->traj.tau, xi, r->an.mms_xi, th, r->an.mms_th};
  /* named after the case: a group page links several of these side by side */
  char file[300];
  snprintf(file, sizeof file, "fig_mms_vs_exact_%s", r->c->name);
  fs_join(r->fig_cmp.base, sizeof r->fig_cmp.base, r->dir, file);
  int rc = fig_compare(&d, 1, &fo, r->fig_cmp.base, r->err, sizeof r->err);
  free(xi);
  free(th);
  if (rc != 0) return -1;
  r->have_cmp = 1;
  snprintf(r->fig_cmp.title, sizeof r->fig_cmp.title, "MMS vs exact — %s", r->c->label);
  snprintf(r->fig_cmp.caption, sizeof r->fig_cmp.caption,
           "The paper's second-order multiple-scales solution (eqs. 13, 18–27, A and B by reconstitution) against "
           "CVODE's integration of the %s equations; lower panel: |difference| on a log scale. "
           "max |ξ_MMS − ξ| = %.3g, max |θ_MMS − θ| = %.3g rad.",
           r->c->model == CP_MODEL_FULL ? "full (6)–(7)" : "small-angle (8)–(9)", r->an.mms_err_xi, r->an.mms_err_th);
  r->t_figs = cp_now() - t0;
  return 0;
}

/* The case's results from the store (a shard's or an earlier run's):
 * its files linked into r->dir and into the new store, the arrays loaded.
 * 1 when taken, 0 when it must be computed. */
static int store_take(case_run *r) {
  if (!r->store_old) return 0;
  cp_str ent = {0}, bin = {0}, keep = {0};
  int ok = 0;
  if (res_entry_path(&ent, r->store_old, r->key) == 0 && str_path(&bin, str_cstr(&ent), RES_FILE) == 0 &&
      res_load(str_cstr(&bin), &r->traj, &r->st, &r->an, &r->have_an) == 1) {
    char err[512];
    str_clear(&bin);
    ok = fs_link_tree(str_cstr(&ent), r->dir, err, sizeof err) == 0 &&
         str_path(&bin, r->dir, RES_FILE) == 0 && unlink(str_cstr(&bin)) == 0;
    /* the store entry lives on in the new report */
    if (ok && r->store_new && res_entry_path(&keep, r->store_new, r->key) == 0 &&
        fs_link_tree(str_cstr(&ent), str_cstr(&keep), err, sizeof err) != 0)
      log_warn("store", "%s: %s", r->c->name, err);
    if (!ok) {
      log_warn("store", "%s: stored result unusable (%s): recomputing", r->c->name, err);
      traj_free(&r->traj);
      analysis_result_free(&r->an);
      r->have_an = 0;
    }
  }
  str_free(&ent);
  str_free(&bin);
  str_free(&keep);
  if (ok) log_info("store", "%s: taken from the result store", r->c->name);
  return ok;
}

/* Put the freshly computed case into the new store: its files (linked)
 * and result.bin in a private folder, published by one rename. */
static int store_put(case_run *r, int in_place) {
  cp_str tmp = {0}, fin = {0}, bin = {0};
  int rc = -1;
  if ((in_place ? str_add(&tmp, r->dir) : res_tmp_path(&tmp, r->store_new)) != 0 ||
      res_entry_path(&fin, r->store_new, r->key) != 0 || str_path(&bin, str_cstr(&tmp), RES_FILE) != 0) {
    cp_errf(r->err, sizeof r->err, "store: out of memory");
    goto done;
  }
  if (!in_place && fs_link_tree(r->dir, str_cstr(&tmp), r->err, sizeof r->err) != 0) goto done;
  if (res_save(str_cstr(&bin), &r->traj, &r->st, &r->an, r->have_an, r->err, sizeof r->err) != 0) goto done;
  rc = res_publish(str_cstr(&tmp), str_cstr(&fin), r->err, sizeof r->err);
done:
  if (rc != 0 && !in_place) fs_remove_tree(str_cstr(&tmp));
  str_free(&tmp);
  str_free(&fin);
  str_free(&bin);
  return rc;
}

static void run_case(const pipe_opts *o, case_run *r) {
  r->t_sim = r->t_an = r->t_frames = r->t_figs = -1;
  if (o->shard_n > 0) {
    /* a shard: compute into a private folder of the store, publish, done */
    cp_str tmp = {0};
    if (res_tmp_path(&tmp, r->store_new) != 0 || snprintf(r->dir, sizeof r->dir, "%s", str_cstr(&tmp)) >= (int)sizeof r->dir) {
      str_free(&tmp);
      cp_errf(r->err, sizeof r->err, "store: path too long");
      goto failed;
    }
    str_free(&tmp);
    if (fs_mkdirs(r->dir, r->err, sizeof r->err) != 0 || stage_simulate(r) != 0 ||
        (r->c->analysis.enabled && stage_analyse(r) != 0) || store_put(r, 1) != 0) {
      fs_remove_tree(r->dir);
      goto failed;
    }
    return;
  }
  if (fs_mkdirs(r->dir, r->err, sizeof r->err) != 0) goto failed;
  if (!store_take(r)) {
    if (o->upto >= STAGE_SIMULATE && stage_simulate(r) != 0) goto failed;
    if (o->upto >= STAGE_ANALYSE && r->c->analysis.enabled && stage_analyse(r) != 0) goto failed;
    if (r->store_new && store_put(r, 0) != 0) {
      log_warn("store", "%s: %s (the next run recomputes it)", r->c->name, r->err);
      r->err[0] = '\0';
    }
  }
  if (o->upto >= STAGE_PLOT && r->c->plot.enabled && stage_case_figures(o, r) != 0) goto failed;
  if (o->upto >= STAGE_RENDER && r->c->anim.enabled && stage_frames(o, r) != 0) goto failed;
  return;
failed:
  r->failed = 1;
  rmdir(r->dir); /* a case that failed before writing anything leaves no empty folder */
  log_error("run", "%s: %s", r->c->name, r->err);
}

static void *worker(void *arg) {
  pool *p = arg;
  for (;;) {
    int i = atomic_fetch_add(&p->next, 1);
    if (i >= p->nrun) break;
    run_case(p->o, p->runs[i]);
  }
  return NULL;
}

/* ------------------------------------------------------------ group stage */

typedef struct {
  const cp_group *g;
  case_run *runs;         /* g->ncase of them */
  char dir[1200];         /* group figures */
  fig_made figs[MAX_FIGS];
  int nfig;
  int reused;             /* taken from the previous report */
  int failed;             /* every case failed, or the page could not be made */
  double t_figs;
} group_run;

/* A new group figure; paper names the paper's figure it reproduces ("" if none). */
static fig_made *new_fig(group_run *gr, const char *file, const char *title, const char *paper) {
  if (gr->nfig >= MAX_FIGS) return NULL;
  fig_made *f = &gr->figs[gr->nfig];
  fs_join(f->base, sizeof f->base, gr->dir, file);
  if (paper && paper[0])
    snprintf(f->title, sizeof f->title, "%s — reproduces the paper's %s", title, paper);
  else
    snprintf(f->title, sizeof f->title, "%s", title);
  f->caption[0] = '\0';
  return f;
}

/* Temporary arrays of one figure, freed together. */
typedef struct {
  void *p[512];
  int n;
} scratch;

static void *scratch_alloc(scratch *s, size_t bytes) {
  if (s->n == (int)(sizeof s->p / sizeof s->p[0])) return NULL;
  void *q = calloc(1, bytes ? bytes : 1);
  if (q) s->p[s->n++] = q;
  return q;
}

static void scratch_free(scratch *s) {
  for (int i = 0; i < s->n; i++) free(s->p[i]);
  s->n = 0;
}

/* Legend labels of the group's cases, as Pango markup (case i at i). */
typedef char label_t[200];

/* time histories of every case (the paper's Figs 2-5) */
static int figs_time_history(const fig_opts *fo, group_run *gr, label_t *labels, char *err, size_t errsz) {
  const cp_case *c0 = &gr->g->cases[0];
  scratch sc = {.n = 0};
  fig_th_case *th = scratch_alloc(&sc, sizeof *th * (size_t)gr->g->ncase);
  int k = 0, rc = -1;
  if (!th) goto nomem;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (r->failed) continue;
    double *xi = scratch_alloc(&sc, sizeof(double) * r->traj.n), *t = scratch_alloc(&sc, sizeof(double) * r->traj.n);
    if (!xi || !t) goto nomem;
    for (size_t j = 0; j < r->traj.n; j++) xi[j] = r->traj.y[4 * j], t[j] = r->traj.y[4 * j + 2];
    th[k++] = (fig_th_case){labels[i], r->traj.n, r->traj.tau, xi, t};
  }
  fig_made *f = new_fig(gr, "fig_time_history", "Time histories ξ(τ), θ(τ)", c0->pfig_time_history);
  if (f && k > 0) {
    if (fig_time_history(th, k, c0->plot.windows[0], c0->plot.windows[1], fo, f->base, err, errsz) != 0) goto done;
    snprintf(f->caption, sizeof f->caption,
             "ξ(τ) and θ(τ) from CVODE's integration of the %s equations, on τ ∈ [0, %g] (a, c) and [0, %g] (b, d). %s",
             c0->model == CP_MODEL_FULL ? "full (6)–(7)" : "small-angle (8)–(9)", c0->plot.windows[0],
             c0->plot.windows[1], c0->figure_note);
    gr->nfig++;
  }
  rc = 0;
  goto done;
nomem:
  cp_errf(err, errsz, "figures: out of memory");
done:
  scratch_free(&sc);
  return rc;
}

/* slow-flow amplitudes and phases (the paper's Figs 6-9) of flow fl */
static int figs_modulation(const fig_opts *fo, group_run *gr, label_t *labels, int fl, char *err,
                           size_t errsz) {
  static const char *file[2] = {"fig_modulation_paper34", "fig_modulation_corrected"};
  const cp_case *c0 = &gr->g->cases[0];
  scratch sc = {.n = 0};
  fig_mod_case *mc = scratch_alloc(&sc, sizeof *mc * (size_t)gr->g->ncase);
  int k = 0, rc = -1;
  if (!mc) goto nomem;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (r->failed || !r->have_an || r->an.hist[fl].n == 0) continue;
    const an_history *h = &r->an.hist[fl];
    double *a = scratch_alloc(&sc, sizeof(double) * h->n), *b = scratch_alloc(&sc, sizeof(double) * h->n);
    if (!a || !b) goto nomem;
    for (size_t j = 0; j < h->n; j++) a[j] = h->u[4 * j], b[j] = h->u[4 * j + 1];
    mc[k++] = (fig_mod_case){labels[i], h->n, h->tau, a, b, h->delta, h->gamma};
  }
  fig_made *f;
  if (k > 0 && (f = new_fig(gr, file[fl],
                            fl == 0 ? "Amplitudes and phases: paper's eq. (34)" : "Amplitudes and phases: corrected slow flow",
                            fl == 0 ? c0->pfig_modulation : ""))) {
    if (fig_modulation(mc, k, FIG_MOD_BOTH, fl == 0 ? "paper eq. (34)" : "corrected slow flow", fo, f->base, err,
                       errsz) != 0)
      goto done;
    snprintf(f->caption, sizeof f->caption, "%s",
             fl == 0 ? "Amplitudes a (of ξ), b (of θ) and phases δ, γ from the paper's modulation equations (34) as "
                       "printed, integrated with CVODE from the case's initial amplitudes (the paper's Figs 6–9). "
                       "(34) has no amplitude damping: compare with the corrected flow."
                     : "The same from the corrected first-order slow flow (damping, coupling and pendulum forcing "
                       "restored; NOTES §7), integrated with CVODE.");
    gr->nfig++;
  }
  rc = 0;
  goto done;
nomem:
  cp_errf(err, errsz, "figures: out of memory");
done:
  scratch_free(&sc);
  return rc;
}

/* one plotted branch from an analysis branch (stable: 1 unless unstable) */
static int plot_branch(scratch *sc, const an_branch *ab, fig_branch *out) {
  unsigned char *s = scratch_alloc(sc, (size_t)ab->n);
  if (!s) return -1;
  for (int q = 0; q < ab->n; q++) s[q] = ab->stable[q] >= 0;
  *out = (fig_branch){(size_t)ab->n, ab->sigma1, ab->a, ab->b, s};
  return 0;
}

/* frequency responses (the paper's Figs 10-13) of flow fl, each case with its exact response */
static int figs_frc(const fig_opts *fo, group_run *gr, label_t *labels, int fl, char *err, size_t errsz) {
  static const char *file[2] = {"fig_frc_paper34", "fig_frc_corrected"};
  static const char *vlab[2] = {"linear ω<sub>a</sub>", "linear ω<sub>b</sub>"};
  const cp_case *c0 = &gr->g->cases[0];
  scratch sc = {.n = 0};
  fig_frc_case *fc = scratch_alloc(&sc, sizeof *fc * (size_t)gr->g->ncase);
  int k = 0, any = 0, rc = -1;
  if (!fc) goto nomem;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (r->failed || !r->have_an) continue;
    const an_method *m = &r->an.method[fl == 0 ? AN_PAPER34 : AN_CORRECTED];
    const an_method *ex = r->an.have_exact ? &r->an.method[AN_EXACT] : NULL;
    int nb = m->nbranch, ne = ex ? ex->nbranch : 0;
    fig_branch *b = scratch_alloc(&sc, sizeof *b * (size_t)(nb + ne));
    double *vl = scratch_alloc(&sc, sizeof(double) * 2);
    if (!b || !vl) goto nomem;
    for (int j = 0; j < nb + ne; j++)
      if (plot_branch(&sc, j < nb ? &m->br[j] : &ex->br[j - nb], &b[j]) != 0) goto nomem;
    /* the linear natural frequencies that fall in the range */
    cp_scalings s;
    case_scalings(r->c, &s);
    int nv = 0;
    for (int q = 0; q < 2; q++) {
      double s1 = s.w_lin[q] - 1.0;
      if (isfinite(s1) && s1 >= r->c->analysis.sigma1_min && s1 <= r->c->analysis.sigma1_max) vl[nv++] = s1;
    }
    fc[k++] = (fig_frc_case){labels[i], nb, b, ne, b + nb, nv, vl, nv ? vlab : NULL};
    any += nb + ne;
  }
  fig_made *f;
  if (k > 0 && any > 0 &&
      (f = new_fig(gr, file[fl], fl == 0 ? "Frequency response: paper's eq. (34)" : "Frequency response: corrected slow flow",
                   fl == 0 ? c0->pfig_frc : ""))) {
    if (fig_frc(fc, k, fl == 0 ? "paper eq. (34)" : "corrected slow flow", fo, f->base, err, errsz) != 0) goto done;
    snprintf(f->caption, sizeof f->caption,
             "%s Steady amplitudes a (of ξ) and b (of θ) against σ₁ (p = 1 + σ₁, σ₂ = %g): solid = not unstable, "
             "dashed = unstable (eigenvalues of the 4×4 Jacobian). Open markers: the exact periodic responses of the "
             "full equations (shooting + continuation; first-harmonic amplitudes), where computed. Vertical lines: "
             "the linear natural frequencies of (6)–(7).",
             fl == 0 ? "The paper's modulation equations (34): all steady states from the quintic in b (Figs 10–13)."
                     : "The corrected slow flow (NOTES §7): branches by continuation.",
             c0->analysis.sigma2);
    gr->nfig++;
  }
  rc = 0;
  goto done;
nomem:
  cp_errf(err, errsz, "figures: out of memory");
done:
  scratch_free(&sc);
  return rc;
}

/* The figures that overlay the group's cases. */
static int group_figures(const pipe_opts *o, group_run *gr, char *err, size_t errsz) {
  double t0 = cp_now();
  const cp_group *g = gr->g;
  int nok = 0, rc = -1;
  for (int i = 0; i < g->ncase; i++) nok += !gr->runs[i].failed;
  if (nok == 0 || !g->cases[0].plot.enabled) return 0;
  fig_opts fo;
  if (fs_mkdirs(gr->dir, err, errsz) != 0 || fig_options(o, &g->cases[0], &fo, err, errsz) != 0) return -1;
  label_t *labels = calloc((size_t)g->ncase, sizeof *labels);
  if (!labels) {
    cp_errf(err, errsz, "figures: out of memory");
    return -1;
  }
  for (int i = 0; i < g->ncase; i++) markup_escape(labels[i], sizeof labels[i], g->cases[i].label);
  if (figs_time_history(&fo, gr, labels, err, errsz) == 0 && figs_modulation(&fo, gr, labels, 0, err, errsz) == 0 &&
      figs_modulation(&fo, gr, labels, 1, err, errsz) == 0 && figs_frc(&fo, gr, labels, 0, err, errsz) == 0 &&
      figs_frc(&fo, gr, labels, 1, err, errsz) == 0)
    rc = 0;
  free(labels);
  gr->t_figs = cp_now() - t0;
  return rc;
}

/* ------------------------------------------------------------ report page */

/* base.ext if that file was made, else NULL (formats not asked for) */
static const char *with_ext(cp_report *rep, const char *base, const char *ext) {
  const char *p = report_fmt(rep, "%s.%s", base, ext);
  return p && fs_exists(p) ? p : NULL;
}

static void add_figure(cp_report *rep, report_figure *figs, int *nfig, const fig_made *f) {
  report_figure *rf = &figs[(*nfig)];
  rf->title = report_fmt(rep, "%s", f->title);
  rf->caption = report_fmt(rep, "%s", f->caption);
  rf->png = with_ext(rep, f->base, "png");
  rf->svg = with_ext(rep, f->base, "svg");
  rf->pdf = with_ext(rep, f->base, "pdf");
  rf->csv = with_ext(rep, f->base, "csv");
  if (rf->png) (*nfig)++; /* a page shows a figure inline only as PNG */
}

/* "Where the paper differs", with this group's numbers. */
static int differs_paragraphs(cp_report *rep, const group_run *gr, const char **out, int max) {
  int n = 0;
  const cp_case *c0 = &gr->g->cases[0];
  cp_scalings sc;
  case_scalings(c0, &sc);
  int any_an = 0, any_mms = 0;
  double worst_xi = 0;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (!r->have_an) continue;
    any_an = 1;
    if (r->an.n_mms > 0 && isfinite(r->an.mms_err_xi)) {
      any_mms = 1;
      worst_xi = fmax(worst_xi, r->an.mms_err_xi);
    }
  }
  if (c0->paper_claim[0] && n < max) {
    /* what (34) gives, case by case, beside the claim */
    char got[6000] = "";
    size_t len = 0;
    for (int i = 0; i < gr->g->ncase && len + 1 < sizeof got; i++) {
      const case_run *r = &gr->runs[i];
      if (!r->have_an) continue;
      const char *t = r->an.method[AN_PAPER34].intervals;
      const char *nl = strchr(t, '\n'); /* skip the heading line */
      t = nl ? nl + 1 : t;
      int w = snprintf(got + len, sizeof got - len, "%s%s: ", len ? " — " : "", r->c->label);
      if (w > 0) len += (size_t)w;
      for (; *t && len + 2 < sizeof got; t++) {
        if (*t == '\n') {
          if (t[1]) got[len++] = ';', got[len++] = ' ';
        } else {
          got[len++] = *t;
        }
      }
      got[len] = '\0';
    }
    out[n++] = report_fmt(rep,
                          "The paper states: %s What (34) actually gives at the same parameters (\"stable\" in the "
                          "paper can only mean neutrally stable, see below): %s",
                          c0->paper_claim, got[0] ? got : "not computed");
  }
  if (any_an && n < max)
    out[n++] = report_fmt(rep,
                          "The paper's modulation equations (34) have no amplitude damping, so their Jacobian has zero "
                          "trace at every steady state: Γ₁ = Γ₃ = 0 and the eigenvalues come in ± pairs. The strict "
                          "Routh–Hurwitz conditions (40) (Γ₁ > 0, …) can therefore never hold, and no steady state of "
                          "(34) is asymptotically stable — at best neutrally stable. The paper's printed stability "
                          "intervals cannot follow from (34) with its own criterion; the table shows the honest "
                          "classification, and the corrected slow flow (damping restored) beside it.");
  if (c0->physical && n < max)
    out[n++] = report_fmt(rep,
                          "For any physical cart-pendulum μα = 3/2, so the coupling term εμ̂α ξ̈ of (12) is of order one, "
                          "not small: the ε-ordering (10) does not hold. The linear natural frequencies of (6)–(7) are "
                          "%.4f and %.4f (units of ω₁), not 1 and K = %.4f.",
                          sc.w_lin[0], sc.w_lin[1], c0->par.K);
  if (any_an && sc.sigma2_mismatch > 1e-3 && n < max)
    out[n++] = report_fmt(rep,
                          "The internal-resonance relation (28), 1 ≈ K + σ₂, is violated by the paper's own numbers: "
                          "1 − K = %.4f while σ₂ = %g (|1 − K − σ₂| = %.4f). σ₂ is treated as the free parameter the "
                          "paper treats it as.",
                          1.0 - c0->par.K, c0->analysis.sigma2, sc.sigma2_mismatch);
  if (any_mms && n < max)
    out[n++] = report_fmt(rep,
                          "The multiple-scales expansion is of the small-angle equations (8)–(9) with the ordering (10); "
                          "against the numerical solution its largest error in ξ here is %.3g.",
                          worst_xi);
  if (any_an && n < max)
    out[n++] = report_fmt(rep,
                          "Misprints corrected in the computation: (35) lacks the factor a on c₁²/4 and drops cos θ₁ = ±1; "
                          "(36) holds only for sin θ₂ = +1; Γ₄ in (39) has a sign typo (c₂² − 8(σ₁+σ₂) should read "
                          "c₂² + 8(σ₁+σ₂)); the characteristic polynomial is computed from the Jacobian instead. The "
                          "steady states reduce to an odd quintic in b, so at most five states with b > 0 per σ₁ (the "
                          "paper says one to seven).");
  return n;
}

static int write_group_page(const pipe_opts *o, cp_report *rep, group_run *gr, char *err, size_t errsz) {
  const cp_group *g = gr->g;
  const cp_case *c0 = &g->cases[0];
  report_case page;
  memset(&page, 0, sizeof page);
  page.name = g->name;
  page.title = c0->title[0] ? c0->title : g->name;
  page.description = c0->description;

  /* status and warnings: load-time, analysis, failures; a message that
   * several cases share is shown once, naming them (or none: all cases) */
  int nfail = 0;
  const char *msg[256];
  unsigned long long who[256]; /* bit i: case i has it */
  int nm = 0;
  for (int i = 0; i < g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    const char *mine[64];
    int nmine = 0;
    if (r->failed) {
      nfail++;
      mine[nmine++] = report_fmt(rep, "failed: %s", r->err);
    }
    for (int w = 0; w < r->c->nwarn && nmine < 64; w++) mine[nmine++] = r->c->warn[w];
    for (int w = 0; r->have_an && w < r->an.nwarn && nmine < 64; w++) mine[nmine++] = r->an.warn[w];
    for (int k = 0; k < nmine; k++) {
      int j = 0;
      while (j < nm && strcmp(msg[j], mine[k]) != 0) j++;
      if (j == nm) {
        if (nm == 256) break;
        msg[nm] = mine[k];
        who[nm++] = 0;
      }
      if (i < 64) who[j] |= 1ull << i;
    }
  }
  const char *warns[256];
  int nw = 0;
  unsigned long long all = g->ncase >= 64 ? ~0ull : (1ull << g->ncase) - 1;
  for (int j = 0; j < nm; j++) {
    if (g->ncase == 1 || who[j] == all) {
      warns[nw++] = report_fmt(rep, "%s%s", g->ncase > 1 ? "all cases: " : "", msg[j]);
      continue;
    }
    char names[1024] = "";
    size_t len = 0;
    for (int i = 0; i < g->ncase && i < 64; i++)
      if (who[j] >> i & 1) {
        int w = snprintf(names + len, sizeof names - len, "%s%s", len ? ", " : "", gr->runs[i].c->label);
        if (w > 0 && (size_t)w < sizeof names - len) len += (size_t)w;
      }
    warns[nw++] = report_fmt(rep, "%s: %s", names, msg[j]);
  }
  page.warnings = warns;
  page.nwarn = nw;
  page.status = nfail == g->ncase ? REPORT_FAILED : nw ? REPORT_WARNINGS : REPORT_OK;
  if (page.status == REPORT_FAILED) page.failure = gr->runs[0].err;
  if (report_params_fill(rep, g->cases, g->ncase, &page, err, errsz) != 0) return -1;

  /* figures: the still (Fig. 1), group figures, per-case MMS comparisons */
  report_figure figs[MAX_FIGS + 64];
  int nfig = 0;
  for (int i = 0; i < g->ncase && nfig < MAX_FIGS; i++) {
    const case_run *r = &gr->runs[i];
    if (!r->have_still) continue;
    fig_made st;
    fs_join(st.base, sizeof st.base, r->dir, "still");
    if (r->c->pfig_model[0])
      snprintf(st.title, sizeof st.title, "The model, rendered — reproduces the paper's %s", r->c->pfig_model);
    else
      snprintf(st.title, sizeof st.title, "The model, rendered — %s", r->c->label);
    snprintf(st.caption, sizeof st.caption,
             "Cart on spring and dashpot, uniform link hinged to it, the horizontal force F(t) at its lower end (arrow), "
             "at t = %g %s of the simulation; cart displacement drawn ×%g.",
             r->c->anim.still_at, r->c->anim.time_in_tau ? "(τ)" : "s", r->c->anim.x_scale);
    add_figure(rep, figs, &nfig, &st);
  }
  for (int i = 0; i < gr->nfig; i++) add_figure(rep, figs, &nfig, &gr->figs[i]);
  for (int i = 0; i < g->ncase && nfig < MAX_FIGS + 60; i++)
    if (gr->runs[i].have_cmp) add_figure(rep, figs, &nfig, &gr->runs[i].fig_cmp);
  page.figures = figs;
  page.nfig = nfig;
  /* the index thumbnail: the first figure (the still, or the time histories),
   * or the frequency response where that is what the page reproduces */
  if (c0->pfig_frc[0])
    for (int i = 0; i < nfig; i++)
      if (figs[i].png && strstr(figs[i].png, "fig_frc_paper34")) page.thumbnail = figs[i].png;

  /* the animation of the group's first case */
  const case_run *ra = &gr->runs[0];
  if (ra->nframes > 0) {
    const char **files = report_alloc(rep, sizeof(char *) * (size_t)ra->nframes);
    if (!files) goto nomem;
    for (long i = 0; i < ra->nframes; i++) files[i] = report_fmt(rep, ANIM_FRAME_PATTERN, (int)(i + 1));
    page.frames.dir = report_fmt(rep, "%s/frames", ra->dir);
    page.frames.files = files;
    page.frames.nfiles = (int)ra->nframes;
    page.frames.fps = ra->c->anim.fps;
    page.frames.t0 = ra->c->anim.t_start;
    page.frames.dt = 1.0 / ra->c->anim.fps;
    page.frames.time_unit = ra->c->anim.time_in_tau ? "τ" : "s";
    page.frames.width = ra->c->anim.width;
    page.frames.height = ra->c->anim.height;
    if (ra->have_mp4) page.frames.mp4 = report_fmt(rep, "%s/animation.mp4", ra->dir);
  }

  /* stability intervals per case and method */
  {
    int ncol = 3, nrow = 0;
    const char **cells = report_alloc(rep, sizeof(char *) * (size_t)(g->ncase * AN_NMETHOD * ncol + 1));
    static const char *head[3] = {"case", "method", "stability in σ₁ (intervals, folds, Hopf points)"};
    if (!cells) goto nomem;
    for (int i = 0; i < g->ncase; i++) {
      const case_run *r = &gr->runs[i];
      if (!r->have_an) continue;
      for (int m = 0; m < AN_NMETHOD; m++) {
        if (m == AN_EXACT && !r->an.have_exact) continue;
        const an_method *am = &r->an.method[m];
        cells[nrow * ncol + 0] = r->c->label;
        cells[nrow * ncol + 1] = am->label ? am->label : "";
        if (m == AN_PAPER34 && am->nbranch > 0)
          /* the zero-trace structure of (34), shown rather than hidden */
          cells[nrow * ncol + 2] =
              report_fmt(rep, "%s\nΓ₁ = Γ₃ = 0 at every state (max |Γ₁| = %.2g, max |Γ₃| = %.2g, against max |Γ₂| = %.2g, "
                              "max |Γ₄| = %.2g): eigenvalues in ± pairs, never asymptotically stable.",
                         am->intervals, am->gamma_absmax[0], am->gamma_absmax[2], am->gamma_absmax[1],
                         am->gamma_absmax[3]);
        else
          cells[nrow * ncol + 2] = report_fmt(rep, "%s", am->intervals[0] ? am->intervals : "no steady state in range");
        nrow++;
      }
    }
    if (nrow) {
      page.stability = (report_table){"Steady states and their stability",
                                      "σ₁ range of the case; classification from the eigenvalues of each steady state "
                                      "(tolerance |Re λ| ≤ 1e-8·‖J‖), exact orbits from their Floquet multipliers.",
                                      ncol, nrow, head, cells};
    }
  }
  /* MMS and resonance peaks per method */
  {
    int ncol = 6, nrow = 0;
    static const char *head[6] = {"case", "max |ξ_MMS − ξ|", "max |θ_MMS − θ| (rad)", "peak a, (34) (σ₁)",
                                  "peak a, corrected (σ₁)", "peak a, exact (σ₁)"};
    const char **cells = report_alloc(rep, sizeof(char *) * (size_t)(g->ncase * ncol + 1));
    if (!cells) goto nomem;
    for (int i = 0; i < g->ncase; i++) {
      const case_run *r = &gr->runs[i];
      if (!r->have_an) continue;
      const cp_analysis_result *a = &r->an;
      cells[nrow * ncol + 0] = r->c->label;
      cells[nrow * ncol + 1] = a->n_mms ? report_fmt(rep, "%.3g", a->mms_err_xi) : "not computed";
      cells[nrow * ncol + 2] = a->n_mms ? report_fmt(rep, "%.3g", a->mms_err_th) : "not computed";
      for (int m = 0; m < 3; m++) {
        const an_method *am = &a->method[m];
        cells[nrow * ncol + 3 + m] = (m == AN_EXACT && !a->have_exact) || am->nbranch == 0
                                         ? "—"
                                         : report_fmt(rep, "%.4g (%.4g)", am->peak_a, am->peak_sigma1);
      }
      nrow++;
    }
    if (nrow)
      page.mms_errors = (report_table){"Asymptotics against the exact answer",
                                       "MMS errors over the whole integration window; peak amplitude of ξ on any branch "
                                       "in the σ₁ range, and where.",
                                       ncol, nrow, head, cells};
  }
  const char *diffs[8];
  page.differs = diffs;
  page.ndiffers = differs_paragraphs(rep, gr, diffs, 8);

  /* provenance */
  page.case_file = g->path;
  page.case_sha256 = g->sha256;
  page.solver = report_fmt(rep, "SUNDIALS CVODE %s, rtol %g, atol %g, τ ∈ [%g, %g], Δτ = %g",
                           c0->method == CP_METHOD_BDF ? "BDF + Newton" : "Adams + fixed point", c0->rtol, c0->atol,
                           c0->tau0, c0->tau1, c0->dtau);
  report_timing *tm = report_alloc(rep, sizeof(report_timing) * 5);
  if (!tm) goto nomem;
  double ts = 0, ta = 0, tf = 0, tr = 0;
  for (int i = 0; i < g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    ts += fmax(r->t_sim, 0), ta += fmax(r->t_an, 0), tr += fmax(r->t_frames, 0), tf += fmax(r->t_figs, 0);
  }
  tm[0] = (report_timing){"simulate", ts, 0};
  tm[1] = (report_timing){"analyse", o->upto >= STAGE_ANALYSE ? ta : -1, 0};
  tm[2] = (report_timing){"figures", tf + gr->t_figs, 0};
  tm[3] = (report_timing){"frames", tr, 0};
  page.timings = tm;
  page.ntiming = 4;
  if (gr->runs[0].nframes > 0 || gr->runs[0].have_still) {
    report_kv *kv = report_alloc(rep, sizeof(report_kv) * 2);
    if (!kv) goto nomem;
    kv[0] = (report_kv){"renderer", report_fmt(rep, "%s back end", gr->runs[0].anst.backend[0] ? gr->runs[0].anst.backend : "GL")};
    page.provenance = kv;
    page.nprov = 1;
  }
  return report_write_case(rep, &page, err, errsz);
nomem:
  snprintf(err, errsz, "report: out of memory");
  return -1;
}

/* ------------------------------------------------------------ result cache */

/* This program's identity for the cache: the SHA-256 of the running
 * executable, so a rebuild with changed code never reuses old results
 * (version and commit alone miss uncommitted edits). */
static char exe_sha[65];

static void program_hash(void) {
  char *bin = NULL, err[256];
  size_t n = 0;
  if (fs_read_all("/proc/self/exe", &bin, &n, err, sizeof err) == 0)
    fs_sha256_hex(bin, n, exe_sha);
  else
    snprintf(exe_sha, sizeof exe_sha, "%s-%s", CP_VERSION, CP_GIT_COMMIT);
  free(bin);
}

/* Key of a group's results: its file's bytes, this program, the options that
 * change outputs. */
static void group_key(const pipe_opts *o, const cp_group *g, char out[65]) {
  char buf[512];
  int n = snprintf(buf, sizeof buf, "%s|%s|%s|%s|%g|%g|%s|%d|%d", g->sha256, CP_VERSION, exe_sha, o->formats,
                   o->dpi, o->width_mm, o->backend, o->no_frames, (int)o->upto);
  fs_sha256_hex(buf, (size_t)(n > 0 ? n : 0), out);
}

static int cache_reuse(const pipe_opts *o, cp_report *rep, group_run *gr) {
  const cp_group *g = gr->g;
  char key[65], path[1400], old[1400], err[1024];
  group_key(o, g, key);
  snprintf(path, sizeof path, "%s/%s/.cachekey", o->outdir, g->name);
  char *text = NULL;
  size_t len = 0;
  if (fs_read_all(path, &text, &len, err, sizeof err) != 0) return 0;
  int same = len >= 64 && !strncmp(text, key, 64);
  free(text);
  if (!same) return 0;
  const char *stage = report_staging_dir(rep);
  /* the page, its folder and every case's raw results */
  snprintf(old, sizeof old, "%s/%s.html", o->outdir, g->name);
  snprintf(path, sizeof path, "%s/%s.html", stage, g->name);
  if (fs_link_file(old, path, err, sizeof err) != 0) return 0;
  snprintf(old, sizeof old, "%s/%s", o->outdir, g->name);
  snprintf(path, sizeof path, "%s/%s", stage, g->name);
  if (fs_link_tree(old, path, err, sizeof err) != 0) return 0;
  for (int i = 0; i < g->ncase; i++) {
    if (snprintf(old, sizeof old, "%s/data/%s", o->outdir, g->cases[i].outdir) >= (int)sizeof old ||
        snprintf(path, sizeof path, "%s/data/%s", stage, g->cases[i].outdir) >= (int)sizeof path)
      return 0;
    if (fs_exists(old) && (fs_mkdirs(path, err, sizeof err) != 0 || fs_link_tree(old, path, err, sizeof err) != 0))
      return 0;
  }
  snprintf(path, sizeof path, "%s/%s/.entry", stage, g->name);
  if (report_load_entry(rep, path, err, sizeof err) != 0) {
    log_warn("cache", "%s: %s: recomputing", g->name, err);
    return 0;
  }
  return 1;
}

static int cache_store(const pipe_opts *o, cp_report *rep, const group_run *gr, char *err, size_t errsz) {
  char key[65], path[1400];
  const char *stage = report_staging_dir(rep);
  group_key(o, gr->g, key);
  snprintf(path, sizeof path, "%s/%s", stage, gr->g->name);
  if (fs_mkdirs(path, err, errsz) != 0) return -1;
  snprintf(path, sizeof path, "%s/%s/.entry", stage, gr->g->name);
  if (report_save_entry(rep, gr->g->name, path, err, errsz) != 0) return -1;
  /* a group with a failed case is not cached: the next run retries it */
  for (int i = 0; i < gr->g->ncase; i++)
    if (gr->runs[i].failed) return 0;
  snprintf(path, sizeof path, "%s/%s/.cachekey", stage, gr->g->name);
  return fs_write_atomic(path, key, 64, err, errsz);
}

/* ------------------------------------------------------------ main */

/* The shipped paper cases, found beside the working directory or the source tree. */
static int default_cases(glob_t *g) {
  if (glob("cases/paper/*.yaml", 0, NULL, g) == 0) return 0;
  globfree(g);
  if (glob(CP_SOURCE_DIR "/cases/paper/*.yaml", 0, NULL, g) == 0) return 0;
  globfree(g);
  return -1;
}

static int run_pool(const pipe_opts *o, case_run **runs, int nrun) {
  pool p = {o, runs, nrun, 0};
  int nthreads = o->jobs < nrun ? o->jobs : nrun;
  pthread_t th[256];
  int started = 0;
  for (int i = 0; i < nthreads && i < 256; i++) {
    if (pthread_create(&th[i], NULL, worker, &p) != 0) break;
    started++;
  }
  if (started == 0) worker(&p);
  for (int i = 0; i < started; i++) pthread_join(th[i], NULL);
  return 0;
}

/* cartpend run --shard I/N: this shard's part of the cases (shard.h),
 * each computed and published into OUT/.results (results.h); no figures,
 * no pages.  Cases already in the store are skipped, so a shard that was
 * stopped can simply be run again.  Returns the exit status. */
static int run_shard(const pipe_opts *o, cp_group *groups, int npaths, int nrun) {
  char err[1024];
  program_hash();
  int rc = 0;
  double *cost = calloc((size_t)nrun + 1, sizeof *cost);
  int *owner = calloc((size_t)nrun + 1, sizeof *owner);
  case_run *runs = calloc((size_t)nrun + 1, sizeof *runs);
  case_run **queue = calloc((size_t)nrun + 1, sizeof *queue);
  cp_str store = {0};
  if (!cost || !owner || !runs || !queue || str_addf(&store, "%s/" RES_DIR, o->outdir) != 0) {
    rc = 2;
    goto done;
  }
  int n = 0;
  for (int i = 0; i < npaths; i++)
    for (int k = 0; k < groups[i].ncase; k++) cost[n++] = shard_cost(&groups[i].cases[k]);
  if (shard_assign(cost, (size_t)nrun, o->shard_n, owner) != 0) {
    rc = 2;
    goto done;
  }
  /* OUT may not exist yet: claim it as a report folder so the report run may replace it */
  if (report_claim_folder(o->outdir, err, sizeof err) != 0 || fs_mkdirs(str_cstr(&store), err, sizeof err) != 0) {
    log_error("shard", "%s", err);
    rc = 3;
    goto done;
  }
  int mine = 0, nq = 0, have = 0;
  n = 0;
  for (int i = 0; i < npaths; i++)
    for (int k = 0; k < groups[i].ncase; k++, n++) {
      if (owner[n] != o->shard_i - 1) continue;
      mine++;
      case_run *r = &runs[n];
      r->c = &groups[i].cases[k];
      res_case_key(exe_sha, &groups[i], r->c, r->key);
      r->store_new = o->outdir;
      cp_str ent = {0};
      int exists = res_entry_path(&ent, o->outdir, r->key) == 0 && fs_exists(str_cstr(&ent));
      str_free(&ent);
      if (exists) have++;
      else queue[nq++] = r;
    }
  run_pool(o, queue, nq);
  int nfail = 0;
  for (int q = 0; q < nq; q++) nfail += queue[q]->failed;
  log_info("shard", "%d/%d: %d of %d case(s) are this shard's: %d computed, %d already stored, %d failed",
           o->shard_i, o->shard_n, mine, nrun, nq - nfail, have, nfail);
  rc = nfail ? 1 : 0;
done:
  if (runs)
    for (int i = 0; i < nrun; i++) {
      traj_free(&runs[i].traj);
      analysis_result_free(&runs[i].an);
    }
  free(runs);
  free(queue);
  free(cost);
  free(owner);
  str_free(&store);
  return rc;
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
  group_run *grs = calloc((size_t)npaths, sizeof(group_run));
  case_run *runs = NULL;
  cp_report *rep = NULL;
  if (!groups || !grs) return 2;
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
  /* every case owns a folder, every group a page */
  for (int i = 0; i < npaths && !bad; i++) {
    for (int j = i + 1; j < npaths; j++)
      if (!strcmp(groups[i].name, groups[j].name)) {
        fprintf(stderr, "%s: case name '%s' is also used by %s\n", paths[j], groups[j].name, paths[i]);
        bad = 1;
      }
    for (int a = 0; a < groups[i].ncase; a++)
      for (int j = i; j < npaths; j++)
        for (int b = (j == i ? a + 1 : 0); b < groups[j].ncase; b++)
          if (!strcmp(groups[i].cases[a].outdir, groups[j].cases[b].outdir)) {
            fprintf(stderr, "%s: case '%s' has the same output folder as a case in %s\n", paths[j],
                    groups[j].cases[b].name, paths[i]);
            bad = 1;
          }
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

  double t0 = cp_now();
  char err[1024];
  char base[1200];
  if (o->shard_n > 0) {
    rc = run_shard(o, groups, npaths, nrun);
    goto done;
  }
  if (o->upto == STAGE_RUN) {
    program_hash();
    rep = report_begin(o->outdir, NULL, err, sizeof err);
    if (!rep) {
      fprintf(stderr, "cartpend: %s\n", err);
      rc = 3;
      goto done;
    }
    fs_join(base, sizeof base, report_staging_dir(rep), "data");
  } else {
    snprintf(base, sizeof base, "%s", o->outdir);
  }

  runs = calloc((size_t)nrun + 1, sizeof(case_run));
  if (!runs) {
    rc = 2;
    goto done;
  }
  /* reused groups are linked in; the rest queued for the workers */
  int n = 0, nreused = 0, nqueued = 0;
  case_run **queue = calloc((size_t)nrun + 1, sizeof(case_run *));
  if (!queue) {
    rc = 2;
    goto done;
  }
  for (int i = 0; i < npaths; i++) {
    group_run *gr = &grs[i];
    gr->g = &groups[i];
    gr->runs = runs + n;
    int len = snprintf(gr->dir, sizeof gr->dir, "%s/%s/figures", base, groups[i].name);
    int toolong = len < 0 || (size_t)len >= sizeof gr->dir;
    gr->reused = !toolong && rep && !o->force && cache_reuse(o, rep, gr);
    for (int k = 0; k < groups[i].ncase; k++, n++) {
      case_run *r = &runs[n];
      r->c = &groups[i].cases[k];
      r->first_in_group = k == 0;
      toolong |= fs_join(r->dir, sizeof r->dir, base, r->c->outdir) != 0;
      if (rep) {
        /* per-case results: a shard's or the previous report's, when current */
        res_case_key(exe_sha, &groups[i], r->c, r->key);
        r->store_old = o->force ? NULL : o->outdir;
        r->store_new = report_staging_dir(rep);
      }
      if (!gr->reused) queue[nqueued++] = r;
    }
    if (toolong) {
      fprintf(stderr, "%s: output path too long\n", paths[i]);
      rc = 2;
      free(queue);
      goto done;
    }
    if (gr->reused) {
      /* the reused cases' stored results stay in the new report */
      for (int k = 0; k < groups[i].ncase; k++) {
        case_run *r = &gr->runs[k];
        cp_str a = {0}, b = {0};
        char lerr[256];
        if (res_entry_path(&a, o->outdir, r->key) == 0 && res_entry_path(&b, r->store_new, r->key) == 0 &&
            fs_exists(str_cstr(&a)) && fs_link_tree(str_cstr(&a), str_cstr(&b), lerr, sizeof lerr) != 0)
          log_warn("store", "%s: %s", r->c->name, lerr);
        str_free(&a);
        str_free(&b);
      }
      nreused += groups[i].ncase;
      log_info("cache", "%s: unchanged, reusing %d case(s)", groups[i].name, groups[i].ncase);
    }
  }
  run_pool(o, queue, nqueued);
  free(queue);

  /* group figures and pages */
  int nfail = 0;
  for (int i = 0; i < npaths; i++) {
    group_run *gr = &grs[i];
    if (gr->reused) continue;
    for (int k = 0; k < gr->g->ncase; k++) nfail += gr->runs[k].failed;
    if (o->upto >= STAGE_PLOT && group_figures(o, gr, err, sizeof err) != 0) {
      log_error("plot", "%s: %s", gr->g->name, err);
      gr->failed = 1;
      nfail++;
    }
    if (!rep) continue;
    if (write_group_page(o, rep, gr, err, sizeof err) != 0) {
      log_error("report", "%s: %s", gr->g->name, err);
      nfail++;
      if (report_add_failed(rep, gr->g->name, gr->g->cases[0].title, err, err, sizeof err) != 0)
        log_error("report", "%s", err);
      continue;
    }
    if (cache_store(o, rep, gr, err, sizeof err) != 0) log_warn("cache", "%s: %s", gr->g->name, err);
  }

  if (rep) {
    report_timing tot[4] = {{"simulate", 0, 0}, {"analyse", 0, 0}, {"figures", 0, 0}, {"frames", 0, 0}};
    for (int i = 0; i < nrun; i++) {
      tot[0].seconds += fmax(runs[i].t_sim, 0);
      tot[1].seconds += fmax(runs[i].t_an, 0);
      tot[2].seconds += fmax(runs[i].t_figs, 0);
      tot[3].seconds += fmax(runs[i].t_frames, 0);
    }
    for (int i = 0; i < npaths; i++) tot[2].seconds += grs[i].t_figs;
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
        .ntiming = 4,
    };
    if (report_write_index(rep, &s, err, sizeof err) != 0 || report_commit(rep, err, sizeof err) != 0) {
      log_error("report", "%s", err);
      rc = 3;
      goto done;
    }
  }
  {
    double ts = 0, ta = 0, tf = 0, tr = 0;
    for (int i = 0; i < nrun; i++)
      ts += fmax(runs[i].t_sim, 0), ta += fmax(runs[i].t_an, 0), tf += fmax(runs[i].t_figs, 0),
          tr += fmax(runs[i].t_frames, 0);
    for (int i = 0; i < npaths; i++) tf += grs[i].t_figs;
    log_info("run", "stage totals (summed over workers): simulate %.2f s, analyse %.2f s, figures %.2f s, frames %.2f s",
             ts, ta, tf, tr);
  }
  log_info("run", "%d case(s): %d computed, %d reused, %d failed; %.2f s; output in %s", nrun, nrun - nreused,
           nreused, nfail, cp_now() - t0, o->outdir);
  if (rep) log_info("run", "report: %s/index.html", o->outdir);
  rc = nfail ? 1 : 0;

done:
  report_destroy(rep);
  if (runs)
    for (int i = 0; i < nrun; i++) {
      traj_free(&runs[i].traj);
      analysis_result_free(&runs[i].an);
    }
  free(runs);
  free(grs);
  for (int i = 0; i < npaths; i++) group_free(&groups[i]);
  free(groups);
  if (used_glob) globfree(&gl);
  pl_shutdown();
  return rc;
}
