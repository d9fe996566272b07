/* stages.c: the case stages that are not figures: simulate, analysis, frames.
 * pipeline.c lists them in order; each reads the read-only case and fills
 * the case's run state (run.h). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fs.h"
#include "log.h"
#include "meta.h"
#include "figtypes.h"
#include "run.h"
#include "trace.h"

/* A file of the case's folder as a new string (NULL: out of memory, said in r->err). */
static const char *case_file(case_run *r, cp_str *s, const char *name) {
  str_clear(s);
  if (str_path(s, r->dir.s, name) != 0) {
    cp_errf(r->err, sizeof r->err, "out of memory");
    return NULL;
  }
  return s->s;
}

/* simulate: trajectory.csv + meta.json */
int stage_simulate(const pipe_opts *o, case_run *r) {
  (void)o;
  cp_str p = {0};
  int rc = -1;
  if (sim_trajectory(r->c, &r->traj, &r->st, r->err, sizeof r->err) != 0) goto done;
  if (!case_file(r, &p, "trajectory.csv") || sim_write_csv(r->c, &r->traj, p.s, r->err, sizeof r->err) != 0) goto done;
  if (!case_file(r, &p, "meta.json") || meta_write(r->c, &r->st, &r->traj, p.s, r->err, sizeof r->err) != 0) goto done;
  log_info("sim", "%s: %zu samples, %ld steps, %ld rhs evals (%.0f per unit tau), %.3f s", r->c->name, r->traj.n,
           r->st.nsteps, r->st.nrhs, (double)r->st.nrhs / (r->c->tau1 - r->c->tau0), r->st.seconds);
  rc = 0;
done:
  str_free(&p);
  return rc;
}

/* analysis: asymptotics, slow flows, steady states, exact response */
int stage_analysis(const pipe_opts *o, case_run *r) {
  (void)o;
  double t0 = cp_now();
  if (analysis_run(r->c, &r->traj, r->dir.s, &r->an, r->err, sizeof r->err) != 0) return -1;
  r->have_an = 1;
  cp_str line = {0};
  for (int m = 0; m < ANALYSIS_NMETHOD; m++)
    if (r->an.out[m].done && (analysis_methods[m].flags & ANALYSIS_BRANCHES))
      str_addf(&line, "%s %s %d", line.len ? "," : "", analysis_methods[m].short_label, r->an.out[m].nbranch);
  log_info("analysis", "%s: branches%s; %.2f s", r->c->name, str_cstr(&line), cp_now() - t0);
  str_free(&line);
  return 0;
}

/* GL contexts and llvmpipe's threads: one animation at a time */
static pthread_mutex_t render_lock = PTHREAD_MUTEX_INITIALIZER;

