/* figtypes.c: the figure registry (fig_types[] at the end) and one draw
 * function per figure type: run state -> plain arrays -> figures.h. */
#include "figtypes.h"

#include "fig_fold2p.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fs.h"
#include "log.h"
#include "study.h"

/* ------------------------------------------------------------ small helpers */

struct fig_var_ {
  const char *name;
  cp_str value;
};

int fig_var(fig_vars *v, const char *name, const char *fmt, ...) {
  if (buf_grow((void **)&v->v, &v->cap, v->n + 1, sizeof *v->v) != 0) return -1;
  struct fig_var_ *x = &v->v[v->n];
  memset(x, 0, sizeof *x);
  x->name = name;
  va_list ap;
  va_start(ap, fmt);
  int rc = str_vaddf(&x->value, fmt, ap);
  va_end(ap);
  if (rc != 0) return -1;
  v->n++;
  return 0;
}

void fig_vars_free(fig_vars *v) {
  for (size_t i = 0; i < v->n; i++) str_free(&v->v[i].value);
  free(v->v);
  memset(v, 0, sizeof *v);
}

int fig_caption(fig_made *f, const fig_vars *v, char *err, size_t errsz) {
  const char *t = f->type->caption;
  str_clear(&f->caption);
  for (;;) {
    const char *open = strchr(t, '{');
    if (!open) return str_add(&f->caption, t) == 0 ? 0 : (cp_errf(err, errsz, "figures: out of memory"), -1);
    const char *close = strchr(open, '}');
    if (str_addn(&f->caption, t, (size_t)(open - t)) != 0) break;
    size_t len = close ? (size_t)(close - open - 1) : 0;
    size_t i = 0;
    while (close && i < v->n && !(strlen(v->v[i].name) == len && !strncmp(v->v[i].name, open + 1, len))) i++;
    if (!close || i == v->n) {
      cp_errf(err, errsz, "figure type '%s': its caption names {%.*s}, which its draw function did not set",
              f->type->id, close ? (int)len : 10, open + 1);
      return -1;
    }
    if (str_add(&f->caption, str_cstr(&v->v[i].value)) != 0) break;
    t = close + 1;
  }
  cp_errf(err, errsz, "figures: out of memory");
  return -1;
}

int fig_file(cp_str *out, const fig_type *t, const char *dir, const cp_case *c) {
  str_clear(out);
  if (str_path(out, dir, t->file ? t->file : "fig_") != 0) return -1;
  if (!t->file && str_add(out, t->id) != 0) return -1;
  /* case rows are named after the case: a group page shows several side by side */
  if (t->scope == FIG_CASE && !t->file && str_addf(out, "_%s", c->name) != 0) return -1;
  /* a fixed name (the still) too when the case is one of a sweep's */
  if (t->scope == FIG_CASE && t->file && c->sweep_key[0] && str_addf(out, "_%s", c->name) != 0) return -1;
  return 0;
}

fig_made *fig_list_add(fig_list *l, const fig_type *t, int ci) {
  if (buf_grow((void **)&l->f, &l->cap, l->n + 1, sizeof *l->f) != 0) return NULL;
  fig_made *f = &l->f[l->n++];
  memset(f, 0, sizeof *f);
  f->type = t;
  f->ci = ci;
  return f;
}

void fig_list_free(fig_list *l) {
  for (size_t i = 0; i < l->n; i++) {
    str_free(&l->f[i].base);
    str_free(&l->f[i].caption);
  }
  free(l->f);
  memset(l, 0, sizeof *l);
}

int fig_options(const pipe_opts *o, const cp_case *c, fig_opts *fo, char *err, size_t errsz) {
  fig_opts_default(fo);
  return fig_opts_from(o->formats[0] ? o->formats : c->plot.formats, o->width_mm > 0 ? o->width_mm : c->plot.width_mm,
                       o->width_mm > 0 ? 0.0 : c->plot.height_mm, c->plot.font_pt, o->dpi > 0 ? o->dpi : c->plot.dpi,
                       fo, err, errsz);
}

/* Pango markup needs &, <, > escaped in labels taken from case files. */
static int markup_escape(cp_str *out, const char *s) {
  for (; *s; s++) {
    const char *rep = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;" : NULL;
    if (rep ? str_add(out, rep) != 0 : str_addn(out, s, 1) != 0) return -1;
  }
  return str_add(out, ""); /* a label may be empty: still a string */
}

