/* plot_save.c: one figure -> files: lay out and draw on a cairo surface per
 * format; PNG through pngio (libdeflate), SVG and PDF through cairo. */
#include "plot_int.h"
#include "cores.h"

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
#include "trace.h"

/* Lay out and draw the whole figure on cr (user units: pt); colw: the
 * decimation column width, tol: the curves' simplification tolerance (pt). */
static int render(pl_figure *f, cairo_t *cr, double colw, double tol, char *err, size_t errsz) {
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
    if (!a->hidden && pli_draw_axes(&tc, cr, a, i, colw, tol)) goto done;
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

/* ---- the helper threads ---------------------------------------------------- */

/* The formats of one figure are drawn at the same time: each on its own layout copy of the figure (render() writes only
 * the layout fields, held in the struct, and the marker lines' flags, copied
 * too; series, labels and styles are shared and only read), by helper
 * threads that live as long as the process, each with its own Pango font
 * map (plot_fonts.c).  A job nobody has picked up when its owner is ready
 * for it is run by the owner, and an owner waiting for a job runs its other
 * pending ones meanwhile, so a busy helper never makes anyone wait. */

enum { JOB_PENDING, JOB_RUNNING, JOB_DONE };

typedef struct save_job save_job;
struct save_job {
  const void *owner;      /* the save it belongs to: whose waits may run it */
  pl_figure *fig;         /* the copy to draw */
  int (*run)(save_job *j);
  /* a format: to path */
  const char *path;
  pl_format fmt;
  double dpi;
  int state, rc;
  char err[512];
  save_job *next;         /* the helpers' queue */
};

static struct {
  pthread_mutex_t mu;
  pthread_cond_t work, done;  /* a job was queued / a job finished */
  save_job *head, *tail;
  pthread_t *tid;
  int n, quit;
} pool = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, PTHREAD_COND_INITIALIZER, NULL, NULL, NULL, 0, 0};
static pthread_once_t pool_once = PTHREAD_ONCE_INIT;

/* Run j (pool.mu held on entry and on return). */
static void run_locked(save_job *j) {
  j->state = JOB_RUNNING;
  pthread_mutex_unlock(&pool.mu);
  j->rc = j->run(j);
  pthread_mutex_lock(&pool.mu);
  j->state = JOB_DONE;
  pthread_cond_broadcast(&pool.done);
}

/* A helper: runs queued jobs until shut down.  In a CARTPEND_TRACE timeline
 * each job is a "figures" span of its own row, so the figure stage's CPU
 * time includes what the helpers drew. */
static void *helper_main(void *arg) {
  (void)arg;
  trace_thread_name("plot helper");
  pthread_mutex_lock(&pool.mu);
  for (;;) {
    while (!pool.head && !pool.quit) pthread_cond_wait(&pool.work, &pool.mu);
    if (pool.quit) break;
    save_job *j = pool.head;
    pool.head = j->next;
    if (!pool.head) pool.tail = NULL;
    j->state = JOB_RUNNING;
    pthread_mutex_unlock(&pool.mu);
    trace_span ts; /* ended before the job is done: its owner may free the path then */
    trace_begin(&ts, "figures", j->path);
    j->rc = j->run(j);
    trace_end(&ts);
    pthread_mutex_lock(&pool.mu);
    j->state = JOB_DONE;
    pthread_cond_broadcast(&pool.done);
  }
  pthread_mutex_unlock(&pool.mu);
  return NULL;
}

/* One helper per core of the run's budget (cores.h: -j N, else the online
 * CPUs) beyond the first, at most 3 (three formats); none
 * on one core or when no thread can be started (then the
 * caller draws everything itself, in turn). */
static void pool_start(void) {
  long ncpu = cores_total();
  int want = ncpu > 4 ? 3 : (int)(ncpu > 1 ? ncpu - 1 : 0);
  if (want == 0 || !(pool.tid = calloc((size_t)want, sizeof *pool.tid))) return;
  for (int i = 0; i < want; i++) {
    if (pthread_create(&pool.tid[pool.n], NULL, helper_main, NULL) != 0) break;
    pool.n++;
  }
}

/* Queue j for the helpers: at the front (a part of a job already running,
 * which waits for it) or at the back (pool.mu held). */
