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

#include "buf.h"
#include "fs.h"
#include "plot_int.h"
#include "log.h"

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
  int labelled; /* the last save drew its label */
} vline;

typedef struct {
  char *label;
  pl_style st;
} legend_entry;

/* An arrow from (x0, y0) to (x1, y1) in data units (a sweep's jump). */
typedef struct {
  double x0, y0, x1, y1;
  pl_style st;
} arrow;

/* Tick positions and labels given by the caller (a heat map's swept values). */
typedef struct {
  double *v;
  char (*label)[PL_LABEL_MAX];
  int n;
} fixed_ticks;

/* A grid of filled cells under the data (a heat map). */
typedef struct {
  int nx, ny;
  double *xe, *ye;     /* nx + 1, ny + 1 cell edges (data units, increasing) */
  pl_rgb *rgb;         /* nx * ny, cell (i, j) at j * nx + i */
  unsigned char *miss; /* nx * ny: 1 = no value (hatched) */
} cell_grid;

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
  arrow *arr;
  size_t narr, arrcap;
  legend_list leg;
  char *title;            /* above the frame (small multiples) */
  int hidden;             /* an unused cell of the grid: not drawn */
  fixed_ticks fxt, fyt;   /* caller's ticks; n == 0: automatic */
  cell_grid cells;
  /* layout results */
  double x0, x1, y0, y1;  /* final data limits (log axes: log10 of them) */
  int has_data;           /* some finite point exists */
  pl_ticks xt, yt;
  double px, py, pw, ph;  /* plot rectangle (pt, origin top left) */
  double ml, mr, mt, mb;  /* margins (pt) */
  double lx, ly, lw, lh;  /* legend box (pt); lw == 0: none */
  double lab[PL_MAX_VLABELS][4]; /* marker-line label boxes {x0, y0, x1, y1} (pt) */
  int nlab;
};

struct pl_figure {
  pl_figure_opts o;
  char *title;
  double roww[PL_MAX_ROWS];
  pl_axes ax[PL_MAX_ROWS * PL_MAX_COLS];
  legend_list leg;
  double W, H; /* pt */
  struct {
    pl_cmap_fn cmap; /* NULL: no colour bar */
    double lo, hi;
    char *label, *missing;
    pl_ticks t;
    double w;        /* width of the strip at the right (pt), from the last layout */
    double ybar1;    /* bottom of the bar (pt), from the last drawing */
  } cbar;
};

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
  /* muted: nine colours, so up to nine curves of a panel never share one */
  static const unsigned muted[9] = {0x332288, 0x88CCEE, 0x44AA99, 0x117733, 0x999933,
                                    0xDDCC77, 0xCC6677, 0x882255, 0xAA4499};
  if (i < 0) i = -i;
  unsigned c = p == PL_MUTED ? muted[i % 9] : (p == PL_VIBRANT ? vibrant : bright)[i % 7];
  pl_rgb r = {((c >> 16) & 0xFF) / 255.0, ((c >> 8) & 0xFF) / 255.0, (c & 0xFF) / 255.0};
  return r;
}

int pl_palette_size(pl_palette p) { return p == PL_MUTED ? 9 : 7; }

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
    cp_errf(err, errsz, "empty figure width");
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
    cp_errf(err, errsz, "figure width '%s': expected single, double or a length like 120mm", s);
    return -1;
  }
  while (*end && isspace((unsigned char)*end)) end++;
  double f;
  if (*end == '\0' || strcmp(end, "mm") == 0) f = 1.0;
  else if (strcmp(end, "pt") == 0) f = 1.0 / PT_PER_MM;
  else if (strcmp(end, "in") == 0) f = 25.4;
  else if (strcmp(end, "cm") == 0) f = 10.0;
  else {
    cp_errf(err, errsz, "figure width '%s': unknown unit '%s' (mm, cm, pt, in)", s, end);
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
      cp_errf(err, errsz, "figure format '%.*s': expected png, svg or pdf", (int)n, p);
      return -1;
    }
    p = q;
  }
  if (*mask == 0) {
    cp_errf(err, errsz, "no figure format in '%s' (expected e.g. png,svg,pdf)", list);
    return -1;
  }
  return 0;
}

pl_figure *pl_figure_create(const pl_figure_opts *o, char *err, size_t errsz) {
  if (!o) {
    cp_errf(err, errsz, "pl_figure_create: no options");
    return NULL;
  }
  if (!(o->width_mm >= 10.0 && o->width_mm <= 1000.0) ||
      !(o->height_mm >= 10.0 && o->height_mm <= 1000.0)) {
    cp_errf(err, errsz, "figure size %g x %g mm is outside 10..1000 mm", o->width_mm, o->height_mm);
    return NULL;
  }
  if (!(o->font_pt >= 4.0 && o->font_pt <= 30.0)) {
    cp_errf(err, errsz, "font size %g pt is outside 4..30 pt", o->font_pt);
    return NULL;
  }
  if (o->rows < 1 || o->rows > PL_MAX_ROWS || o->cols < 1 || o->cols > PL_MAX_COLS) {
    cp_errf(err, errsz, "panel grid %d x %d is outside 1..%d x 1..%d", o->rows, o->cols,
            PL_MAX_ROWS, PL_MAX_COLS);
    return NULL;
  }
  pl_figure *f = calloc(1, sizeof *f);
  if (!f) {
    cp_errf(err, errsz, "pl_figure_create: out of memory");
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

static void fixed_ticks_free(fixed_ticks *t);
static void cells_free(cell_grid *g);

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
    free(a->arr);
    legend_free(&a->leg);
    free(a->title);
    fixed_ticks_free(&a->fxt);
    fixed_ticks_free(&a->fyt);
    cells_free(&a->cells);
  }
  legend_free(&f->leg);
  free(f->title);
  free(f->cbar.label);
  free(f->cbar.missing);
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
    cp_errf(err, errsz, "no style given");
    return -1;
  }
  if (!(st->width_pt >= 0.0 && st->width_pt <= 20.0) ||
      !(st->marker_pt >= 0.0 && st->marker_pt <= 40.0)) {
    cp_errf(err, errsz, "style: line width %g pt or marker size %g pt out of range",
            st->width_pt, st->marker_pt);
    return -1;
  }
  return 0;
}

int pl_axes_add_series(pl_axes *a, const double *x, const double *y, const unsigned char *unstable,
                       size_t n, const pl_style *st, const char *label, char *err, size_t errsz) {
  if (style_ok(st, err, errsz)) return -1;
  if (n > 0 && (!x || !y)) {
    cp_errf(err, errsz, "pl_axes_add_series: %zu points but no x or y array", n);
    return -1;
  }
  if (n > (size_t)100000000) {
    cp_errf(err, errsz, "pl_axes_add_series: %zu points is more than 1e8", n);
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
  cp_errf(err, errsz, "pl_axes_add_series: out of memory for %zu points", n);
  return -1;
}

int pl_axes_add_legend(pl_axes *a, const char *markup, const pl_style *st) {
  return legend_add(&a->leg, markup, st);
}

int pl_axes_add_vline(pl_axes *a, double x, const char *label, const pl_style *st, char *err,
                      size_t errsz) {
  if (style_ok(st, err, errsz)) return -1;
  if (!isfinite(x)) {
    cp_errf(err, errsz, "pl_axes_add_vline: x = %g is not finite", x);
    return -1;
  }
  if (a->nv == a->vcap) {
    int cap = a->vcap ? 2 * a->vcap : 4;
    vline *v = realloc(a->v, (size_t)cap * sizeof *v);
    if (!v) {
      cp_errf(err, errsz, "pl_axes_add_vline: out of memory");
      return -1;
    }
    a->v = v;
    a->vcap = cap;
  }
  vline v = {x, NULL, *st, 0};
  if (label && !(v.label = dup_or_null(label))) {
    cp_errf(err, errsz, "pl_axes_add_vline: out of memory");
    return -1;
  }
  a->v[a->nv++] = v;
  return 0;
}

int pl_axes_add_arrow(pl_axes *a, double x0, double y0, double x1, double y1, const pl_style *st, char *err,
                      size_t errsz) {
  if (style_ok(st, err, errsz)) return -1;
  if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1)) {
    cp_errf(err, errsz, "pl_axes_add_arrow: an end is not finite");
    return -1;
  }
  if (buf_grow((void **)&a->arr, &a->arrcap, a->narr + 1, sizeof *a->arr) != 0) {
    cp_errf(err, errsz, "pl_axes_add_arrow: out of memory");
    return -1;
  }
  a->arr[a->narr++] = (arrow){x0, y0, x1, y1, *st};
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

