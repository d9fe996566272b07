/* plot.c: figure model, layout and drawing (cairo surfaces, Pango text). */
#include "plot.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fs.h"
#include "plot_int.h"

#define PT_PER_MM (72.0 / 25.4)
#define MAX_ABS 1e300      /* larger values are not plottable (spans overflow) */
#define TICK_LEN 3.0       /* pt, major ticks (minor: half) */
#define PAD 2.0            /* pt, between text and what it labels */
#define VEC_COL_PT (72.0 / 600.0) /* decimation column width of vector output */
#define MAX_PIXELS 1.2e8   /* refuse PNGs above this many pixels */

/* ---- model -------------------------------------------------------------- */

typedef struct {
  double *x, *y;
  unsigned char *flag; /* NULL: all stable */
  size_t n;
  pl_style st;
  char *label;
} series;

typedef struct {
  double x;
  char *label;
  pl_style st;
} vline;

typedef struct {
  char *label;
  pl_style st;
} legend_entry;

typedef struct {
  legend_entry *e;
  int n, cap;
} legend_list;

struct pl_axes {
  pl_figure *fig;
  int row, col;
  char *xlabel, *ylabel;
  double xlim[2], ylim[2]; /* fixed limits; NaN: automatic */
  int ylog, grid, hide_xtl;
  pl_legend_pos legend;
  series *s;
  int ns, scap;
  vline *v;
  int nv, vcap;
  legend_list leg;
  /* layout results */
  double x0, x1, y0, y1;  /* final data limits (log axes: log10 of them) */
  int has_data;           /* some finite point exists */
  pl_ticks xt, yt;
  double px, py, pw, ph;  /* plot rectangle (pt, origin top left) */
  double ml, mr, mt, mb;  /* margins (pt) */
  double lx, ly, lw, lh;  /* legend box (pt); lw == 0: none */
};

struct pl_figure {
  pl_figure_opts o;
  char *title;
  double roww[PL_MAX_ROWS];
  pl_axes ax[PL_MAX_ROWS * PL_MAX_COLS];
  legend_list leg;
  double W, H; /* pt */
};

