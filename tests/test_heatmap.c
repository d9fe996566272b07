/* test_heatmap: the heat-map module -> a colour map that is perceptually
 * uniform and monotone in lightness, cells painted where their edges say
 * with no seams, hatched "no value" cells, a colour bar running from the
 * map's low colour to its high colour, tick labels thinned to fit, axis
 * placement of swept values, the long-form CSV at full precision, and bad
 * input refused with a message. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>
#include <libxml/parser.h>

#include "check.h"
#include "fs.h"
#include "heatmap.h"
#include "log.h"

static char outdir[1024];

/* outdir/name; four results may be live at once (a test names a few files) */
static const char *out(const char *name) {
  static char ring[4][1200];
  static unsigned turn;
  char *p = ring[turn++ % 4];
  snprintf(p, sizeof ring[0], "%s/%s", outdir, name);
  return p;
}

/* The RGB of the pixel under (xpt, ypt) pt of a PNG drawn at dpi. */
static void px(cairo_surface_t *s, double xpt, double ypt, double dpi, int *r, int *g, int *b) {
  const unsigned char *row = cairo_image_surface_get_data(s) +
                             (size_t)cairo_image_surface_get_stride(s) * (size_t)floor(ypt * dpi / 72.0);
  uint32_t v;
  memcpy(&v, row + 4 * (size_t)floor(xpt * dpi / 72.0), sizeof v);
  *r = (int)((v >> 16) & 0xFF);
  *g = (int)((v >> 8) & 0xFF);
  *b = (int)(v & 0xFF);
}

static int near_rgb(int r, int g, int b, pl_rgb c, int tol) {
  return abs(r - (int)lround(255 * c.r)) <= tol && abs(g - (int)lround(255 * c.g)) <= tol &&
         abs(b - (int)lround(255 * c.b)) <= tol;
}

/* The colour map: endpoints are viridis's ends, lightness rises strictly,
 * equal steps in t are equal steps in Oklab (within 10 %: a little gamut
 * clipping near the yellow end), and the hue changes (not a grey ramp). */
static void test_cmap(void) {
  pl_rgb c0 = hm_cmap_viridis(0.0), c1 = hm_cmap_viridis(1.0);
  CHECK(near_rgb((int)lround(255 * c0.r), (int)lround(255 * c0.g), (int)lround(255 * c0.b),
                 (pl_rgb){0x44 / 255.0, 0x01 / 255.0, 0x54 / 255.0}, 1));
  CHECK(near_rgb((int)lround(255 * c1.r), (int)lround(255 * c1.g), (int)lround(255 * c1.b),
                 (pl_rgb){0xfd / 255.0, 0xe7 / 255.0, 0x25 / 255.0}, 1));
  double prev[3], dmin = INFINITY, dmax = 0.0;
  hm_oklab(c0, prev);
  int mono = 1;
  for (int i = 1; i <= 256; i++) {
    double lab[3];
    hm_oklab(hm_cmap_viridis(i / 256.0), lab);
    if (!(lab[0] > prev[0])) mono = 0;
    double d = sqrt(pow(lab[0] - prev[0], 2) + pow(lab[1] - prev[1], 2) + pow(lab[2] - prev[2], 2));
    if (d < dmin) dmin = d;
    if (d > dmax) dmax = d;
    memcpy(prev, lab, sizeof prev);
  }
  CHECK_MSG(mono, "Oklab lightness not strictly increasing");
  CHECK_MSG(dmax / dmin < 1.10, "Oklab steps from %g to %g", dmin, dmax);
  double mid[3];
  hm_oklab(hm_cmap_viridis(0.5), mid);
  CHECK(hypot(mid[1], mid[2]) > 0.05); /* teal, not grey */
  /* clamped outside [0, 1] and for NaN */
  pl_rgb cn = hm_cmap_viridis(NAN), cm = hm_cmap_viridis(-3.0), cp = hm_cmap_viridis(7.0);
  CHECK(cn.r == c0.r && cm.g == c0.g && cp.b == c1.b);
}