/* Copy of markup with <sub>, <sup> and their end tags replaced by spans. */
static char *rewrite_scripts(const char *markup, double pt) {
  char sub[96], sup[96];
  snprintf(sub, sizeof sub, "<span size=\"%d\" rise=\"%d\">", (int)lround(0.7 * pt * PANGO_SCALE),
           -(int)lround(0.18 * pt * PANGO_SCALE));
  snprintf(sup, sizeof sup, "<span size=\"%d\" rise=\"%d\">", (int)lround(0.7 * pt * PANGO_SCALE),
           (int)lround(0.38 * pt * PANGO_SCALE));
  size_t n = strlen(markup), cap = n * 6 + 1;
  char *out = malloc(cap);
  if (!out) return NULL;
  size_t j = 0;
  for (size_t i = 0; i < n;) {
    const char *rep = NULL;
    size_t skip = 0;
    if (strncmp(markup + i, "<sub>", 5) == 0) rep = sub, skip = 5;
    else if (strncmp(markup + i, "<sup>", 5) == 0) rep = sup, skip = 5;
    else if (strncmp(markup + i, "</sub>", 6) == 0 || strncmp(markup + i, "</sup>", 6) == 0)
      rep = "</span>", skip = 6;
    if (rep) {
      size_t m = strlen(rep);
      if (j + m + 1 > cap) {
        cap = 2 * cap + m;
        char *o2 = realloc(out, cap);
        if (!o2) {
          free(out);
          return NULL;
        }
        out = o2;
      }
      memcpy(out + j, rep, m);
      j += m;
      i += skip;
    } else {
      if (j + 2 > cap) {
        cap *= 2;
        char *o2 = realloc(out, cap);
        if (!o2) {
          free(out);
          return NULL;
        }
        out = o2;
      }
      out[j++] = markup[i++];
    }
  }
  out[j] = '\0';
  return out;
}

/* Lay out markup at size pt (bold/italic flags).  Returns 0 or -1 + err. */
static int text_make(textctx *tc, const char *markup, double pt, int bold, text *t) {
  PangoAttrList *attrs = NULL;
  char *plain = NULL;
  GError *ge = NULL;
  t->l = NULL;
  t->w = t->h = 0.0;
  /* <sub>/<sup> as explicit size and rise: Pango 1.50's font_scale for them
   * ignores the layout's font size */
  char *mk = rewrite_scripts(markup, pt);
  if (!mk) {
    cp_errf(tc->err, tc->errsz, "text_make: out of memory");
    return -1;
  }
  int ok = pango_parse_markup(mk, -1, 0, &attrs, &plain, NULL, &ge);
  free(mk);
  if (!ok) {
    cp_errf(tc->err, tc->errsz, "pango_parse_markup: label \"%s\": %s", markup,
            ge ? ge->message : "invalid markup");
    if (ge) g_error_free(ge);
    return -1;
  }
  t->l = pango_layout_new(tc->pc);
  if (!t->l) {
    cp_errf(tc->err, tc->errsz, "pango_layout_new failed");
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
  dpt prev = {0, 0, 0};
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
}

/* ---- styles --------------------------------------------------------------- */

static void set_dash(cairo_t *cr, pl_dash d, double lw) {
  /* patterns in pt, stretched a little for heavy lines */
  double k = lw > 1.0 ? lw : 1.0;
  double p[4];
  int n = 0;
  switch (d) {
  case PL_DASH_DASHED: p[0] = 3.2 * k; p[1] = 2.0 * k; n = 2; break;
  case PL_DASH_LONG: p[0] = 7.0 * k; p[1] = 2.5 * k; n = 2; break;
  case PL_DASH_DASHDOT: p[0] = 5.0 * k; p[1] = 1.6 * k; p[2] = 1.2 * k; p[3] = 1.6 * k; n = 4; break;
  case PL_DASH_DOTTED: p[0] = 1.0 * k; p[1] = 1.5 * k; n = 2; break;
  case PL_DASH_SOLID:
  default: n = 0; break;
  }
  cairo_set_dash(cr, n ? p : NULL, n, 0.0);
}

static void draw_marker(cairo_t *cr, const pl_style *st, double X, double Y) {
  double r = 0.5 * st->marker_pt;
  cairo_new_path(cr);
  switch (st->marker) {
  case PL_MARK_CIRCLE: cairo_arc(cr, X, Y, r, 0.0, 2.0 * M_PI); break;
  case PL_MARK_SQUARE: cairo_rectangle(cr, X - 0.85 * r, Y - 0.85 * r, 1.7 * r, 1.7 * r); break;
  case PL_MARK_TRIANGLE:
    cairo_move_to(cr, X, Y - 1.1 * r);
    cairo_line_to(cr, X + r, Y + 0.7 * r);
    cairo_line_to(cr, X - r, Y + 0.7 * r);
    cairo_close_path(cr);
    break;
  case PL_MARK_DIAMOND:
    cairo_move_to(cr, X, Y - 1.15 * r);
    cairo_line_to(cr, X + 0.85 * r, Y);
    cairo_line_to(cr, X, Y + 1.15 * r);
    cairo_line_to(cr, X - 0.85 * r, Y);
    cairo_close_path(cr);
    break;
  case PL_MARK_CROSS:
    cairo_move_to(cr, X - r, Y - r);
    cairo_line_to(cr, X + r, Y + r);
    cairo_move_to(cr, X - r, Y + r);
    cairo_line_to(cr, X + r, Y - r);
    break;
  case PL_MARK_NONE:
  default: return;
  }
  cairo_set_dash(cr, NULL, 0, 0.0);
  cairo_set_line_width(cr, 0.6);
  if (st->marker == PL_MARK_CROSS) {
    cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
    cairo_stroke(cr);
    return;
  }
  if (st->marker_open) cairo_set_source_rgb(cr, 1, 1, 1);
  else cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
  cairo_stroke(cr);
}

/* Legend sample: a short line in the style's solid dash, a marker at its middle. */
static void draw_sample(cairo_t *cr, const pl_style *st, double x, double y, double len) {
  if (st->width_pt > 0.0) {
    cairo_new_path(cr);
    cairo_move_to(cr, x, y);
    cairo_line_to(cr, x + len, y);
    cairo_set_source_rgb(cr, st->color.r, st->color.g, st->color.b);
    cairo_set_line_width(cr, st->width_pt);
    set_dash(cr, st->dash, st->width_pt);
    cairo_stroke(cr);
  }
  if (st->marker != PL_MARK_NONE) draw_marker(cr, st, x + 0.5 * len, y);
}

/* ---- heat-map support: panel titles, fixed ticks, cells, colour bar ------ */

#define CB_GAP 8.0 /* pt between the panels and the bar */

static void fixed_ticks_free(fixed_ticks *t) {
  free(t->v);
  free(t->label);
  memset(t, 0, sizeof *t);
}

static void cells_free(cell_grid *g) {
  free(g->xe);
  free(g->ye);
  free(g->rgb);
  free(g->miss);
  memset(g, 0, sizeof *g);
}

void pl_axes_hide(pl_axes *a) { a->hidden = 1; }

int pl_axes_ticks(const pl_axes *a, int y, pl_ticks *out) {
  if (!a || !(a->pw > 0.0)) return -1;
  *out = y ? a->yt : a->xt;
  return 0;
}

int pl_figure_colorbar_box(const pl_figure *f, double r[4]) {
  if (!f || !f->cbar.cmap || !(f->cbar.w > 0.0)) return -1;
  r[0] = f->W - f->cbar.w + CB_GAP;
  r[1] = f->ax[0].py;
  r[2] = 1.2 * f->o.font_pt;
  r[3] = f->cbar.ybar1 - f->ax[0].py;
  return 0;
}

int pl_axes_set_title(pl_axes *a, const char *markup) {
  char *d = NULL;
  if (markup && !(d = dup_or_null(markup))) return -1;
  free(a->title);
  a->title = d;
  return 0;
}

static int set_fixed(fixed_ticks *t, const double *v, const char *const *labels, int n) {
  fixed_ticks nt = {0};
  if (n < 0 || n > 100000 || (n > 0 && (!v || !labels))) return -1;
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i]) || (i > 0 && !(v[i] > v[i - 1]))) return -1;
  if (n > 0) {
    nt.v = malloc((size_t)n * sizeof *nt.v);
    nt.label = malloc((size_t)n * sizeof *nt.label);
    if (!nt.v || !nt.label) {
      fixed_ticks_free(&nt);
      return -1;
    }
    for (int i = 0; i < n; i++) {
      nt.v[i] = v[i];
      snprintf(nt.label[i], PL_LABEL_MAX, "%s", labels[i] ? labels[i] : "");
    }
    nt.n = n;
  }
  fixed_ticks_free(t);
  *t = nt;
  return 0;
}

int pl_axes_set_xticks(pl_axes *a, const double *v, const char *const *labels, int n) {
  return set_fixed(&a->fxt, v, labels, n);
}

