/* plot_save.c: one figure -> files: lay out and draw on a cairo surface per
 * format; PNG through pngio (libdeflate), SVG and PDF through cairo. */
#include "plot_int.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "buf.h"
#include "fs.h"
#include "log.h"
#include "pngio.h"

/* Lay out and draw the whole figure on cr (user units: pt). */
static int render(pl_figure *f, cairo_t *cr, double colw, char *err, size_t errsz) {
  int rc = -1;
  textctx tc;
  if (pli_text_begin(&tc, cr, f->o.font_pt, err, errsz)) goto done;

  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  int n = f->o.rows * f->o.cols;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    if (pli_axes_limits(a, err, errsz)) goto done;
  }
  double top;
  if (pli_draw_header(&tc, cr, f, 0, &top)) goto done;
  if (top > 0.4 * f->H) {
    cp_errf(err, errsz, "figure too small: title and legend take %.0f of %.0f pt height", top, f->H);
    goto done;
  }
  if (pli_cbar_measure(&tc, f, err, errsz)) goto done;
  if (pli_layout_all(f, &tc, top, err, errsz)) goto done;
  int changed = 0;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    int c = pli_place_legend(&tc, a, colw, 1);
    if (c < 0) goto done;
    changed |= c;
  }
  if (changed) {
    if (pli_layout_all(f, &tc, top, err, errsz)) goto done;
    for (int i = 0; i < n; i++) {
      pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
      if (pli_place_legend(&tc, a, colw, 0) < 0) goto done;
    }
  }
  if (pli_draw_header(&tc, cr, f, 1, &top)) goto done;
  for (int i = 0; i < n; i++) {
    pl_axes *a = &f->ax[(i / f->o.cols) * PL_MAX_COLS + i % f->o.cols];
    if (!a->hidden && pli_draw_axes(&tc, cr, a, i, colw)) goto done;
  }
  if (pli_cbar_draw(&tc, cr, f)) goto done;
  cairo_status_t st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "cairo drawing: %s", cairo_status_to_string(st));
    goto done;
  }
  rc = 0;
done:
  pli_text_end(&tc);
  return rc;
}

/* ---- output --------------------------------------------------------------- */

/* PNG: the drawn image (cairo's native-endian xRGB words) as RGB scanlines,
 * compressed by pngio (libdeflate).  cairo's own writer goes through libpng
 * and zlib at its default level, which was half of a figure's time; the
 * pixels are the same (level and filter: PL_PNG_* in plot_int.h). */
static int write_png(cairo_surface_t *sf, const char *path, char *err, size_t errsz) {
  cp_png_opts po = {PL_PNG_LEVEL, PL_PNG_FILTER};
  cp_png_enc *e = cp_png_enc_create(&po, err, errsz);
  int w = cairo_image_surface_get_width(sf), h = cairo_image_surface_get_height(sf);
  int sst = cairo_image_surface_get_stride(sf);
  const unsigned char *px = cairo_image_surface_get_data(sf);
  size_t stride = 0;
  uint8_t *rows = e ? cp_png_enc_rows(e, w, h, &stride) : NULL;
  int rc = -1;
  if (!e) return -1;
  if (!rows || !px) {
    cp_errf(err, errsz, "%s: out of memory for a %d x %d PNG", path, w, h);
    goto done;
  }
  for (int y = 0; y < h; y++) {
    const unsigned char *s = px + (size_t)y * (size_t)sst;
    uint8_t *d = rows + (size_t)y * stride;
    for (int x = 0; x < w; x++) {
      uint32_t v;
      memcpy(&v, s + 4 * (size_t)x, 4);
      d[3 * x] = (uint8_t)(v >> 16);
      d[3 * x + 1] = (uint8_t)(v >> 8);
      d[3 * x + 2] = (uint8_t)v;
    }
  }
  rc = cp_png_enc_write_rows(e, path, w, h, err, errsz);
done:
  cp_png_enc_destroy(e);
  return rc;
}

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
  int of_open = 0;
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

  if (fmt == PL_PNG) {
    sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wpx, hpx);
  } else {
    /* vector formats stream into the temporary file; a PNG is written whole at the end */
    if (ofile_open(&of, path, err, errsz)) return -1;
    of_open = 1;
    if (fmt == PL_SVG) {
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
    rc = write_png(sf, path, err, errsz);
    cairo_surface_destroy(sf);
    return rc;
  }
  cairo_surface_finish(sf);
  st = cairo_surface_status(sf);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "%s: cairo_surface_finish: %s", path, cairo_status_to_string(st));
    goto done;
  }
  cairo_surface_destroy(sf);
  sf = NULL;
  of_open = 0;
  if (ofile_commit(&of, err, errsz)) return -1;
  return 0;
done:
  if (cr) cairo_destroy(cr);
  if (sf) cairo_surface_destroy(sf);
  if (of_open) ofile_abort(&of);
  return rc;
}

/* ---- several formats at once ----------------------------------------------- */

/* The formats of one figure are drawn at the same time: each on its own
 * shallow copy of the figure (render() writes only the layout fields, held
 * in the struct; series, labels and styles are shared and only read), by
 * helper threads that live as long as the process, each with its own Pango
 * font map (plot_fonts.c).  The group figures of a run are drawn one after
 * the other on the main thread: this is what puts the second core to work
 * there.  A job nobody has picked up when the caller is done with its own
 * format is run by the caller, so a busy helper never makes anyone wait. */

enum { JOB_PENDING, JOB_RUNNING, JOB_DONE };

typedef struct save_job {
  pl_figure *fig;         /* the copy to draw */
  const char *path;
  pl_format fmt;
  double dpi;
  int state, rc;
  char err[512];
  struct save_job *next;  /* the helpers' queue */
} save_job;

