/* heatmap.c: heat maps on the plot module (cells, fixed ticks, colour bar). */
#include "heatmap.h"

#include <math.h>
#include <pango/pango.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"
#include "log.h"

/* ---- colour ------------------------------------------------------------- */

static double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

static double linear_to_srgb(double c) {
  if (c <= 0.0) return 0.0;
  if (c >= 1.0) return 1.0;
  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
}

void hm_oklab(pl_rgb c, double lab[3]) {
  /* Björn Ottosson's Oklab (2020): linear sRGB -> LMS -> cube root -> Lab */
  double r = srgb_to_linear(c.r), g = srgb_to_linear(c.g), b = srgb_to_linear(c.b);
  double l = cbrt(0.4122214708 * r + 0.5363325363 * g + 0.0514459929 * b);
  double m = cbrt(0.2119034982 * r + 0.6806995451 * g + 0.1073969566 * b);
  double s = cbrt(0.0883024619 * r + 0.2817188376 * g + 0.6299787005 * b);
  lab[0] = 0.2104542553 * l + 0.7936177850 * m - 0.0040720468 * s;
  lab[1] = 1.9779984951 * l - 2.4285922050 * m + 0.4505937099 * s;
  lab[2] = 0.0259040371 * l + 0.7827717662 * m - 0.8086757660 * s;
}

static pl_rgb oklab_to_rgb(const double lab[3]) {
  double l = lab[0] + 0.3963377774 * lab[1] + 0.2158037573 * lab[2];
  double m = lab[0] - 0.1055613458 * lab[1] - 0.0638541728 * lab[2];
  double s = lab[0] - 0.0894841775 * lab[1] - 1.2914855480 * lab[2];
  l = l * l * l;
  m = m * m * m;
  s = s * s * s;
  pl_rgb c = {linear_to_srgb(4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s),
              linear_to_srgb(-1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s),
              linear_to_srgb(-0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s)};
  return c;
}

pl_rgb hm_cmap_viridis(double t) {
  static const unsigned land[5] = {0x440154, 0x3b528b, 0x21918c, 0x5ec962, 0xfde725};
  double p[5][3], len[4], total = 0.0;
  for (int i = 0; i < 5; i++) {
    pl_rgb c = {((land[i] >> 16) & 0xFF) / 255.0, ((land[i] >> 8) & 0xFF) / 255.0,
                (land[i] & 0xFF) / 255.0};
    hm_oklab(c, p[i]);
  }
  for (int i = 0; i < 4; i++) {
    len[i] = sqrt(pow(p[i + 1][0] - p[i][0], 2) + pow(p[i + 1][1] - p[i][1], 2) +
                  pow(p[i + 1][2] - p[i][2], 2));
    total += len[i];
  }
  if (!(t >= 0.0)) t = 0.0; /* NaN too */
  if (t > 1.0) t = 1.0;
  /* constant speed along the polyline: the arc length decides the segment */
  double s = t * total;
  int k = 0;
  while (k < 3 && s > len[k]) s -= len[k++];
  double u = len[k] > 0.0 ? s / len[k] : 0.0;
  if (u > 1.0) u = 1.0;
  double q[3];
  for (int d = 0; d < 3; d++) q[d] = p[k][d] + u * (p[k + 1][d] - p[k][d]);
  return oklab_to_rgb(q);
}

/* ---- axes ---------------------------------------------------------------- */

/* max gap / min gap of a sequence (1 = evenly spaced); inf if not increasing */
static double spacing_ratio(const double *v, int n, int logs) {
  double lo = INFINITY, hi = 0.0;
  for (int i = 1; i < n; i++) {
    double g = logs ? log(v[i] / v[i - 1]) : v[i] - v[i - 1];
    if (!(g > 0.0)) return INFINITY;
    if (g < lo) lo = g;
    if (g > hi) hi = g;
  }
  return n < 3 ? 1.0 : hi / lo;
}

int hm_axis_scale(const hm_axis *ax) {
  if (!ax || ax->n < 1 || !ax->v) return -1;
  for (int i = 0; i < ax->n; i++)
    if (!isfinite(ax->v[i]) || (i > 0 && !(ax->v[i] > ax->v[i - 1]))) return -1;
  int pos = ax->v[0] > 0.0;
  if (ax->scale == HM_SCALE_LOG && !pos) return -1;
  if (ax->scale != HM_SCALE_AUTO) return (int)ax->scale;
  if (ax->n < 3 || spacing_ratio(ax->v, ax->n, 0) <= 1.5) return HM_SCALE_LINEAR;
  if (pos && spacing_ratio(ax->v, ax->n, 1) <= 1.5) return HM_SCALE_LOG;
  return HM_SCALE_INDEX;
}