int pl_axes_set_yticks(pl_axes *a, const double *v, const char *const *labels, int n) {
  return set_fixed(&a->fyt, v, labels, n);
}

/* The caller's ticks inside [lo, hi] that fit length len (pt): every k-th
 * labelled (k = 1, 2, 5, 10, ...) so neighbours are at least `need` pt
 * apart (plus the label width when tc is given, an x axis), the rest minor. */
static int fixed_fit(const fixed_ticks *ft, pl_ticks *out, double len, double lo, double hi,
                     textctx *tc, double need) {
  static const int steps[] = {1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000};
  double wmax = 0.0;
  if (tc) {
    for (int i = 0; i < ft->n; i++) {
      double w, h;
      if (text_size(tc, ft->label[i], tc->font_pt, &w, &h)) return -2;
      if (w > wmax) wmax = w;
    }
  }
  int k = steps[0];
  for (size_t s = 0; s < sizeof steps / sizeof steps[0]; s++) {
    k = steps[s];
    int nlab = 0;
    double last = NAN, gap = INFINITY;
    for (int i = 0; i < ft->n; i += k) {
      if (ft->v[i] < lo || ft->v[i] > hi) continue;
      double X = len * (ft->v[i] - lo) / (hi - lo);
      if (!isnan(last) && X - last < gap) gap = X - last;
      last = X;
      nlab++;
    }
    if (nlab <= PL_MAX_TICKS && gap >= wmax + need) break;
  }
  memset(out, 0, sizeof *out);
  for (int i = 0; i < ft->n; i++) {
    if (ft->v[i] < lo || ft->v[i] > hi) continue;
    if (i % k == 0 && out->n < PL_MAX_TICKS) {
      out->v[out->n] = ft->v[i];
      memcpy(out->label[out->n], ft->label[i], PL_LABEL_MAX);
      out->n++;
    } else if (out->nminor < PL_MAX_MINOR) {
      out->minor[out->nminor++] = ft->v[i];
    }
  }
  return 0;
}

int pl_axes_add_cells(pl_axes *a, int nx, int ny, const double *xe, const double *ye,
                      const pl_rgb *rgb, const unsigned char *missing, char *err, size_t errsz) {
  if (nx < 1 || ny < 1 || nx > 10000 || ny > 10000 || (long)nx * ny > 10000000L || !xe || !ye ||
      !rgb) {
    cp_errf(err, errsz, "pl_axes_add_cells: bad grid %d x %d (1..10000 a side, 1e7 cells)", nx, ny);
    return -1;
  }
  for (int i = 0; i <= nx; i++)
    if (!(isfinite(xe[i]) && fabs(xe[i]) <= MAX_ABS) || (i > 0 && !(xe[i] > xe[i - 1]))) {
      cp_errf(err, errsz, "pl_axes_add_cells: x edges not finite and increasing at %d", i);
      return -1;
    }
  for (int j = 0; j <= ny; j++)
    if (!(isfinite(ye[j]) && fabs(ye[j]) <= MAX_ABS) || (j > 0 && !(ye[j] > ye[j - 1]))) {
      cp_errf(err, errsz, "pl_axes_add_cells: y edges not finite and increasing at %d", j);
      return -1;
    }
  size_t nc = (size_t)nx * (size_t)ny;
  cell_grid g = {nx, ny, malloc((size_t)(nx + 1) * sizeof(double)),
                 malloc((size_t)(ny + 1) * sizeof(double)), malloc(nc * sizeof(pl_rgb)),
                 calloc(nc, 1)};
  if (!g.xe || !g.ye || !g.rgb || !g.miss) {
    cells_free(&g);
    cp_errf(err, errsz, "pl_axes_add_cells: out of memory for %zu cells", nc);
    return -1;
  }
  memcpy(g.xe, xe, (size_t)(nx + 1) * sizeof(double));
  memcpy(g.ye, ye, (size_t)(ny + 1) * sizeof(double));
  memcpy(g.rgb, rgb, nc * sizeof(pl_rgb));
  if (missing) memcpy(g.miss, missing, nc);
  cells_free(&a->cells);
  a->cells = g;
  return 0;
}

/* The "no value" pattern: light grey with dark diagonal hatching anchored
 * to the page, so neighbouring missing cells join up. */
static void hatch_rect(cairo_t *cr, double x, double y, double w, double h) {
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgb(cr, 0.86, 0.86, 0.86);
  cairo_fill_preserve(cr);
  cairo_clip(cr);
  const double sp = 2.5;
  double c0 = floor((x - y - h) / sp) * sp;
  cairo_new_path(cr);
  for (double c = c0; c <= x + w - y; c += sp) {
    /* the line X - Y = c across the box */
    cairo_move_to(cr, y + c, y);
    cairo_line_to(cr, y + h + c, y + h);
  }
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 0.4);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  cairo_restore(cr);
}

static void draw_cells(cairo_t *cr, const pl_axes *a, double colw) {
  const cell_grid *g = &a->cells;
  if (g->nx == 0) return;
  /* each cell overlaps the next one drawn by a pixel: no hairline seams
   * where anti-aliased edges meet */
  double ov = colw > 0.2 ? colw : 0.2;
  for (int j = 0; j < g->ny; j++) {
    double Yb = map_y(a, g->ye[j]), Yt = map_y(a, g->ye[j + 1]);
    double up = j + 1 < g->ny ? ov : 0.0;
    for (int i = 0; i < g->nx; i++) {
      size_t k = (size_t)j * (size_t)g->nx + (size_t)i;
      if (g->miss[k]) continue;
      double X0 = map_x(a, g->xe[i]), X1 = map_x(a, g->xe[i + 1]);
      double right = i + 1 < g->nx ? ov : 0.0;
      cairo_new_path(cr);
      cairo_rectangle(cr, X0, Yt - up, X1 - X0 + right, Yb - Yt + up);
      cairo_set_source_rgb(cr, g->rgb[k].r, g->rgb[k].g, g->rgb[k].b);
      cairo_fill(cr);
    }
  }
  for (int j = 0; j < g->ny; j++) {
    for (int i = 0; i < g->nx; i++) {
      size_t k = (size_t)j * (size_t)g->nx + (size_t)i;
      if (!g->miss[k]) continue;
      double X0 = map_x(a, g->xe[i]), X1 = map_x(a, g->xe[i + 1]);
      double Yb = map_y(a, g->ye[j]), Yt = map_y(a, g->ye[j + 1]);
      hatch_rect(cr, X0, Yt, X1 - X0, Yb - Yt);
    }
  }
}

int pl_figure_set_colorbar(pl_figure *f, pl_cmap_fn cmap, double lo, double hi, const char *label,
                           const char *missing_label) {
  if (!cmap || !isfinite(lo) || !isfinite(hi) || !(lo < hi)) return -1;
  char *l = NULL, *m = NULL;
  if ((label && !(l = dup_or_null(label))) || (missing_label && !(m = dup_or_null(missing_label)))) {
    free(l);
    return -1;
  }
  free(f->cbar.label);
  free(f->cbar.missing);
  f->cbar.cmap = cmap;
  f->cbar.lo = lo;
  f->cbar.hi = hi;
  f->cbar.label = l;
  f->cbar.missing = m;
  return 0;
}


/* The colour bar's ticks and the width of its strip (f->cbar.w). */
static int cbar_measure(textctx *tc, pl_figure *f, char *err, size_t errsz) {
  f->cbar.w = 0.0;
  if (!f->cbar.cmap) return 0;
  double fs = f->o.font_pt, bar = 1.2 * fs;
  if (pl_ticks_linear_max(f->cbar.lo, f->cbar.hi, 6, &f->cbar.t)) {
    cp_errf(err, errsz, "colour bar: no ticks for [%g, %g]", f->cbar.lo, f->cbar.hi);
    return -1;
  }
  double wl = 0.0, w, h;
  for (int i = 0; i < f->cbar.t.n; i++) {
    if (text_size(tc, f->cbar.t.label[i], fs, &w, &h)) return -1;
    if (w > wl) wl = w;
  }
  double need = bar + TICK_LEN + PAD + wl;
  if (f->cbar.label) {
    if (text_size(tc, f->cbar.label, fs, &w, &h)) return -1;
    need += PAD + h;
  }
  if (f->cbar.missing) {
    if (text_size(tc, f->cbar.missing, 0.92 * fs, &w, &h)) return -1;
    if (bar + PAD + w > need) need = bar + PAD + w;
  }
  f->cbar.w = CB_GAP + need + 2.0;
  if (f->cbar.w > 0.4 * f->W) {
    cp_errf(err, errsz, "figure too small: the colour bar needs %.0f of %.0f pt width", f->cbar.w,
            f->W);
    return -1;
  }
  return 0;
}