/* Temporary arrays of one figure, freed together. */
typedef struct {
  void **p;
  size_t n, cap;
} scratch;

static void *scratch_alloc(scratch *s, size_t bytes) {
  if (buf_grow((void **)&s->p, &s->cap, s->n + 1, sizeof *s->p) != 0) return NULL;
  void *q = calloc(1, bytes ? bytes : 1);
  if (q) s->p[s->n++] = q;
  return q;
}

static void scratch_free(scratch *s) {
  for (size_t i = 0; i < s->n; i++) free(s->p[i]);
  free(s->p);
  memset(s, 0, sizeof *s);
}

static const char *model_name(const cp_case *c) {
  return c->model == CP_MODEL_FULL ? "full (6)–(7)" : "small-angle (8)–(9)";
}

/* ------------------------------------------------------------ draw functions */

/* time histories of every case (the paper's Figs 2-5) */
static int draw_time_history(const fig_job *j, char *err, size_t errsz) {
  const group_run *gr = j->gr;
  const cp_case *c0 = &gr->g->cases[0];
  scratch sc = {0};
  fig_th_case *th = scratch_alloc(&sc, sizeof *th * (size_t)gr->g->ncase);
  int k = 0, rc = -1;
  if (!th) goto nomem;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (r->failed || !study_curve_shown(gr->g, i)) continue;
    double *xi = scratch_alloc(&sc, sizeof(double) * r->traj.n), *t = scratch_alloc(&sc, sizeof(double) * r->traj.n);
    if (!xi || !t) goto nomem;
    for (size_t q = 0; q < r->traj.n; q++) xi[q] = r->traj.y[4 * q], t[q] = r->traj.y[4 * q + 2];
    th[k++] = (fig_th_case){j->labels[i], r->traj.n, r->traj.tau, xi, t};
  }
  rc = 1;
  if (k > 0) {
    rc = fig_time_history(th, k, c0->plot.windows[0], c0->plot.windows[1], j->fo, j->base, err, errsz);
    if (rc == 0 && (fig_var(j->vars, "model", "%s", model_name(c0)) != 0 ||
                    fig_var(j->vars, "w1", "%g", c0->plot.windows[0]) != 0 ||
                    fig_var(j->vars, "w2", "%g", c0->plot.windows[1]) != 0 ||
                    fig_var(j->vars, "note", "%s", c0->figure_note) != 0))
      goto nomem;
  }
  goto done;
nomem:
  cp_errf(err, errsz, "figures: out of memory");
  rc = -1;
done:
  scratch_free(&sc);
  return rc;
}

/* slow-flow amplitudes and phases (the paper's Figs 6-9) of flow fl */
static int draw_modulation(const fig_job *j, sf_kind fl, char *err, size_t errsz) {
  const group_run *gr = j->gr;
  scratch sc = {0};
  fig_mod_case *mc = scratch_alloc(&sc, sizeof *mc * (size_t)gr->g->ncase);
  int k = 0, rc = -1;
  if (!mc) goto nomem;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (r->failed || !r->have_an || r->an.hist[fl].n == 0 || !study_curve_shown(gr->g, i)) continue;
    const analysis_history *h = &r->an.hist[fl];
    double *a = scratch_alloc(&sc, sizeof(double) * h->n), *b = scratch_alloc(&sc, sizeof(double) * h->n);
    if (!a || !b) goto nomem;
    for (size_t q = 0; q < h->n; q++) a[q] = h->u[4 * q], b[q] = h->u[4 * q + 1];
    mc[k++] = (fig_mod_case){j->labels[i], h->n, h->tau, a, b, h->delta, h->gamma};
  }
  rc = k > 0 ? fig_modulation(mc, k, FIG_MOD_BOTH, fl == SF_PAPER34 ? "paper eq. (34)" : "corrected slow flow", j->fo,
                              j->base, err, errsz)
             : 1;
  goto done;
nomem:
  cp_errf(err, errsz, "figures: out of memory");
done:
  scratch_free(&sc);
  return rc;
}

