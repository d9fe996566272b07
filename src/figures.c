/* figures.c: the paper's figure types on the plot module, plus their CSV. */
#include "figures.h"

#include <math.h>
#include <pango/pango.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "csv.h"
#include "fs.h"
#include "log.h"

#define XI "<i>ξ</i>"
#define THETA "<i>θ</i>"
#define TAU "<i>τ</i>"
#define SIGMA1 "<i>σ</i><sub>1</sub>"

void fig_opts_default(fig_opts *o) {
  memset(o, 0, sizeof *o);
  o->formats = PL_PNG | PL_SVG | PL_PDF;
  o->font_pt = 8.0;
  o->dpi = 300.0;
  o->palette = PL_BRIGHT;
}

int fig_opts_from(const char *formats, double width_mm, double height_mm, double font_pt,
                  double dpi, fig_opts *o, char *err, size_t errsz) {
  fig_opts_default(o);
  if (formats && *formats && pl_parse_formats(formats, &o->formats, err, errsz)) return -1;
  if (width_mm > 0) o->width_mm = width_mm;
  if (height_mm > 0) o->height_mm = height_mm;
  if (font_pt > 0) o->font_pt = font_pt;
  if (dpi > 0) o->dpi = dpi;
  return 0;
}

/* ---- helpers ---------------------------------------------------------- */

/* Figure size: defaults per type, height from aspect when not given. */
static pl_figure *make_figure(const fig_opts *o, int rows, int cols, double aspect, char *err,
                              size_t errsz) {
  pl_figure_opts fo = pl_figure_defaults();
  fo.width_mm = o->width_mm > 0 ? o->width_mm : PL_WIDTH_DOUBLE_MM;
  fo.height_mm = o->height_mm > 0 ? o->height_mm : fo.width_mm * aspect;
  /* a narrow (single-column) figure needs relatively more height per panel */
  if (o->height_mm <= 0 && fo.width_mm < 120.0 && cols > 1) fo.height_mm *= 1.35;
  fo.font_pt = o->font_pt > 0 ? o->font_pt : 8.0;
  fo.rows = rows;
  fo.cols = cols;
  fo.palette = o->palette;
  return pl_figure_create(&fo, err, errsz);
}

/* Start drawing every requested format of f to outbase.<ext> (helper
 * threads, plot.h); the figure's CSV is written meanwhile.  NULL + err. */
static pl_saving *save_start(pl_figure *f, const fig_opts *o, const char *outbase, char *err, size_t errsz) {
  return pl_figure_save_start(f, o->formats, o->dpi > 0 ? o->dpi : 300.0, outbase, err, errsz);
}

/* Markup -> plain UTF-8 for the CSV (sub/superscripts flattened). */
static void plain_text(const char *markup, char *out, size_t outsz) {
  char *txt = NULL;
  if (!markup) markup = "";
  if (pango_parse_markup(markup, -1, 0, NULL, &txt, NULL, NULL) && txt) {
    snprintf(out, outsz, "%s", txt);
    g_free(txt);
  } else {
    snprintf(out, outsz, "%s", markup);
  }
}

