/* fig_fold2p.c: the (sigma1, q) plane of a case's fold and Neimark-Sacker curves. */
#include "fig_fold2p.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fs.h"
#include "log.h"

/* axis markup of the second parameter */
static const char *q_markup(f2p_param q) {
  static const char *const m[F2P_NPARAM] = {"<i>f</i>", "<i>c</i><sub>1</sub>", "<i>c</i><sub>2</sub>", "<i>K</i>",
                                            "<i>μ</i>", "<i>α</i>"};
  return (q >= 0 && q < F2P_NPARAM) ? m[q] : "?";
}

static pl_style style(const fig_opts *o, int colour, double width, pl_dash dash, pl_marker mk) {
  pl_style s = pl_style_for(o->palette, colour);
  s.width_pt = width;
  s.dash = dash;
  s.dash_unstable = PL_DASH_DOTTED;
  s.marker = mk;
  s.marker_pt = 5.0;
  s.marker_every = 1;
  s.marker_open = mk == PL_MARK_DIAMOND;
  return s;
}

/* the figure: curves, cusps, the case's line and its response's events */
static int plot(const fig_job *j, const f2p_result *r, const analysis_out *resp, double q0, char *err,
                size_t errsz) {
  const fig_opts *o = j->fo;
  pl_figure_opts fo = pl_figure_defaults();
  fo.width_mm = o->width_mm > 0 ? o->width_mm : PL_WIDTH_SINGLE_MM * 1.4;
  fo.height_mm = o->height_mm > 0 ? o->height_mm : fo.width_mm * 0.7;
  fo.font_pt = o->font_pt > 0 ? o->font_pt : 8.0;
  fo.rows = fo.cols = 1;
  fo.palette = o->palette;
  pl_figure *f = pl_figure_create(&fo, err, errsz);
  if (!f) return -1;
  pl_axes *a = pl_figure_axes(f, 0, 0);
  int rc = -1, first[2] = {1, 1}, any_neutral = 0;
  unsigned char *flag = NULL;
  double slo = INFINITY, shi = -INFINITY;
  pl_style sf = style(o, 0, 1.1, PL_DASH_SOLID, PL_MARK_NONE), sn = style(o, 1, 1.1, PL_DASH_LONG, PL_MARK_NONE);
  for (int c = 0; c < r->ncurve; c++) {
    const f2p_curve *cv = &r->c[c];
    int k = cv->kind == F2P_NS;
    free(flag);
    flag = malloc((size_t)(cv->np > 0 ? cv->np : 1));
    if (!flag) goto nomem;
    for (int i = 0; i < cv->np; i++) {
      flag[i] = (unsigned char)(k && cv->neutral[i]);
      any_neutral |= flag[i];
      slo = fmin(slo, cv->sigma1[i]);
      shi = fmax(shi, cv->sigma1[i]);
    }
    if (first[k] && pl_figure_add_legend(f, k ? "Neimark–Sacker" : "fold (hysteresis inside)", k ? &sn : &sf)) goto nomem;
    first[k] = 0;
    if (pl_axes_add_series(a, cv->sigma1, cv->q, flag, (size_t)cv->np, k ? &sn : &sf, NULL, err, errsz)) goto done;
  }
  if (any_neutral) {
    pl_style sd = sn;
    sd.dash = PL_DASH_DOTTED;
    if (pl_figure_add_legend(f, "neutral saddle (no bifurcation)", &sd)) goto nomem;
  }
  if (r->ncusp > 0) {
    double *xs = malloc(sizeof(double) * 2 * (size_t)r->ncusp);
    if (!xs) goto nomem;
    for (int u = 0; u < r->ncusp; u++) xs[u] = r->cusp[u].sigma1, xs[r->ncusp + u] = r->cusp[u].q;
    pl_style sc = style(o, 2, 0.0, PL_DASH_SOLID, PL_MARK_TRIANGLE);
    int bad = pl_figure_add_legend(f, "cusp", &sc) ||
              pl_axes_add_series(a, xs, xs + r->ncusp, NULL, (size_t)r->ncusp, &sc, NULL, err, errsz);
    free(xs);
    if (bad) goto done;
  }
  /* the case's response: its line and its events on it */
  if (isfinite(slo) && isfinite(shi)) {
    double lx[2] = {slo, shi}, ly[2] = {q0, q0};
    pl_style sl = style(o, 3, 0.5, PL_DASH_DOTTED, PL_MARK_NONE);
    sl.color = (pl_rgb){0.45, 0.45, 0.45};
    char lab[96];
    snprintf(lab, sizeof lab, "the case: %s = %g", q_markup(r->param), q0);
    if (pl_figure_add_legend(f, lab, &sl) || pl_axes_add_series(a, lx, ly, NULL, 2, &sl, NULL, err, errsz)) goto done;
  }
  for (int k = 0; resp && k < 2; k++) {
    double ex[64], ey[64];
    size_t ne = 0;
    for (int e = 0; e < resp->nevent && ne < 64; e++)
      if (strcmp(resp->ev[e].kind, k ? "Neimark-Sacker" : "fold") == 0) ex[ne] = resp->ev[e].sigma1, ey[ne++] = q0;
    pl_style se = style(o, k ? 1 : 0, 0.0, PL_DASH_SOLID, k ? PL_MARK_DIAMOND : PL_MARK_CROSS);
    if (ne && (pl_figure_add_legend(f, k ? "NS point of the response" : "fold of the response", &se) ||
               pl_axes_add_series(a, ex, ey, NULL, ne, &se, NULL, err, errsz)))
      goto done;
  }
  if (pl_axes_set_labels(a, "<i>σ</i><sub>1</sub>", q_markup(r->param))) goto nomem;
  pl_axes_set_grid(a, o->grid);
  if (pl_figure_save_formats(f, o->formats, o->dpi > 0 ? o->dpi : 300.0, j->base, err, errsz)) goto done;
  rc = 0;
  goto done;
nomem:
  cp_errf(err, errsz, "fig_fold2p: out of memory");
done:
  free(flag);
  pl_figure_destroy(f);
  return rc;
}