static int draw_modulation_paper34(const fig_job *j, char *err, size_t errsz) {
  return draw_modulation(j, SF_PAPER34, err, errsz);
}

static int draw_modulation_corrected(const fig_job *j, char *err, size_t errsz) {
  return draw_modulation(j, SF_CORRECTED, err, errsz);
}

/* one plotted branch from an analysis branch (stable: 1 unless unstable) */
static int plot_branch(scratch *sc, const analysis_branch *ab, fig_branch *out) {
  unsigned char *s = scratch_alloc(sc, (size_t)ab->n);
  if (!s) return -1;
  for (int q = 0; q < ab->n; q++) s[q] = ab->stable[q] >= 0;
  *out = (fig_branch){(size_t)ab->n, ab->sigma1, ab->a, ab->b, s};
  return 0;
}

/* Where event e lies on its branch when the method did not record it: the
 * segment that brackets its sigma1 (one whose stability changes first: a
 * fold or NS point is where it does), linearly interpolated; else the
 * nearest point. */
static void event_point(const analysis_branch *br, const analysis_event *e, double *a, double *b) {
  *a = e->a, *b = e->b;
  if (isfinite(*a) && isfinite(*b)) return;
  int best[2] = {-1, -1}; /* nearest segment: any, one whose stability changes */
  double dist[2] = {INFINITY, INFINITY};
  for (int q = 0; q + 1 < br->n; q++) {
    double lo = fmin(br->sigma1[q], br->sigma1[q + 1]), hi = fmax(br->sigma1[q], br->sigma1[q + 1]);
    double d = e->sigma1 < lo ? lo - e->sigma1 : e->sigma1 > hi ? e->sigma1 - hi : 0.0;
    int change = (br->stable[q] >= 0) != (br->stable[q + 1] >= 0);
    for (int k = 0; k <= change; k++)
      if (d < dist[k]) dist[k] = d, best[k] = q;
  }
  int q = best[1] >= 0 && dist[1] <= 1e-9 + dist[0] ? best[1] : best[0];
  if (q < 0) {
    *a = *b = NAN;
    return;
  }
  double s0 = br->sigma1[q], s1 = br->sigma1[q + 1];
  double t = s1 != s0 ? (e->sigma1 - s0) / (s1 - s0) : 0.5;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  *a = br->a[q] + t * (br->a[q + 1] - br->a[q]);
  *b = br->b[q] + t * (br->b[q + 1] - br->b[q]);
}

/* The folds (x) and Neimark-Sacker points (diamonds; a slow flow's Hopf
 * points are the orbit's NS points) of method m into ev (n so far). */
static void frc_events(const analysis_out *m, int exact, fig_event *ev, int *n) {
  for (int q = 0; q < m->nevent; q++) {
    const analysis_event *e = &m->ev[q];
    int fold = !strcmp(e->kind, "fold"), ns = !strcmp(e->kind, "Neimark-Sacker") || !strcmp(e->kind, "hopf");
    if (!(fold || ns) || e->branch < 0 || e->branch >= m->nbranch) continue;
    fig_event *f = &ev[(*n)++];
    f->kind = fold ? FIG_EV_FOLD : FIG_EV_NS;
    f->exact = exact;
    f->sigma1 = e->sigma1;
    event_point(&m->br[e->branch], e, &f->a, &f->b);
  }
}

