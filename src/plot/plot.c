/* plot.c: the figure model: options, panels, series, marker lines, arrows,
 * legends, heat-map cells, colour bar; the queries of the last layout.
 * Layout, drawing and output are in the other plot_*.c files (plot_int.h). */
#include "plot.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "log.h"
#include "plot_int.h"

/* ---- model -------------------------------------------------------------- */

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
  l->n = 0;
  l->cap = 0;
}

static int legend_add(legend_list *l, const char *markup, const pl_style *st) {
  if (buf_grow((void **)&l->e, &l->cap, (size_t)l->n + 1, sizeof *l->e) != 0) return -1;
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
  if (buf_grow((void **)&a->s, &a->scap, (size_t)a->ns + 1, sizeof *a->s) != 0) goto oom;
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
  if (buf_grow((void **)&a->v, &a->vcap, (size_t)a->nv + 1, sizeof *a->v) != 0) {
    cp_errf(err, errsz, "pl_axes_add_vline: out of memory");
    return -1;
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

void pl_figure_set_simplify(pl_figure *f, int on) {
  if (f) f->exact_paths = !on;
}

void pl_figure_colorbar_integer(pl_figure *f, int on) {
  if (f) f->cbar.integer = on != 0;
}

int pl_axes_frame(const pl_axes *a, double r[4]) {
  if (!a || !(a->pw > 0.0)) return -1;
  r[0] = a->px;
  r[1] = a->py;
  r[2] = a->pw;
  r[3] = a->ph;
  return 0;
}

int pl_axes_vline_labelled(const pl_axes *a, int k) { return a && k >= 0 && k < a->nv && a->v[k].labelled; }

int pl_axes_vline_label_boxes(const pl_axes *a, double (*r)[4], int max) {
  int n = 0;
  for (; a && n < a->nlab && n < max; n++) memcpy(r[n], a->lab[n], sizeof r[n]);
  return n;
}

int pl_axes_legend_box(const pl_axes *a, double r[4]) {
  if (!a || !(a->lw > 0.0)) return -1;
  r[0] = a->lx;
  r[1] = a->ly;
  r[2] = a->lw;
  r[3] = a->lh;
  return 0;
}