static void set_err(char *err, size_t errsz, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void set_err(char *err, size_t errsz, const char *fmt, ...) {
  if (!err || errsz == 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errsz, fmt, ap);
  va_end(ap);
}

static char *dup_or_null(const char *s) {
  if (!s) return NULL;
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

pl_rgb pl_palette_color(pl_palette p, int i) {
  /* Paul Tol's qualitative schemes (https://personal.sron.nl/~pault/) */
  static const unsigned bright[7] = {0x4477AA, 0xEE6677, 0x228833, 0xCCBB44,
                                     0x66CCEE, 0xAA3377, 0xBBBBBB};
  static const unsigned vibrant[7] = {0x0077BB, 0xEE7733, 0x009988, 0xCC3311,
                                      0x33BBEE, 0xEE3377, 0xBBBBBB};
  if (i < 0) i = -i;
  unsigned c = (p == PL_VIBRANT ? vibrant : bright)[i % 7];
  pl_rgb r = {((c >> 16) & 0xFF) / 255.0, ((c >> 8) & 0xFF) / 255.0, (c & 0xFF) / 255.0};
  return r;
}

pl_style pl_style_for(pl_palette p, int i) {
  static const pl_dash dashes[4] = {PL_DASH_SOLID, PL_DASH_LONG, PL_DASH_DASHDOT, PL_DASH_DOTTED};
  pl_style s;
  memset(&s, 0, sizeof s);
  s.color = pl_palette_color(p, i);
  s.width_pt = 1.0;
  s.dash = dashes[(i < 0 ? -i : i) % 4];
  s.dash_unstable = PL_DASH_DASHED;
  s.marker = PL_MARK_NONE;
  s.marker_pt = 3.5;
  return s;
}

pl_figure_opts pl_figure_defaults(void) {
  pl_figure_opts o;
  memset(&o, 0, sizeof o);
  o.width_mm = PL_WIDTH_DOUBLE_MM;
  o.height_mm = 110.0;
  o.font_pt = 8.0;
  o.rows = 1;
  o.cols = 1;
  o.panel_letters = 1;
  o.palette = PL_BRIGHT;
  return o;
}

int pl_parse_width(const char *s, double *mm, char *err, size_t errsz) {
  if (!s || !*s) {
    set_err(err, errsz, "empty figure width");
    return -1;
  }
  if (strcmp(s, "single") == 0) {
    *mm = PL_WIDTH_SINGLE_MM;
    return 0;
  }
  if (strcmp(s, "double") == 0) {
    *mm = PL_WIDTH_DOUBLE_MM;
    return 0;
  }
  char *end = NULL;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || errno || !isfinite(v) || v <= 0) {
    set_err(err, errsz, "figure width '%s': expected single, double or a length like 120mm", s);
    return -1;
  }
  while (*end && isspace((unsigned char)*end)) end++;
  double f;
  if (*end == '\0' || strcmp(end, "mm") == 0) f = 1.0;
  else if (strcmp(end, "pt") == 0) f = 1.0 / PT_PER_MM;
  else if (strcmp(end, "in") == 0) f = 25.4;
  else if (strcmp(end, "cm") == 0) f = 10.0;
  else {
    set_err(err, errsz, "figure width '%s': unknown unit '%s' (mm, cm, pt, in)", s, end);
    return -1;
  }
  *mm = v * f;
  return 0;
}

int pl_parse_formats(const char *list, unsigned *mask, char *err, size_t errsz) {
  *mask = 0;
  if (!list) list = "";
  const char *p = list;
  while (*p) {
    while (*p == ',' || isspace((unsigned char)*p)) p++;
    if (!*p) break;
    const char *q = p;
    while (*q && *q != ',' && !isspace((unsigned char)*q)) q++;
    size_t n = (size_t)(q - p);
    if (n == 3 && strncmp(p, "png", 3) == 0) *mask |= PL_PNG;
    else if (n == 3 && strncmp(p, "svg", 3) == 0) *mask |= PL_SVG;
    else if (n == 3 && strncmp(p, "pdf", 3) == 0) *mask |= PL_PDF;
    else {
      set_err(err, errsz, "figure format '%.*s': expected png, svg or pdf", (int)n, p);
      return -1;
    }
    p = q;
  }
  if (*mask == 0) {
    set_err(err, errsz, "no figure format in '%s' (expected e.g. png,svg,pdf)", list);
    return -1;
  }
  return 0;
}

pl_figure *pl_figure_create(const pl_figure_opts *o, char *err, size_t errsz) {
  if (!o) {
    set_err(err, errsz, "pl_figure_create: no options");
    return NULL;
  }
  if (!(o->width_mm >= 10.0 && o->width_mm <= 1000.0) ||
      !(o->height_mm >= 10.0 && o->height_mm <= 1000.0)) {
    set_err(err, errsz, "figure size %g x %g mm is outside 10..1000 mm", o->width_mm, o->height_mm);
    return NULL;
  }
  if (!(o->font_pt >= 4.0 && o->font_pt <= 30.0)) {
    set_err(err, errsz, "font size %g pt is outside 4..30 pt", o->font_pt);
    return NULL;
  }
  if (o->rows < 1 || o->rows > PL_MAX_ROWS || o->cols < 1 || o->cols > PL_MAX_COLS) {
    set_err(err, errsz, "panel grid %d x %d is outside 1..%d x 1..%d", o->rows, o->cols,
            PL_MAX_ROWS, PL_MAX_COLS);
    return NULL;
  }
  pl_figure *f = calloc(1, sizeof *f);
  if (!f) {
    set_err(err, errsz, "pl_figure_create: out of memory");
    return NULL;
  }
  f->o = *o;
  f->W = o->width_mm * PT_PER_MM;
  f->H = o->height_mm * PT_PER_MM;
  for (int r = 0; r < PL_MAX_ROWS; r++) f->roww[r] = 1.0;
  for (int i = 0; i < PL_MAX_ROWS * PL_MAX_COLS; i++) {
    pl_axes *a = &f->ax[i];
    a->fig = f;
    a->row = i / PL_MAX_COLS;
    a->col = i % PL_MAX_COLS;
    a->xlim[0] = a->xlim[1] = a->ylim[0] = a->ylim[1] = NAN;
    a->legend = PL_LEGEND_AUTO;
  }
  return f;
}

static void legend_free(legend_list *l) {
  for (int i = 0; i < l->n; i++) free(l->e[i].label);
  free(l->e);
  l->e = NULL;
  l->n = l->cap = 0;
}

static int legend_add(legend_list *l, const char *markup, const pl_style *st) {
  if (l->n == l->cap) {
    int cap = l->cap ? 2 * l->cap : 8;
    legend_entry *e = realloc(l->e, (size_t)cap * sizeof *e);
    if (!e) return -1;
    l->e = e;
    l->cap = cap;
  }
  char *d = dup_or_null(markup ? markup : "");
  if (!d) return -1;
  l->e[l->n].label = d;
  l->e[l->n].st = *st;
  l->n++;
  return 0;
}

void pl_figure_destroy(pl_figure *f) {
  if (!f) return;
  for (int i = 0; i < PL_MAX_ROWS * PL_MAX_COLS; i++) {
    pl_axes *a = &f->ax[i];
    free(a->xlabel);
    free(a->ylabel);
    for (int k = 0; k < a->ns; k++) {
      free(a->s[k].x);
      free(a->s[k].y);
      free(a->s[k].flag);
      free(a->s[k].label);
    }
    free(a->s);
    for (int k = 0; k < a->nv; k++) free(a->v[k].label);
    free(a->v);
    legend_free(&a->leg);
  }
  legend_free(&f->leg);
  free(f->title);
  free(f);
}

pl_axes *pl_figure_axes(pl_figure *f, int row, int col) {
  if (!f || row < 0 || col < 0 || row >= f->o.rows || col >= f->o.cols) return NULL;
  return &f->ax[row * PL_MAX_COLS + col];
}

int pl_figure_set_title(pl_figure *f, const char *markup) {
  char *d = NULL;
  if (markup && !(d = dup_or_null(markup))) return -1;
  free(f->title);
  f->title = d;
  return 0;
}

int pl_figure_set_row_weights(pl_figure *f, const double *w, int n) {
  if (n != f->o.rows) return -1;
  for (int i = 0; i < n; i++)
    if (!(w[i] > 0.0 && w[i] < 100.0)) return -1;
  for (int i = 0; i < n; i++) f->roww[i] = w[i];
  return 0;
}

int pl_figure_add_legend(pl_figure *f, const char *markup, const pl_style *st) {
  return legend_add(&f->leg, markup, st);
}

int pl_axes_set_labels(pl_axes *a, const char *xlabel, const char *ylabel) {
  char *x = NULL, *y = NULL;
  if ((xlabel && !(x = dup_or_null(xlabel))) || (ylabel && !(y = dup_or_null(ylabel)))) {
    free(x);
    free(y);
    return -1;
  }
  free(a->xlabel);
  free(a->ylabel);
  a->xlabel = x;
  a->ylabel = y;
  return 0;
}

void pl_axes_set_xlim(pl_axes *a, double lo, double hi) {
  a->xlim[0] = lo;
  a->xlim[1] = hi;
}

void pl_axes_set_ylim(pl_axes *a, double lo, double hi) {
  a->ylim[0] = lo;
  a->ylim[1] = hi;
}

void pl_axes_set_ylog(pl_axes *a, int on) { a->ylog = on != 0; }
void pl_axes_set_grid(pl_axes *a, int on) { a->grid = on != 0; }
void pl_axes_hide_xticklabels(pl_axes *a, int hide) { a->hide_xtl = hide != 0; }
void pl_axes_set_legend(pl_axes *a, pl_legend_pos pos) { a->legend = pos; }

static int style_ok(const pl_style *st, char *err, size_t errsz) {
  if (!st) {
    set_err(err, errsz, "no style given");
    return -1;
  }
  if (!(st->width_pt >= 0.0 && st->width_pt <= 20.0) ||
      !(st->marker_pt >= 0.0 && st->marker_pt <= 40.0)) {
    set_err(err, errsz, "style: line width %g pt or marker size %g pt out of range",
            st->width_pt, st->marker_pt);
    return -1;
  }
  return 0;
}

int pl_axes_add_series(pl_axes *a, const double *x, const double *y, const unsigned char *unstable,
                       size_t n, const pl_style *st, const char *label, char *err, size_t errsz) {
  if (style_ok(st, err, errsz)) return -1;
  if (n > 0 && (!x || !y)) {
    set_err(err, errsz, "pl_axes_add_series: %zu points but no x or y array", n);
    return -1;
  }
  if (n > (size_t)100000000) {
    set_err(err, errsz, "pl_axes_add_series: %zu points is more than 1e8", n);
    return -1;
  }
  if (a->ns == a->scap) {
    int cap = a->scap ? 2 * a->scap : 8;
    series *s = realloc(a->s, (size_t)cap * sizeof *s);
    if (!s) goto oom;
    a->s = s;
    a->scap = cap;
  }
  series s;
  memset(&s, 0, sizeof s);
  s.n = n;
  s.st = *st;
  size_t bytes = (n ? n : 1) * sizeof(double);
  s.x = malloc(bytes);
  s.y = malloc(bytes);
  if (unstable) s.flag = malloc(n ? n : 1);
  if (label) s.label = dup_or_null(label);
  if (!s.x || !s.y || (unstable && !s.flag) || (label && !s.label)) {
    free(s.x);
    free(s.y);
    free(s.flag);
    free(s.label);
    goto oom;
  }
  if (n) {
    memcpy(s.x, x, n * sizeof(double));
    memcpy(s.y, y, n * sizeof(double));
    if (unstable) memcpy(s.flag, unstable, n);
  }
  if (label && legend_add(&a->leg, label, st)) {
    free(s.x);
    free(s.y);
    free(s.flag);
    free(s.label);
    goto oom;
  }
  a->s[a->ns++] = s;
  return 0;
oom:
  set_err(err, errsz, "pl_axes_add_series: out of memory for %zu points", n);
  return -1;
}

int pl_axes_add_legend(pl_axes *a, const char *markup, const pl_style *st) {
  return legend_add(&a->leg, markup, st);
}

int pl_axes_add_vline(pl_axes *a, double x, const char *label, const pl_style *st, char *err,
                      size_t errsz) {
  if (style_ok(st, err, errsz)) return -1;
  if (!isfinite(x)) {
    set_err(err, errsz, "pl_axes_add_vline: x = %g is not finite", x);
    return -1;
  }
  if (a->nv == a->vcap) {
    int cap = a->vcap ? 2 * a->vcap : 4;
    vline *v = realloc(a->v, (size_t)cap * sizeof *v);
    if (!v) {
      set_err(err, errsz, "pl_axes_add_vline: out of memory");
      return -1;
    }
    a->v = v;
    a->vcap = cap;
  }
  vline v = {x, NULL, *st};
  if (label && !(v.label = dup_or_null(label))) {
    set_err(err, errsz, "pl_axes_add_vline: out of memory");
    return -1;
  }
  a->v[a->nv++] = v;
  return 0;
}

/* ---- text --------------------------------------------------------------- */

typedef struct {
  PangoContext *pc;
  PangoFontDescription *fd;
  double font_pt;
  char *err;
  size_t errsz;
} textctx;

typedef struct {
  PangoLayout *l;
  double w, h; /* logical size (pt) */
} text;

/* Lay out markup at size pt (bold/italic flags).  Returns 0 or -1 + err. */
static int text_make(textctx *tc, const char *markup, double pt, int bold, text *t) {
  PangoAttrList *attrs = NULL;
  char *plain = NULL;
  GError *ge = NULL;
  t->l = NULL;
  t->w = t->h = 0.0;
  if (!pango_parse_markup(markup, -1, 0, &attrs, &plain, NULL, &ge)) {
    set_err(tc->err, tc->errsz, "pango_parse_markup: label \"%s\": %s", markup,
            ge ? ge->message : "invalid markup");
    if (ge) g_error_free(ge);
    return -1;
  }
  t->l = pango_layout_new(tc->pc);
  if (!t->l) {
    set_err(tc->err, tc->errsz, "pango_layout_new failed");
    pango_attr_list_unref(attrs);
    g_free(plain);
    return -1;
  }
  PangoFontDescription *fd = pango_font_description_copy(tc->fd);
  pango_font_description_set_size(fd, (gint)lround(pt * PANGO_SCALE));
  if (bold) pango_font_description_set_weight(fd, PANGO_WEIGHT_BOLD);
  pango_layout_set_font_description(t->l, fd);
  pango_font_description_free(fd);
  pango_layout_set_text(t->l, plain, -1);
  pango_layout_set_attributes(t->l, attrs);
  pango_attr_list_unref(attrs);
  g_free(plain);
  PangoRectangle log;
  pango_layout_get_extents(t->l, NULL, &log);
  t->w = (double)log.width / PANGO_SCALE;
  t->h = (double)log.height / PANGO_SCALE;
  return 0;
}

static void text_free(text *t) {
  if (t->l) g_object_unref(t->l);
  t->l = NULL;
}

/* Measure markup; returns 0 or -1 + err. */
static int text_size(textctx *tc, const char *markup, double pt, double *w, double *h) {
  text t;
  if (text_make(tc, markup, pt, 0, &t)) return -1;
  *w = t.w;
  *h = t.h;
  text_free(&t);
  return 0;
}

/* Draw a laid-out text with its anchor (ax, ay in 0..1 of its box) at (x, y),
 * rotated by rot radians about the anchor. */
static void text_draw(cairo_t *cr, const text *t, double x, double y, double ax, double ay,
                      double rot) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (rot != 0.0) cairo_rotate(cr, rot);
  cairo_move_to(cr, -ax * t->w, -ay * t->h);
  pango_cairo_show_layout(cr, t->l);
  cairo_restore(cr);
}