/* The bar beside the panels' frames: the colour map as a gradient, ticks
 * and labels on its right, the quantity's label beyond them, and the
 * "no value" swatch below it. */
static int cbar_draw(textctx *tc, cairo_t *cr, pl_figure *f) {
  if (!f->cbar.cmap) return 0;
  double fs = f->o.font_pt, bar = 1.2 * fs;
  const pl_axes *top = &f->ax[0], *bot = &f->ax[(f->o.rows - 1) * PL_MAX_COLS];
  double x0 = f->W - f->cbar.w + CB_GAP, y0 = top->py, y1 = bot->py + bot->ph;
  double sw = 0.0, sh = 0.0;
  if (f->cbar.missing && text_size(tc, f->cbar.missing, 0.92 * fs, &sw, &sh)) return -1;
  double ybar1 = f->cbar.missing ? y1 - sh - 2.0 * PAD : y1;
  if (ybar1 - y0 < 20.0) ybar1 = y1;
  f->cbar.ybar1 = ybar1;
  /* the gradient: low values at the bottom */
  cairo_pattern_t *pat = cairo_pattern_create_linear(0.0, ybar1, 0.0, y0);
  for (int i = 0; i <= 64; i++) {
    pl_rgb c = f->cbar.cmap(i / 64.0);
    cairo_pattern_add_color_stop_rgb(pat, i / 64.0, c.r, c.g, c.b);
  }
  cairo_new_path(cr);
  cairo_rectangle(cr, x0, y0, bar, ybar1 - y0);
  cairo_set_source(cr, pat);
  cairo_fill_preserve(cr);
  cairo_pattern_destroy(pat);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 0.5);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  /* ticks, labels, shared exponent above */
  const pl_ticks *t = &f->cbar.t;
  double wl = 0.0, w, h;
  for (int i = 0; i < t->n; i++) {
    double Y = ybar1 - (t->v[i] - f->cbar.lo) / (f->cbar.hi - f->cbar.lo) * (ybar1 - y0);
    cairo_new_path(cr);
    cairo_move_to(cr, x0 + bar - TICK_LEN, Y);
    cairo_line_to(cr, x0 + bar + TICK_LEN, Y);
    cairo_set_line_width(cr, 0.45);
    cairo_stroke(cr);
    if (text_put(tc, cr, t->label[i], fs, 0, x0 + bar + TICK_LEN + PAD, Y, 0.0, 0.5, 0.0)) return -1;
    if (text_size(tc, t->label[i], fs, &w, &h)) return -1;
    if (w > wl) wl = w;
  }
  if (t->annot[0] && text_put(tc, cr, t->annot, 0.9 * fs, 0, x0, y0 - PAD, 0.0, 1.0, 0.0))
    return -1;
  if (f->cbar.label && text_put(tc, cr, f->cbar.label, fs, 0, x0 + bar + TICK_LEN + 2.0 * PAD + wl,
                                0.5 * (y0 + ybar1), 0.5, 0.0, -0.5 * M_PI))
    return -1;
  if (f->cbar.missing && ybar1 < y1) {
    hatch_rect(cr, x0, y1 - sh, bar, sh);
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (text_put(tc, cr, f->cbar.missing, 0.92 * fs, 0, x0 + bar + PAD, y1 - 0.5 * sh, 0.0, 0.5,
                 0.0))
      return -1;
  }
  return 0;
}

/* ---- limits --------------------------------------------------------------- */

static int valid_y(const pl_axes *a, double y) {
  return isfinite(y) && fabs(y) <= MAX_ABS && (!a->ylog || y > 0.0);
}

static int valid_x(double x) { return isfinite(x) && fabs(x) <= MAX_ABS; }

static void panel_name(const pl_axes *a, char *out, size_t n) {
  snprintf(out, n, "panel (%c)", 'a' + a->row * a->fig->o.cols + a->col);
}

/* Data limits of a panel: automatic ends from its finite data (x exact, y
 * padded by 5%), fixed ends as given.  Returns 0 or -1 + err. */
static int axes_limits(pl_axes *a, char *err, size_t errsz) {
  char name[32];
  panel_name(a, name, sizeof name);
  for (int i = 0; i < 2; i++) {
    if (isinf(a->xlim[i]) || isinf(a->ylim[i]) || (!isnan(a->ylim[i]) && a->ylog && !(a->ylim[i] > 0))) {
      cp_errf(err, errsz, "%s: axis limit is infinite or not positive on a log axis", name);
      return -1;
    }
  }
  if (!isnan(a->xlim[0]) && !isnan(a->xlim[1]) && !(a->xlim[0] < a->xlim[1])) {
    cp_errf(err, errsz, "%s: x limits [%g, %g] are not increasing", name, a->xlim[0], a->xlim[1]);
    return -1;
  }
  if (!isnan(a->ylim[0]) && !isnan(a->ylim[1]) && !(a->ylim[0] < a->ylim[1])) {
    cp_errf(err, errsz, "%s: y limits [%g, %g] are not increasing", name, a->ylim[0], a->ylim[1]);
    return -1;
  }
  /* x: exact data range of the points that can be drawn */
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    for (size_t i = 0; i < s->n; i++) {
      /* a log axis's non-positive y still spans x (e.g. a zero error at tau = 0) */
      if (!valid_x(s->x[i]) || !isfinite(s->y[i])) continue;
      if (s->x[i] < lo) lo = s->x[i];
      if (s->x[i] > hi) hi = s->x[i];
    }
  }
  a->has_data = lo <= hi || a->cells.nx > 0;
  if (!isnan(a->xlim[0])) lo = a->xlim[0];
  if (!isnan(a->xlim[1])) hi = a->xlim[1];
  if (!(lo < hi)) {
    if (!a->has_data && isnan(a->xlim[0]) && isnan(a->xlim[1])) {
      lo = 0.0;
      hi = 1.0;
    } else {
      pl_range_pad(&lo, &hi, 0.0);
    }
  }
  a->x0 = lo;
  a->x1 = hi;
  /* y: range of the points inside the x window, padded */
  double ylo = INFINITY, yhi = -INFINITY;
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    for (size_t i = 0; i < s->n; i++) {
      if (!valid_x(s->x[i]) || !valid_y(a, s->y[i])) continue;
      if (s->x[i] < a->x0 || s->x[i] > a->x1) continue;
      double y = a->ylog ? log10(s->y[i]) : s->y[i];
      if (y < ylo) ylo = y;
      if (y > yhi) yhi = y;
    }
  }
  int auto_lo = isnan(a->ylim[0]), auto_hi = isnan(a->ylim[1]);
  if (ylo <= yhi) {
    double plo = ylo, phi = yhi;
    pl_range_pad(&plo, &phi, 0.05);
    ylo = plo;
    yhi = phi;
  } else {
    ylo = a->ylog ? 0.0 : 0.0;
    yhi = 1.0;
  }
  if (!auto_lo) ylo = a->ylog ? log10(a->ylim[0]) : a->ylim[0];
  if (!auto_hi) yhi = a->ylog ? log10(a->ylim[1]) : a->ylim[1];
  if (!(ylo < yhi)) pl_range_pad(&ylo, &yhi, 0.0);
  if (a->ylog) {
    /* decades a double can hold */
    if (ylo < -300.0) ylo = -300.0;
    if (yhi > 300.0) yhi = 300.0;
    if (!(ylo < yhi)) {
      ylo = -300.0;
      yhi = 300.0;
    }
  }
  a->y0 = ylo;
  a->y1 = yhi;
  return 0;
}

/* ---- layout --------------------------------------------------------------- */

typedef struct {
  double cx, cy, cw, ch; /* cell (pt) */
} cell;

/* y ticks that fit the panel height ph (labels of height lh). */
static int fit_yticks(pl_axes *a, double ph, double lh) {
  if (a->fyt.n > 0) return fixed_fit(&a->fyt, &a->yt, ph, a->y0, a->y1, NULL, 1.5 * lh);
  if (a->ylog) return pl_ticks_log(pow(10.0, a->y0), pow(10.0, a->y1), &a->yt);
  for (int maxn = 10; maxn >= 2; maxn--) {
    if (pl_ticks_linear_max(a->y0, a->y1, maxn, &a->yt)) return -1;
    double sp = ph * a->yt.step / (a->y1 - a->y0);
    if (sp >= 1.5 * lh) return 0;
  }
  return 0;
}

