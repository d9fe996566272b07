/* test_plot: the plot module -> PNG size and pixels where the data says,
 * PDF fonts embedded (no Type 3), SVG well formed with the expected curve
 * paths and dashes, determinism, and bad input giving an error or a
 * sensible figure (never a crash, hang or blank file). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include "check.h"
#include "fs.h"
#include "log.h"
#include "plot.h"

static char outdir[1024];

static const char *out(const char *name) {
  static char path[4][1200];
  static int k = 0;
  k = (k + 1) % 4;
  snprintf(path[k], sizeof path[k], "%s/%s", outdir, name);
  return path[k];
}

static pl_figure *fig(double wmm, double hmm, int rows, int cols) {
  pl_figure_opts o = pl_figure_defaults();
  o.width_mm = wmm;
  o.height_mm = hmm;
  o.rows = rows;
  o.cols = cols;
  char err[256];
  pl_figure *f = pl_figure_create(&o, err, sizeof err);
  CHECK_MSG(f != NULL, "%s", err);
  return f;
}

static pl_style pure(double r, double g, double b) {
  pl_style s = pl_style_for(PL_BRIGHT, 0);
  s.color = (pl_rgb){r, g, b};
  s.width_pt = 1.0;
  return s;
}

/* pixel (x, y) of an RGB24 image */
static void px(cairo_surface_t *s, int x, int y, int *r, int *g, int *b) {
  unsigned char *d = cairo_image_surface_get_data(s);
  int st = cairo_image_surface_get_stride(s);
  uint32_t v = *(uint32_t *)(void *)(d + (size_t)y * (size_t)st + (size_t)x * 4);
  *r = (v >> 16) & 0xFF;
  *g = (v >> 8) & 0xFF;
  *b = v & 0xFF;
}

/* Centre row (weighted) of the red pixels in column x inside [y0, y1); -1 if none. */
static double red_row(cairo_surface_t *s, int x, int y0, int y1) {
  double sw = 0.0, sy = 0.0;
  for (int y = y0; y < y1; y++) {
    int r, g, b;
    px(s, x, y, &r, &g, &b);
    int v = r - (g + b) / 2;
    if (r > 150 && v > 60) {
      sw += v;
      sy += v * (y + 0.5);
    }
  }
  return sw > 0 ? sy / sw : -1.0;
}

/* Count of non-white pixels in a rectangle. */
static long ink(cairo_surface_t *s, int x0, int y0, int x1, int y1) {
  long n = 0;
  for (int y = y0; y < y1; y++)
    for (int x = x0; x < x1; x++) {
      int r, g, b;
      px(s, x, y, &r, &g, &b);
      if (r < 245 || g < 245 || b < 245) n++;
    }
  return n;
}