/* A CSV field, quoted when it holds a comma, quote or newline. */
static void csv_str(FILE *fp, const char *s) {
  if (!strpbrk(s, ",\"\n\r")) {
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  for (; *s; s++) {
    if (*s == '"') fputc('"', fp);
    fputc(*s, fp);
  }
  fputc('"', fp);
}

static int csv_open(cp_ofile *of, const char *outbase, char *err, size_t errsz) {
  cp_str path = {0};
  if (str_addf(&path, "%s.csv", outbase) != 0) {
    cp_errf(err, errsz, "%s: out of memory", outbase);
    return -1;
  }
  int rc = ofile_open(of, path.s, err, errsz);
  str_free(&path);
  return rc;
}

/* Finish the figure's formats (save_start), then put its CSV (of, written
 * meanwhile) in place, or remove it when either failed.  NULL of: the CSV
 * could not be opened (err says why); the formats are still waited for. */
static int save_finish(pl_saving *sv, cp_ofile *of, char *err, size_t errsz) {
  int rc = of ? 0 : -1;
  char ferr[512] = "";
  if (pl_figure_save_finish(sv, ferr, sizeof ferr) != 0 && rc == 0) {
    cp_errf(err, errsz, "%s", ferr);
    rc = -1;
  }
  if (!of) return -1;
  if (rc == 0 && ferror(of->fp)) {
    cp_errf(err, errsz, "%s: write error", of->path);
    rc = -1;
  }
  if (rc != 0) {
    ofile_abort(of);
    return -1;
  }
  return ofile_commit(of, err, errsz);
}

static const char *label_or(const char *l, int i, char *buf, size_t n) {
  if (l && *l) return l;
  snprintf(buf, n, "case %d", i + 1);
  return buf;
}

/* ---- time histories ---------------------------------------------------- */

int fig_time_history(const fig_th_case *c, int ncase, double w1, double w2, const fig_opts *o,
                     const char *outbase, char *err, size_t errsz) {
  if (!c || ncase < 1 || !o || !outbase) {
    cp_errf(err, errsz, "fig_time_history: no cases");
    return -1;
  }
  if (!(w1 > 0) || !isfinite(w1)) w1 = 100.0;
  if (!(w2 > 0) || !isfinite(w2)) w2 = 200.0;
  for (int i = 0; i < ncase; i++) {
    if (c[i].n > 0 && (!c[i].tau || !c[i].xi || !c[i].theta)) {
      cp_errf(err, errsz, "fig_time_history: case %d has %zu samples but no tau/xi/theta", i + 1,
              c[i].n);
      return -1;
    }
  }
  int rc = -1;
  pl_figure *f = make_figure(o, 2, 2, 0.62, err, errsz);
  if (!f) return -1;
  double win[2] = {w1, w2};
  for (int i = 0; i < ncase; i++) {
    char lb[32];
    pl_style st = pl_style_for(o->palette, i);
    if (pl_figure_add_legend(f, label_or(c[i].label, i, lb, sizeof lb), &st)) goto oom;
    for (int p = 0; p < 4; p++) {
      pl_axes *a = pl_figure_axes(f, p / 2, p % 2);
      const double *y = p < 2 ? c[i].xi : c[i].theta;
      if (pl_axes_add_series(a, c[i].tau, y, NULL, c[i].n, &st, NULL, err, errsz)) goto done;
    }
  }
  for (int p = 0; p < 4; p++) {
    pl_axes *a = pl_figure_axes(f, p / 2, p % 2);
    pl_axes_set_xlim(a, 0.0, win[p % 2]);
    pl_axes_set_grid(a, o->grid);
    if (pl_axes_set_labels(a, TAU, p < 2 ? XI : THETA " (rad)")) goto oom;
  }
  pl_saving *sv = save_start(f, o, outbase, err, errsz);
  if (!sv) goto done;

  /* CSV: the samples inside the longer window */
  cp_ofile of;
  if (csv_open(&of, outbase, err, errsz)) {
    save_finish(sv, NULL, err, errsz);
    goto done;
  }
  fprintf(of.fp, "case,tau,xi,theta_rad\n");
  double wmax = fmax(w1, w2);
  for (int i = 0; i < ncase; i++) {
    char lb[32], plain[512];
    plain_text(label_or(c[i].label, i, lb, sizeof lb), plain, sizeof plain);
    for (size_t k = 0; k < c[i].n; k++) {
      if (c[i].tau[k] < 0.0 || c[i].tau[k] > wmax) continue;
      csv_str(of.fp, plain);
      fputc(',', of.fp);
      csv_num(of.fp, c[i].tau[k]);
      fputc(',', of.fp);
      csv_num(of.fp, c[i].xi[k]);
      fputc(',', of.fp);
      csv_num(of.fp, c[i].theta[k]);
      fputc('\n', of.fp);
    }
  }
  if (save_finish(sv, &of, err, errsz)) goto done;
  rc = 0;
  goto done;
oom:
  cp_errf(err, errsz, "fig_time_history: out of memory");
done:
  pl_figure_destroy(f);
  return rc;
}

/* ---- modulation (slow flow) --------------------------------------------- */

int fig_modulation(const fig_mod_case *c, int ncase, fig_mod_kind kind, const char *flow,
                   const fig_opts *o, const char *outbase, char *err, size_t errsz) {
  if (!c || ncase < 1 || !o || !outbase) {
    cp_errf(err, errsz, "fig_modulation: no cases");
    return -1;
  }
  if (kind != FIG_MOD_AMPLITUDES && kind != FIG_MOD_PHASES && kind != FIG_MOD_BOTH) {
    cp_errf(err, errsz, "fig_modulation: unknown kind %d", (int)kind);
    return -1;
  }
  /* the quantities shown, in panel order */
  int q[4], nq = 0;
  if (kind & FIG_MOD_AMPLITUDES) {
    q[nq++] = 0;
    q[nq++] = 1;
  }
  if (kind & FIG_MOD_PHASES) {
    q[nq++] = 2;
    q[nq++] = 3;
  }
  static const char *const ylab[4] = {"<i>a</i>", "<i>b</i>", "<i>δ</i> (rad)", "<i>γ</i> (rad)"};
  for (int i = 0; i < ncase; i++) {
    const double *arr[4] = {c[i].a, c[i].b, c[i].delta, c[i].gamma};
    if (c[i].n > 0 && !c[i].tau) goto missing;
    for (int k = 0; k < nq; k++)
      if (c[i].n > 0 && !arr[q[k]]) goto missing;
    continue;
  missing:
    cp_errf(err, errsz, "fig_modulation: case %d lacks tau or a plotted quantity", i + 1);
    return -1;
  }
  int rc = -1;
  int rows = nq == 4 ? 2 : 1;
  pl_figure *f = make_figure(o, rows, 2, rows == 2 ? 0.62 : 0.36, err, errsz);
  if (!f) return -1;
  char title[256];
  snprintf(title, sizeof title, "Modulation equations: %s", flow && *flow ? flow : "slow flow");
  if (pl_figure_set_title(f, title)) goto oom;
  for (int i = 0; i < ncase; i++) {
    char lb[32];
    const double *arr[4] = {c[i].a, c[i].b, c[i].delta, c[i].gamma};
    pl_style st = pl_style_for(o->palette, i);
    if (pl_figure_add_legend(f, label_or(c[i].label, i, lb, sizeof lb), &st)) goto oom;
    for (int k = 0; k < nq; k++) {
      pl_axes *a = pl_figure_axes(f, k / 2, k % 2);
      if (pl_axes_add_series(a, c[i].tau, arr[q[k]], NULL, c[i].n, &st, NULL, err, errsz))
        goto done;
    }
  }
  for (int k = 0; k < nq; k++) {
    pl_axes *a = pl_figure_axes(f, k / 2, k % 2);
    pl_axes_set_grid(a, o->grid);
    if (pl_axes_set_labels(a, TAU, ylab[q[k]])) goto oom;
  }
  pl_saving *sv = save_start(f, o, outbase, err, errsz);
  if (!sv) goto done;

  cp_ofile of;
  if (csv_open(&of, outbase, err, errsz)) {
    save_finish(sv, NULL, err, errsz);
    goto done;
  }
  static const char *const col[4] = {"a", "b", "delta_rad", "gamma_rad"};
  fprintf(of.fp, "case,tau");
  for (int k = 0; k < nq; k++) fprintf(of.fp, ",%s", col[q[k]]);
  fputc('\n', of.fp);
  for (int i = 0; i < ncase; i++) {
    char lb[32], plain[512];
    const double *arr[4] = {c[i].a, c[i].b, c[i].delta, c[i].gamma};
    plain_text(label_or(c[i].label, i, lb, sizeof lb), plain, sizeof plain);
    for (size_t j = 0; j < c[i].n; j++) {
      csv_str(of.fp, plain);
      fputc(',', of.fp);
      csv_num(of.fp, c[i].tau[j]);
      for (int k = 0; k < nq; k++) {
        fputc(',', of.fp);
        csv_num(of.fp, arr[q[k]][j]);
      }
      fputc('\n', of.fp);
    }
  }
  if (save_finish(sv, &of, err, errsz)) goto done;
  rc = 0;
  goto done;
oom:
  cp_errf(err, errsz, "fig_modulation: out of memory");
done:
  pl_figure_destroy(f);
  return rc;
}

/* ---- frequency response --------------------------------------------------- */

/* Series flags for a branch: 1 where unstable (the plot's convention). */
static unsigned char *unstable_flags(const fig_branch *b) {
  unsigned char *u = malloc(b->n ? b->n : 1);
  if (!u) return NULL;
  for (size_t i = 0; i < b->n; i++) u[i] = b->stable ? (b->stable[i] == 0) : 0;
  return u;
}

static int check_branches(const fig_branch *b, int n, int ci, const char *what, char *err,
                          size_t errsz) {
  if (n > 0 && !b) {
    cp_errf(err, errsz, "fig_frc: case %d: %d %s branches but no array", ci + 1, n, what);
    return -1;
  }
  for (int k = 0; k < n; k++) {
    if (b[k].n > 0 && (!b[k].sigma1 || !b[k].a || !b[k].b)) {
      cp_errf(err, errsz, "fig_frc: case %d: %s branch %d lacks sigma1, a or b", ci + 1, what,
              k + 1);
      return -1;
    }
  }
  return 0;
}

/* Does any case have slow-flow points?  Without them (an exact response
 * alone) the exact response takes its case's colour and legend entry. */
static int any_slow_flow(const fig_frc_case *c, int ncase) {
  for (int i = 0; i < ncase; i++)
    for (int k = 0; k < c[i].nbranch; k++)
      if (c[i].branch[k].n > 0) return 1;
  return 0;
}

/* The colour of case i's exact response: its own colour beside several
 * cases or alone, the palette's next one beside a single case's slow flow. */
static pl_rgb exact_color(const fig_opts *o, const fig_frc_case *c, int ncase, int i) {
  return pl_palette_color(o->palette, ncase == 1 && any_slow_flow(c, ncase) ? 1 : i);
}

pl_rgb fig_frc_event_color(const fig_opts *o, const fig_frc_case *c, int ncase, int i, int exact) {
  return exact ? exact_color(o, c, ncase, i) : pl_palette_color(o->palette, i);
}

/* Is step j -> j + 1 of sweep w a jump: larger than a fifth of the sweep's
 * range in a or in b?  Judged on both, so both panels arrow the same steps. */
static int sweep_jump(const fig_branch *w, size_t j) {
  for (int q = 0; q < 2; q++) {
    const double *y = q ? w->b : w->a;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t k = 0; k < w->n; k++)
      if (isfinite(y[k])) lo = fmin(lo, y[k]), hi = fmax(hi, y[k]);
    if (hi > lo && isfinite(y[j]) && isfinite(y[j + 1]) && fabs(y[j + 1] - y[j]) > 0.2 * (hi - lo)) return 1;
  }
  return 0;
}