double hm_axis_coord(const hm_axis *ax, int scale, double v) {
  if (scale == HM_SCALE_LINEAR) return v;
  if (scale == HM_SCALE_LOG) return v > 0.0 ? log10(v) : NAN;
  if (!isfinite(v)) return NAN;
  if (ax->n == 1) return v - ax->v[0];
  /* index: the segment containing v, the end segments extended */
  int k = 0;
  while (k < ax->n - 2 && v > ax->v[k + 1]) k++;
  return k + (v - ax->v[k]) / (ax->v[k + 1] - ax->v[k]);
}

void hm_axis_edges(const hm_axis *ax, int scale, double *e) {
  int n = ax->n;
  if (n == 1) {
    double c = hm_axis_coord(ax, scale, ax->v[0]);
    double h = scale == HM_SCALE_LINEAR && ax->v[0] != 0.0 ? 0.1 * fabs(ax->v[0]) : 0.5;
    e[0] = c - h;
    e[1] = c + h;
    return;
  }
  double prev = hm_axis_coord(ax, scale, ax->v[0]);
  for (int i = 1; i < n; i++) {
    double c = hm_axis_coord(ax, scale, ax->v[i]);
    e[i] = 0.5 * (prev + c);
    if (i == 1) e[0] = prev - (c - prev) * 0.5;
    if (i == n - 1) e[n] = c + (c - prev) * 0.5;
    prev = c;
  }
}

/* ---- figure -------------------------------------------------------------- */

static void plain(const char *markup, char *out, size_t outsz) {
  char *txt = NULL;
  if (markup && pango_parse_markup(markup, -1, 0, NULL, &txt, NULL, NULL) && txt) {
    snprintf(out, outsz, "%s", txt);
    g_free(txt);
  } else {
    snprintf(out, outsz, "%s", markup ? markup : "");
  }
}

static void put_num(FILE *fp, double v) {
  if (isnan(v)) fputs("nan", fp);
  else if (isinf(v)) fputs(v > 0 ? "inf" : "-inf", fp);
  else fprintf(fp, "%.17g", v);
}

static int write_csv(const hm_map *m, const char *outbase, char *err, size_t errsz) {
  cp_str path = {0};
  cp_ofile of;
  if (str_addf(&path, "%s.csv", outbase)) {
    cp_errf(err, errsz, "%s: out of memory", outbase);
    return -1;
  }
  int rc = ofile_open(&of, str_cstr(&path), err, errsz);
  str_free(&path);
  if (rc) return -1;
  char q[128];
  plain(m->qname ? m->qname : m->qlabel, q, sizeof q);
  if (m->third_name) fprintf(of.fp, "%s,", m->third_name);
  fprintf(of.fp, "%s,%s,%s\n", m->x.name ? m->x.name : "x", m->y.name ? m->y.name : "y", q);
  for (int p = 0; p < m->npanel; p++) {
    for (int j = 0; j < m->y.n; j++) {
      for (int i = 0; i < m->x.n; i++) {
        if (m->third_name) {
          put_num(of.fp, m->panel[p].value);
          fputc(',', of.fp);
        }
        put_num(of.fp, m->x.v[i]);
        fputc(',', of.fp);
        put_num(of.fp, m->y.v[j]);
        fputc(',', of.fp);
        put_num(of.fp, m->panel[p].z[(size_t)j * (size_t)m->x.n + (size_t)i]);
        fputc('\n', of.fp);
      }
    }
  }
  if (ferror(of.fp)) {
    cp_errf(err, errsz, "%s: write error", of.path);
    ofile_abort(&of);
    return -1;
  }
  return ofile_commit(&of, err, errsz);
}