/* Make, draw and free in one go. */
static int text_put(textctx *tc, cairo_t *cr, const char *markup, double pt, int bold, double x,
                    double y, double ax, double ay, double rot) {
  text t;
  if (text_make(tc, markup, pt, bold, &t)) return -1;
  text_draw(cr, &t, x, y, ax, ay, rot);
  text_free(&t);
  return 0;
}

/* ---- geometry: mapping, decimation, clipping ----------------------------- */

static double map_x(const pl_axes *a, double x) {
  return a->px + (x - a->x0) / (a->x1 - a->x0) * a->pw;
}

static double map_y(const pl_axes *a, double y) {
  if (a->ylog) y = y > 0.0 ? log10(y) : NAN;
  return a->py + a->ph - (y - a->y0) / (a->y1 - a->y0) * a->ph;
}

/* Liang-Barsky: clip segment p->q to the rectangle; 0 if nothing is left. */
static int clip_segment(double r[4], double *x0, double *y0, double *x1, double *y1) {
  double dx = *x1 - *x0, dy = *y1 - *y0;
  double p[4] = {-dx, dx, -dy, dy};
  double q[4] = {*x0 - r[0], r[2] - *x0, *y0 - r[1], r[3] - *y0};
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 4; i++) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return 0;
    } else {
      double t = q[i] / p[i];
      if (p[i] < 0.0) {
        if (t > t1) return 0;
        if (t > t0) t0 = t;
      } else {
        if (t < t0) return 0;
        if (t < t1) t1 = t;
      }
    }
  }
  double ax = *x0 + t0 * dx, ay = *y0 + t0 * dy;
  double bx = *x0 + t1 * dx, by = *y0 + t1 * dy;
  *x0 = ax;
  *y0 = ay;
  *x1 = bx;
  *y1 = by;
  return 1;
}