/* Arrows at the jumps of sweep w in the panel of y (= w->a or w->b), from
 * the last point before each jump to the first after it. */
static int sweep_arrows(pl_axes *ax, const fig_branch *w, const double *y, const pl_style *st, char *err,
                        size_t errsz) {
  for (size_t j = 0; j + 1 < w->n; j++) {
    if (!sweep_jump(w, j) || !isfinite(y[j]) || !isfinite(y[j + 1])) continue;
    if (pl_axes_add_arrow(ax, w->sigma1[j], y[j], w->sigma1[j + 1], y[j + 1], st, err, errsz)) return -1;
  }
  return 0;
}

/* Is x one of the first n values of v (to a millionth of the scale)? */
static int seen_before(const double *v, int n, double x) {
  for (int k = 0; k < n; k++)
    if (fabs(v[k] - x) <= 1e-6 * fmax(1.0, fabs(x))) return 1;
  return 0;
}

static void csv_point(FILE *fp, const char *plain, const char *curve, int branch, double s, double a, double b,
                      int stable) {
  csv_str(fp, plain);
  fprintf(fp, ",%s,%d,", curve, branch);
  csv_num(fp, s);
  fputc(',', fp);
  csv_num(fp, a);
  fputc(',', fp);
  csv_num(fp, b);
  fprintf(fp, ",%d\n", stable);
}