/* Placement of swept values on an axis. */
static void test_axis(void) {
  double lin[5] = {0.6, 0.65, 0.7, 0.75, 0.8}, geo[4] = {0.002, 0.005, 0.01, 0.02},
         irr[4] = {1, 2, 10, 11}, one[1] = {0.3};
  hm_axis a = {"p", "p", 5, lin, HM_SCALE_AUTO};
  CHECK(hm_axis_scale(&a) == HM_SCALE_LINEAR);
  double e[6];
  hm_axis_edges(&a, HM_SCALE_LINEAR, e);
  CHECK_NEAR(e[0], 0.575, 1e-12);
  CHECK_NEAR(e[1], 0.625, 1e-12);
  CHECK_NEAR(e[5], 0.825, 1e-12);
  hm_axis g = {"f", "f", 4, geo, HM_SCALE_AUTO};
  CHECK(hm_axis_scale(&g) == HM_SCALE_LOG);
  CHECK_NEAR(hm_axis_coord(&g, HM_SCALE_LOG, 0.01), -2.0, 1e-12);
  hm_axis r = {"k", "k", 4, irr, HM_SCALE_AUTO};
  CHECK(hm_axis_scale(&r) == HM_SCALE_INDEX);
  /* index placement: the i-th value at i, linear between, extended at the ends */
  for (int i = 0; i < 4; i++) CHECK_NEAR(hm_axis_coord(&r, HM_SCALE_INDEX, irr[i]), i, 1e-12);
  CHECK_NEAR(hm_axis_coord(&r, HM_SCALE_INDEX, 6.0), 1.5, 1e-12);
  CHECK_NEAR(hm_axis_coord(&r, HM_SCALE_INDEX, 0.0), -1.0, 1e-12);
  CHECK_NEAR(hm_axis_coord(&r, HM_SCALE_INDEX, 12.0), 4.0, 1e-12);
  hm_axis_edges(&r, HM_SCALE_INDEX, e);
  for (int i = 0; i <= 4; i++) CHECK_NEAR(e[i], i - 0.5, 1e-12);
  hm_axis o = {"x", "x", 1, one, HM_SCALE_AUTO};
  hm_axis_edges(&o, hm_axis_scale(&o), e);
  CHECK(e[0] < 0.3 && e[1] > 0.3);
  /* not increasing, or a log axis through zero: refused */
  double bad[3] = {1, 1, 2}, zero[3] = {0, 1, 2};
  hm_axis b = {"x", "x", 3, bad, HM_SCALE_AUTO}, z = {"x", "x", 3, zero, HM_SCALE_LOG};
  CHECK(hm_axis_scale(&b) == -1);
  CHECK(hm_axis_scale(&z) == -1);
}

/* Cells at the plot level: each cell's centre has its colour, the missing
 * one is hatched grey, no pixel between cells is lighter than both cells
 * beside it (no seams), the colour bar runs from cmap(0) to cmap(1). */