static void test_png_pixels(void) {
  char err[512];
  pl_figure *f = fig(85.0, 60.0, 1, 1);
  pl_axes *a = pl_figure_axes(f, 0, 0);
  pl_axes_set_xlim(a, 0.0, 10.0);
  pl_axes_set_ylim(a, 0.0, 10.0);
  CHECK(pl_axes_set_labels(a, "<i>x</i>", "<i>y</i>") == 0);
  double x[2] = {0.0, 10.0}, h[2] = {2.5, 2.5};
  pl_style red = pure(1, 0, 0);
  CHECK(pl_axes_add_series(a, x, h, NULL, 2, &red, NULL, err, sizeof err) == 0);
  const char *path = out("pixels.png");
  double dpi = 300.0;
  CHECK_MSG(pl_figure_save(f, path, PL_PNG, dpi, err, sizeof err) == 0, "%s", err);
  cairo_surface_t *s = cairo_image_surface_create_from_png(path);
  CHECK(cairo_surface_status(s) == CAIRO_STATUS_SUCCESS);
  int W = cairo_image_surface_get_width(s), H = cairo_image_surface_get_height(s);
  CHECK(W == (int)lround(85.0 / 25.4 * dpi));
  CHECK(H == (int)lround(60.0 / 25.4 * dpi));
  double r[4];
  CHECK(pl_axes_frame(a, r) == 0);
  double k = dpi / 72.0;
  int fx0 = (int)ceil(r[0] * k) + 3, fx1 = (int)floor((r[0] + r[2]) * k) - 3;
  int fy0 = (int)ceil(r[1] * k) + 3, fy1 = (int)floor((r[1] + r[3]) * k) - 3;
  /* the horizontal line at y = 2.5 sits a quarter up the frame */
  double want = (r[1] + r[3] * 0.75) * k;
  for (int i = 1; i < 10; i++) {
    int col = fx0 + (fx1 - fx0) * i / 10;
    double row = red_row(s, col, fy0, fy1);
    CHECK_MSG(fabs(row - want) <= 1.5, "col %d: line at row %.1f, want %.1f", col, row, want);
  }
  /* tick labels and axis labels put ink outside the frame, not only inside */
  CHECK(ink(s, 0, 0, (int)(r[0] * k) - 2, H) > 200);
  CHECK(ink(s, 0, (int)((r[1] + r[3]) * k) + 3, W, H) > 200);
  cairo_surface_destroy(s);

  /* the diagonal y = x crosses each column at the matching row */
  pl_figure_destroy(f);
  f = fig(85.0, 60.0, 1, 1);
  a = pl_figure_axes(f, 0, 0);
  pl_axes_set_xlim(a, 0.0, 10.0);
  pl_axes_set_ylim(a, 0.0, 10.0);
  double d[2] = {0.0, 10.0};
  CHECK(pl_axes_add_series(a, d, d, NULL, 2, &red, NULL, err, sizeof err) == 0);
  CHECK_MSG(pl_figure_save(f, path, PL_PNG, 150.0, err, sizeof err) == 0, "%s", err);
  s = cairo_image_surface_create_from_png(path);
  CHECK(pl_axes_frame(a, r) == 0);
  k = 150.0 / 72.0;
  for (int i = 1; i < 10; i++) {
    double u = i / 10.0;
    int col = (int)lround((r[0] + u * r[2]) * k);
    double row = red_row(s, col, (int)(r[1] * k) + 2, (int)((r[1] + r[3]) * k) - 2);
    double wrow = (r[1] + (1.0 - u) * r[3]) * k;
    CHECK_MSG(fabs(row - wrow) <= 2.0, "diag col %d: row %.1f, want %.1f", col, row, wrow);
  }
  cairo_surface_destroy(s);
  pl_figure_destroy(f);
}

/* Parse pdffonts output: every font embedded and none Type 3. */
static void check_pdf_fonts(const char *path) {
  char cmd[1400];
  snprintf(cmd, sizeof cmd, "pdffonts '%s' 2>&1", path);
  FILE *p = popen(cmd, "r");
  CHECK(p != NULL);
  if (!p) return;
  char line[512];
  int nfont = 0, seen_dash = 0, emb_col = -1;
  char header[512] = "";
  while (fgets(line, sizeof line, p)) {
    if (!header[0]) {
      snprintf(header, sizeof header, "%s", line);
      char *e = strstr(header, " emb ");
      if (e) emb_col = (int)(e - header) + 1;
      continue;
    }
    if (!seen_dash) {
      seen_dash = line[0] == '-';
      continue;
    }
    nfont++;
    CHECK_MSG(strstr(line, "Type 3") == NULL, "Type 3 font: %s", line);
    CHECK_MSG(emb_col > 0 && (int)strlen(line) > emb_col + 3 &&
                  strncmp(line + emb_col, "yes", 3) == 0,
              "font not embedded: %s", line);
  }
  int rc = pclose(p);
  CHECK_MSG(rc == 0, "pdffonts exit %d", rc);
  CHECK_MSG(nfont >= 1, "no fonts listed by pdffonts for %s", path);
}

/* Stroked curve paths in colour c (0..1), outside <defs>; counts those
 * with a dash array separately. */