int fig_frc(const fig_frc_case *c, int ncase, const char *flow, const fig_opts *o,
            const char *outbase, char *err, size_t errsz) {
  if (!c || ncase < 1 || !o || !outbase) {
    cp_errf(err, errsz, "fig_frc: no cases");
    return -1;
  }
  int any_exact = 0, any_unstable = 0, any_ev[2] = {0, 0}, any_sweep[2] = {0, 0};
  for (int i = 0; i < ncase; i++) {
    if (c[i].nsweep > 2) { /* before the sweeps are read */
      cp_errf(err, errsz, "fig_frc: case %d: %d sweeps, at most 2 (up, down)", i + 1, c[i].nsweep);
      return -1;
    }
    if (check_branches(c[i].branch, c[i].nbranch, i, "slow-flow", err, errsz) ||
        check_branches(c[i].exact, c[i].nexact, i, "exact", err, errsz) ||
        check_branches(c[i].sweep, c[i].nsweep, i, "sweep", err, errsz))
      return -1;
    if ((c[i].nvline > 0 && !c[i].vline) || (c[i].nevent > 0 && !c[i].event) || c[i].nsweep > 2) {
      cp_errf(err, errsz, "fig_frc: case %d: marker lines or events without an array, or more than 2 sweeps", i + 1);
      return -1;
    }
    for (int k = 0; k < c[i].nexact; k++) any_exact |= c[i].exact[k].n > 0;
    for (int pass = 0; pass < 2; pass++) {
      const fig_branch *br = pass ? c[i].exact : c[i].branch;
      for (int k = 0; k < (pass ? c[i].nexact : c[i].nbranch); k++)
        for (size_t j = 0; br[k].stable && j < br[k].n; j++) any_unstable |= br[k].stable[j] == 0;
    }
    for (int k = 0; k < c[i].nevent; k++) any_ev[c[i].event[k].kind == FIG_EV_NS] = 1;
    for (int k = 0; k < c[i].nsweep; k++) any_sweep[k] |= c[i].sweep[k].n > 0;
  }
  int rc = -1, slow = any_slow_flow(c, ncase), any_unsettled = 0;
  double *vseen = NULL;
  unsigned char *vlabelled = NULL;
  int nvseen = 0;
  pl_figure *f = make_figure(o, 1, 2, 0.40, err, errsz);
  if (!f) return -1;
  char title[256];
  snprintf(title, sizeof title, "Frequency response: %s", flow && *flow ? flow : "slow flow");
  if (pl_figure_set_title(f, title)) goto oom;
  pl_axes *ax[2] = {pl_figure_axes(f, 0, 0), pl_figure_axes(f, 0, 1)};
  int nvl = 0;
  for (int i = 0; i < ncase; i++) nvl += c[i].nvline;
  vseen = malloc(sizeof *vseen * (size_t)(nvl > 0 ? nvl : 1));
  vlabelled = malloc((size_t)(nvl > 0 ? nvl : 1));
  if (!vseen || !vlabelled) goto oom;
  /* the time sweeps (under the curves), the slow flow, the exact response, the events on top */
  static const pl_marker sweep_mark[2] = {PL_MARK_TRIANGLE, PL_MARK_SQUARE};
  static const int sweep_col[2] = {2, 5}; /* green, purple: clear of the curves' blue and red */
  for (int i = 0; i < ncase; i++) {
    pl_style ws = pl_style_for(o->palette, 0);
    ws.width_pt = 0.0;
    ws.marker_every = 1;
    ws.marker_pt = 2.6;
    for (int k = 0; k < c[i].nsweep; k++) {
      const fig_branch *w = &c[i].sweep[k];
      ws.color = pl_palette_color(o->palette, ncase == 1 ? sweep_col[k] : i);
      ws.marker = sweep_mark[k];
      pl_style arrow = ws, open = ws;
      arrow.width_pt = 0.8;
      open.marker_open = 1; /* not settled: the largest amplitude of the modulated motion */
      for (int p = 0; p < 2; p++) {
        const double *y = p ? w->b : w->a;
        for (int part = 0; part < 2; part++) { /* settled points filled, the others open */
          double *yp = malloc(sizeof *yp * (w->n ? w->n : 1));
          if (!yp) goto oom;
          for (size_t q = 0; q < w->n; q++) yp[q] = ((w->stable ? w->stable[q] != 0 : 1) == !part) ? y[q] : NAN;
          int e = pl_axes_add_series(ax[p], w->sigma1, yp, NULL, w->n, part ? &open : &ws, NULL, err, errsz);
          free(yp);
          if (e) goto done;
        }
        if (sweep_arrows(ax[p], w, y, &arrow, err, errsz)) goto done;
      }
      for (size_t q = 0; w->stable && q < w->n; q++) any_unsettled |= w->stable[q] == 0;
    }
  }
  for (int i = 0; i < ncase; i++) {
    char lb[32];
    pl_style st = pl_style_for(o->palette, i);
    st.dash = PL_DASH_SOLID; /* dashes mean "unstable" here */
    st.dash_unstable = PL_DASH_DASHED;
    st.width_pt = 1.1;
    pl_style ex = st;
    ex.color = exact_color(o, c, ncase, i);
    ex.width_pt = 0.7;
    ex.marker = PL_MARK_CIRCLE;
    ex.marker_open = 1;
    ex.marker_pt = 2.8;
    if (pl_figure_add_legend(f, label_or(c[i].label, i, lb, sizeof lb), slow ? &st : &ex)) goto oom;
    for (int pass = 0; pass < 2; pass++) {
      const fig_branch *br = pass == 0 ? c[i].branch : c[i].exact;
      int nb = pass == 0 ? c[i].nbranch : c[i].nexact;
      for (int k = 0; k < nb; k++) {
        unsigned char *u = unstable_flags(&br[k]);
        if (!u) goto oom;
        int e = pl_axes_add_series(ax[0], br[k].sigma1, br[k].a, u, br[k].n, pass ? &ex : &st, NULL,
                                   err, errsz) ||
                pl_axes_add_series(ax[1], br[k].sigma1, br[k].b, u, br[k].n, pass ? &ex : &st, NULL,
                                   err, errsz);
        free(u);
        if (e) goto done;
      }
    }
    /* one marker line per distinct frequency over all cases, labelled once */
    pl_style vs = st;
    vs.width_pt = 0.6;
    vs.dash = PL_DASH_DOTTED;
    for (int k = 0; k < c[i].nvline; k++) {
      if (seen_before(vseen, nvseen, c[i].vline[k])) continue;
      const char *l = c[i].vline_label ? c[i].vline_label[k] : NULL;
      vlabelled[nvseen] = l != NULL;
      vseen[nvseen++] = c[i].vline[k];
      for (int p = 0; p < 2; p++)
        if (pl_axes_add_vline(ax[p], c[i].vline[k], l, &vs, err, errsz)) goto done;
    }
  }
  /* the events on top, each in its curve's colour (case i's slow flow or exact response) */
  pl_style evs = pl_style_for(o->palette, 0);
  evs.width_pt = 0.0;
  evs.marker_every = 1;
  evs.marker_pt = 5.0;
  evs.marker_open = 1;
  for (int i = 0; i < ncase; i++) {
    for (int k = 0; k < c[i].nevent; k++) {
      const fig_event *e = &c[i].event[k];
      /* a cross sits on a white disc: on a curve of its own colour it would vanish */
      pl_style disc = evs;
      disc.marker = PL_MARK_CIRCLE;
      disc.marker_open = 0;
      disc.marker_pt = 4.6;
      disc.color = (pl_rgb){1, 1, 1};
      evs.marker = e->kind == FIG_EV_NS ? PL_MARK_DIAMOND : PL_MARK_CROSS;
      evs.color = fig_frc_event_color(o, c, ncase, i, e->exact);
      for (int p = 0; p < 2; p++)
        if ((e->kind == FIG_EV_FOLD &&
             pl_axes_add_series(ax[p], &e->sigma1, p ? &e->b : &e->a, NULL, 1, &disc, NULL, err, errsz)) ||
            pl_axes_add_series(ax[p], &e->sigma1, p ? &e->b : &e->a, NULL, 1, &evs, NULL, err, errsz))
          goto done;
    }
  }
  evs.color = (pl_rgb){0.25, 0.25, 0.25}; /* the key: the shape says the kind, the colour the curve */
  /* style key: what solid, dashed and the markers mean */
  pl_style key = pl_style_for(o->palette, 0);
  key.color = (pl_rgb){0.25, 0.25, 0.25};
  key.width_pt = 1.1;
  key.dash = PL_DASH_SOLID;
  if (any_unstable || any_exact) {
    if (pl_figure_add_legend(f, "stable", &key)) goto oom;
    key.dash = PL_DASH_DASHED;
    if (pl_figure_add_legend(f, "unstable", &key)) goto oom;
  }
  if (any_exact && slow) { /* an exact response alone: the title says what it is */
    key.dash = PL_DASH_SOLID;
    key.width_pt = 0.7;
    key.marker = PL_MARK_CIRCLE;
    key.marker_open = 1;
    key.marker_pt = 2.8;
    if (ncase == 1) key.color = exact_color(o, c, 1, 0);
    if (pl_figure_add_legend(f, "exact, full equations (6)–(7)", &key)) goto oom;
  }
  static const char *const sweep_name[2] = {"up-sweep in time", "down-sweep in time"};
  for (int k = 0; k < 2; k++) {
    if (!any_sweep[k]) continue;
    pl_style ws = pl_style_for(o->palette, 0);
    ws.color = ncase == 1 ? pl_palette_color(o->palette, sweep_col[k]) : (pl_rgb){0.25, 0.25, 0.25};
    ws.width_pt = 0.0;
    ws.marker = sweep_mark[k];
    ws.marker_pt = 2.6;
    if (pl_figure_add_legend(f, sweep_name[k], &ws)) goto oom;
  }
  if (any_unsettled) {
    pl_style ws = pl_style_for(o->palette, 0);
    ws.color = (pl_rgb){0.25, 0.25, 0.25};
    ws.width_pt = 0.0;
    ws.marker = PL_MARK_SQUARE;
    ws.marker_open = 1;
    ws.marker_pt = 2.6;
    if (pl_figure_add_legend(f, "open: not settled (modulated, its largest amplitude)", &ws)) goto oom;
  }
  const char *const ev_name[2] = {"fold", slow ? "Neimark–Sacker (slow flow: Hopf)" : "Neimark–Sacker"};
  for (int k = 0; k < 2; k++) {
    if (!any_ev[k]) continue;
    evs.marker = k ? PL_MARK_DIAMOND : PL_MARK_CROSS;
    if (pl_figure_add_legend(f, ev_name[k], &evs)) goto oom;
  }
  for (int p = 0; p < 2; p++) {
    pl_axes_set_grid(ax[p], o->grid);
    pl_axes_set_legend(ax[p], PL_LEGEND_NONE); /* the key is the row above: never over the data */
    if (pl_axes_set_labels(ax[p], SIGMA1, p == 0 ? "<i>a</i>" : "<i>b</i>")) goto oom;
  }
  pl_saving *sv = save_start(f, o, outbase, err, errsz);
  if (!sv) goto done;

  cp_ofile of;
  if (csv_open(&of, outbase, err, errsz)) {
    save_finish(sv, NULL, err, errsz);
    goto done;
  }
  fprintf(of.fp, "case,curve,branch,sigma1,a,b,stable\n");
  for (int i = 0; i < ncase; i++) {
    char lb[32], plain[512];
    plain_text(label_or(c[i].label, i, lb, sizeof lb), plain, sizeof plain);
    for (int pass = 0; pass < 3; pass++) {
      static const char *const curve[3] = {"slow_flow", "exact", NULL};
      const fig_branch *br = pass == 0 ? c[i].branch : pass == 1 ? c[i].exact : c[i].sweep;
      int nb = pass == 0 ? c[i].nbranch : pass == 1 ? c[i].nexact : c[i].nsweep;
      for (int k = 0; k < nb; k++)
        for (size_t j = 0; j < br[k].n; j++)
          csv_point(of.fp, plain, curve[pass] ? curve[pass] : k ? "sweep_down" : "sweep_up", pass == 2 ? 1 : k + 1,
                    br[k].sigma1[j], br[k].a[j], br[k].b[j], br[k].stable ? br[k].stable[j] != 0 : 1);
    }
    /* events: the curve names the kind and whose (branch 0, stable -1: not applicable) */
    for (int k = 0; k < c[i].nevent; k++) {
      const fig_event *e = &c[i].event[k];
      static const char *const evc[2][2] = {{"slow_flow_fold", "slow_flow_ns"}, {"exact_fold", "exact_ns"}};
      csv_point(of.fp, plain, evc[e->exact != 0][e->kind == FIG_EV_NS], 0, e->sigma1, e->a, e->b, -1);
    }
  }
  if (save_finish(sv, &of, err, errsz)) goto done;
  /* each distinct frequency is labelled in a panel where its label covers nothing (plot.h) */
  for (int k = 0; k < nvseen; k++)
    if (vlabelled[k] && !pl_axes_vline_labelled(ax[0], k) && !pl_axes_vline_labelled(ax[1], k))
      log_warn("figures", "%s: the marker line at sigma1 = %g has no place for its label clear of the curves", outbase,
               vseen[k]);
  rc = 0;
  goto done;
oom:
  cp_errf(err, errsz, "fig_frc: out of memory");
done:
  free(vseen);
  free(vlabelled);
  pl_figure_destroy(f);
  return rc;
}

