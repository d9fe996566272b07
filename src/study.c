/* study.c: parameter studies -> headline numbers, maps, study.csv, table pages. */
#include "study.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"
#include "heatmap.h"
#include "log.h"

/* ---- headline numbers ------------------------------------------------------ */

static const analysis_out *method(const case_run *r, int m) {
  return !r->failed && r->have_an && r->an.out[m].done ? &r->an.out[m] : NULL;
}

static double peak_a_exact(const case_run *r) {
  const analysis_out *m = method(r, ANALYSIS_EXACT);
  return m && m->nbranch ? m->peak_a : NAN;
}

static double peak_b_exact(const case_run *r) {
  const analysis_out *m = method(r, ANALYSIS_EXACT);
  double best = NAN;
  for (int b = 0; m && b < m->nbranch; b++)
    for (int i = 0; i < m->br[b].n; i++)
      if (isfinite(m->br[b].b[i]) && !(m->br[b].b[i] <= best)) best = m->br[b].b[i];
  return best;
}

/* Stable orbits at sigma1 = s: the stable segments of every branch that
 * cover s (half-open, so a segment's shared end is counted once). */
static int stable_at(const analysis_out *m, double s) {
  int n = 0;
  for (int b = 0; b < m->nbranch; b++) {
    const analysis_branch *br = &m->br[b];
    for (int i = 0; i + 1 < br->n; i++) {
      if (br->stable[i] != ANALYSIS_STABLE || br->stable[i + 1] != ANALYSIS_STABLE) continue;
      double lo = fmin(br->sigma1[i], br->sigma1[i + 1]), hi = fmax(br->sigma1[i], br->sigma1[i + 1]);
      if (s >= lo && s < hi) n++;
    }
  }
  return n;
}

#define SCAN 2001 /* sigma1 samples for counting coexisting orbits */

/* The most stable orbits at one sigma1, and the measure of sigma1 where
 * two or more coexist (hysteresis), from the exact branches. */
static void coexist(const case_run *r, double *nmax, double *width) {
  const analysis_out *m = method(r, ANALYSIS_EXACT);
  *nmax = *width = NAN;
  if (!m || m->nbranch == 0 || !(m->smax > m->smin)) return;
  int best = 0, multi = 0;
  for (int k = 0; k < SCAN; k++) {
    int c = stable_at(m, m->smin + (m->smax - m->smin) * (k + 0.5) / SCAN);
    if (c > best) best = c;
    multi += c >= 2;
  }
  *nmax = best;
  *width = (m->smax - m->smin) * multi / SCAN;
}

static double n_stable_exact(const case_run *r) {
  double n, w;
  coexist(r, &n, &w);
  return n;
}

static double hysteresis_width(const case_run *r) {
  double n, w;
  coexist(r, &n, &w);
  return w;
}

static double peak_a_paper34(const case_run *r) {
  const analysis_out *m = method(r, ANALYSIS_PAPER34);
  return m && m->nbranch ? m->peak_a : NAN;
}

static double peak_a_corrected(const case_run *r) {
  const analysis_out *m = method(r, ANALYSIS_CORRECTED);
  return m && m->nbranch ? m->peak_a : NAN;
}

static double err34_peak(const case_run *r) {
  double p = peak_a_paper34(r), e = peak_a_exact(r);
  return isfinite(p) && isfinite(e) && e > 0 ? fabs(p - e) / e : NAN;
}

static double mms_err(const case_run *r) { return !r->failed && r->have_an ? r->an.mms_err_xi : NAN; }

/* The largest |y_k| of the integrated trajectory (no analysis needed). */
static double traj_absmax(const case_run *r, int k) {
  if (r->failed || r->traj.n == 0) return NAN;
  double m = 0;
  for (size_t q = 0; q < r->traj.n; q++) m = fmax(m, fabs(r->traj.y[4 * q + (size_t)k]));
  return m;
}

static double sim_max_xi(const case_run *r) { return traj_absmax(r, 0); }
static double sim_max_theta(const case_run *r) { return traj_absmax(r, 2); }