/* Tick labels of an axis: the swept values, short. */
static int axis_ticks(pl_axes *a, const hm_axis *ax, int scale, int is_x) {
  double *pos = malloc((size_t)ax->n * sizeof *pos);
  char (*lab)[PL_LABEL_MAX] = malloc((size_t)ax->n * sizeof *lab);
  const char **lp = malloc((size_t)ax->n * sizeof *lp);
  int rc = -1;
  if (pos && lab && lp) {
    /* one style an axis: where its largest value prints plainly, a small
     * positive one does too (0.0002 beside 0.0042, not 2×10⁻⁴) */
    double big = 0;
    for (int i = 0; i < ax->n; i++) big = fmax(big, fabs(ax->v[i]));
    int plain = big >= 1e-3 && big < 1e5;
    for (int i = 0; i < ax->n; i++) {
      pos[i] = hm_axis_coord(ax, scale, ax->v[i]);
      if (plain && ax->v[i] >= 1e-4 && ax->v[i] < 1e-3) snprintf(lab[i], PL_LABEL_MAX, "%.6g", ax->v[i]);
      else pl_format_number(ax->v[i], 6, lab[i], PL_LABEL_MAX);
      lp[i] = lab[i];
    }
    rc = is_x ? pl_axes_set_xticks(a, pos, lp, ax->n) : pl_axes_set_yticks(a, pos, lp, ax->n);
  }
  free(pos);
  free(lab);
  free(lp);
  return rc;
}

/* A curve in axis coordinates, drawn as a white casing under a black line
 * so it shows on every colour of the map. */
static int add_curve(pl_axes *a, const hm_map *m, const int sc[2], const hm_curve *c, char *err,
                     size_t errsz) {
  if (c->n == 0) return 0;
  if (!c->x || !c->y) {
    cp_errf(err, errsz, "heat map: overlay curve of %zu points has no data", c->n);
    return -1;
  }
  double *x = malloc(c->n * sizeof *x), *y = malloc(c->n * sizeof *y);
  int rc = -1;
  if (!x || !y) {
    cp_errf(err, errsz, "heat map: out of memory");
  } else {
    for (size_t i = 0; i < c->n; i++) {
      x[i] = hm_axis_coord(&m->x, sc[0], c->x[i]);
      y[i] = hm_axis_coord(&m->y, sc[1], c->y[i]);
    }
    pl_style casing = pl_style_for(PL_BRIGHT, 0), line = casing;
    casing.color = (pl_rgb){1, 1, 1};
    casing.width_pt = 2.2;
    line.color = (pl_rgb){0, 0, 0};
    line.width_pt = 1.0;
    rc = pl_axes_add_series(a, x, y, NULL, c->n, &casing, NULL, err, errsz) ||
                 pl_axes_add_series(a, x, y, NULL, c->n, &line, NULL, err, errsz)
             ? -1
             : 0;
  }
  free(x);
  free(y);
  return rc;
}

static int check_map(const hm_map *m, int sc[2], char *err, size_t errsz) {
  if (!m || m->npanel < 1 || m->npanel > HM_MAX_PANELS || !m->panel) {
    cp_errf(err, errsz, "heat map: %d maps (need 1..%d)", m ? m->npanel : 0, HM_MAX_PANELS);
    return -1;
  }
  sc[0] = hm_axis_scale(&m->x);
  sc[1] = hm_axis_scale(&m->y);
  if (sc[0] < 0 || sc[1] < 0) {
    cp_errf(err, errsz, "heat map: the %s values are not finite and increasing (or not > 0 on a "
            "log axis)", sc[0] < 0 ? "x" : "y");
    return -1;
  }
  for (int p = 0; p < m->npanel; p++)
    if (!m->panel[p].z) {
      cp_errf(err, errsz, "heat map: map %d has no values", p + 1);
      return -1;
    }
  return 0;
}