/* Receives the clipped sub-segments of one style of one series. */
typedef struct {
  cairo_t *cr;        /* drawing: build a path */
  double lx, ly;      /* end of the last emitted sub-segment */
  int have_last;
  double box[4];      /* counting: segments crossing this box */
  long hits;
} seg_sink;

static void sink_segment(seg_sink *k, double rect[4], double ax, double ay, double bx, double by) {
  if (!clip_segment(rect, &ax, &ay, &bx, &by)) {
    k->have_last = 0;
    return;
  }
  if (k->cr) {
    if (!k->have_last || ax != k->lx || ay != k->ly) cairo_move_to(k->cr, ax, ay);
    cairo_line_to(k->cr, bx, by);
  } else {
    double cx0 = ax, cy0 = ay, cx1 = bx, cy1 = by;
    if (clip_segment(k->box, &cx0, &cy0, &cx1, &cy1)) k->hits++;
  }
  k->lx = bx;
  k->ly = by;
  k->have_last = 1;
}

typedef struct {
  double X, Y;
  int fl;
} dpt;

/* Walk series s in device space: M4 decimation per column of width colw
 * (first, min, max, last of each run of points in one column), NaN breaks,
 * and the segments of style want (0 stable, 1 unstable) go to the sink.  A
 * segment between points of different flags is split at its midpoint. */