/* The picture's state at the times tau[] (n of them), from CVODE's dense output. */
static int frame_states(case_run *r, const double *tau, long n, cp_frame *fr) {
  const cp_case *c = r->c;
  double *y = malloc(sizeof(double) * 4 * (size_t)n);
  if (!y) {
    cp_errf(r->err, sizeof r->err, "frames: out of memory");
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

/* The group's animation (n frames into r->dir/frames) and, where ffmpeg is
 * installed, a video of it (never required). */
static int write_animation(const pipe_opts *o, case_run *r, const cp_anim_opts *a, const cp_scene *scene,
                           double unit, cp_str *p) {
  const cp_case *c = r->c;
  long n = anim_frame_count(a, c->tau0 / unit, c->tau1 / unit, r->err, sizeof r->err);
  (void)o;
  if (n < 0 || anim_check(a, n, r->dir.s, r->err, sizeof r->err) != 0) return -1;
  cp_frame *fr = calloc((size_t)n, sizeof *fr);
  double *tau = malloc(sizeof(double) * (size_t)n);
  cp_str mp4 = {0};
  int rc = -1;
  if (!fr || !tau || !case_file(r, p, "frames") || str_path(&mp4, r->dir.s, "animation.mp4") != 0) {
    cp_errf(r->err, sizeof r->err, "frames: out of memory for %ld frames", n);
    goto done;
  }
  for (long i = 0; i < n; i++) tau[i] = fmin(anim_frame_time(a, i) * unit, c->tau1);
  if (frame_states(r, tau, n, fr) != 0) goto done;
  if (anim_write_frames(a, scene, fr, n, p->s, &r->anst, r->err, sizeof r->err) != 0) goto done;
  r->nframes = n;
  char verr[512];
  int v = anim_make_video(p->s, a->fps, mp4.s, verr, sizeof verr);
  if (v == 0)
    r->have_mp4 = 1;
  else if (v < 0)
    log_warn("render", "%s: %s", c->name, verr);
  else
    log_debug("render", "%s: %s", c->name, verr);
  rc = 0;
done:
  free(fr);
  free(tau);
  str_free(&mp4);
  return rc;
}

int stage_frames_renders(const pipe_opts *o, const cp_case *c) {
  const cp_anim_opts *a = &c->anim;
  return (case_sel_has(a->cases, c->index, c->ngroup) && !o->no_frames) ||
         (a->still_at >= 0 && case_sel_has(c->plot.cases, c->index, c->ngroup));
}

/* frames: the group's animation (animation.cases, default the first case) and the still */
int stage_frames(const pipe_opts *o, case_run *r) {
  const cp_case *c = r->c;
  cp_anim_opts a = c->anim;
  if (o->backend[0]) snprintf(a.backend, sizeof a.backend, "%s", o->backend);
  if (!a.time_in_tau && !c->physical) {
    cp_errf(r->err, sizeof r->err, "animation: time_unit 'seconds' needs physical parameters (use 'tau')");
    return -1;
  }
  double w1 = c->physical ? c->phys.omega1 : 1.0;
  double unit = a.time_in_tau ? 1.0 : w1; /* tau per window unit */
  cp_scene scene;
  render_scene_defaults(&scene, c->physical ? c->phys.l : 1.0);
  scene.x_scale = a.x_scale;
  /* nothing to draw (not among animation.cases, no still): no wait for the GL lock either */
  if (!stage_frames_renders(o, c)) return 0;
  int rc = -1;
  cp_str p = {0};
  double tw = cp_now();
  trace_span tsw;
  trace_begin(&tsw, "wait for render", c->name);
  pthread_mutex_lock(&render_lock);
  trace_end(&tsw);
  r->t_wait = cp_now() - tw; /* the stage's time excludes the wait for another case's frames */
  /* frames and the still only for the cases asked for (animation.cases, figures.cases) */
  if (case_sel_has(a.cases, c->index, c->ngroup) && !o->no_frames && write_animation(o, r, &a, &scene, unit, &p) != 0)
    goto done;
  if (a.still_at >= 0 && case_sel_has(c->plot.cases, c->index, c->ngroup)) {
    cp_frame f1;
    double ts = a.still_at * unit;
    if (ts < c->tau0 || ts > c->tau1) {
      cp_errf(r->err, sizeof r->err, "animation: still_at = %g lies outside the simulated range", a.still_at);
      goto done;
    }
    if (frame_states(r, &ts, 1, &f1) != 0) goto done;
    /* a figure of the registry (the paper's Fig. 1): parts labelled, no running numbers */
    fig_made *f = fig_list_add(&r->figs, fig_type_model, -1);
    fig_vars v = {0};
    str_clear(&p);
    if (!f || fig_file(&f->base, f->type, r->dir.s, c) != 0 || str_addf(&p, "%s.png", f->base.s) != 0 ||
        fig_var(&v, "t", "%g", a.still_at) != 0 || fig_var(&v, "unit", "%s", a.time_in_tau ? "(τ)" : "s") != 0 ||
        fig_var(&v, "x_scale", "%g", a.x_scale) != 0) {
      fig_vars_free(&v);
      cp_errf(r->err, sizeof r->err, "frames: out of memory");
      goto done;
    }
    int bad = anim_write_labelled_still(&a, &scene, &f1, p.s, r->err, sizeof r->err) != 0 ||
              fig_caption(f, &v, r->err, sizeof r->err) != 0;
    fig_vars_free(&v);
    if (bad) goto done;
    r->have_still = 1;
  }
  rc = 0;
done:
  pthread_mutex_unlock(&render_lock);
  str_free(&p);
  return rc;
}