const study_quantity study_quantities[] = {
    {"peak_a_exact", "peak <i>a</i> (exact)", "Peak exact amplitude of ξ", peak_a_exact, 0},
    {"peak_b_exact", "peak <i>b</i> (exact, rad)", "Peak exact amplitude of θ", peak_b_exact, 0},
    {"stable_orbits", "stable orbits", "Most coexisting stable periodic orbits at one σ₁", n_stable_exact, 1},
    {"hysteresis_width", "width in <i>σ</i><sub>1</sub>", "Width of the σ₁ interval where two or more stable orbits coexist (hysteresis)", hysteresis_width, 0},
    {"peak_a_corrected", "peak <i>a</i> (corrected flow)", "Peak amplitude of ξ, corrected slow flow", peak_a_corrected, 0},
    {"peak_a_paper34", "peak <i>a</i> (34)", "Peak amplitude of ξ, paper's (34)", peak_a_paper34, 0},
    {"err34_peak", "|(34) − exact| / exact", "Relative error of (34)'s peak against the exact peak", err34_peak, 0},
    {"mms_err_xi", "max |<i>ξ</i><sub>MMS</sub> − <i>ξ</i>|", "MMS against the integration, max error in ξ", mms_err, 0},
    {"sim_max_xi", "max |<i>ξ</i>| (integration)", "Largest |ξ| of the integrated trajectory", sim_max_xi, 0},
    {"sim_max_theta", "max |<i>θ</i>| (integration, rad)", "Largest |θ| of the integrated trajectory", sim_max_theta, 0},
};
const size_t n_study_quantities = sizeof study_quantities / sizeof study_quantities[0];

/* ---- axes -------------------------------------------------------------------- */

int study_is(const cp_group *g) { return g->ncase > 0 && g->cases[0].nsweep >= 2; }

int study_has_table(const cp_group *g) {
  return g->ncase > 1 && g->cases[0].nsweep >= 1 && (study_is(g) || g->ncase > STUDY_MAX_CURVES);
}

int study_curve_shown(const cp_group *g, int i) {
  int n = g->ncase, m = STUDY_MAX_CURVES;
  if (n <= m) return 1;
  /* the k-th shown case is round(k (n - 1) / (m - 1)) */
  for (int k = 0; k < m; k++)
    if (lround((double)k * (n - 1) / (m - 1)) == i) return 1;
  return 0;
}

int study_shown_text(const cp_group *g, cp_str *out) {
  int n = 0;
  for (int i = 0; i < g->ncase; i++) n += study_curve_shown(g, i);
  if (str_addf(out, "%d of %d cases shown (at most %d curves a panel), evenly spread over the case list, first and "
                    "last included:", n, g->ncase, STUDY_MAX_CURVES) != 0)
    return -1;
  for (int i = 0, k = 0; i < g->ncase; i++)
    if (study_curve_shown(g, i) && str_addf(out, "%s %s", k++ ? ";" : "", g->cases[i].label) != 0) return -1;
  return str_add(out, ". The study table lists every case.");
}

pl_palette study_palette(const cp_group *g, pl_palette p) { return g->ncase > 7 ? PL_MUTED : p; }