/* x ticks whose labels do not collide in width pw. */
static int fit_xticks(textctx *tc, pl_axes *a, double pw) {
  if (a->fxt.n > 0) return fixed_fit(&a->fxt, &a->xt, pw, a->x0, a->x1, tc, 0.8 * tc->font_pt);
  for (int maxn = 10; maxn >= 2; maxn--) {
    if (pl_ticks_linear_max(a->x0, a->x1, maxn, &a->xt)) return -1;
    double wmax = 0.0;
    for (int i = 0; i < a->xt.n; i++) {
      double w, h;
      if (text_size(tc, a->xt.label[i], tc->font_pt, &w, &h)) return -2;
      if (w > wmax) wmax = w;
    }
    double sp = pw * a->xt.step / (a->x1 - a->x0);
    if (sp >= wmax + 0.8 * tc->font_pt) return 0;
  }
  return 0;
}

/* The largest width of the y tick labels. */
static int ytick_width(textctx *tc, const pl_axes *a, double *wmax) {
  *wmax = 0.0;
  for (int i = 0; i < a->yt.n; i++) {
    double w, h;
    if (text_size(tc, a->yt.label[i], tc->font_pt, &w, &h)) return -1;
    if (w > *wmax) *wmax = w;
  }
  return 0;
}

/* Lay out all panels of f below height top: margins shared per row/column
 * so the frames line up, ticks fitted to the space.  Returns 0 or -1. */
static int layout_all(pl_figure *f, textctx *tc, double top, char *err, size_t errsz) {
  int R = f->o.rows, C = f->o.cols;
  double fs = f->o.font_pt;
  double wdig, hx, hl;
  if (text_size(tc, "0123456789", fs, &wdig, &hx)) return -1;
  if (text_size(tc, "<b>(a)</b>", fs, &wdig, &hl)) return -1;
  double mt[PL_MAX_ROWS] = {0}, mb[PL_MAX_ROWS] = {0}, ml[PL_MAX_COLS] = {0}, mr[PL_MAX_COLS] = {0};
  double wsum = 0.0;
  for (int r = 0; r < R; r++) wsum += f->roww[r];
  double gh = f->H - top - 2.0, cw = (f->W - f->cbar.w) / C;
  double rowy[PL_MAX_ROWS], rowh[PL_MAX_ROWS];
  double y = top;
  for (int r = 0; r < R; r++) {
    rowy[r] = y;
    rowh[r] = gh * f->roww[r] / wsum;
    y += rowh[r];
  }
  /* vertical margins: letters/exponent above, tick labels and label below */
  for (int r = 0; r < R; r++) {
    for (int c = 0; c < C; c++) {
      pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
      /* one text row above the frame: the panel letter and the y exponent */
      double t = hl + PAD;
      double b = PAD;
      if (!a->hide_xtl) b += hx + PAD;
      if (a->xlabel) {
        double w, h;
        if (text_size(tc, a->xlabel, fs, &w, &h)) return -1;
        b += h + PAD;
      } else if (!a->hide_xtl) {
        b += hx + PAD; /* room for a shared exponent of the x labels */
      }
      if (t > mt[r]) mt[r] = t;
      if (b > mb[r]) mb[r] = b;
    }
  }
  /* y ticks from the heights; left margins from their labels */
  for (int r = 0; r < R; r++) {
    for (int c = 0; c < C; c++) {
      pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
      double ph = rowh[r] - mt[r] - mb[r];
      if (ph < 15.0) {
        char name[32];
        panel_name(a, name, sizeof name);
        cp_errf(err, errsz, "figure too small: %s would be %.0f pt high (need 15); "
                "enlarge the figure or reduce font_pt", name, ph);
        return -1;
      }
      if (fit_yticks(a, ph, hx)) {
        cp_errf(err, errsz, "no y ticks for range [%g, %g]", a->y0, a->y1);
        return -1;
      }
      double yw;
      if (ytick_width(tc, a, &yw)) return -1;
      double l = 1.0 + yw + PAD + 1.0;
      if (a->ylabel) {
        double w, h;
        if (text_size(tc, a->ylabel, fs, &w, &h)) return -1;
        l += h + PAD;
      }
      if (l > ml[c]) ml[c] = l;
      if (mr[c] < 0.6 * fs + 2.0) mr[c] = 0.6 * fs + 2.0;
    }
  }
  /* x ticks from the widths; the last label may overhang the frame */
  for (int pass = 0; pass < 2; pass++) {
    for (int r = 0; r < R; r++) {
      for (int c = 0; c < C; c++) {
        pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
        double pw = cw - ml[c] - mr[c];
        if (pw < 20.0) {
          char name[32];
          panel_name(a, name, sizeof name);
          cp_errf(err, errsz, "figure too small: %s would be %.0f pt wide (need 20); "
                  "enlarge the figure or reduce font_pt", name, pw);
          return -1;
        }
        int rc = fit_xticks(tc, a, pw);
        if (rc == -2) return -1;
        if (rc) {
          cp_errf(err, errsz, "no x ticks for range [%g, %g]", a->x0, a->x1);
          return -1;
        }
        if (a->xt.n > 0 && !a->hide_xtl) {
          double w, h;
          if (text_size(tc, a->xt.label[a->xt.n - 1], fs, &w, &h)) return -1;
          double over = 0.5 * w - pw * (a->x1 - a->xt.v[a->xt.n - 1]) / (a->x1 - a->x0) + 1.0;
          if (over > mr[c]) mr[c] = over;
        }
      }
    }
  }
  for (int r = 0; r < R; r++) {
    for (int c = 0; c < C; c++) {
      pl_axes *a = &f->ax[r * PL_MAX_COLS + c];
      a->ml = ml[c];
      a->mr = mr[c];
      a->mt = mt[r];
      a->mb = mb[r];
      a->px = c * cw + ml[c];
      a->pw = cw - ml[c] - mr[c];
      a->py = rowy[r] + mt[r];
      a->ph = rowh[r] - mt[r] - mb[r];
    }
  }
  return 0;
}

/* ---- legends -------------------------------------------------------------- */

#define SAMPLE_LEN 16.0

/* Size of a panel legend box (pt). */
static int legend_size(textctx *tc, const legend_list *l, double fs, double *w, double *h,
                       double *rowh) {
  double tw = 0.0, th = 0.0;
  for (int i = 0; i < l->n; i++) {
    double ew, eh;
    if (text_size(tc, l->e[i].label, fs, &ew, &eh)) return -1;
    if (ew > tw) tw = ew;
    if (eh > th) th = eh;
  }
  *rowh = th + 0.5;
  *w = 3.0 + SAMPLE_LEN + 3.0 + tw + 3.0;
  *h = 2.0 + l->n * *rowh + 2.0;
  return 0;
}

/* Data segments and marker lines crossing box b (pt). */
static long legend_hits(const pl_axes *a, const double b[4], double colw) {
  long hits = 0;
  for (int k = 0; k < a->ns; k++) {
    for (int want = 0; want < 2; want++) {
      seg_sink sk;
      memset(&sk, 0, sizeof sk);
      memcpy(sk.box, b, sizeof sk.box);
      walk_series(a, &a->s[k], colw, want, &sk);
      hits += sk.hits;
    }
    if (a->s[k].st.width_pt == 0.0 || a->s[k].n < 2) {
      /* marker-only series: count the points inside */
      for (size_t i = 0; i < a->s[k].n; i++) {
        double X = map_x(a, a->s[k].x[i]), Y = map_y(a, a->s[k].y[i]);
        if (X >= b[0] && X <= b[2] && Y >= b[1] && Y <= b[3]) hits++;
      }
    }
  }
  for (int k = 0; k < a->nv; k++) {
    double X = map_x(a, a->v[k].x);
    if (X >= b[0] - 2 && X <= b[2] + 2) hits += 5;
  }
  return hits;
}

/* What a marker-line label at box b beside its line at X would cover: 1000
 * per curve segment, marker or arrow within a point of b (line widths and
 * marker sizes), 1 per other marker line it crosses. */
static long vlabel_hits(const pl_axes *a, const double b[4], double colw, double X) {
  double pb[4] = {b[0] - 1.0, b[1] - 1.0, b[2] + 1.0, b[3] + 1.0};
  long hits = 0;
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    for (int want = 0; s->st.width_pt > 0.0 && want < 2; want++) {
      seg_sink sk;
      memset(&sk, 0, sizeof sk);
      memcpy(sk.box, pb, sizeof sk.box);
      walk_series(a, s, colw, want, &sk);
      hits += 1000 * sk.hits;
    }
    if (s->st.marker == PL_MARK_NONE && s->st.width_pt > 0.0) continue;
    size_t every = s->st.marker_every > 0 ? (size_t)s->st.marker_every : (s->n + 39) / 40;
    double r = 0.5 * (s->st.marker_pt > 0 ? s->st.marker_pt : 1.0) + 1.0;
    for (size_t i = 0; i < s->n; i += every > 0 ? every : 1) {
      if (!valid_x(s->x[i]) || !valid_y(a, s->y[i])) continue;
      double Xm = map_x(a, s->x[i]), Ym = map_y(a, s->y[i]);
      hits += 1000 * (Xm >= b[0] - r && Xm <= b[2] + r && Ym >= b[1] - r && Ym <= b[3] + r);
    }
  }
  for (size_t k = 0; k < a->narr; k++) {
    const arrow *w = &a->arr[k];
    if (!valid_y(a, w->y0) || !valid_y(a, w->y1)) continue;
    double x0 = map_x(a, w->x0), y0 = map_y(a, w->y0), x1 = map_x(a, w->x1), y1 = map_y(a, w->y1);
    hits += 1000 * clip_segment(pb, &x0, &y0, &x1, &y1);
  }
  for (int k = 0; k < a->nv; k++) {
    double Xq = map_x(a, a->v[k].x);
    hits += fabs(Xq - X) >= 0.5 && Xq >= b[0] - 1.0 && Xq <= b[2] + 1.0;
  }
  return hits;
}