static void push_locked(save_job *j, int front) {
  j->state = JOB_PENDING;
  j->next = NULL;
  if (front) {
    j->next = pool.head;
    pool.head = j;
    if (!pool.tail) pool.tail = j;
  } else {
    if (pool.tail) pool.tail->next = j;
    else pool.head = j;
    pool.tail = j;
  }
  pthread_cond_signal(&pool.work);
}

/* Take the first pending job of owner (any owner: NULL) off the queue, or
 * NULL (pool.mu held). */
static save_job *take_locked(const void *owner) {
  save_job **pp = &pool.head, *prev = NULL;
  while (*pp && owner && (*pp)->owner != owner) prev = *pp, pp = &(*pp)->next;
  save_job *j = *pp;
  if (!j) return NULL;
  *pp = j->next;
  if (pool.tail == j) pool.tail = prev;
  return j;
}

/* Run owner's pending jobs here (pool.mu held). */
static void help_locked(const void *owner) {
  save_job *j;
  while ((j = take_locked(owner))) run_locked(j);
}

/* Until j is done: run j here if no helper has it, else the owner's other
 * pending jobs, else sleep (pool.mu held). */
static void wait_locked(save_job *j) {
  while (j->state != JOB_DONE) {
    save_job *k = take_locked(j->owner);
    if (k) run_locked(k);
    else pthread_cond_wait(&pool.done, &pool.mu);
  }
}

/* The helpers stop and are joined once, whoever calls first (each thread
 * may call pl_shutdown at its end); saves after that draw on their caller. */
void pli_save_shutdown(void) {
  pthread_mutex_lock(&pool.mu);
  pthread_t *tid = pool.tid;
  int n = pool.n;
  pool.tid = NULL;
  pool.n = 0;
  if (tid) {
    pool.quit = 1;
    pthread_cond_broadcast(&pool.work);
  }
  pthread_mutex_unlock(&pool.mu);
  for (int i = 0; i < n; i++) pthread_join(tid[i], NULL);
  free(tid);
}

/* Queue j (push_locked) when there are helpers: 1, else 0 (draw it yourself). */
static int push_if_helpers(save_job *j, int front) {
  pthread_mutex_lock(&pool.mu);
  int ok = pool.n > 0;
  if (ok) push_locked(j, front);
  pthread_mutex_unlock(&pool.mu);
  return ok;
}

/* A copy of f whose layout fields and marker-line flags are its own (see
 * above); NULL when out of memory.  Free with layout_free. */
static pl_figure *layout_copy(const pl_figure *f) {
  pl_figure *c = malloc(sizeof *c);
  if (!c) return NULL;
  memcpy(c, f, sizeof *c);
  int ok = 1;
  for (int i = 0; i < PL_MAX_ROWS * PL_MAX_COLS; i++) {
    pl_axes *a = &c->ax[i];
    a->fig = c;
    if (a->nv == 0) continue;
    vline *v = ok ? malloc(sizeof *v * (size_t)a->nv) : NULL;
    if (v) memcpy(v, a->v, sizeof *v * (size_t)a->nv);
    else ok = 0;
    a->v = v;
  }
  if (ok) return c;
  for (int i = 0; i < PL_MAX_ROWS * PL_MAX_COLS; i++)
    if (c->ax[i].nv > 0) free(c->ax[i].v);
  free(c);
  return NULL;
}

static void layout_free(pl_figure *c) {
  if (!c) return;
  for (int i = 0; i < PL_MAX_ROWS * PL_MAX_COLS; i++)
    if (c->ax[i].nv > 0) free(c->ax[i].v);
  free(c);
}

/* ---- output --------------------------------------------------------------- */

/* ---- per-thread buffers ------------------------------------------------------ */

/* A PNG's pixels (a band's surface) and its encoder (scanlines, compressor,
 * file buffer) stay allocated per thread from one figure to the next: fresh
 * ones were some 20 MB of new pages, zeroed by the kernel, per 300-dpi
 * figure.  Freed when the thread ends, or by pl_shutdown for its caller. */
typedef struct {
  unsigned char *px;
  size_t pxcap;
  int px_busy;
  cp_png_enc *enc;
  int enc_busy;
} thread_bufs;

static pthread_key_t bufs_key;
static pthread_once_t bufs_once = PTHREAD_ONCE_INIT;
static int bufs_ok;