/* the plotted data: every curve point and cusp */
static int write_csv(const fig_job *j, const f2p_result *r, char *err, size_t errsz) {
  cp_str p = {0};
  cp_ofile of;
  if (str_addf(&p, "%s.csv", j->base) != 0) {
    cp_errf(err, errsz, "fig_fold2p: out of memory");
    return -1;
  }
  int rc = ofile_open(&of, p.s, err, errsz);
  str_free(&p);
  if (rc != 0) return -1;
  fprintf(of.fp, "series,curve,sigma1,%s\n", f2p_param_name(r->param));
  for (int c = 0; c < r->ncurve; c++) {
    const f2p_curve *cv = &r->c[c];
    for (int i = 0; i < cv->np; i++)
      fprintf(of.fp, "%s,%d,%.17g,%.17g\n", cv->kind == F2P_FOLD ? "fold" : cv->neutral[i] ? "neutral_saddle" : "ns",
              c + 1, cv->sigma1[i], cv->q[i]);
  }
  for (int u = 0; u < r->ncusp; u++)
    fprintf(of.fp, "cusp,%d,%.17g,%.17g\n", r->cusp[u].curve + 1, r->cusp[u].sigma1, r->cusp[u].q);
  return ofile_commit(&of, err, errsz);
}

int fig_draw_fold2p(const fig_job *j, char *err, size_t errsz) {
  const case_run *cr = j->r;
  if (!cr || !cr->have_an || cr->an.fold2p.ncurve == 0) return 1;
  const f2p_result *r = &cr->an.fold2p;
  const analysis_out *resp = cr->an.out[ANALYSIS_HB].done ? &cr->an.out[ANALYSIS_HB] : NULL;
  if (!resp && cr->an.out[ANALYSIS_EXACT].done) resp = &cr->an.out[ANALYSIS_EXACT];
  double q0 = f2p_get(&cr->c->par, r->param);
  if (plot(j, r, resp, q0, err, errsz) != 0 || write_csv(j, r, err, errsz) != 0) return -1;
  int nf = 0;
  for (int c = 0; c < r->ncurve; c++) nf += r->c[c].kind == F2P_FOLD;
  if (fig_var(j->vars, "q", "%s", f2p_param_name(r->param)) != 0 || fig_var(j->vars, "q0", "%g", q0) != 0 ||
      fig_var(j->vars, "H", "%d", cr->an.hb_H) != 0 || fig_var(j->vars, "nfold", "%d", nf) != 0 ||
      fig_var(j->vars, "nns", "%d", r->ncurve - nf) != 0 || fig_var(j->vars, "ncusp", "%d", r->ncusp) != 0) {
    cp_errf(err, errsz, "fig_fold2p: out of memory");
    return -1;
  }
  return 0;
}