static void walk_series(const pl_axes *a, const series *s, double colw, int want, seg_sink *k) {
  double rect[4] = {a->px - 1.0, a->py - 1.0, a->px + a->pw + 1.0, a->py + a->ph + 1.0};
  dpt prev = {0, 0, 0}, bucket[4];
  int have_prev = 0, nb = 0;
  double bcol = 0.0;
  size_t imin = 0, imax = 0;
  dpt first = {0, 0, 0}, mn = {0, 0, 0}, mx = {0, 0, 0}, last = {0, 0, 0};
  size_t ifirst = 0, ilast = 0;
  k->have_last = 0;

  for (size_t i = 0; i <= s->n; i++) {
    int brk = 1;
    dpt c = {0, 0, 0};
    if (i < s->n) {
      double x = s->x[i], y = s->y[i];
      if (isfinite(x) && isfinite(y) && fabs(x) <= MAX_ABS && fabs(y) <= MAX_ABS) {
        c.X = map_x(a, x);
        c.Y = map_y(a, y);
        c.fl = s->flag ? (s->flag[i] != 0) : 0;
        brk = !(isfinite(c.X) && isfinite(c.Y));
      }
    }
    double col = brk ? 0.0 : floor(c.X / colw);
    /* flush the bucket on a break or a new column */
    if (nb > 0 && (brk || col != bcol)) {
      /* order the bucket's extreme points by index */
      int m = 0;
      size_t idx[4] = {ifirst, imin, imax, ilast};
      dpt pts[4] = {first, mn, mx, last};
      for (int u = 0; u < 4; u++) {
        int dup = 0;
        for (int w = 0; w < m; w++)
          if (idx[w] == idx[u]) dup = 1;
        if (dup) continue;
        idx[m] = idx[u];
        pts[m] = pts[u];
        m++;
      }
      for (int u = 1; u < m; u++)
        for (int w = u; w > 0 && idx[w - 1] > idx[w]; w--) {
          size_t ti = idx[w];
          idx[w] = idx[w - 1];
          idx[w - 1] = ti;
          dpt tp = pts[w];
          pts[w] = pts[w - 1];
          pts[w - 1] = tp;
        }
      for (int u = 0; u < m; u++) {
        dpt p = pts[u];
        if (have_prev) {
          if (prev.fl == p.fl) {
            if (p.fl == want) sink_segment(k, rect, prev.X, prev.Y, p.X, p.Y);
            else k->have_last = 0;
          } else {
            double mxp = 0.5 * (prev.X + p.X), myp = 0.5 * (prev.Y + p.Y);
            if (prev.fl == want) sink_segment(k, rect, prev.X, prev.Y, mxp, myp);
            else k->have_last = 0;
            if (p.fl == want) sink_segment(k, rect, mxp, myp, p.X, p.Y);
            else k->have_last = 0;
          }
        }
        prev = p;
        have_prev = 1;
      }
      nb = 0;
    }
    if (brk) {
      have_prev = 0;
      k->have_last = 0;
      continue;
    }
    if (nb == 0) {
      bcol = col;
      first = mn = mx = last = c;
      ifirst = imin = imax = ilast = i;
      nb = 1;
    } else {
      if (c.Y < mn.Y) {
        mn = c;
        imin = i;
      }
      if (c.Y > mx.Y) {
        mx = c;
        imax = i;
      }
      last = c;
      ilast = i;
      nb++;
    }
  }
  (void)bucket;
}