/* frequency responses (the paper's Figs 10-13) of method m, each case with its exact response */
static int draw_frc(const fig_job *j, int m, char *err, size_t errsz) {
  static const char *vlab[2] = {"linear ω<sub>a</sub>", "linear ω<sub>b</sub>"};
  const group_run *gr = j->gr;
  scratch sc = {0};
  fig_frc_case *fc = scratch_alloc(&sc, sizeof *fc * (size_t)gr->g->ncase);
  int k = 0, any = 0, rc = -1;
  if (!fc) goto nomem;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (r->failed || !r->have_an || !study_curve_shown(gr->g, i)) continue;
    const analysis_out *mm = &r->an.out[m];
    const analysis_out *ex = r->an.out[ANALYSIS_EXACT].done ? &r->an.out[ANALYSIS_EXACT] : NULL;
    const analysis_out *sw = r->an.out[ANALYSIS_SWEEPS].done ? &r->an.out[ANALYSIS_SWEEPS] : NULL;
    int nb = mm->nbranch, ne = ex ? ex->nbranch : 0, ns = sw ? (sw->nbranch < 2 ? sw->nbranch : 2) : 0;
    fig_branch *b = scratch_alloc(&sc, sizeof *b * (size_t)(nb + ne + ns));
    fig_event *ev = scratch_alloc(&sc, sizeof *ev * (size_t)(mm->nevent + (ex ? ex->nevent : 0)));
    double *vl = scratch_alloc(&sc, sizeof(double) * 2);
    const char **vn = scratch_alloc(&sc, sizeof(char *) * 2);
    if (!b || !ev || !vl || !vn) goto nomem;
    for (int q = 0; q < nb + ne + ns; q++)
      if (plot_branch(&sc, q < nb ? &mm->br[q] : q < nb + ne ? &ex->br[q - nb] : &sw->br[q - nb - ne], &b[q]) != 0)
        goto nomem;
    int nev = 0;
    frc_events(mm, 0, ev, &nev);
    if (ex) frc_events(ex, 1, ev, &nev);
    /* the linear natural frequencies that fall in the range */
    cp_scalings s;
    case_scalings(r->c, &s);
    int nv = 0;
    for (int q = 0; q < 2; q++) {
      double s1 = s.w_lin[q] - 1.0;
      /* each line named by its own mode (only omega_b may be in range) */
      if (isfinite(s1) && s1 >= r->c->analysis.sigma1_min && s1 <= r->c->analysis.sigma1_max)
        vn[nv] = vlab[q], vl[nv++] = s1;
    }
    fc[k++] = (fig_frc_case){j->labels[i], nb, b, ne, b + nb, nv, vl, nv ? vn : NULL, nev, ev, ns, b + nb + ne};
    any += nb + ne;
  }
  rc = 1;
  if (k > 0 && any > 0) {
    rc = fig_frc(fc, k,
                 m == ANALYSIS_PAPER34 ? "paper eq. (34)" : m == ANALYSIS_MODAL ? "modal averaging" : "corrected slow flow",
                 j->fo, j->base, err, errsz);
    if (rc == 0 && fig_var(j->vars, "sigma2", "%g", gr->g->cases[0].analysis.sigma2) != 0) goto nomem;
  }
  goto done;
nomem:
  cp_errf(err, errsz, "figures: out of memory");
  rc = -1;
done:
  scratch_free(&sc);
  return rc;
}

static int draw_frc_paper34(const fig_job *j, char *err, size_t errsz) { return draw_frc(j, ANALYSIS_PAPER34, err, errsz); }

static int draw_frc_corrected(const fig_job *j, char *err, size_t errsz) {
  return draw_frc(j, ANALYSIS_CORRECTED, err, errsz);
}

static int draw_frc_modal(const fig_job *j, char *err, size_t errsz) { return draw_frc(j, ANALYSIS_MODAL, err, errsz); }

/* the exact response over both coupled modes (the wide row), each case's
 * over its own window, with both linear frequencies marked */