/* Put the panel legend in the corner with least data under it; if every
 * corner is covered and the y top is automatic, raise the top (grow) until
 * an upper corner is free.  Returns 1 when the y limits changed. */
static int place_legend(textctx *tc, pl_axes *a, double colw, int grow) {
  a->lw = 0.0;
  if (a->legend == PL_LEGEND_NONE || a->leg.n == 0) return 0;
  double w, h, rh;
  if (legend_size(tc, &a->leg, 0.92 * tc->font_pt, &w, &h, &rh)) return -1;
  if (w > a->pw - 4.0 || h > a->ph - 4.0) return 0; /* does not fit: no legend */
  double inset = 3.0;
  double cand[4][2] = {
      {a->px + a->pw - inset - w, a->py + inset},          /* upper right */
      {a->px + inset, a->py + inset},                      /* upper left */
      {a->px + a->pw - inset - w, a->py + a->ph - inset - h}, /* lower right */
      {a->px + inset, a->py + a->ph - inset - h},          /* lower left */
  };
  long best = -1;
  int bi = 0;
  for (int i = 0; i < 4; i++) {
    double b[4] = {cand[i][0], cand[i][1], cand[i][0] + w, cand[i][1] + h};
    long hits = legend_hits(a, b, colw);
    if (best < 0 || hits < best) {
      best = hits;
      bi = i;
    }
  }
  int changed = 0;
  if (best > 0 && grow && isnan(a->ylim[1])) {
    double y1 = a->y1, span = a->y1 - a->y0;
    for (double g = 0.1; g <= 1.01; g += 0.1) {
      a->y1 = y1 + g * span;
      for (int i = 0; i < 2; i++) {
        double b[4] = {cand[i][0], cand[i][1], cand[i][0] + w, cand[i][1] + h};
        if (legend_hits(a, b, colw) == 0) {
          bi = i;
          changed = 1;
          break;
        }
      }
      if (changed) break;
    }
    if (!changed) a->y1 = y1;
  }
  a->lx = cand[bi][0];
  a->ly = cand[bi][1];
  a->lw = w;
  a->lh = h;
  return changed;
}

static int draw_legend_box(textctx *tc, cairo_t *cr, const pl_axes *a) {
  if (a->lw <= 0.0) return 0;
  double fs = 0.92 * tc->font_pt;
  double w, h, rh;
  if (legend_size(tc, &a->leg, fs, &w, &h, &rh)) return -1;
  cairo_new_path(cr);
  cairo_rectangle(cr, a->lx, a->ly, a->lw, a->lh);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.9);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 0.4);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_stroke(cr);
  for (int i = 0; i < a->leg.n; i++) {
    double yc = a->ly + 2.0 + (i + 0.5) * rh;
    draw_sample(cr, &a->leg.e[i].st, a->lx + 3.0, yc, SAMPLE_LEN);
    cairo_set_source_rgb(cr, 0, 0, 0);
    if (text_put(tc, cr, a->leg.e[i].label, fs, 0, a->lx + 6.0 + SAMPLE_LEN, yc, 0.0, 0.5, 0.0))
      return -1;
  }
  return 0;
}

/* Figure header: title and the legend row(s).  With draw == 0 only measures
 * the height it needs. */
static int draw_header(textctx *tc, cairo_t *cr, const pl_figure *f, int draw, double *height) {
  double fs = f->o.font_pt, y = 2.0;
  if (f->title) {
    text t;
    if (text_make(tc, f->title, fs, 0, &t)) return -1;
    if (draw) {
      cairo_set_source_rgb(cr, 0, 0, 0);
      text_draw(cr, &t, 0.5 * f->W, y, 0.5, 0.0, 0.0);
    }
    y += t.h + PAD;
    text_free(&t);
  }
  if (f->leg.n > 0) {
    /* entries flow left to right, wrapped, each row centred */
    double lfs = 0.92 * fs, maxw = f->W - 12.0, gap = 10.0;
    int i = 0;
    while (i < f->leg.n) {
      double roww = 0.0, rowh = 0.0;
      int j = i;
      while (j < f->leg.n) {
        double w, h;
        if (text_size(tc, f->leg.e[j].label, lfs, &w, &h)) return -1;
        double ew = SAMPLE_LEN + 3.0 + w;
        if (j > i && roww + gap + ew > maxw) break;
        roww += (j > i ? gap : 0.0) + ew;
        if (h > rowh) rowh = h;
        j++;
      }
      if (draw) {
        double x = 0.5 * (f->W - roww);
        for (int k = i; k < j; k++) {
          text t;
          if (text_make(tc, f->leg.e[k].label, lfs, 0, &t)) return -1;
          draw_sample(cr, &f->leg.e[k].st, x, y + 0.5 * rowh, SAMPLE_LEN);
          cairo_set_source_rgb(cr, 0, 0, 0);
          text_draw(cr, &t, x + SAMPLE_LEN + 3.0, y + 0.5 * rowh, 0.0, 0.5, 0.0);
          x += SAMPLE_LEN + 3.0 + t.w + gap;
          text_free(&t);
        }
      }
      y += rowh + 1.0;
      i = j;
    }
    y += PAD;
  }
  *height = y;
  return 0;
}

/* ---- drawing -------------------------------------------------------------- */

static void stroke_line(cairo_t *cr, double x0, double y0, double x1, double y1) {
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
}