static void bufs_free(void *p) {
  thread_bufs *b = p;
  if (!b) return;
  cp_png_enc_destroy(b->enc);
  free(b->px);
  free(b);
}

static void bufs_init(void) { bufs_ok = pthread_key_create(&bufs_key, bufs_free) == 0; }

/* This thread's buffers, NULL when none can be had (then allocate afresh). */
static thread_bufs *my_bufs(void) {
  pthread_once(&bufs_once, bufs_init);
  if (!bufs_ok) return NULL;
  thread_bufs *b = pthread_getspecific(bufs_key);
  if (b) return b;
  if (!(b = calloc(1, sizeof *b))) return NULL;
  if (pthread_setspecific(bufs_key, b) != 0) {
    free(b);
    return NULL;
  }
  return b;
}

void pli_save_thread_end(void) {
  pthread_once(&bufs_once, bufs_init);
  if (!bufs_ok) return;
  thread_bufs *b = pthread_getspecific(bufs_key);
  pthread_setspecific(bufs_key, NULL);
  bufs_free(b);
}

/* A drawing context on a new surface of kind what ("image", "svg", "pdf"):
 * NULL + err when either failed (the caller still destroys sf). */
static cairo_t *context_for(cairo_surface_t *sf, const char *what, char *err, size_t errsz) {
  cairo_status_t st = cairo_surface_status(sf);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "cairo_%s_surface_create: %s", what, cairo_status_to_string(st));
    return NULL;
  }
  cairo_t *cr = cairo_create(sf);
  st = cairo_status(cr);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "cairo_create: %s", cairo_status_to_string(st));
    cairo_destroy(cr);
    return NULL;
  }
  return cr;
}

/* Draw rows y0..y1-1 of f's wpx-wide picture at dpi and put them, as RGB,
 * into rows (PNG scanlines of the given stride).  A band is drawn on its own
 * surface shifted by whole pixels, so its pixels are those of the whole
 * picture; cairo skips what lies outside it. */
static int draw_band(pl_figure *f, double dpi, int wpx, int y0, int y1, uint8_t *rows, size_t stride, char *err,
                     size_t errsz) {
  /* the thread's pixel buffer when free (not zeroed: the drawing paints it white first) */
  thread_bufs *b = my_bufs();
  int sst = cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, wpx);
  size_t need = (size_t)sst * (size_t)(y1 - y0);
  cairo_surface_t *sf;
  if (b && !b->px_busy && sst > 0 && buf_grow((void **)&b->px, &b->pxcap, need, 1) == 0) {
    b->px_busy = 1;
    sf = cairo_image_surface_create_for_data(b->px, CAIRO_FORMAT_RGB24, wpx, y1 - y0, sst);
  } else {
    b = NULL;
    sf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, wpx, y1 - y0);
  }
  cairo_t *cr = context_for(sf, "image", err, errsz);
  int rc = -1;
  if (!cr) goto done;
  cairo_translate(cr, 0.0, -(double)y0);
  cairo_scale(cr, dpi / 72.0, dpi / 72.0);
  if (render(f, cr, 72.0 / dpi, f->exact_paths ? 0.0 : SIMP_TOL_PX * 72.0 / dpi, err, errsz)) goto done;
  cairo_surface_flush(sf);
  /* cairo's native-endian xRGB words -> RGB bytes */
  sst = cairo_image_surface_get_stride(sf);
  const unsigned char *px = cairo_image_surface_get_data(sf);
  for (int y = y0; y < y1; y++) {
    const unsigned char *s = px + (size_t)(y - y0) * (size_t)sst;
    uint8_t *d = rows + (size_t)y * stride;
    for (int x = 0; x < wpx; x++) {
      uint32_t v;
      memcpy(&v, s + 4 * (size_t)x, 4);
      d[3 * x] = (uint8_t)(v >> 16);
      d[3 * x + 1] = (uint8_t)(v >> 8);
      d[3 * x + 2] = (uint8_t)v;
    }
  }
  rc = 0;
done:
  if (cr) cairo_destroy(cr);
  cairo_surface_destroy(sf);
  if (b) b->px_busy = 0;
  return rc;
}