static struct {
  pthread_mutex_t mu;
  pthread_cond_t work, done;  /* a job was queued / a job finished */
  save_job *head, *tail;
  pthread_t *tid;
  int n, quit;
} pool = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, PTHREAD_COND_INITIALIZER, NULL, NULL, NULL, 0, 0};
static pthread_once_t pool_once = PTHREAD_ONCE_INIT;

static void run_job(save_job *j) {
  j->rc = pl_figure_save(j->fig, j->path, j->fmt, j->dpi, j->err, sizeof j->err);
}

static void *helper_main(void *arg) {
  (void)arg;
  pthread_mutex_lock(&pool.mu);
  for (;;) {
    while (!pool.head && !pool.quit) pthread_cond_wait(&pool.work, &pool.mu);
    if (pool.quit) break;
    save_job *j = pool.head;
    pool.head = j->next;
    if (!pool.head) pool.tail = NULL;
    j->state = JOB_RUNNING;
    pthread_mutex_unlock(&pool.mu);
    run_job(j);
    pthread_mutex_lock(&pool.mu);
    j->state = JOB_DONE;
    pthread_cond_broadcast(&pool.done);
  }
  pthread_mutex_unlock(&pool.mu);
  return NULL;
}

/* One helper per core beyond the first (at most 2: three formats); none on
 * one core or when no thread can be started (then the caller draws all). */
static void pool_start(void) {
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  int want = ncpu > 3 ? 2 : (int)(ncpu > 1 ? ncpu - 1 : 0);
  if (want == 0 || !(pool.tid = calloc((size_t)want, sizeof *pool.tid))) return;
  for (int i = 0; i < want; i++) {
    if (pthread_create(&pool.tid[pool.n], NULL, helper_main, NULL) != 0) break;
    pool.n++;
  }
}

/* Take j off the queue if no helper has it yet: 1 when taken. */
static int unqueue(save_job *j) {
  save_job **pp = &pool.head, *prev = NULL;
  while (*pp && *pp != j) prev = *pp, pp = &(*pp)->next;
  if (!*pp) return 0;
  *pp = j->next;
  if (pool.tail == j) pool.tail = prev;
  return 1;
}

void pli_save_shutdown(void) {
  if (!pool.tid) return;
  pthread_mutex_lock(&pool.mu);
  pool.quit = 1;
  pthread_cond_broadcast(&pool.work);
  pthread_mutex_unlock(&pool.mu);
  for (int i = 0; i < pool.n; i++) pthread_join(pool.tid[i], NULL);
  free(pool.tid);
  pool.tid = NULL;
  pool.n = 0;
}

/* A copy of f whose layout fields are its own (see above); NULL when out of memory. */
static pl_figure *layout_copy(const pl_figure *f) {
  pl_figure *c = malloc(sizeof *c);
  if (!c) return NULL;
  memcpy(c, f, sizeof *c);
  for (int i = 0; i < PL_MAX_ROWS * PL_MAX_COLS; i++) c->ax[i].fig = c;
  return c;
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
  if (dpi <= 0) dpi = 300.0;
  cp_str path[3] = {{0}, {0}, {0}};
  save_job job[3];
  int nf = 0, idx[3], rc = 0;
  for (int i = 0; i < 3; i++) {
    if (!(formats & (unsigned)fmts[i].f)) continue;
    if (str_addf(&path[nf], "%s.%s", outbase, fmts[i].ext)) {
      cp_errf(err, errsz, "%s: out of memory", outbase);
      rc = -1;
      goto done;
    }
    idx[nf++] = i;
  }
  pthread_once(&pool_once, pool_start);
  /* every format but the last to the helpers (on copies), the last here, on f
   * itself: f keeps the layout of the last format, as when drawn in turn */
  memset(job, 0, sizeof job);
  int queued = 0;
  for (int k = 0; k + 1 < nf && pool.n > 0; k++) {
    save_job *j = &job[k];
    j->path = path[k].s;
    j->fmt = fmts[idx[k]].f;
    j->dpi = dpi;
    j->state = JOB_PENDING;
    if (!(j->fig = layout_copy(f))) break; /* drawn in turn below */
    pthread_mutex_lock(&pool.mu);
    if (pool.tail) pool.tail->next = j;
    else pool.head = j;
    pool.tail = j;
    pthread_cond_signal(&pool.work);
    pthread_mutex_unlock(&pool.mu);
    queued++;
  }
  /* the formats not queued, in order, then take back what no helper started */
  for (int k = queued; k < nf && rc == 0; k++)
    rc = pl_figure_save(f, path[k].s, fmts[idx[k]].f, dpi, err, errsz);
  pthread_mutex_lock(&pool.mu);
  for (int k = 0; k < queued; k++) {
    save_job *j = &job[k];
    if (j->state == JOB_PENDING && unqueue(j)) {
      j->state = JOB_RUNNING;
      pthread_mutex_unlock(&pool.mu);
      run_job(j);
      pthread_mutex_lock(&pool.mu);
      j->state = JOB_DONE;
    }
    while (j->state != JOB_DONE) pthread_cond_wait(&pool.done, &pool.mu);
  }
  pthread_mutex_unlock(&pool.mu);
  /* the first failure in format order (the helpers' formats come first) */
  int failed = 0;
  for (int k = 0; k < queued; k++) {
    free(job[k].fig);
    if (job[k].rc != 0 && !failed) {
      cp_errf(err, errsz, "%s", job[k].err);
      failed = 1;
      rc = -1;
    }
  }
done:
  for (int k = 0; k < 3; k++) str_free(&path[k]);
  return rc;
}