static void count_paths(xmlNode *n, pl_rgb c, int in_defs, int *solid, int *dashed, int *moves) {
  for (; n; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    int defs = in_defs || xmlStrcmp(n->name, (const xmlChar *)"defs") == 0;
    if (!defs && xmlStrcmp(n->name, (const xmlChar *)"path") == 0) {
      xmlChar *st = xmlGetProp(n, (const xmlChar *)"style");
      xmlChar *d = xmlGetProp(n, (const xmlChar *)"d");
      const char *q = st ? strstr((const char *)st, "stroke:rgb(") : NULL;
      double r, g, b;
      if (q && sscanf(q, "stroke:rgb(%lf%%,%lf%%,%lf%%)", &r, &g, &b) == 3 &&
          fabs(r / 100 - c.r) < 0.01 && fabs(g / 100 - c.g) < 0.01 && fabs(b / 100 - c.b) < 0.01) {
        if (strstr((const char *)st, "stroke-dasharray")) (*dashed)++;
        else (*solid)++;
        for (const char *m = d ? (const char *)d : ""; *m; m++) *moves += *m == 'M';
      }
      xmlFree(st);
      xmlFree(d);
    }
    count_paths(n->children, c, defs, solid, dashed, moves);
  }
}

static void svg_count(const char *path, pl_rgb c, int *solid, int *dashed, int *moves) {
  *solid = *dashed = *moves = 0;
  xmlDoc *doc = xmlReadFile(path, NULL, XML_PARSE_NONET | XML_PARSE_HUGE);
  CHECK_MSG(doc != NULL, "%s does not parse as XML", path);
  if (!doc) return;
  xmlNode *root = xmlDocGetRootElement(doc);
  CHECK(root && xmlStrcmp(root->name, (const xmlChar *)"svg") == 0);
  count_paths(root, c, 0, solid, dashed, moves);
  xmlFreeDoc(doc);
}