/* Sorted distinct values of sweep key k over the group (caller frees). */
static int cmp_dbl(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double *distinct(const cp_group *g, int k, int *n) {
  double *v = malloc((size_t)g->ncase * sizeof *v);
  *n = 0;
  if (!v) return NULL;
  for (int i = 0; i < g->ncase; i++) v[i] = g->cases[i].sweep_values[k];
  qsort(v, (size_t)g->ncase, sizeof *v, cmp_dbl);
  for (int i = 0; i < g->ncase; i++)
    if (*n == 0 || v[i] != v[*n - 1]) v[(*n)++] = v[i];
  return v;
}

static int find(const double *v, int n, double x) {
  int lo = 0, hi = n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (v[mid] == x) return mid;
    if (v[mid] < x) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

/* An axis label for a key: its name after the section, Greek spelled out. */
static void key_label(const char *key, char *out, size_t n) {
  static const struct { const char *k, *m; } T[] = {
      {"p", "<i>p</i> = Ω/ω<sub>1</sub>"}, {"f", "<i>f</i>"}, {"K", "<i>K</i>"}, {"c1", "<i>c</i><sub>1</sub>"},
      {"c2", "<i>c</i><sub>2</sub>"}, {"mu", "<i>μ</i>"}, {"alpha", "<i>α</i>"}, {"sigma2", "<i>σ</i><sub>2</sub>"},
      {"omega1", "<i>ω</i><sub>1</sub>"}, {"omega2", "<i>ω</i><sub>2</sub>"}, {"Omega", "<i>Ω</i>"},
  };
  const char *dot = strrchr(key, '.');
  const char *k = dot ? dot + 1 : key;
  for (size_t i = 0; i < sizeof T / sizeof T[0]; i++)
    if (!strcmp(T[i].k, k)) {
      snprintf(out, n, "%s", T[i].m);
      return;
    }
  snprintf(out, n, "%s", k);
}

static const char *short_key(const char *key) {
  const char *dot = strrchr(key, '.');
  return dot ? dot + 1 : key;
}

int study_axes_text(const cp_group *g, cp_str *out) {
  const cp_case *c0 = &g->cases[0];
  int nk = c0->nsweep < CP_STUDY_KEYS ? c0->nsweep : CP_STUDY_KEYS;
  if (str_addf(out, "%d cases over ", g->ncase) != 0) return -1;
  for (int k = 0; k < nk; k++) {
    int n = 0;
    double *v = distinct(g, k, &n);
    if (!v) return -1;
    /* plain text (the page escapes it), not the figures' markup */
    int rc = str_addf(out, "%s%s (%d value%s, %.6g … %.6g)", k ? " × " : "", short_key(c0->sweep_keys[k]), n,
                      n == 1 ? "" : "s", v[0], v[n - 1]);
    free(v);
    if (rc != 0) return -1;
  }
  if (c0->nsweep > nk && str_addf(out, " and %d more key(s)", c0->nsweep - nk) != 0) return -1;
  return str_add(out, study_is(g) ? "; the maps are over the first two keys." : ".");
}

/* ---- fold curves over the maps --------------------------------------------- */

/* 1 when case c lies in the panel of third-key value `third` (NaN: no third
 * key) with the fourth key at its first value. */
static int in_panel(const cp_group *g, const cp_case *c, double third) {
  int nk = c->nsweep < CP_STUDY_KEYS ? c->nsweep : CP_STUDY_KEYS;
  if (nk >= 3 && c->sweep_values[2] != third) return 0;
  return nk < 4 || c->sweep_values[3] == g->cases[0].sweep_values[3];
}

static const f2p_result *case_f2p(const case_run *r) {
  return !r->failed && r->have_an && r->an.fold2p.ncurve > 0 ? &r->an.fold2p : NULL;
}

static int cmp_pt(const void *a, const void *b) {
  const double *x = a, *y = b;
  return x[0] < y[0] ? -1 : x[0] > y[0] ? 1 : x[1] < y[1] ? -1 : x[1] > y[1];
}

int study_overlay(const group_run *gr, double third, hm_curve **out, int *nout, double **pts, char *label,
                  size_t labelsz) {
  const cp_group *g = gr->g;
  *out = NULL, *nout = 0, *pts = NULL, label[0] = '\0';
  if (!study_is(g)) return 0;
  const char *kx = short_key(g->cases[0].sweep_keys[0]), *ky = short_key(g->cases[0].sweep_keys[1]);
  const case_run *src = NULL;
  for (int i = 0; i < g->ncase && !src; i++)
    if (in_panel(g, gr->runs[i].c, third) && case_f2p(&gr->runs[i])) src = &gr->runs[i];
  if (!src) return 0;
  const f2p_result *f = case_f2p(src);
  const char *q = f2p_param_name(f->param);
  int swap = !strcmp(kx, q); /* q on x: the other key on y */
  if ((!strcmp(kx, "p") && !strcmp(ky, q)) || (!strcmp(ky, "p") && !strcmp(kx, q))) {
    /* the map is over (p, q): the fold curves themselves, sigma1 = p - 1 */
    size_t np = 0;
    int nc = 0;
    for (int c = 0; c < f->ncurve; c++)
      if (f->c[c].kind == F2P_FOLD) np += (size_t)f->c[c].np, nc++;
    if (nc == 0) return 0;
    *out = calloc((size_t)nc, sizeof **out);
    *pts = malloc(2 * (np ? np : 1) * sizeof **pts);
    if (!*out || !*pts) goto nomem;
    double *x = *pts, *y = *pts + np;
    for (int c = 0; c < f->ncurve; c++) {
      const f2p_curve *cv = &f->c[c];
      if (cv->kind != F2P_FOLD) continue;
      for (int k = 0; k < cv->np; k++) {
        double pv = 1.0 + cv->sigma1[k], qv = cv->q[k];
        x[k] = swap ? qv : pv;
        y[k] = swap ? pv : qv;
      }
      (*out)[(*nout)++] = (hm_curve){(size_t)cv->np, x, y};
      x += cv->np, y += cv->np;
    }
    snprintf(label, labelsz, "fold curves in (σ₁ = p − 1, %s), case %s", q, src->c->label);
    return 0;
  }
  if (strcmp(kx, q) != 0 && strcmp(ky, q) != 0) return 0;
  /* one axis is q: each row's cusp (where its folds merge), joined row to
   * row; a row with several cusps gives its smallest q */
  double *rows = malloc(2 * (size_t)g->ncase * sizeof *rows);
  int n = 0;
  if (!rows) goto nomem;
  for (int i = 0; i < g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    const f2p_result *fr = case_f2p(r);
    if (!fr || fr->param != f->param || fr->ncusp == 0 || !in_panel(g, r->c, third)) continue;
    double other = r->c->sweep_values[swap ? 1 : 0], best = INFINITY;
    for (int u = 0; u < fr->ncusp; u++) best = fmin(best, fr->cusp[u].q);
    rows[2 * n] = other, rows[2 * n + 1] = best, n++;
  }
  if (n == 0) {
    free(rows);
    return 0;
  }
  /* by row (then q: a row's cases agree up to the continuation's accuracy), one point a row */
  qsort(rows, (size_t)n, 2 * sizeof *rows, cmp_pt);
  int m = 0;
  for (int k = 0; k < n; k++)
    if (m == 0 || rows[2 * k] != rows[2 * (m - 1)]) rows[2 * m] = rows[2 * k], rows[2 * m + 1] = rows[2 * k + 1], m++;
  n = m;
  *out = calloc(1, sizeof **out);
  *pts = malloc(2 * (size_t)n * sizeof **pts);
  if (!*out || !*pts) {
    free(rows);
    goto nomem;
  }
  for (int k = 0; k < n; k++) {
    (*pts)[k] = swap ? rows[2 * k + 1] : rows[2 * k];
    (*pts)[n + k] = swap ? rows[2 * k] : rows[2 * k + 1];
  }
  free(rows);
  (*out)[0] = (hm_curve){(size_t)n, *pts, *pts + n};
  *nout = 1;
  /* more forcing or less damping bends the peak over: the side hysteresis lies on */
  const char *side = f->param == F2P_F ? "larger" : f->param == F2P_C1 || f->param == F2P_C2 ? "smaller" : NULL;
  if (side) snprintf(label, labelsz, "cusp of the fold curve in (σ₁, %s): hysteresis on its %s-%s side", q, side, q);
  else snprintf(label, labelsz, "cusp of the fold curve in (σ₁, %s), where its two folds merge", q);
  return 0;
nomem:
  free(*out);
  free(*pts);
  *out = NULL, *pts = NULL, *nout = 0;
  return -1;
}

int study_map(const group_run *gr, size_t q, const fig_opts *fo, const char *outbase, char *err, size_t errsz) {
  const cp_group *g = gr->g;
  if (!study_is(g) || q >= n_study_quantities) return 1;
  const cp_case *c0 = &g->cases[0];
  int nk = c0->nsweep < CP_STUDY_KEYS ? c0->nsweep : CP_STUDY_KEYS;
  int nx = 0, ny = 0, nt = 1, rc = -1;
  double *xv = distinct(g, 0, &nx), *yv = distinct(g, 1, &ny), *tv = nk >= 3 ? distinct(g, 2, &nt) : NULL;
  double *z = NULL;
  hm_panel pn[HM_MAX_PANELS];
  char titles[HM_MAX_PANELS][160], xl[96], yl[96], tl[96];
  int pick[HM_MAX_PANELS], np = nt < HM_MAX_PANELS ? nt : HM_MAX_PANELS;
  hm_curve *ov[HM_MAX_PANELS] = {0};
  double *ovp[HM_MAX_PANELS] = {0};
  char ovl[160], curve_label[160] = "";
  if (!xv || !yv || (nk >= 3 && !tv)) goto nomem;
  /* more values of the third key than panels: evenly chosen, ends kept */
  for (int p = 0; p < np; p++) pick[p] = np > 1 ? (int)lround((double)p * (nt - 1) / (np - 1)) : 0;
  size_t cells = (size_t)nx * (size_t)ny;
  if (!(z = malloc(cells * (size_t)np * sizeof *z))) goto nomem;
  for (size_t k = 0; k < cells * (size_t)np; k++) z[k] = NAN;
  int finite = 0;
  double first4 = nk >= 4 ? c0->sweep_values[3] : 0.0;
  for (int i = 0; i < g->ncase; i++) {
    const cp_case *c = &g->cases[i];
    if (nk >= 4 && c->sweep_values[3] != first4) continue;
    int ix = find(xv, nx, c->sweep_values[0]), iy = find(yv, ny, c->sweep_values[1]);
    int it = nk >= 3 ? find(tv, nt, c->sweep_values[2]) : 0, p = -1;
    for (int k = 0; k < np; k++)
      if (pick[k] == it) p = k;
    if (ix < 0 || iy < 0 || p < 0) continue;
    double v = study_quantities[q].value(&gr->runs[i]);
    z[(size_t)p * cells + (size_t)iy * (size_t)nx + (size_t)ix] = v;
    finite += isfinite(v);
  }
  if (finite == 0) {
    rc = 1;
    goto done;
  }
  key_label(c0->sweep_keys[0], xl, sizeof xl);
  key_label(c0->sweep_keys[1], yl, sizeof yl);
  if (nk >= 3) key_label(c0->sweep_keys[2], tl, sizeof tl);
  for (int p = 0; p < np; p++) {
    titles[p][0] = '\0';
    if (nk >= 3) {
      char num[PL_LABEL_MAX];
      pl_format_number(tv[pick[p]], 6, num, sizeof num);
      snprintf(titles[p], sizeof titles[p], "%s = %s", tl, num);
    }
    pn[p] = (hm_panel){nk >= 3 ? titles[p] : NULL, nk >= 3 ? tv[pick[p]] : NAN, z + (size_t)p * cells, 0, NULL};
    if (study_overlay(gr, nk >= 3 ? tv[pick[p]] : NAN, &ov[p], &pn[p].ncurve, &ovp[p], ovl, sizeof ovl) != 0) goto nomem;
    pn[p].curve = ov[p];
    if (ovl[0]) snprintf(curve_label, sizeof curve_label, "%s", ovl);
  }
  hm_map m;
  memset(&m, 0, sizeof m);
  m.x = (hm_axis){short_key(c0->sweep_keys[0]), xl, nx, xv, HM_SCALE_AUTO};
  m.y = (hm_axis){short_key(c0->sweep_keys[1]), yl, ny, yv, HM_SCALE_AUTO};
  m.third_name = nk >= 3 ? short_key(c0->sweep_keys[2]) : NULL;
  m.qname = study_quantities[q].id;
  m.qlabel = study_quantities[q].label;
  m.missing_label = "not computed / failed";
  m.curve_label = curve_label[0] ? curve_label : NULL;
  m.zlo = m.zhi = NAN;
  m.zinteger = study_quantities[q].count;
  m.npanel = np;
  m.panel = pn;
  m.formats = fo->formats;
  m.width_mm = np > 1 ? fo->width_mm : 0.0;
  m.font_pt = fo->font_pt;
  m.dpi = fo->dpi;
  rc = hm_write(&m, outbase, err, errsz);
  goto done;
nomem:
  cp_errf(err, errsz, "study: out of memory");
done:
  free(xv);
  free(yv);
  free(tv);
  free(z);
  for (int p = 0; p < HM_MAX_PANELS; p++) free(ov[p]), free(ovp[p]);
  return rc;
}

/* ---- study.csv and the table pages ---------------------------------------- */

static void put_num(FILE *fp, double v) {
  if (isnan(v)) fputs("nan", fp);
  else if (isinf(v)) fputs(v > 0 ? "inf" : "-inf", fp);
  else fprintf(fp, "%.17g", v);
}

static void html_text(FILE *fp, const char *s) {
  for (; *s; s++) {
    if (*s == '<') fputs("&lt;", fp);
    else if (*s == '>') fputs("&gt;", fp);
    else if (*s == '&') fputs("&amp;", fp);
    else if (*s == '"') fputs("&quot;", fp);
    else fputc(*s, fp);
  }
}

static int close_file(cp_ofile *of, char *err, size_t errsz) {
  if (ferror(of->fp)) {
    cp_errf(err, errsz, "%s: write error", of->path);
    ofile_abort(of);
    return -1;
  }
  return ofile_commit(of, err, errsz);
}

static int write_csv(const group_run *gr, const char *dir, char *err, size_t errsz) {
  const cp_group *g = gr->g;
  int nk = g->cases[0].nsweep < CP_STUDY_KEYS ? g->cases[0].nsweep : CP_STUDY_KEYS;
  cp_str path = {0};
  cp_ofile of;
  if (str_path(&path, dir, "study.csv") != 0) {
    cp_errf(err, errsz, "study: out of memory");
    return -1;
  }
  int rc = ofile_open(&of, path.s, err, errsz);
  str_free(&path);
  if (rc) return -1;
  fputs("case", of.fp);
  for (int k = 0; k < nk; k++) fprintf(of.fp, ",%s", short_key(g->cases[0].sweep_keys[k]));
  fputs(",status", of.fp);
  for (size_t q = 0; q < n_study_quantities; q++) fprintf(of.fp, ",%s", study_quantities[q].id);
  fputc('\n', of.fp);
  for (int i = 0; i < g->ncase; i++) {
    const case_run *r = &gr->runs[i];
    fputs(r->c->name, of.fp);
    for (int k = 0; k < nk; k++) {
      fputc(',', of.fp);
      put_num(of.fp, r->c->sweep_values[k]);
    }
    fputs(r->failed ? ",failed" : ",ok", of.fp);
    for (size_t q = 0; q < n_study_quantities; q++) {
      fputc(',', of.fp);
      put_num(of.fp, study_quantities[q].value(r));
    }
    fputc('\n', of.fp);
  }
  return close_file(&of, err, errsz);
}

/* Sorting where JavaScript runs: a click on a heading orders the rows of
 * this page by that column (numbers as numbers, "nan" last). */
static const char sort_js[] =
    "<script>\n"
    "document.querySelectorAll('table.study th').forEach(function (th, col) {\n"
    "  th.tabIndex = 0; th.title = 'sort by this column';\n"
    "  th.addEventListener('click', function () {\n"
    "    var tb = th.closest('table').tBodies[0], rows = Array.from(tb.rows);\n"
    "    var dir = th.dataset.dir === 'asc' ? -1 : 1; th.dataset.dir = dir > 0 ? 'asc' : 'desc';\n"
    "    function key(r) { var t = r.cells[col].dataset.v || r.cells[col].textContent;"
    " var x = parseFloat(t); return isNaN(x) ? t : x; }\n"
    "    rows.sort(function (a, b) { var x = key(a), y = key(b);\n"
    "      if (typeof x !== typeof y) return typeof x === 'number' ? -1 : 1;\n"
    "      return (x < y ? -1 : x > y ? 1 : 0) * dir; });\n"
    "    rows.forEach(function (r) { tb.appendChild(r); });\n"
    "  });\n"
    "});\n"
    "</script>\n";

static int page_name(cp_str *s, const char *dir, int page) {
  str_clear(s);
  return page == 0 ? str_path(s, dir, "study.html") : str_addf(s, "%s/study_%d.html", dir, page + 1);
}

static void page_links(FILE *fp, int page, int npage) {
  fputs("<nav class=\"pages\">Pages:", fp);
  for (int p = 0; p < npage; p++) {
    if (p == page) fprintf(fp, " <strong>%d</strong>", p + 1);
    else if (p == 0) fputs(" <a href=\"study.html\">1</a>", fp);
    else fprintf(fp, " <a href=\"study_%d.html\">%d</a>", p + 1, p + 1);
  }
  fputs("</nav>\n", fp);
}

static int write_pages(const group_run *gr, const char *dir, int per, char *err, size_t errsz) {
  const cp_group *g = gr->g;
  int nk = g->cases[0].nsweep < CP_STUDY_KEYS ? g->cases[0].nsweep : CP_STUDY_KEYS;
  int npage = (g->ncase + per - 1) / per;
  cp_str path = {0};
  int rc = 0;
  /* columns only for the quantities some case has (study.csv keeps all) */
  int has[sizeof study_quantities / sizeof study_quantities[0]] = {0};
  for (size_t q = 0; q < n_study_quantities; q++)
    for (int i = 0; i < g->ncase && !has[q]; i++) has[q] = isfinite(study_quantities[q].value(&gr->runs[i]));
  for (int p = 0; p < npage && rc == 0; p++) {
    cp_ofile of;
    if (page_name(&path, dir, p) != 0) {
      cp_errf(err, errsz, "study: out of memory");
      rc = -1;
      break;
    }
    if ((rc = ofile_open(&of, path.s, err, errsz)) != 0) break;
    FILE *fp = of.fp;
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>", fp);
    html_text(fp, g->name);
    fputs(" — study table</title>\n<link rel=\"stylesheet\" href=\"../style.css\">\n"
          "<style>table.study{border-collapse:collapse;font-size:0.85em}"
          "table.study th,table.study td{padding:2px 6px;border-bottom:1px solid #ddd;text-align:right}"
          "table.study td:first-child,table.study th:first-child{text-align:left;white-space:nowrap}"
          "table.study th{cursor:pointer;position:sticky;top:0;background:#f4f4f4}"
          "td.failed{color:#b00}nav.pages{margin:0.5em 0}</style>\n</head>\n<body>\n<main>\n", fp);
    fprintf(fp, "<p><a href=\"../%s.html\">&larr; the study's page</a> &middot; <a href=\"study.csv\">study.csv</a> "
                "(every case, full precision)</p>\n<h1>", g->name);
    html_text(fp, g->name);
    fprintf(fp, ": %d cases</h1>\n", g->ncase);
    if (npage > 1) page_links(fp, p, npage);
    fputs("<table class=\"study\">\n<thead><tr><th>case</th>", fp);
    for (int k = 0; k < nk; k++) {
      fputs("<th>", fp);
      html_text(fp, short_key(g->cases[0].sweep_keys[k]));
      fputs("</th>", fp);
    }
    fputs("<th>status</th>", fp);
    for (size_t q = 0; q < n_study_quantities; q++)
      if (has[q]) fprintf(fp, "<th>%s</th>", study_quantities[q].id);
    fputs("</tr></thead>\n<tbody>\n", fp);
    int end = (p + 1) * per < g->ncase ? (p + 1) * per : g->ncase;
    for (int i = p * per; i < end; i++) {
      const case_run *r = &gr->runs[i];
      fputs("<tr><td><a href=\"../data/", fp);
      html_text(fp, r->c->outdir);
      fputs(r->have_an ? "/summary.json\">" : "/meta.json\">", fp); /* the case's own record */
      html_text(fp, r->c->name);
      fputs("</a></td>", fp);
      for (int k = 0; k < nk; k++) fprintf(fp, "<td>%.6g</td>", r->c->sweep_values[k]);
      fputs(r->failed ? "<td class=\"failed\">failed</td>" : "<td>ok</td>", fp);
      for (size_t q = 0; q < n_study_quantities; q++) {
        if (!has[q]) continue;
        double v = study_quantities[q].value(r);
        if (isfinite(v)) fprintf(fp, "<td data-v=\"%.17g\">%.4g</td>", v, v);
        else fputs("<td>—</td>", fp);
      }
      fputs("</tr>\n", fp);
    }
    fputs("</tbody>\n</table>\n", fp);
    if (npage > 1) page_links(fp, p, npage);
    fputs("</main>\n", fp);
    fputs(sort_js, fp);
    fputs("</body>\n</html>\n", fp);
    rc = close_file(&of, err, errsz);
  }
  str_free(&path);
  return rc;
}

int study_write_table(const group_run *gr, const char *dir, int rows_per_page, char *err, size_t errsz) {
  if (!study_has_table(gr->g)) return 1;
  if (rows_per_page < 1) rows_per_page = 500;
  if (fs_mkdirs(dir, err, errsz) != 0 || write_csv(gr, dir, err, errsz) != 0) return -1;
  return write_pages(gr, dir, rows_per_page, err, errsz);
}