/* PNG: drawn whole on one thread (its formats run side by side), then the
 * RGB scanlines compressed by pngio (libdeflate).  Not in bands on several
 * threads: a band's clipped strokes and gradients come out up to 7/255 off
 * the whole picture's, so a figure's bytes would depend on the machine's
 * cores (test_slurm compares a 1-CPU shard run with a plain run).  cairo's
 * own writer goes through libpng and zlib at its default level, which was
 * half of a figure's time; the pixels are the same (level and filter:
 * PL_PNG_* in plot_int.h). */
static int save_png(pl_figure *f, const char *path, double dpi, int wpx, int hpx, char *err, size_t errsz) {
  /* the thread's encoder when free, else a fresh one */
  cp_png_opts po = {PL_PNG_LEVEL, PL_PNG_FILTER};
  thread_bufs *b = my_bufs();
  if (b && !b->enc_busy && !b->enc) b->enc = cp_png_enc_create(&po, err, errsz);
  cp_png_enc *e = b && !b->enc_busy && b->enc ? b->enc : cp_png_enc_create(&po, err, errsz);
  if (!e) return -1;
  if (b && e == b->enc) b->enc_busy = 1;
  size_t stride = 0;
  uint8_t *rows = cp_png_enc_rows(e, wpx, hpx, &stride);
  int rc = -1;
  if (!rows) {
    cp_errf(err, errsz, "%s: out of memory for a %d x %d PNG", path, wpx, hpx);
    goto done;
  }
  rc = draw_band(f, dpi, wpx, 0, hpx, rows, stride, err, errsz);
  if (rc == 0) rc = cp_png_enc_write_rows(e, path, wpx, hpx, err, errsz);
done:
  if (b && e == b->enc) b->enc_busy = 0;
  else cp_png_enc_destroy(e);
  return rc;
}