int hm_write(const hm_map *m, const char *outbase, char *err, size_t errsz) {
  int sc[2];
  if (check_map(m, sc, err, errsz)) return -1;
  size_t nc = (size_t)m->x.n * (size_t)m->y.n;
  /* colour range: the finite values of every map (one scale for all) */
  double lo = INFINITY, hi = -INFINITY;
  for (int p = 0; p < m->npanel; p++)
    for (size_t k = 0; k < nc; k++) {
      double z = m->panel[p].z[k];
      if (!isfinite(z)) continue;
      if (z < lo) lo = z;
      if (z > hi) hi = z;
    }
  if (!isnan(m->zlo)) lo = m->zlo;
  if (!isnan(m->zhi)) hi = m->zhi;
  if (!(lo <= hi)) lo = 0.0, hi = 1.0; /* no value anywhere */
  if (m->zinteger) lo = floor(lo) - 0.5, hi = ceil(hi) + 0.5; /* each count the centre of its band */
  if (!(lo < hi)) pl_range_pad(&lo, &hi, 0.0);

  int cols = 1;
  while (cols * cols < m->npanel) cols++;
  int rows = (m->npanel + cols - 1) / cols;
  pl_figure_opts fo = pl_figure_defaults();
  fo.rows = rows;
  fo.cols = cols;
  fo.font_pt = m->font_pt > 0 ? m->font_pt : 8.0;
  fo.width_mm = m->width_mm > 0 ? m->width_mm : (m->npanel == 1 ? 120.0 : PL_WIDTH_DOUBLE_MM);
  fo.height_mm = m->height_mm > 0 ? m->height_mm
                                  : (m->npanel == 1 ? 90.0 : 20.0 + rows * 0.85 * fo.width_mm / cols);
  if (fo.height_mm > 1000.0) fo.height_mm = 1000.0;
  pl_figure *f = pl_figure_create(&fo, err, errsz);
  if (!f) return -1;

  int rc = -1;
  double *xe = malloc((size_t)(m->x.n + 1) * sizeof *xe);
  double *ye = malloc((size_t)(m->y.n + 1) * sizeof *ye);
  pl_rgb *rgb = malloc(nc * sizeof *rgb);
  unsigned char *miss = malloc(nc);
  if (!xe || !ye || !rgb || !miss) {
    cp_errf(err, errsz, "heat map: out of memory for %zu cells", nc);
    goto done;
  }
  hm_axis_edges(&m->x, sc[0], xe);
  hm_axis_edges(&m->y, sc[1], ye);
  int any_missing = 0;
  pl_figure_colorbar_integer(f, m->zinteger);
  if ((m->title && pl_figure_set_title(f, m->title)) ||
      pl_figure_set_colorbar(f, hm_cmap_viridis, lo, hi, m->qlabel, NULL)) {
    cp_errf(err, errsz, "heat map: out of memory");
    goto done;
  }
  for (int p = 0; p < m->npanel; p++) {
    const hm_panel *pn = &m->panel[p];
    pl_axes *a = pl_figure_axes(f, p / cols, p % cols);
    for (size_t k = 0; k < nc; k++) {
      double z = pn->z[k];
      miss[k] = (unsigned char)!isfinite(z);
      if (miss[k]) any_missing = 1;
      rgb[k] = hm_cmap_viridis(miss[k] ? 0.0 : (z - lo) / (hi - lo));
    }
    int bottom = p / cols == rows - 1 || p + cols >= m->npanel, left = p % cols == 0;
    if (pl_axes_add_cells(a, m->x.n, m->y.n, xe, ye, rgb, miss, err, errsz)) goto done;
    pl_axes_set_xlim(a, xe[0], xe[m->x.n]);
    pl_axes_set_ylim(a, ye[0], ye[m->y.n]);
    pl_axes_set_legend(a, PL_LEGEND_NONE);
    if (axis_ticks(a, &m->x, sc[0], 1) || axis_ticks(a, &m->y, sc[1], 0) ||
        pl_axes_set_labels(a, bottom ? m->x.label : NULL, left ? m->y.label : NULL) ||
        (pn->title && pl_axes_set_title(a, pn->title))) {
      cp_errf(err, errsz, "heat map: out of memory");
      goto done;
    }
    pl_axes_hide_xticklabels(a, !bottom);
    for (int c = 0; c < pn->ncurve; c++)
      if (add_curve(a, m, sc, &pn->curve[c], err, errsz)) goto done;
  }
  for (int p = m->npanel; p < rows * cols; p++) pl_axes_hide(pl_figure_axes(f, p / cols, p % cols));
  /* the "no value" swatch only when some cell has none */
  if (any_missing && pl_figure_set_colorbar(f, hm_cmap_viridis, lo, hi, m->qlabel,
                                            m->missing_label ? m->missing_label : "no value")) {
    cp_errf(err, errsz, "heat map: out of memory");
    goto done;
  }
  if (m->curve_label) {
    pl_style st = pl_style_for(PL_BRIGHT, 0);
    st.color = (pl_rgb){0, 0, 0};
    if (pl_figure_add_legend(f, m->curve_label, &st)) {
      cp_errf(err, errsz, "heat map: out of memory");
      goto done;
    }
  }
  if (pl_figure_save_formats(f, m->formats, m->dpi, outbase, err, errsz)) goto done;
  rc = write_csv(m, outbase, err, errsz);
done:
  free(xe);
  free(ye);
  free(rgb);
  free(miss);
  pl_figure_destroy(f);
  return rc;
}