static int draw_axes(textctx *tc, cairo_t *cr, pl_axes *a, int index, double colw) {
  double fs = tc->font_pt;
  double L = a->px, T = a->py, Rr = a->px + a->pw, B = a->py + a->ph;
  cairo_set_dash(cr, NULL, 0, 0);

  /* grid under everything */
  if (a->grid) {
    cairo_new_path(cr);
    for (int i = 0; i < a->xt.n; i++) {
      double X = map_x(a, a->xt.v[i]);
      stroke_line(cr, X, T, X, B);
    }
    for (int i = 0; i < a->yt.n; i++) {
      double Y = map_y(a, a->yt.v[i]);
      stroke_line(cr, L, Y, Rr, Y);
    }
    cairo_set_source_rgb(cr, 0.87, 0.87, 0.87);
    cairo_set_line_width(cr, 0.35);
    cairo_stroke(cr);
  }

  /* data, clipped to the frame */
  cairo_save(cr);
  cairo_new_path(cr);
  cairo_rectangle(cr, L, T, a->pw, a->ph);
  cairo_clip(cr);
  draw_cells(cr, a, colw);
  for (int k = 0; k < a->nv; k++) {
    const vline *v = &a->v[k];
    if (v->x < a->x0 || v->x > a->x1) continue;
    double X = map_x(a, v->x);
    cairo_new_path(cr);
    stroke_line(cr, X, T, X, B);
    cairo_set_source_rgb(cr, v->st.color.r, v->st.color.g, v->st.color.b);
    cairo_set_line_width(cr, v->st.width_pt > 0 ? v->st.width_pt : 0.6);
    set_dash(cr, v->st.dash, v->st.width_pt);
    cairo_stroke(cr);
  }
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (int k = 0; k < a->ns; k++) {
    const series *s = &a->s[k];
    if (s->st.width_pt > 0.0) {
      for (int want = 0; want < 2; want++) {
        seg_sink sk;
        memset(&sk, 0, sizeof sk);
        sk.cr = cr;
        cairo_new_path(cr);
        walk_series(a, s, colw, want, &sk);
        cairo_set_source_rgb(cr, s->st.color.r, s->st.color.g, s->st.color.b);
        cairo_set_line_width(cr, s->st.width_pt);
        set_dash(cr, want ? s->st.dash_unstable : s->st.dash, s->st.width_pt);
        cairo_stroke(cr);
      }
    }
    if (s->st.marker != PL_MARK_NONE && s->n > 0) {
      size_t every = s->st.marker_every > 0 ? (size_t)s->st.marker_every : (s->n + 39) / 40;
      if (every < 1) every = 1;
      for (size_t i = 0; i < s->n; i += every) {
        if (!valid_x(s->x[i]) || !valid_y(a, s->y[i])) continue;
        double X = map_x(a, s->x[i]), Y = map_y(a, s->y[i]);
        if (X < L - 2 || X > Rr + 2 || Y < T - 2 || Y > B + 2) continue;
        draw_marker(cr, &s->st, X, Y);
      }
    }
  }
  /* arrows: a line that stops short of both ends (the markers there) and a filled head */
  for (size_t k = 0; k < a->narr; k++) {
    const arrow *w = &a->arr[k];
    if (!valid_y(a, w->y0) || !valid_y(a, w->y1)) continue;
    double X0 = map_x(a, w->x0), Y0 = map_y(a, w->y0), X1 = map_x(a, w->x1), Y1 = map_y(a, w->y1);
    double len = hypot(X1 - X0, Y1 - Y0), gap = 0.6 * w->st.marker_pt + 0.5, head = 2.5 + 1.5 * w->st.width_pt;
    if (len <= 2.0 * gap + head) continue;
    double ux = (X1 - X0) / len, uy = (Y1 - Y0) / len;
    double tx = X1 - gap * ux, ty = Y1 - gap * uy; /* the tip */
    cairo_new_path(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
    stroke_line(cr, X0 + gap * ux, Y0 + gap * uy, tx - head * ux, ty - head * uy);
    cairo_set_source_rgb(cr, w->st.color.r, w->st.color.g, w->st.color.b);
    cairo_set_line_width(cr, w->st.width_pt > 0 ? w->st.width_pt : 0.6);
    cairo_stroke(cr);
    cairo_new_path(cr);
    cairo_move_to(cr, tx, ty);
    cairo_line_to(cr, tx - head * ux - 0.45 * head * uy, ty - head * uy + 0.45 * head * ux);
    cairo_line_to(cr, tx - head * ux + 0.45 * head * uy, ty - head * uy - 0.45 * head * ux);
    cairo_close_path(cr);
    cairo_fill(cr);
  }
  cairo_restore(cr);

  /* frame and inward ticks on all four sides */
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_new_path(cr);
  cairo_rectangle(cr, L, T, a->pw, a->ph);
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 0.45);
  for (int i = 0; i < a->xt.n; i++) {
    double X = map_x(a, a->xt.v[i]);
    stroke_line(cr, X, B, X, B - TICK_LEN);
    stroke_line(cr, X, T, X, T + TICK_LEN);
  }
  for (int i = 0; i < a->xt.nminor; i++) {
    double X = map_x(a, a->xt.minor[i]);
    stroke_line(cr, X, B, X, B - 0.5 * TICK_LEN);
    stroke_line(cr, X, T, X, T + 0.5 * TICK_LEN);
  }
  for (int i = 0; i < a->yt.n; i++) {
    double Y = map_y(a, a->yt.v[i]);
    stroke_line(cr, L, Y, L + TICK_LEN, Y);
    stroke_line(cr, Rr, Y, Rr - TICK_LEN, Y);
  }
  for (int i = 0; i < a->yt.nminor; i++) {
    double Y = map_y(a, a->yt.minor[i]);
    stroke_line(cr, L, Y, L + 0.5 * TICK_LEN, Y);
    stroke_line(cr, Rr, Y, Rr - 0.5 * TICK_LEN, Y);
  }
  cairo_stroke(cr);

  /* tick labels */
  double hx = 0.0, wd;
  if (text_size(tc, "0123456789", fs, &wd, &hx)) return -1;
  if (!a->hide_xtl) {
    for (int i = 0; i < a->xt.n; i++)
      if (text_put(tc, cr, a->xt.label[i], fs, 0, map_x(a, a->xt.v[i]), B + PAD, 0.5, 0.0, 0.0))
        return -1;
  }
  for (int i = 0; i < a->yt.n; i++)
    if (text_put(tc, cr, a->yt.label[i], fs, 0, L - PAD - 1.0, map_y(a, a->yt.v[i]), 1.0, 0.5, 0.0))
      return -1;

  /* axis labels, shared exponents, panel letter */
  double yrow = B + PAD + (a->hide_xtl ? 0.0 : hx + PAD);
  if (a->xlabel && text_put(tc, cr, a->xlabel, fs, 0, L + 0.5 * a->pw, yrow, 0.5, 0.0, 0.0))
    return -1;
  if (a->xt.annot[0] && !a->hide_xtl &&
      text_put(tc, cr, a->xt.annot, 0.9 * fs, 0, Rr, yrow, 1.0, 0.0, 0.0))
    return -1;
  if (a->ylabel && text_put(tc, cr, a->ylabel, fs, 0, L - a->ml + 1.0, T + 0.5 * a->ph, 0.5, 0.0,
                            -0.5 * M_PI))
    return -1;
  if (a->yt.annot[0] && text_put(tc, cr, a->yt.annot, 0.9 * fs, 0, L, T - PAD, 0.0, 1.0, 0.0))
    return -1;
  if (a->title && text_put(tc, cr, a->title, fs, 0, L + 0.5 * a->pw, T - PAD, 0.5, 1.0, 0.0))
    return -1;
  if (a->fig->o.panel_letters && a->fig->o.rows * a->fig->o.cols > 1) {
    char letter[16];
    snprintf(letter, sizeof letter, "<b>(%c)</b>", 'a' + index);
    if (text_put(tc, cr, letter, fs, 0, L - a->ml + 1.0, T - PAD, 0.0, 1.0, 0.0)) return -1;
  }

  /* marker-line labels, reading upwards beside their line, each where it
   * overlaps no earlier label nor the legend, and crosses no curve, marker or
   * arrow (collision test over both sides of its line and every height;
   * crossing another marker line only counts as a tie-break); left out
   * where there is no such place (pl_axes_vline_labelled says so) */
  a->nlab = 0;
  for (int k = 0; k < a->nv; k++) {
    vline *v = &a->v[k];
    v->labelled = 0;
    if (!v->label || v->x < a->x0 || v->x > a->x1 || a->nlab >= PL_MAX_VLABELS) continue;
    text t;
    if (text_make(tc, v->label, 0.8 * fs, 0, &t)) return -1;
    double X = map_x(a, v->x), best[4] = {0, 0, 0, 0};
    long best_hits = -1;
    for (double y0 = T + 3.0; y0 + t.w <= B - 2.0 && best_hits != 0; y0 += 2.0) {
      for (int side = 0; side < 2 && best_hits != 0; side++) {
        double x0 = side ? X + 1.0 : X - 1.0 - t.h;
        double b[4] = {x0, y0, x0 + t.h, y0 + t.w};
        if (b[0] < L + 1.0 || b[2] > Rr - 1.0) continue;
        int clash = a->lw > 0.0 && b[0] < a->lx + a->lw && b[2] > a->lx && b[1] < a->ly + a->lh && b[3] > a->ly;
        for (int q = 0; q < a->nlab && !clash; q++)
          clash = b[0] < a->lab[q][2] + 1.0 && b[2] > a->lab[q][0] - 1.0 && b[1] < a->lab[q][3] + 1.0 &&
                  b[3] > a->lab[q][1] - 1.0;
        if (clash) continue;
        long hits = vlabel_hits(a, b, colw, X);
        if (best_hits < 0 || hits < best_hits) best_hits = hits, memcpy(best, b, sizeof best);
      }
    }
    if (best_hits >= 0 && best_hits < 1000) {
      v->labelled = 1;
      memcpy(a->lab[a->nlab++], best, sizeof best);
      cairo_new_path(cr);
      cairo_rectangle(cr, best[0], best[1], t.h, t.w);
      cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
      cairo_fill(cr);
      cairo_set_source_rgb(cr, v->st.color.r, v->st.color.g, v->st.color.b);
      text_draw(cr, &t, best[0], best[1] + t.w, 0.0, 0.0, -0.5 * M_PI);
    }
    text_free(&t);
  }

  if (!a->has_data) {
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    if (text_put(tc, cr, a->ns > 0 ? "<i>no finite data</i>" : "<i>no data</i>", fs, 0,
                 L + 0.5 * a->pw, T + 0.5 * a->ph, 0.5, 0.5, 0.0))
      return -1;
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  return draw_legend_box(tc, cr, a);
}

/* Lay out and draw the whole figure on cr (user units: pt). */
static int render(pl_figure *f, cairo_t *cr, double colw, char *err, size_t errsz) {
  int rc = -1;
  PangoFontMap *fm = pl_font_map();
  if (!fm) {
    cp_errf(err, errsz, "pango_cairo_font_map_new_for_font_type: no font map");
    return -1;
  }
  textctx tc;
  memset(&tc, 0, sizeof tc);
  tc.err = err;
  tc.errsz = errsz;
  tc.font_pt = f->o.font_pt;
  tc.pc = pango_font_map_create_context(fm);
  cairo_font_options_t *fo = cairo_font_options_create();
  tc.fd = pango_font_description_from_string("DejaVu Sans");
  if (!tc.pc || !fo || !tc.fd) {
    cp_errf(err, errsz, "pango_font_map_create_context: out of memory");
    goto done;
  }
  /* unhinted metrics: the same layout at every resolution and format */
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(tc.pc, fo);
  pango_cairo_context_set_resolution(tc.pc, 72.0);
  pango_context_set_round_glyph_positions(tc.pc, FALSE);
  {
    /* the context's own font matters: <sub>/<sup> scale relative to it */
    PangoFontDescription *cfd = pango_font_description_copy(tc.fd);
    pango_font_description_set_size(cfd, (gint)lround(tc.font_pt * PANGO_SCALE));
    pango_context_set_font_description(tc.pc, cfd);
    pango_font_description_free(cfd);
  }
  pango_cairo_update_context(cr, tc.pc);

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  int n = f->o.rows * f->o.cols;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    if (axes_limits(a, err, errsz)) goto done;
  }
  double top;
  if (draw_header(&tc, cr, f, 0, &top)) goto done;
  if (top > 0.4 * f->H) {
    cp_errf(err, errsz, "figure too small: title and legend take %.0f of %.0f pt height", top, f->H);
    goto done;
  }
  if (cbar_measure(&tc, f, err, errsz)) goto done;
  if (layout_all(f, &tc, top, err, errsz)) goto done;
  int changed = 0;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    int c = place_legend(&tc, a, colw, 1);
    if (c < 0) goto done;
    changed |= c;
  }
  if (changed) {
    if (layout_all(f, &tc, top, err, errsz)) goto done;
    for (int i = 0; i < n; i++) {
      pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
      if (place_legend(&tc, a, colw, 0) < 0) goto done;
    }
  }
  if (draw_header(&tc, cr, f, 1, &top)) goto done;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    if (!a->hidden && draw_axes(&tc, cr, a, i, colw)) goto done;
  }
  if (cbar_draw(&tc, cr, f)) goto done;
  cairo_status_t st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "cairo drawing: %s", cairo_status_to_string(st));
    goto done;
  }
  rc = 0;