static int draw_frc_wide(const fig_job *j, char *err, size_t errsz) {
  static const char *vlab[2] = {"linear ω<sub>a</sub>", "linear ω<sub>b</sub>"};
  const group_run *gr = j->gr;
  scratch sc = {0};
  fig_frc_case *fc = scratch_alloc(&sc, sizeof *fc * (size_t)gr->g->ncase);
  cp_str evs = {0};
  int k = 0, rc = -1, nfold = 0, nns = 0;
  double lo = INFINITY, hi = -INFINITY;
  if (!fc) goto nomem;
  for (int i = 0; i < gr->g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    if (r->failed || !r->have_an || !study_curve_shown(gr->g, i) || !r->an.out[ANALYSIS_WIDE].done) continue;
    const analysis_out *w = &r->an.out[ANALYSIS_WIDE];
    fig_branch *b = scratch_alloc(&sc, sizeof *b * (size_t)w->nbranch);
    fig_event *ev = scratch_alloc(&sc, sizeof *ev * (size_t)w->nevent);
    double *vl = scratch_alloc(&sc, sizeof(double) * 2);
    const char **vn = scratch_alloc(&sc, sizeof(char *) * 2);
    if (!b || !ev || !vl || !vn) goto nomem;
    for (int q = 0; q < w->nbranch; q++)
      if (plot_branch(&sc, &w->br[q], &b[q]) != 0) goto nomem;
    int nev = 0;
    frc_events(w, 1, ev, &nev);
    /* the caption's list, by case when the figure has several */
    if (gr->g->ncase > 1 && w->nevent > 0 && str_addf(&evs, "%s%s: ", evs.len ? "; " : "", r->c->label) != 0) goto nomem;
    for (int q = 0; q < w->nevent; q++) {
      int fold = !strcmp(w->ev[q].kind, "fold");
      nfold += fold, nns += !fold;
      if (str_addf(&evs, "%s%s σ₁ = %.5g", q ? ", " : "", fold ? "fold" : "NS", w->ev[q].sigma1) != 0) goto nomem;
    }
    cp_scalings s;
    case_scalings(r->c, &s);
    int nv = 0;
    for (int q = 0; q < 2; q++)
      if (isfinite(s.w_lin[q]) && s.w_lin[q] - 1.0 >= w->smin && s.w_lin[q] - 1.0 <= w->smax)
        vn[nv] = vlab[q], vl[nv++] = s.w_lin[q] - 1.0;
    lo = fmin(lo, w->smin), hi = fmax(hi, w->smax);
    fc[k++] = (fig_frc_case){j->labels[i], 0, NULL, w->nbranch, b, nv, vl, nv ? vn : NULL, nev, ev, 0, NULL};
  }
  rc = 1;
  if (k > 0) {
    rc = fig_frc(fc, k, "exact over both coupled modes", j->fo, j->base, err, errsz);
    const cp_case *c0 = &gr->g->cases[0];
    if (rc == 0 && (fig_var(j->vars, "lo", "%.4g", lo) != 0 || fig_var(j->vars, "hi", "%.4g", hi) != 0 ||
                    fig_var(j->vars, "smin", "%g", c0->analysis.sigma1_min) != 0 ||
                    fig_var(j->vars, "smax", "%g", c0->analysis.sigma1_max) != 0 ||
                    fig_var(j->vars, "events", "%s", nfold + nns ? str_cstr(&evs) : "none") != 0))
      goto nomem;
  }
  goto done;
nomem:
  cp_errf(err, errsz, "figures: out of memory");
  rc = -1;
done:
  str_free(&evs);
  scratch_free(&sc);
  return rc;
}

/* the MMS reconstruction of one case against its integration */
static int draw_mms_vs_exact(const fig_job *j, char *err, size_t errsz) {
  const case_run *r = j->r;
  if (!r->have_an || r->an.n_mms == 0 || r->an.n_mms != r->traj.n) return 1;
  size_t n = r->traj.n;
  double *xi = malloc(sizeof(double) * n), *th = malloc(sizeof(double) * n);
  cp_str label = {0};
  int rc = -1;
  if (!xi || !th || markup_escape(&label, r->c->label) != 0 ||
      str_add(&label, ": second-order multiple scales vs numerical integration") != 0) {
    cp_errf(err, errsz, "figures: out of memory");
    goto done;
  }
  for (size_t i = 0; i < n; i++) xi[i] = r->traj.y[4 * i], th[i] = r->traj.y[4 * i + 2];
  fig_compare_data d = {label.s, n, r->traj.tau, xi, r->an.mms_xi, th, r->an.mms_th};
  rc = fig_compare(&d, 1, j->fo, j->base, err, errsz);
  if (rc == 0 && (fig_var(j->vars, "model", "%s", model_name(r->c)) != 0 ||
                  fig_var(j->vars, "err_xi", "%.3g", r->an.mms_err_xi) != 0 ||
                  fig_var(j->vars, "err_th", "%.3g", r->an.mms_err_th) != 0)) {
    cp_errf(err, errsz, "figures: out of memory");
    rc = -1;
  }
done:
  free(xi);
  free(th);
  str_free(&label);
  return rc;
}

/* ------------------------------------------------------------ the stages */