static void test_cells_png(void) {
  char err[512];
  pl_figure_opts o = pl_figure_defaults();
  o.width_mm = 120;
  o.height_mm = 80;
  pl_figure *f = pl_figure_create(&o, err, sizeof err);
  CHECK_MSG(f != NULL, "%s", err);
  if (!f) return;
  pl_axes *a = pl_figure_axes(f, 0, 0);
  /* non-uniform edges */
  double xe[5] = {0, 1, 3, 4, 7}, ye[4] = {0, 2, 3, 5};
  pl_rgb rgb[12];
  unsigned char miss[12] = {0};
  for (int k = 0; k < 12; k++) rgb[k] = hm_cmap_viridis(k / 11.0 * 0.6); /* dark colours */
  miss[5] = 1;
  CHECK_MSG(pl_axes_add_cells(a, 4, 3, xe, ye, rgb, miss, err, sizeof err) == 0, "%s", err);
  pl_axes_set_xlim(a, 0, 7);
  pl_axes_set_ylim(a, 0, 5);
  CHECK(pl_figure_set_colorbar(f, hm_cmap_viridis, 0.0, 1.0, "q", "no value") == 0);
  double dpi = 150;
  CHECK_MSG(pl_figure_save(f, out("cells.png"), PL_PNG, dpi, err, sizeof err) == 0, "%s", err);
  double fr[4], cb[4];
  CHECK(pl_axes_frame(a, fr) == 0);
  CHECK(pl_figure_colorbar_box(f, cb) == 0);
  cairo_surface_t *s = cairo_image_surface_create_from_png(out("cells.png"));
  CHECK(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS);
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    int r, g, b;
    for (int j = 0; j < 3; j++)
      for (int i = 0; i < 4; i++) {
        double X = fr[0] + 0.5 * (xe[i] + xe[i + 1]) / 7.0 * fr[2];
        double Y = fr[1] + fr[3] - 0.5 * (ye[j] + ye[j + 1]) / 5.0 * fr[3];
        px(s, X, Y, dpi, &r, &g, &b);
        if (miss[j * 4 + i]) {
          CHECK_MSG(r == g && g == b, "missing cell not grey: %d %d %d", r, g, b);
        } else {
          CHECK_MSG(near_rgb(r, g, b, rgb[j * 4 + i], 2), "cell (%d,%d): %d %d %d", i, j, r, g, b);
        }
      }
    /* hatching: the missing cell holds both the light and the dark grey */
    int light = 0, dark = 0;
    for (double u = 0.1; u < 0.9; u += 0.02) {
      double X = fr[0] + (xe[1] + u * (xe[2] - xe[1])) / 7.0 * fr[2];
      double Y = fr[1] + fr[3] - 2.5 / 5.0 * fr[3];
      px(s, X, Y, dpi, &r, &g, &b);
      if (r > 200) light++;
      if (r < 140) dark++;
    }
    CHECK_MSG(light > 3 && dark > 0, "hatch: %d light, %d dark samples", light, dark);
    /* no seams: along the middle of row 0 every pixel is dark */
    int seam = 0;
    double Y0 = fr[1] + fr[3] - 1.0 / 5.0 * fr[3];
    for (double X = fr[0] + 2; X < fr[0] + fr[2] - 2; X += 72.0 / dpi) {
      px(s, X, Y0, dpi, &r, &g, &b);
      if (r + g + b > 3 * 200) seam++;
    }
    CHECK_MSG(seam == 0, "%d light pixels between cells", seam);
    /* the colour bar: cmap(0) at its bottom, cmap(1) at its top */
    px(s, cb[0] + 0.5 * cb[2], cb[1] + cb[3] - 2.0, dpi, &r, &g, &b);
    CHECK_MSG(near_rgb(r, g, b, hm_cmap_viridis(0.0), 12), "bar bottom %d %d %d", r, g, b);
    px(s, cb[0] + 0.5 * cb[2], cb[1] + 2.0, dpi, &r, &g, &b);
    CHECK_MSG(near_rgb(r, g, b, hm_cmap_viridis(1.0), 12), "bar top %d %d %d", r, g, b);
    /* the bar stays right of the panel */
    CHECK(cb[0] > fr[0] + fr[2]);
  }
  cairo_surface_destroy(s);
  pl_figure_destroy(f);
}

/* 100 swept values on a narrow axis: every one is a tick, the labelled
 * ones are swept values, evenly thinned, at most PL_MAX_TICKS. */
static void test_fixed_ticks(void) {
  char err[512];
  pl_figure_opts o = pl_figure_defaults();
  o.width_mm = 60;
  o.height_mm = 50;
  pl_figure *f = pl_figure_create(&o, err, sizeof err);
  if (!f) return;
  pl_axes *a = pl_figure_axes(f, 0, 0);
  double v[100];
  char lab[100][16];
  const char *lp[100];
  for (int i = 0; i < 100; i++) {
    v[i] = 0.5 + 0.01 * i;
    snprintf(lab[i], sizeof lab[i], "%.2f", v[i]);
    lp[i] = lab[i];
  }
  double x[2] = {0.5, 1.49}, y[2] = {0, 1};
  pl_style st = pl_style_for(PL_BRIGHT, 0);
  CHECK(pl_axes_add_series(a, x, y, NULL, 2, &st, NULL, err, sizeof err) == 0);
  CHECK(pl_axes_set_xticks(a, v, lp, 100) == 0);
  CHECK_MSG(pl_figure_save(f, out("ticks.png"), PL_PNG, 100, err, sizeof err) == 0, "%s", err);
  pl_ticks t;
  CHECK(pl_axes_ticks(a, 0, &t) == 0);
  CHECK_MSG(t.n >= 2 && t.n <= 8, "%d labelled ticks on 60 mm", t.n);
  CHECK(t.n + t.nminor == 100);
  CHECK(strcmp(t.label[0], "0.50") == 0);
  int k = (int)lround((t.v[1] - t.v[0]) / 0.01);
  for (int i = 1; i < t.n; i++) CHECK_NEAR(t.v[i] - t.v[i - 1], k * 0.01, 1e-9);
  /* decreasing values are refused */
  double d[2] = {2, 1};
  CHECK(pl_axes_set_yticks(a, d, lp, 2) == -1);
  pl_figure_destroy(f);
}

static long count_lines(const char *path) {
  FILE *fp = fopen(path, "r");
  if (!fp) return -1;
  long n = 0;
  int c;
  while ((c = fgetc(fp)) != EOF) n += c == '\n';
  fclose(fp);
  return n;
}