static void test_vector(void) {
  char err[512];
  pl_figure *f = fig(85.0, 60.0, 1, 1);
  pl_axes *a = pl_figure_axes(f, 0, 0);
  CHECK(pl_axes_set_labels(a, "<i>σ</i><sub>1</sub>", "<i>ξ</i>, <i>θ</i> (rad)") == 0);
  double x[40], y1[40], y2[40], y3[40];
  unsigned char unst[40];
  for (int i = 0; i < 40; i++) {
    x[i] = i;
    y1[i] = sin(0.2 * i);
    y2[i] = cos(0.2 * i);
    y3[i] = 0.5 + 0.01 * i;
    unst[i] = i >= 20; /* stable first half, unstable second */
  }
  y2[15] = NAN; /* a gap: one path, two sub-paths */
  pl_rgb c[3] = {{1, 0, 0}, {0, 0, 1}, {0, 0.5, 0}};
  pl_style s0 = pure(1, 0, 0), s1 = pure(0, 0, 1), s2 = pure(0, 0.5, 0);
  CHECK(pl_axes_add_series(a, x, y1, NULL, 40, &s0, NULL, err, sizeof err) == 0);
  CHECK(pl_axes_add_series(a, x, y2, NULL, 40, &s1, NULL, err, sizeof err) == 0);
  CHECK(pl_axes_add_series(a, x, y3, unst, 40, &s2, NULL, err, sizeof err) == 0);
  const char *svg = out("vector.svg"), *pdf = out("vector.pdf");
  CHECK_MSG(pl_figure_save(f, svg, PL_SVG, 300, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(pl_figure_save(f, pdf, PL_PDF, 300, err, sizeof err) == 0, "%s", err);
  int so, da, mv;
  svg_count(svg, c[0], &so, &da, &mv);
  CHECK_MSG(so == 1 && da == 0 && mv == 1, "series 0: %d solid %d dashed %d moves", so, da, mv);
  svg_count(svg, c[1], &so, &da, &mv);
  CHECK_MSG(so == 1 && da == 0 && mv == 2, "series 1 (gap): %d solid %d dashed %d moves", so, da, mv);
  svg_count(svg, c[2], &so, &da, &mv);
  CHECK_MSG(so == 1 && da == 1, "stability: %d solid %d dashed", so, da);
  check_pdf_fonts(pdf);

  /* the same page size in SVG and PDF: W x H pt */
  char *txt = NULL;
  size_t n = 0;
  CHECK(fs_read_all(svg, &txt, &n, err, sizeof err) == 0);
  char want[64];
  snprintf(want, sizeof want, "width=\"%gpt\"", 85.0 * 72.0 / 25.4);
  CHECK_MSG(txt && strstr(txt, "width=\"240.9") != NULL, "svg size, want about %s", want);
  free(txt);
  FILE *p = popen("pdfinfo 2>/dev/null", "r");
  if (p) pclose(p);
  char cmd[1300];
  snprintf(cmd, sizeof cmd, "pdfinfo '%s' | grep 'Page size'", pdf);
  p = popen(cmd, "r");
  char line[256] = "";
  if (p) {
    if (!fgets(line, sizeof line, p)) line[0] = 0;
    pclose(p);
  }
  CHECK_STR_CONTAINS(line, "240.9");
  CHECK_STR_CONTAINS(line, "170.0");
  pl_figure_destroy(f);
}

static void test_determinism(void) {
  char err[512];
  unsigned char *buf[2] = {NULL, NULL}, *svg[2] = {NULL, NULL};
  size_t len[2] = {0, 0}, slen[2] = {0, 0};
  for (int k = 0; k < 2; k++) {
    pl_figure *f = fig(85.0, 70.0, 2, 1);
    for (int r = 0; r < 2; r++) {
      pl_axes *a = pl_figure_axes(f, r, 0);
      double x[100], y[100];
      for (int i = 0; i < 100; i++) {
        x[i] = i * 0.1;
        y[i] = sin(x[i] * (r + 1));
      }
      pl_style st = pl_style_for(PL_BRIGHT, r);
      CHECK(pl_axes_add_series(a, x, y, NULL, 100, &st, "<i>ω</i><sub>1</sub> = 2.5 s<sup>−1</sup>",
                               err, sizeof err) == 0);
      CHECK(pl_axes_set_labels(a, "<i>τ</i>", "<i>ξ</i>") == 0);
    }
    const char *path = out(k ? "det1.png" : "det0.png");
    CHECK_MSG(pl_figure_save(f, path, PL_PNG, 200, err, sizeof err) == 0, "%s", err);
    CHECK(fs_read_all(path, (char **)&buf[k], &len[k], err, sizeof err) == 0);
    /* cairo numbers an SVG's drawing after the surfaces made so far in the
     * process (more by the second time round): plot_save.c renumbers them */
    path = out(k ? "det1.svg" : "det0.svg");
    CHECK_MSG(pl_figure_save(f, path, PL_SVG, 0, err, sizeof err) == 0, "%s", err);
    CHECK(fs_read_all(path, (char **)&svg[k], &slen[k], err, sizeof err) == 0);
    pl_figure_destroy(f);
  }
  CHECK(len[0] > 1000 && len[0] == len[1] && memcmp(buf[0], buf[1], len[0]) == 0);
  CHECK(slen[0] > 1000 && slen[0] == slen[1] && memcmp(svg[0], svg[1], slen[0]) == 0);
  CHECK(svg[0] && strstr((const char *)svg[0], "id=\"surface1\""));
  free(buf[0]);
  free(buf[1]);
  free(svg[0]);
  free(svg[1]);
}

/* No stray temporaries (".name.tmp.*") left in the output folder. */
static int temporaries(void) {
  DIR *d = opendir(outdir);
  int n = 0;
  if (!d) return -1;
  struct dirent *e;
  while ((e = readdir(d)))
    if (e->d_name[0] == '.' && strstr(e->d_name, ".tmp.")) n++;
  closedir(d);
  return n;
}

/* Save a one-panel figure with one series as PNG; 0 and ink in the frame. */
static int save_one(const char *name, const double *x, const double *y, size_t n, int ylog,
                    long *inside, char *err, size_t errsz) {
  pl_figure *f = fig(85.0, 60.0, 1, 1);
  pl_axes *a = pl_figure_axes(f, 0, 0);
  pl_axes_set_ylog(a, ylog);
  pl_style st = pure(1, 0, 0);
  int rc = pl_axes_add_series(a, x, y, NULL, n, &st, NULL, err, errsz);
  if (!rc) rc = pl_figure_save(f, out(name), PL_PNG, 100, err, errsz);
  if (!rc && inside) {
    double r[4];
    pl_axes_frame(a, r);
    cairo_surface_t *s = cairo_image_surface_create_from_png(out(name));
    double k = 100.0 / 72.0;
    *inside = ink(s, (int)(r[0] * k) + 3, (int)(r[1] * k) + 3, (int)((r[0] + r[2]) * k) - 3,
                  (int)((r[1] + r[3]) * k) - 3);
    cairo_surface_destroy(s);
  }
  pl_figure_destroy(f);
  return rc;
}

static void test_bad_input(void) {
  char err[512];
  long inside = 0;
  double x[5] = {0, 1, 2, 3, 4};
  double nan5[5] = {NAN, NAN, INFINITY, -INFINITY, NAN};
  double c5[5] = {3, 3, 3, 3, 3};
  double big[5] = {1e300, -1e308, INFINITY, 5, 1e-300};

  /* empty series: a framed panel saying so */
  CHECK_MSG(save_one("empty.png", x, x, 0, 0, &inside, err, sizeof err) == 0, "%s", err);
  CHECK(inside > 50);
  /* all NaN / inf */
  CHECK_MSG(save_one("nan.png", x, nan5, 5, 0, &inside, err, sizeof err) == 0, "%s", err);
  CHECK(inside > 50);
  CHECK_MSG(save_one("nanlog.png", x, nan5, 5, 1, &inside, err, sizeof err) == 0, "%s", err);
  /* constant: a padded range, the line drawn mid-panel */
  CHECK_MSG(save_one("const.png", x, c5, 5, 0, &inside, err, sizeof err) == 0, "%s", err);
  CHECK(inside > 100);
  /* absurd magnitudes mixed with inf */
  CHECK_MSG(save_one("huge.png", x, big, 5, 0, NULL, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(save_one("hugelog.png", x, big, 5, 1, NULL, err, sizeof err) == 0, "%s", err);

  /* 10^6 points: decimated, quick, small vector output */
  size_t n = 1000000;
  double *bx = malloc(n * sizeof *bx), *by = malloc(n * sizeof *by);
  CHECK(bx && by);
  for (size_t i = 0; i < n; i++) {
    bx[i] = (double)i * 1e-4;
    by[i] = sin(bx[i] * 3.0) * (1.0 + 0.1 * sin(bx[i] * 997.0));
  }
  pl_figure *f = fig(85.0, 60.0, 1, 1);
  pl_style st = pure(1, 0, 0);
  CHECK(pl_axes_add_series(pl_figure_axes(f, 0, 0), bx, by, NULL, n, &st, NULL, err, sizeof err) == 0);
  double t0 = cp_now();
  CHECK_MSG(pl_figure_save(f, out("million.svg"), PL_SVG, 300, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(pl_figure_save(f, out("million.png"), PL_PNG, 300, err, sizeof err) == 0, "%s", err);
  double dt = cp_now() - t0;
  CHECK_MSG(dt < 20.0, "1e6 points took %.1f s", dt);
  char *txt = NULL;
  size_t len = 0;
  CHECK(fs_read_all(out("million.svg"), &txt, &len, err, sizeof err) == 0);
  CHECK_MSG(len < 3000000, "1e6-point SVG is %zu bytes: not decimated", len);
  free(txt);
  /* the envelope survives decimation: ink reaches the top and bottom of the data */
  cairo_surface_t *s = cairo_image_surface_create_from_png(out("million.png"));
  double r[4];
  pl_axes_frame(pl_figure_axes(f, 0, 0), r);
  double k = 300.0 / 72.0;
  /* y range is max |y| = 1.1 padded by 5%: the extremes lie ~4.5% inside the frame */
  int top = (int)((r[1] + r[3] * (0.05 / 1.1 * 0.5 + 0.0)) * k);
  CHECK(ink(s, (int)(r[0] * k) + 10, top - 4, (int)((r[0] + r[2]) * k) - 10, top + 12) > 100);
  cairo_surface_destroy(s);
  pl_figure_destroy(f);
  free(bx);
  free(by);

  /* absurd sizes: clear errors */
  pl_figure_opts o = pl_figure_defaults();
  o.width_mm = 0;
  err[0] = 0;
  CHECK(pl_figure_create(&o, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "figure size");
  o.width_mm = NAN;
  CHECK(pl_figure_create(&o, err, sizeof err) == NULL);
  o.width_mm = 1e7;
  CHECK(pl_figure_create(&o, err, sizeof err) == NULL);
  o = pl_figure_defaults();
  o.font_pt = 1000;
  CHECK(pl_figure_create(&o, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "font size");
  o = pl_figure_defaults();
  o.rows = 0;
  CHECK(pl_figure_create(&o, err, sizeof err) == NULL);

  f = fig(85.0, 60.0, 1, 1);
  CHECK(pl_figure_save(f, out("dpi.png"), PL_PNG, 1e6, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "dpi");
  CHECK(pl_figure_save(f, out("dpi.png"), PL_PNG, 0, err, sizeof err) == -1);
  CHECK(pl_figure_save(f, out("dpi.png"), PL_PNG, NAN, err, sizeof err) == -1);
  CHECK(!fs_exists(out("dpi.png")));
  pl_figure_destroy(f);
  f = fig(1000.0, 1000.0, 1, 1);
  CHECK(pl_figure_save(f, out("huge.png"), PL_PNG, 2400, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "too large");
  pl_figure_destroy(f);

  /* too small for its text: an error, no file */
  o = pl_figure_defaults();
  o.width_mm = 12;
  o.height_mm = 10;
  o.font_pt = 30;
  o.rows = 2;
  o.cols = 2;
  f = pl_figure_create(&o, err, sizeof err);
  CHECK(f != NULL);
  CHECK(pl_figure_save(f, out("small.pdf"), PL_PDF, 300, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "too small");
  CHECK(!fs_exists(out("small.pdf")));
  pl_figure_destroy(f);

  /* bad markup and bad limits: errors naming the cause */
  f = fig(85.0, 60.0, 1, 1);
  pl_axes *a = pl_figure_axes(f, 0, 0);
  CHECK(pl_axes_set_labels(a, "<i>unclosed", NULL) == 0);
  CHECK(pl_figure_save(f, out("markup.svg"), PL_SVG, 300, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "pango_parse_markup");
  CHECK(!fs_exists(out("markup.svg")));
  CHECK(pl_axes_set_labels(a, "ok", NULL) == 0);
  pl_axes_set_xlim(a, 5, 1);
  CHECK(pl_figure_save(f, out("lim.png"), PL_PNG, 100, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "not increasing");
  pl_axes_set_xlim(a, NAN, NAN);
  CHECK(pl_axes_add_series(a, NULL, NULL, NULL, 5, &st, NULL, err, sizeof err) == -1);
  CHECK(pl_axes_add_vline(a, NAN, "x", &st, err, sizeof err) == -1);
  pl_figure_destroy(f);
  pl_figure_destroy(NULL);

  /* unwritable target: error, nothing left */
  f = fig(85.0, 60.0, 1, 1);
  CHECK(pl_figure_save(f, "/nonexistent-dir/x.png", PL_PNG, 100, err, sizeof err) == -1);
  pl_figure_destroy(f);
  CHECK(temporaries() == 0);

  /* option parsers */
  unsigned m = 0;
  CHECK(pl_parse_formats("png, svg,pdf", &m, err, sizeof err) == 0 && m == (PL_PNG | PL_SVG | PL_PDF));
  CHECK(pl_parse_formats("png,gif", &m, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "gif");
  CHECK(pl_parse_formats("", &m, err, sizeof err) == -1);
  double mm = 0;
  CHECK(pl_parse_width("single", &mm, err, sizeof err) == 0 && mm == 85.0);
  CHECK(pl_parse_width("double", &mm, err, sizeof err) == 0 && mm == 175.0);
  CHECK(pl_parse_width("72pt", &mm, err, sizeof err) == 0 && fabs(mm - 25.4) < 1e-9);
  CHECK(pl_parse_width("12furlong", &mm, err, sizeof err) == -1);
}

static void test_log_axis(void) {
  char err[512];
  pl_figure *f = fig(85.0, 60.0, 1, 1);
  pl_axes *a = pl_figure_axes(f, 0, 0);
  pl_axes_set_ylog(a, 1);
  double x[50], y[50];
  for (int i = 0; i < 50; i++) {
    x[i] = i;
    y[i] = pow(10.0, -8.0 + 0.15 * i);
  }
  y[0] = 0.0; /* not drawable on a log axis: a gap, not an error */
  pl_style st = pure(1, 0, 0);
  CHECK(pl_axes_add_series(a, x, y, NULL, 50, &st, NULL, err, sizeof err) == 0);
  CHECK_MSG(pl_figure_save(f, out("log.png"), PL_PNG, 150, err, sizeof err) == 0, "%s", err);
  /* y = 10^(-8 + 0.15 x) is a straight line on the log axis */
  cairo_surface_t *s = cairo_image_surface_create_from_png(out("log.png"));
  double r[4];
  pl_axes_frame(a, r);
  double k = 150.0 / 72.0, ly0 = log10(y[1]), ly1 = log10(y[49]), pad = 0.05 * (ly1 - ly0);
  for (int i = 2; i < 49; i += 6) {
    double u = (x[i] - 0.0) / 49.0;
    int col = (int)lround((r[0] + u * r[2]) * k);
    double v = (log10(y[i]) - (ly0 - pad)) / ((ly1 + pad) - (ly0 - pad));
    double wrow = (r[1] + (1 - v) * r[3]) * k;
    double row = red_row(s, col, (int)(r[1] * k) + 2, (int)((r[1] + r[3]) * k) - 2);
    CHECK_MSG(fabs(row - wrow) <= 2.5, "log col %d: row %.1f want %.1f", col, row, wrow);
  }
  cairo_surface_destroy(s);
  pl_figure_destroy(f);
}

/* The panel legend goes to the emptiest corner; when none is free the
 * automatic y top is raised to make room. */
static void test_legend(void) {
  char err[512];
  double x[2] = {0, 1}, up[2] = {0, 1}, flat[2] = {0.97, 0.97}, low[2] = {0.02, 0.02};
  pl_style st = pure(1, 0, 0);
  /* the diagonal covers upper right and lower left: upper left is free */
  pl_figure *f = fig(85.0, 60.0, 1, 1);
  pl_axes *a = pl_figure_axes(f, 0, 0);
  pl_axes_set_xlim(a, 0, 1);
  pl_axes_set_ylim(a, 0, 1);
  CHECK(pl_axes_add_series(a, x, up, NULL, 2, &st, "diagonal", err, sizeof err) == 0);
  CHECK_MSG(pl_figure_save(f, out("legend1.png"), PL_PNG, 100, err, sizeof err) == 0, "%s", err);
  double r[4], b[4];
  CHECK(pl_axes_frame(a, r) == 0 && pl_axes_legend_box(a, b) == 0);
  CHECK_MSG(b[0] < r[0] + 0.5 * r[2] && b[1] < r[1] + 0.5 * r[3], "legend at %g,%g not upper left", b[0], b[1]);
  pl_figure_destroy(f);
  /* lines along the top and the bottom: the legend goes upper right after
   * the top was raised; the data stays below the box */
  f = fig(85.0, 60.0, 1, 1);
  a = pl_figure_axes(f, 0, 0);
  CHECK(pl_axes_add_series(a, x, flat, NULL, 2, &st, "top", err, sizeof err) == 0);
  CHECK(pl_axes_add_series(a, x, low, NULL, 2, &st, "bottom", err, sizeof err) == 0);
  CHECK_MSG(pl_figure_save(f, out("legend2.png"), PL_PNG, 100, err, sizeof err) == 0, "%s", err);
  CHECK(pl_axes_frame(a, r) == 0 && pl_axes_legend_box(a, b) == 0);
  CHECK(b[1] < r[1] + 0.5 * r[3]);
  pl_figure_destroy(f);
}

int main(void) {
  char err[512];
  snprintf(outdir, sizeof outdir, "%s/test_plot_out", CP_BINARY_DIR);
  fs_remove_tree(outdir);
  CHECK_MSG(fs_mkdirs(outdir, err, sizeof err) == 0, "%s", err);
  test_png_pixels();
  test_vector();
  test_determinism();
  test_log_axis();
  test_legend();
  test_bad_input();
  pl_shutdown();
  xmlCleanupParser();
  CHECK_DONE();
}