/* Draw row t (into list l at dir) for the group, or for case ci. */
static int draw_one(const fig_type *t, const fig_opts *fo, const group_run *gr, const case_run *r, int ci,
                    const char *const *labels, const char *dir, fig_list *l, char *err, size_t errsz) {
  cp_str base = {0};
  fig_vars v = {0};
  int rc = -1;
  /* case rows are named after their case, group rows after nothing but the row */
  if (fig_file(&base, t, dir, r ? r->c : &gr->g->cases[0]) != 0) {
    cp_errf(err, errsz, "figures: out of memory");
    goto done;
  }
  fig_job j = {fo, gr, r, labels, base.s, &v};
  double t0 = cp_now();
  rc = t->draw(&j, err, errsz);
  log_debug("figures", "%s: %s %.3f s", r ? r->c->name : gr->g->name, t->id, cp_now() - t0);
  if (rc != 0) {
    rc = rc > 0 ? 0 : -1;
    goto done;
  }
  fig_made *f = fig_list_add(l, t, ci);
  if (!f) {
    cp_errf(err, errsz, "figures: out of memory");
    rc = -1;
    goto done;
  }
  f->base = base;
  base = (cp_str){0};
  rc = fig_caption(f, &v, err, errsz);
done:
  str_free(&base);
  fig_vars_free(&v);
  return rc;
}

int stage_case_figures(const pipe_opts *o, case_run *r) {
  if (!case_sel_has(r->c->plot.cases, r->c->index, r->c->ngroup)) return 0; /* figures.cases */
  fig_opts fo;
  if (fig_options(o, r->c, &fo, r->err, sizeof r->err) != 0) return -1;
  for (size_t i = 0; i < n_fig_types; i++) {
    const fig_type *t = &fig_types[i];
    if (t->scope != FIG_CASE || !t->draw) continue;
    if (draw_one(t, &fo, NULL, r, -1, NULL, r->dir.s, &r->figs, r->err, sizeof r->err) != 0) return -1;
  }
  return 0;
}

int stage_group_figures(const pipe_opts *o, group_run *gr, char *err, size_t errsz) {
  double t0 = cp_now();
  const cp_group *g = gr->g;
  int nok = 0, rc = -1;
  for (int i = 0; i < g->ncase; i++) nok += !gr->runs[i].failed;
  if (nok == 0 || !g->cases[0].plot.enabled) return 0;
  fig_opts fo;
  if (fs_mkdirs(gr->dir.s, err, errsz) != 0 || fig_options(o, &g->cases[0], &fo, err, errsz) != 0) return -1;
  fo.palette = study_palette(g, fo.palette); /* up to 8 curves a panel, no colour twice */
  cp_str *esc = calloc((size_t)g->ncase, sizeof *esc);
  const char **labels = calloc((size_t)g->ncase, sizeof *labels);
  if (!esc || !labels) {
    cp_errf(err, errsz, "figures: out of memory");
    goto done;
  }
  for (int i = 0; i < g->ncase; i++) {
    if (markup_escape(&esc[i], g->cases[i].label) != 0) {
      cp_errf(err, errsz, "figures: out of memory");
      goto done;
    }
    labels[i] = esc[i].s;
  }
  rc = 0;
  for (size_t i = 0; i < n_fig_types && rc == 0; i++)
    if (fig_types[i].scope == FIG_GROUP && fig_types[i].draw)
      rc = draw_one(&fig_types[i], &fo, gr, NULL, -1, labels, gr->dir.s, &gr->figs, err, errsz);
done:
  for (int i = 0; esc && i < g->ncase; i++) str_free(&esc[i]);
  free(esc);
  free(labels);
  gr->t_figs = cp_now() - t0;
  return rc;
}

/* study maps (study.h): one row per headline quantity, drawn for groups
 * with two or more sweep keys only */
#define STUDY_MAP(q, id)                                                          \
  static int draw_map_##id(const fig_job *j, char *err, size_t errsz) {            \
    int rc = study_map(j->gr, q, j->fo, j->base, err, errsz);                     \
    if (rc == 0 && fig_var(j->vars, "what", "%s", study_quantities[q].title) != 0) \
      return -1;                                                                  \
    return rc;                                                                    \
  }
STUDY_MAP(0, peak_a_exact)
STUDY_MAP(1, peak_b_exact)
STUDY_MAP(2, stable_orbits)
STUDY_MAP(3, hysteresis_width)
STUDY_MAP(4, peak_a_corrected)
STUDY_MAP(5, peak_a_paper34)
STUDY_MAP(6, err34_peak)
STUDY_MAP(7, mms_err_xi)
STUDY_MAP(8, sim_max_xi)
STUDY_MAP(9, sim_max_theta)