/* ---- MMS vs exact --------------------------------------------------------- */

int fig_compare(const fig_compare_data *d, int log_diff, const fig_opts *o, const char *outbase,
                char *err, size_t errsz) {
  if (!d || !o || !outbase) {
    cp_errf(err, errsz, "fig_compare: no data");
    return -1;
  }
  int has_th = d->theta_exact && d->theta_mms;
  if (d->n > 0 && (!d->tau || !d->xi_exact || !d->xi_mms)) {
    cp_errf(err, errsz, "fig_compare: %zu samples but no tau, xi_exact or xi_mms", d->n);
    return -1;
  }
  int cols = has_th ? 2 : 1;
  int rc = -1;
  double *diff = NULL;
  pl_figure *f = make_figure(o, 2, cols, has_th ? 0.62 : 0.75, err, errsz);
  if (!f) return -1;
  double w[2] = {2.0, 1.0};
  if (pl_figure_set_row_weights(f, w, 2)) goto oom;
  if (d->label && pl_figure_set_title(f, d->label)) goto oom;
  diff = malloc((d->n ? d->n : 1) * sizeof *diff);
  if (!diff) goto oom;
  pl_style se = pl_style_for(o->palette, 0), sm = pl_style_for(o->palette, 1);
  se.width_pt = 1.0;
  sm.width_pt = 0.9;
  sm.dash = PL_DASH_LONG;
  pl_style sd = pl_style_for(o->palette, 2);
  sd.width_pt = 0.7;
  sd.dash = PL_DASH_SOLID;
  if (pl_figure_add_legend(f, "exact (full equations, CVODE)", &se) ||
      pl_figure_add_legend(f, "MMS reconstruction", &sm))
    goto oom;
  for (int col = 0; col < cols; col++) {
    const double *ex = col ? d->theta_exact : d->xi_exact;
    const double *mm = col ? d->theta_mms : d->xi_mms;
    pl_axes *top = pl_figure_axes(f, 0, col), *bot = pl_figure_axes(f, 1, col);
    if (pl_axes_add_series(top, d->tau, ex, NULL, d->n, &se, NULL, err, errsz) ||
        pl_axes_add_series(top, d->tau, mm, NULL, d->n, &sm, NULL, err, errsz))
      goto done;
    for (size_t i = 0; i < d->n; i++) diff[i] = log_diff ? fabs(mm[i] - ex[i]) : mm[i] - ex[i];
    if (pl_axes_add_series(bot, d->tau, diff, NULL, d->n, &sd, NULL, err, errsz)) goto done;
    pl_axes_set_ylog(bot, log_diff);
    if (log_diff) {
      /* the difference vanishes where the initial conditions are matched
       * (tau = 0): show five decades below the largest error, not 1e-16 */
      double mx = 0;
      for (size_t i = 0; i < d->n; i++)
        if (isfinite(diff[i]) && diff[i] > mx) mx = diff[i];
      if (mx > 0) pl_axes_set_ylim(bot, mx * 1e-5, mx * 2.0);
    }
    if (d->n > 1 && isfinite(d->tau[0]) && isfinite(d->tau[d->n - 1]) && d->tau[0] < d->tau[d->n - 1]) {
      pl_axes_set_xlim(top, d->tau[0], d->tau[d->n - 1]);
      pl_axes_set_xlim(bot, d->tau[0], d->tau[d->n - 1]);
    }
    pl_axes_hide_xticklabels(top, 1); /* shares the lower panel's tau axis */
    const char *q = col ? THETA : XI;
    char yl[128], dl[160];
    snprintf(yl, sizeof yl, "%s%s", q, col ? " (rad)" : "");
    if (log_diff)
      snprintf(dl, sizeof dl, "|%s<sub>MMS</sub> − %s|", q, q);
    else
      snprintf(dl, sizeof dl, "%s<sub>MMS</sub> − %s", q, q);
    if (pl_axes_set_labels(top, NULL, yl) || pl_axes_set_labels(bot, TAU, dl)) goto oom;
    pl_axes_set_grid(top, o->grid);
    pl_axes_set_grid(bot, o->grid || log_diff);
  }
  pl_saving *sv = save_start(f, o, outbase, err, errsz);
  if (!sv) goto done;

  cp_ofile of;
  if (csv_open(&of, outbase, err, errsz)) {
    save_finish(sv, NULL, err, errsz);
    goto done;
  }
  fprintf(of.fp, "tau,xi_exact,xi_mms,xi_diff%s\n",
          has_th ? ",theta_exact_rad,theta_mms_rad,theta_diff_rad" : "");
  for (size_t i = 0; i < d->n; i++) {
    csv_num(of.fp, d->tau[i]);
    fputc(',', of.fp);
    csv_num(of.fp, d->xi_exact[i]);
    fputc(',', of.fp);
    csv_num(of.fp, d->xi_mms[i]);
    fputc(',', of.fp);
    csv_num(of.fp, d->xi_mms[i] - d->xi_exact[i]);
    if (has_th) {
      fputc(',', of.fp);
      csv_num(of.fp, d->theta_exact[i]);
      fputc(',', of.fp);
      csv_num(of.fp, d->theta_mms[i]);
      fputc(',', of.fp);
      csv_num(of.fp, d->theta_mms[i] - d->theta_exact[i]);
    }
    fputc('\n', of.fp);
  }
  if (save_finish(sv, &of, err, errsz)) goto done;
  rc = 0;
  goto done;
oom:
  cp_errf(err, errsz, "fig_compare: out of memory");
done:
  free(diff);
  pl_figure_destroy(f);
  return rc;
}