done:
  if (tc.fd) pango_font_description_free(tc.fd);
  if (fo) cairo_font_options_destroy(fo);
  if (tc.pc) g_object_unref(tc.pc);
  return rc;
}

/* ---- output --------------------------------------------------------------- */

static cairo_status_t write_cb(void *closure, const unsigned char *data, unsigned int len) {
  FILE *fp = closure;
  return fwrite(data, 1, len, fp) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

int pl_figure_save(pl_figure *f, const char *path, pl_format fmt, double dpi, char *err,
                   size_t errsz) {
  if (!f || !path) {
    cp_errf(err, errsz, "pl_figure_save: no figure or path");
    return -1;
  }
  cp_ofile of;
  cairo_surface_t *sf = NULL;
  cairo_t *cr = NULL;
  int rc = -1;
  double colw = VEC_COL_PT;
  int wpx = 0, hpx = 0;
  if (fmt == PL_PNG) {
    if (!(dpi >= 50.0 && dpi <= 2400.0)) {
      cp_errf(err, errsz, "%s: dpi %g is outside 50..2400", path, dpi);
      return -1;
    }
    wpx = (int)lround(f->W / 72.0 * dpi);
    hpx = (int)lround(f->H / 72.0 * dpi);
    if (wpx > 32767 || hpx > 32767 || (double)wpx * hpx > MAX_PIXELS) {
      cp_errf(err, errsz, "%s: %d x %d pixels is too large (at most %.0f Mpixel, 32767 a side); "
              "lower the dpi or the size", path, wpx, hpx, MAX_PIXELS / 1e6);
      return -1;
    }
    colw = 72.0 / dpi;
  } else if (fmt != PL_SVG && fmt != PL_PDF) {
    cp_errf(err, errsz, "%s: unknown format %d", path, (int)fmt);
    return -1;
  }
  if (ofile_open(&of, path, err, errsz)) return -1;

  if (fmt == PL_PNG) {
    sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wpx, hpx);
  } else if (fmt == PL_SVG) {
    sf = cairo_svg_surface_create_for_stream(write_cb, of.fp, f->W, f->H);
    if (cairo_surface_status(sf) == CAIRO_STATUS_SUCCESS)
      cairo_svg_surface_set_document_unit(sf, CAIRO_SVG_UNIT_PT);
  } else {
    sf = cairo_pdf_surface_create_for_stream(write_cb, of.fp, f->W, f->H);
    if (cairo_surface_status(sf) == CAIRO_STATUS_SUCCESS) {
      cairo_pdf_surface_set_metadata(sf, CAIRO_PDF_METADATA_CREATOR, "cartpend");
      if (f->title) cairo_pdf_surface_set_metadata(sf, CAIRO_PDF_METADATA_TITLE, f->title);
    }
  }
  cairo_status_t st = cairo_surface_status(sf);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "%s: cairo_%s_surface_create: %s", path,
            fmt == PL_PNG ? "image" : fmt == PL_SVG ? "svg" : "pdf", cairo_status_to_string(st));
    goto done;
  }
  cr = cairo_create(sf);
  st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "%s: cairo_create: %s", path, cairo_status_to_string(st));
    goto done;
  }
  if (fmt == PL_PNG) cairo_scale(cr, dpi / 72.0, dpi / 72.0);
  if (render(f, cr, colw, err, errsz)) {
    char tmp[512];
    snprintf(tmp, sizeof tmp, "%s", err ? err : "");
    cp_errf(err, errsz, "%s: %s", path, tmp);
    goto done;
  }
  cairo_destroy(cr);
  cr = NULL;
  if (fmt == PL_PNG) {
    cairo_surface_flush(sf);
    st = cairo_surface_write_to_png_stream(sf, write_cb, of.fp);
    if (st != CAIRO_STATUS_SUCCESS) {
      cp_errf(err, errsz, "%s: cairo_surface_write_to_png_stream: %s", path,
              cairo_status_to_string(st));
      goto done;
    }
  } else {
    cairo_surface_finish(sf);
    st = cairo_surface_status(sf);
    if (st != CAIRO_STATUS_SUCCESS) {
      cp_errf(err, errsz, "%s: cairo_surface_finish: %s", path, cairo_status_to_string(st));
      goto done;
    }
  }
  cairo_surface_destroy(sf);
  sf = NULL;
  if (ofile_commit(&of, err, errsz)) return -1;
  return 0;
done:
  if (cr) cairo_destroy(cr);
  if (sf) cairo_surface_destroy(sf);
  ofile_abort(&of);
  return rc;
}

int pl_axes_frame(const pl_axes *a, double r[4]) {
  if (!a || !(a->pw > 0.0)) return -1;
  r[0] = a->px;
  r[1] = a->py;
  r[2] = a->pw;
  r[3] = a->ph;
  return 0;
}

int pl_axes_vline_label_boxes(const pl_axes *a, double (*r)[4], int max) {
  int n = 0;
  for (; a && n < a->nlab && n < max; n++) memcpy(r[n], a->lab[n], sizeof r[n]);
  return n;
}

int pl_axes_vline_labelled(const pl_axes *a, int k) { return a && k >= 0 && k < a->nv && a->v[k].labelled; }

int pl_axes_legend_box(const pl_axes *a, double r[4]) {
  if (!a || !(a->lw > 0.0)) return -1;
  r[0] = a->lx;
  r[1] = a->ly;
  r[2] = a->lw;
  r[3] = a->lh;
  return 0;
}

int pl_figure_save_formats(pl_figure *f, unsigned formats, double dpi, const char *outbase,
                           char *err, size_t errsz) {
  static const struct {
    pl_format f;
    const char *ext;
  } fmts[3] = {{PL_PNG, "png"}, {PL_SVG, "svg"}, {PL_PDF, "pdf"}};
  if (!(formats & (PL_PNG | PL_SVG | PL_PDF))) {
    cp_errf(err, errsz, "%s: no figure format requested", outbase);
    return -1;
  }
  cp_str path = {0};
  int rc = 0;
  for (int i = 0; i < 3 && rc == 0; i++) {
    if (!(formats & (unsigned)fmts[i].f)) continue;
    str_clear(&path);
    if (str_addf(&path, "%s.%s", outbase, fmts[i].ext)) {
      cp_errf(err, errsz, "%s: out of memory", outbase);
      rc = -1;
    } else {
      rc = pl_figure_save(f, str_cstr(&path), fmts[i].f, dpi > 0 ? dpi : 300.0, err, errsz);
    }
  }
  str_free(&path);
  return rc;
}