/* ------------------------------------------------------------ the registry */

static const char *paper_model(const cp_case *c) { return c->pfig_model; }
static const char *paper_time_history(const cp_case *c) { return c->pfig_time_history; }
static const char *paper_modulation(const cp_case *c) { return c->pfig_modulation; }
static const char *paper_frc(const cp_case *c) { return c->pfig_frc; }

#define FRC_CAPTION_TAIL                                                                                            \
  " Steady amplitudes a (of ξ) and b (of θ) against σ₁ (p = 1 + σ₁, σ₂ = {sigma2}): solid = not unstable, "         \
  "dashed = unstable (eigenvalues of the 4×4 Jacobian). Open circles: the exact periodic responses of the full "     \
  "equations (shooting + continuation; first-harmonic amplitudes; solid/dashed by their Floquet multipliers), "     \
  "where computed. " FRC_CAPTION_MARKS

/* the markers every frequency response shares */
#define FRC_CAPTION_MARKS                                                                                           \
  "×: folds, ◇: Neimark–Sacker points (of a slow flow: its Hopf points), in the colour of the curve they lie on. "  \
  "Triangles and squares: the up- and down-sweeps in time, filled where settled on a periodic orbit, open where "  \
  "not (the largest amplitude of the modulated motion), arrows at their jumps. Dotted vertical lines: the coupled "  \
  "linear natural "                                                                                                \
  "frequencies of (6)–(7), one label per frequency in each panel where it covers no curve, marker or other label."

#define MAP_CAPTION                                                                                           \
  "{what}, over the study's first two sweep keys (a third: one map per value, one colour scale). Cells sit at " \
  "the swept values; hatched: not computed for that case, or the case failed. The CSV holds the map in long "   \
  "form; study.html in this page's folder lists every case."
#define MAP_ROW(name)                                                                                        \
  {.id = "map_" #name, .scope = FIG_GROUP, .draw = draw_map_##name, .title = "Study map", .caption = MAP_CAPTION, \
   .section = "Study maps"}