static cairo_status_t write_cb(void *closure, const unsigned char *data, unsigned int len) {
  FILE *fp = closure;
  return fwrite(data, 1, len, fp) == len ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

/* cairo names an SVG's drawing "surface<N>" after a process-wide count of
 * the surfaces created so far, which depends on what other threads drew
 * meanwhile.  The SVG stream passes through here, each N renumbered by
 * first appearance (1, 2, ...), so the same figure gives the same bytes. */
#define SVG_IDS 16
typedef struct {
  FILE *fp;
  int m;                 /* bytes of "surface" held back (0..7) */
  unsigned long num;     /* and the digits after them */
  int ndig;
  unsigned long id[SVG_IDS];
  int nid;
  char out[4096];
  size_t nout;
  int bad;               /* a write failed */
} svg_out;

static const char svg_word[] = "surface";

static void svg_put(svg_out *o, const char *p, size_t n) {
  for (size_t i = 0; i < n; i++) {
    if (o->nout == sizeof o->out) {
      o->bad |= fwrite(o->out, 1, o->nout, o->fp) != o->nout;
      o->nout = 0;
    }
    o->out[o->nout++] = p[i];
  }
}

/* What is held back, renumbered when digits follow the word. */
static void svg_release(svg_out *o) {
  svg_put(o, svg_word, (size_t)o->m);
  if (o->ndig > 0) {
    int k = 0;
    while (k < o->nid && o->id[k] != o->num) k++;
    if (k == o->nid && o->nid < SVG_IDS) o->id[o->nid++] = o->num;
    char d[24];
    int len = snprintf(d, sizeof d, "%lu", k < SVG_IDS ? (unsigned long)k + 1 : o->num);
    svg_put(o, d, (size_t)len);
  }
  o->m = 0;
  o->num = 0;
  o->ndig = 0;
}

static cairo_status_t svg_cb(void *closure, const unsigned char *data, unsigned int len) {
  svg_out *o = closure;
  for (unsigned int i = 0; i < len; i++) {
    char c = (char)data[i];
    if (o->m == 7 && c >= '0' && c <= '9' && o->ndig < 18) {
      o->num = 10 * o->num + (unsigned long)(c - '0');
      o->ndig++;
      continue;
    }
    if (o->m < 7 && o->ndig == 0 && c == svg_word[o->m]) {
      o->m++;
      continue;
    }
    if (o->m > 0) {
      svg_release(o);
      if (c == svg_word[0]) {
        o->m = 1;
        continue;
      }
    }
    svg_put(o, &c, 1);
  }
  return o->bad ? CAIRO_STATUS_WRITE_ERROR : CAIRO_STATUS_SUCCESS;
}

/* The rest of the SVG stream to the file: 0, or -1 when a write failed. */
static int svg_end(svg_out *o) {
  if (o->m > 0) svg_release(o);
  if (o->nout > 0) o->bad |= fwrite(o->out, 1, o->nout, o->fp) != o->nout;
  o->nout = 0;
  return o->bad ? -1 : 0;
}

/* SVG or PDF: streamed into the temporary file, renamed when complete. */
static int save_vector(pl_figure *f, const char *path, pl_format fmt, char *err, size_t errsz) {
  cp_ofile of;
  cairo_surface_t *sf = NULL;
  cairo_t *cr = NULL;
  svg_out so;
  if (ofile_open(&of, path, err, errsz)) return -1;
  memset(&so, 0, sizeof so);
  so.fp = of.fp;
  if (fmt == PL_SVG) {
    sf = cairo_svg_surface_create_for_stream(svg_cb, &so, f->W, f->H);
    if (cairo_surface_status(sf) == CAIRO_STATUS_SUCCESS) cairo_svg_surface_set_document_unit(sf, CAIRO_SVG_UNIT_PT);
  } else {
    sf = cairo_pdf_surface_create_for_stream(write_cb, of.fp, f->W, f->H);
    if (cairo_surface_status(sf) == CAIRO_STATUS_SUCCESS) {
      cairo_pdf_surface_set_metadata(sf, CAIRO_PDF_METADATA_CREATOR, "cartpend");
      if (f->title) cairo_pdf_surface_set_metadata(sf, CAIRO_PDF_METADATA_TITLE, f->title);
    }
  }
  if (!(cr = context_for(sf, fmt == PL_SVG ? "svg" : "pdf", err, errsz))) goto fail;
  if (render(f, cr, VEC_COL_PT, f->exact_paths ? 0.0 : SIMP_TOL_PT, err, errsz)) goto fail;
  cairo_destroy(cr);
  cr = NULL;
  cairo_surface_finish(sf);
  cairo_status_t st = cairo_surface_status(sf);
  if (st != CAIRO_STATUS_SUCCESS) {
    cp_errf(err, errsz, "cairo_surface_finish: %s", cairo_status_to_string(st));
    goto fail;
  }
  cairo_surface_destroy(sf);
  sf = NULL;
  if (fmt == PL_SVG && svg_end(&so) != 0) {
    cp_errf(err, errsz, "write error");
    goto fail;
  }
  return ofile_commit(&of, err, errsz);
fail:
  if (cr) cairo_destroy(cr);
  if (sf) cairo_surface_destroy(sf);
  ofile_abort(&of);
  return -1;
}

/* pl_figure_save of one format. */
static int save_one(pl_figure *f, const char *path, pl_format fmt, double dpi, char *err, size_t errsz) {
  if (!f || !path) {
    cp_errf(err, errsz, "pl_figure_save: no figure or path");
    return -1;
  }
  char tmp[512];
  int rc;
  if (fmt == PL_PNG) {
    if (!(dpi >= 50.0 && dpi <= 2400.0)) {
      cp_errf(err, errsz, "%s: dpi %g is outside 50..2400", path, dpi);
      return -1;
    }
    int wpx = (int)lround(f->W / 72.0 * dpi), hpx = (int)lround(f->H / 72.0 * dpi);
    if (wpx > 32767 || hpx > 32767 || (double)wpx * hpx > MAX_PIXELS) {
      cp_errf(err, errsz, "%s: %d x %d pixels is too large (at most %.0f Mpixel, 32767 a side); "
              "lower the dpi or the size", path, wpx, hpx, MAX_PIXELS / 1e6);
      return -1;
    }
    rc = save_png(f, path, dpi, wpx, hpx, tmp, sizeof tmp);
  } else if (fmt == PL_SVG || fmt == PL_PDF) {
    rc = save_vector(f, path, fmt, tmp, sizeof tmp);
  } else {
    cp_errf(err, errsz, "%s: unknown format %d", path, (int)fmt);
    return -1;
  }
  /* the path once: pngio's and fs.h's messages may name it already */
  if (rc != 0) {
    if (strstr(tmp, path)) cp_errf(err, errsz, "%s", tmp);
    else cp_errf(err, errsz, "%s: %s", path, tmp);
  }
  return rc;
}

int pl_figure_save(pl_figure *f, const char *path, pl_format fmt, double dpi, char *err, size_t errsz) {
  return save_one(f, path, fmt, dpi, err, errsz);
}

/* ---- several formats at once ----------------------------------------------- */

struct pl_saving {
  pl_figure *f;
  cp_str path[3];
  pl_format fmt[3];
  int nf;
  double dpi;
  save_job job[2]; /* every format but the last, on copies */
  int queued;
};

static int run_format(save_job *j) {
  return save_one(j->fig, j->path, j->fmt, j->dpi, j->err, sizeof j->err);
}

pl_saving *pl_figure_save_start(pl_figure *f, unsigned formats, double dpi, const char *outbase, char *err,
                                size_t errsz) {
  static const struct {
    pl_format f;
    const char *ext;
  } fmts[3] = {{PL_PNG, "png"}, {PL_SVG, "svg"}, {PL_PDF, "pdf"}};
  if (!(formats & (PL_PNG | PL_SVG | PL_PDF))) {
    cp_errf(err, errsz, "%s: no figure format requested", outbase);
    return NULL;
  }
  pl_saving *s = calloc(1, sizeof *s);
  if (!s) {
    cp_errf(err, errsz, "%s: out of memory", outbase);
    return NULL;
  }
  s->f = f;
  s->dpi = dpi > 0 ? dpi : 300.0;
  for (int i = 0; i < 3; i++) {
    if (!(formats & (unsigned)fmts[i].f)) continue;
    if (str_addf(&s->path[s->nf], "%s.%s", outbase, fmts[i].ext)) {
      cp_errf(err, errsz, "%s: out of memory", outbase);
      for (int k = 0; k < 3; k++) str_free(&s->path[k]);
      free(s);
      return NULL;
    }
    s->fmt[s->nf++] = fmts[i].f;
  }
  pthread_once(&pool_once, pool_start);
  /* every format but the last to the helpers (on copies); the last is drawn
   * by pl_figure_save_finish on f itself: f keeps the layout of the last
   * format, as when drawn in turn */
  for (int k = 0; k + 1 < s->nf; k++) {
    save_job *j = &s->job[k];
    if (!(j->fig = layout_copy(f))) break; /* drawn in turn by finish */
    j->owner = s;
    j->run = run_format;
    j->path = s->path[k].s;
    j->fmt = s->fmt[k];
    j->dpi = s->dpi;
    if (!push_if_helpers(j, 0)) {
      layout_free(j->fig);
      j->fig = NULL;
      break;
    }
    s->queued++;
  }
  return s;
}

int pl_figure_save_finish(pl_saving *s, char *err, size_t errsz) {
  if (!s) return -1;
  int rc = 0;
  /* what no helper has started (a format) first: those hold up
   * the helpers' jobs; then the formats not queued, in order */
  pthread_mutex_lock(&pool.mu);
  help_locked(s);
  pthread_mutex_unlock(&pool.mu);
  for (int k = s->queued; k < s->nf && rc == 0; k++)
    rc = save_one(s->f, s->path[k].s, s->fmt[k], s->dpi, err, errsz);
  pthread_mutex_lock(&pool.mu);
  for (int k = 0; k < s->queued; k++) wait_locked(&s->job[k]);
  pthread_mutex_unlock(&pool.mu);
  /* the first failure in format order (the helpers' formats come first) */
  int failed = 0;
  for (int k = 0; k < s->queued; k++) {
    layout_free(s->job[k].fig);
    if (s->job[k].rc != 0 && !failed) {
      cp_errf(err, errsz, "%s", s->job[k].err);
      failed = 1;
      rc = -1;
    }
  }
  for (int k = 0; k < 3; k++) str_free(&s->path[k]);
  free(s);
  return rc;
}

int pl_figure_save_formats(pl_figure *f, unsigned formats, double dpi, const char *outbase, char *err,
                           size_t errsz) {
  pl_saving *s = pl_figure_save_start(f, formats, dpi, outbase, err, errsz);
  return s ? pl_figure_save_finish(s, err, errsz) : -1;
}