/* A 4 x 5 study map with a hole and an overlay curve, and 3 small multiples:
 * every format written, SVG well formed, CSV long form, values exact. */
static void test_write(void) {
  char err[512];
  double f[4] = {0.002, 0.005, 0.01, 0.02}, p[5] = {0.6, 0.65, 0.7, 0.75, 0.8};
  double z[3][20];
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 5; j++)
      for (int i = 0; i < 4; i++) z[k][j * 4 + i] = (k + 1) * sqrt(f[i]) / (p[j] * 3.0);
  z[0][7] = NAN;
  double cx[3] = {0.003, 0.008, 0.03}, cy[3] = {0.62, 0.7, 0.79};
  hm_curve cur = {3, cx, cy};
  hm_panel pn[3] = {{"<i>c</i><sub>1</sub> = 0.01", 0.01, z[0], 1, &cur},
                    {"<i>c</i><sub>1</sub> = 0.02", 0.02, z[1], 0, NULL},
                    {"<i>c</i><sub>1</sub> = 0.05", 0.05, z[2], 0, NULL}};
  hm_map m;
  memset(&m, 0, sizeof m);
  m.x = (hm_axis){"f", "<i>f</i>", 4, f, HM_SCALE_AUTO};
  m.y = (hm_axis){"p", "<i>p</i>", 5, p, HM_SCALE_AUTO};
  m.qname = "peak_a";
  m.qlabel = "peak <i>a</i>";
  m.title = "a test map";
  m.curve_label = "fold curve";
  m.missing_label = "failed";
  m.zlo = m.zhi = NAN;
  m.npanel = 1;
  m.panel = pn;
  m.formats = PL_PNG | PL_SVG | PL_PDF;
  m.dpi = 150;
  CHECK_MSG(hm_write(&m, out("map1"), err, sizeof err) == 0, "%s", err);
  CHECK(fs_exists(out("map1.png")) && fs_exists(out("map1.pdf")));
  xmlDocPtr doc = xmlReadFile(out("map1.svg"), NULL, XML_PARSE_NONET | XML_PARSE_NOERROR);
  CHECK(doc != NULL);
  xmlFreeDoc(doc);
  CHECK(count_lines(out("map1.csv")) == 21);
  FILE *fp = fopen(out("map1.csv"), "r");
  if (fp) {
    char line[256];
    CHECK(fgets(line, sizeof line, fp) && strcmp(line, "f,p,peak_a\n") == 0);
    int rows = 0, exact = 1, nan_seen = 0;
    while (fgets(line, sizeof line, fp)) {
      double a, b;
      char zs[64];
      if (sscanf(line, "%lf,%lf,%63s", &a, &b, zs) != 3) break;
      int i = rows % 4, j = rows / 4;
      if (a != f[i] || b != p[j]) exact = 0;
      if (strcmp(zs, "nan") == 0) nan_seen += rows == 7;
      else if (strtod(zs, NULL) != z[0][rows]) exact = 0;
      rows++;
    }
    fclose(fp);
    CHECK(rows == 20 && exact && nan_seen == 1);
  }
  /* small multiples: one figure, one scale, the third key in the CSV */
  m.npanel = 3;
  m.third_name = "c1";
  m.formats = PL_PNG;
  CHECK_MSG(hm_write(&m, out("map3"), err, sizeof err) == 0, "%s", err);
  CHECK(count_lines(out("map3.csv")) == 61);
  /* bad input: no maps, too many, unsorted values */
  m.npanel = 0;
  CHECK(hm_write(&m, out("bad"), err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "maps");
  m.npanel = 1;
  double pu[5] = {0.6, 0.7, 0.65, 0.75, 0.8};
  m.y.v = pu;
  CHECK(hm_write(&m, out("bad"), err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "y values");
  CHECK(!fs_exists(out("bad.png")) && !fs_exists(out("bad.csv")));
}

int main(void) {
  char err[512];
  snprintf(outdir, sizeof outdir, "%s/test_heatmap_out", CP_BINARY_DIR);
  fs_remove_tree(outdir);
  CHECK_MSG(fs_mkdirs(outdir, err, sizeof err) == 0, "%s", err);
  test_cmap();
  test_axis();
  test_cells_png();
  test_fixed_ticks();
  test_write();
  pl_shutdown();
  xmlCleanupParser();
  CHECK_DONE();
}