const fig_type fig_types[] = {
    /* made by stage_frames (the renderer), not drawn here */
    {.id = "model", .file = "still", .scope = FIG_CASE, .draw = NULL, .title = "The model, rendered",
     .caption = "Cart on spring and dashpot, uniform link hinged to it, the horizontal force F(t) at its lower end "
                "(arrow), at t = {t} {unit} of the simulation; cart displacement drawn ×{x_scale}.",
     .section = "The model", .paper = paper_model, .theory = 1},
    {.id = "time_history", .scope = FIG_GROUP, .draw = draw_time_history, .title = "Time histories ξ(τ), θ(τ)",
     .caption = "ξ(τ) and θ(τ) from CVODE's integration of the {model} equations, on τ ∈ [0, {w1}] (a, c) and "
                "[0, {w2}] (b, d). {note}",
     .section = "Time histories", .paper = paper_time_history, .theory = 5},
    {.id = "modulation_paper34", .scope = FIG_GROUP, .draw = draw_modulation_paper34,
     .title = "Amplitudes and phases: paper's eq. (34)",
     .caption = "Amplitudes a (of ξ), b (of θ) and phases δ, γ from the paper's modulation equations (34) as printed, "
                "integrated with CVODE from the case's initial amplitudes (the paper's Figs 6–9). (34) has no "
                "amplitude damping: compare with the corrected flow.",
     .section = "Slow flows", .paper = paper_modulation, .theory = 3},
    {.id = "modulation_corrected", .scope = FIG_GROUP, .draw = draw_modulation_corrected,
     .title = "Amplitudes and phases: corrected slow flow",
     .caption = "The same from the corrected first-order slow flow (damping, coupling and pendulum forcing restored; "
                "theory §7), integrated with CVODE.",
     .section = "Slow flows", .theory = 7},
    {.id = "frc_paper34", .scope = FIG_GROUP, .draw = draw_frc_paper34,
     .title = "Frequency response: paper's eq. (34)",
     .caption = "The paper's modulation equations (34): all steady states from the quintic in b (Figs 10–13)."
         FRC_CAPTION_TAIL,
     .section = "Frequency response", .paper = paper_frc, .theory = 3, .flags = FIG_THUMB},
    {.id = "frc_corrected", .scope = FIG_GROUP, .draw = draw_frc_corrected,
     .title = "Frequency response: corrected slow flow",
     .caption = "The corrected slow flow (theory §7): branches by continuation." FRC_CAPTION_TAIL,
     .section = "Frequency response", .theory = 7},
    {.id = "frc_modal", .scope = FIG_GROUP, .draw = draw_frc_modal,
     .title = "Frequency response: modal averaging",
     .caption = "The modal averaging (theory §8): the resonant coupled mode's slow flow, all steady states from one "
                "quintic, the other mode slaved; states with θ amplitude above 1 rad left out. Its errors against "
                "the exact response are in the accuracy table. Steady amplitudes a (of ξ) and b (of θ) against σ₁ "
                "(p = 1 + σ₁): solid = not unstable, dashed = unstable (eigenvalues of the slow flow's 2×2 "
                "Jacobian). Open circles: the exact periodic responses, where computed. " FRC_CAPTION_MARKS,
     .section = "Frequency response", .theory = 8},
    {.id = "frc_wide", .scope = FIG_GROUP, .draw = draw_frc_wide, .title = "Frequency response over both coupled modes",
     .caption = "The exact periodic responses of the full equations (harmonic balance, H by a convergence test and "
                "checked against shooting; first-harmonic amplitudes a of ξ and b of θ) over σ₁ ∈ [{lo}, {hi}], a "
                "window holding both coupled linear natural frequencies with half their gap on either side, and more "
                "below while the lower mode's hysteresis loop is open there (analysis.wide_range sets it, "
                "analysis.wide: false leaves it out); the case's window [{smin}, {smax}] is the figures above. Solid = stable, dashed = unstable (Floquet multipliers). Events: {events}. "
                "×: folds, ◇: Neimark–Sacker points, in their curve's colour. Dotted vertical lines: the coupled "
                "linear natural frequencies; the pendulum-like mode's peak leans to lower σ₁ as it grows (a softening "
                "spring).",
     .section = "Frequency response", .theory = 8},
    {.id = "fold2p", .scope = FIG_CASE, .draw = fig_draw_fold2p, .title = "Folds and Neimark–Sacker points in two parameters",
     .caption = "The {nfold} fold curve(s) (solid) and {nns} Neimark–Sacker curve(s) (long dashes) of the periodic "
                "response, continued from the case's folds and NS points in σ₁ and {q} (harmonic balance of the full "
                "equations, H = {H} harmonics). Inside a fold curve three periodic orbits coexist (hysteresis); "
                "where the NS curve is crossed the orbit loses stability to amplitude modulation. {ncusp} cusp(s) "
                "(triangles): the two folds merge and the hysteresis vanishes. Thin line: the case's {q} = {q0}, "
                "with the folds (×) and NS points (◇) of its response. An NS curve that ends on a fold curve meets it "
                "at a fold–Neimark–Sacker point, where the orbit it follows folds.",
     .section = "Frequency response"},
    {.id = "mms_vs_exact", .scope = FIG_CASE, .draw = draw_mms_vs_exact, .title = "MMS vs exact",
     .caption = "The paper's second-order multiple-scales solution (eqs. 13, 18–27, A and B by reconstitution) "
                "against CVODE's integration of the {model} equations; lower panel: |difference| on a log scale. "
                "max |ξ_MMS − ξ| = {err_xi}, max |θ_MMS − θ| = {err_th} rad.",
     .section = "Multiple scales vs exact integration", .theory = 2},
    MAP_ROW(peak_a_exact), MAP_ROW(peak_b_exact), MAP_ROW(stable_orbits), MAP_ROW(hysteresis_width),
    MAP_ROW(peak_a_corrected), MAP_ROW(peak_a_paper34), MAP_ROW(err34_peak), MAP_ROW(mms_err_xi),
    MAP_ROW(sim_max_xi), MAP_ROW(sim_max_theta),
};
const size_t n_fig_types = sizeof fig_types / sizeof fig_types[0];
const fig_type *const fig_type_model = &fig_types[0];
