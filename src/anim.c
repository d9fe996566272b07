/* anim.c: frame sequences: render on this thread, encode in workers.
 *
 * Reproducibility: the same frames give byte-identical PNG files.  llvmpipe
 * rasterises in tiles, each tile drawn by one thread in submission order
 * and the shading per pixel does not depend on which thread ran it, so the
 * pixels do not depend on LP_NUM_THREADS: test_anim checks that the default
 * (drawing on the render thread, glctx.c) and LP_NUM_THREADS=2 give the
 * same bytes (only the same Mesa/LLVM build and CPU features: llvmpipe's code is
 * generated for the host's SIMD width, so another machine may differ in the
 * last bit).  The CPU anti-aliasing uses integer luma and a fixed float
 * sequence, the overlay unhinted text, and libpng writes no time stamps. */
#include "anim.h"

#include <cairo.h>
#include <errno.h>
#include <limits.h>
#include <pango/pangocairo.h>
#include <math.h>
#include <pthread.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include "buf.h"
#include "cores.h"
#include "fs.h"
#include "log.h"
#include "pngio.h"

extern char **environ;

/* PNG size as a fraction of the raw RGB size, for the disk estimate: these
 * illustrations (flat background, few colours) come to 3-6 % at zlib level 1
 * without filtering; 10 % leaves a margin. */
#define PNG_RATIO_EST 0.10

long anim_frame_count(const cp_anim_opts *o, double t_min, double t_max, char *err, size_t errsz) {
  const char *u = o->time_in_tau ? "" : " s";
  double span, n;
  if (!(o->fps > 0) || !isfinite(o->fps)) {
    snprintf(err, errsz, "animation: fps must be > 0 (got %g)", o->fps);
    return -1;
  }
  if (!isfinite(o->t_start) || !isfinite(o->t_end) || o->t_end < o->t_start) {
    snprintf(err, errsz, "animation: window [%g, %g]%s is empty or reversed", o->t_start, o->t_end, u);
    return -1;
  }
  /* a little tolerance: the simulation may stop a rounding error short */
  {
    double tol = 1e-9 * fmax(1.0, fabs(t_max - t_min));
    if (o->t_start < t_min - tol || o->t_end > t_max + tol) {
      snprintf(err, errsz, "animation: window [%g, %g]%s outside the simulated range [%g, %g]%s", o->t_start,
               o->t_end, u, t_min, t_max, u);
      return -1;
    }
  }
  span = o->t_end - o->t_start;
  n = floor(span * o->fps + 1e-9) + 1;
  if (n > (double)CP_ANIM_HARD_MAX) {
    snprintf(err, errsz, "animation: %.0f frames (window %g%s at %g fps) exceed the hard limit %ld", n, span, u,
             o->fps, CP_ANIM_HARD_MAX);
    return -1;
  }
  return (long)n;
}

double anim_frame_time(const cp_anim_opts *o, long i) { return o->t_start + (double)i / o->fps; }

/* picture size and PNG options: what a still needs too */
static int check_picture(const cp_anim_opts *o, char *err, size_t errsz) {
  if (render_check_size(o->width, o->height, err, errsz) != 0) return -1;
  if (o->png_level < 0 || o->png_level > 9 || o->png_filter < 0 || o->png_filter > CP_PNG_FILTER_ALL) {
    snprintf(err, errsz, "animation: png level %d (0..9) or filter %d (0..5) out of range", o->png_level,
             o->png_filter);
    return -1;
  }
  return 0;
}

int anim_check(const cp_anim_opts *o, long n, const char *outdir, char *err, size_t errsz) {
  double raw = (double)o->width * (double)o->height * 3, est;
  struct statvfs vfs;
  if (check_picture(o, err, errsz) != 0) return -1;
  if (!(o->fps > 0) || !isfinite(o->fps)) {
    snprintf(err, errsz, "animation: fps must be > 0 (got %g)", o->fps);
    return -1;
  }
  if (n < 1 || n > CP_ANIM_HARD_MAX) {
    snprintf(err, errsz, "animation: frame count %ld outside 1..%ld", n, CP_ANIM_HARD_MAX);
    return -1;
  }
  est = raw * PNG_RATIO_EST * (double)n;
  if (!o->force && o->max_frames > 0 && n > o->max_frames) {
    snprintf(err, errsz,
             "animation: %ld frames of %dx%d (about %.1f GB of PNG) exceed max_frames = %ld; "
             "shorten the window, lower fps, or set force",
             n, o->width, o->height, est / 1e9, o->max_frames);
    return -1;
  }
  /* free space where the frames go (the nearest existing parent directory) */
  char *probe = strdup(outdir);
  if (!probe) {
    snprintf(err, errsz, "animation: out of memory");
    return -1;
  }
  int rc = 0;
  while (statvfs(probe, &vfs) != 0) {
    char *slash = strrchr(probe, '/');
    if (!slash || slash == probe) {
      /* probe has room for "/" or ".": it held at least one character */
      strcpy(probe, slash == probe ? "/" : ".");
      if (statvfs(probe, &vfs) != 0) {
        snprintf(err, errsz, "statvfs: %s: %s", probe, strerror(errno));
        rc = -1;
      }
      break;
    }
    *slash = '\0';
  }
  if (rc == 0 && !o->force && est > 0.9 * (double)vfs.f_bavail * (double)vfs.f_frsize) {
    snprintf(err, errsz, "animation: %ld frames need about %.2f GB but %s has %.2f GB free; set force to try anyway",
             n, est / 1e9, probe, (double)vfs.f_bavail * (double)vfs.f_frsize / 1e9);
    rc = -1;
  }
  free(probe);
  return rc;
}

/* ---- the pipeline ---------------------------------------------------------- */

typedef struct {
  cp_raw raw;       /* read-back, w*h*CP_RAW_BPP, and the renderer's note of it */
  long index;       /* frame number, 0-based */
} slot;

typedef struct {
  const cp_anim_opts *o;
  const cp_frame *frames;
  const char *outdir;
  size_t npix;            /* w*h */
  pthread_mutex_t mu;
  pthread_cond_t cv;      /* any change: slot freed, slot ready, done, error */
  slot *slots;
  int nslots;
  int *freelist, nfree;   /* stack of free slot numbers */
  int *ready, nready, rhead; /* FIFO ring of filled slot numbers */
  int done;               /* producer finished (or gave up) */
  int failed;             /* first error recorded in err */
  char err[1200];
  unsigned char *written; /* written[i]: frame i's file is in place */
  long completed;
  double post_s, encode_s, bytes;
} pipeline;

typedef struct {
  pipeline *p;
  pthread_t tid;
  int started;
} worker;

static void fail_locked(pipeline *p, const char *msg) {
  if (!p->failed) {
    p->failed = 1;
    snprintf(p->err, sizeof p->err, "%s", msg);
  }
  pthread_cond_broadcast(&p->cv);
}

int anim_frame_name(char *out, size_t n, long i) {
  int k;
  if (i < 0 || i >= CP_ANIM_HARD_MAX) return -1;
  k = snprintf(out, n, ANIM_FRAME_PATTERN, (int)(i + 1));
  return k < 0 || (size_t)k >= n ? -1 : 0;
}

/* dir/<frame i's name> into out; -1 for a bad index or out of memory */
static int frame_path(cp_str *out, const char *dir, long i) {
  char name[32]; /* "frame_" + at most 8 digits + ".png" */
  if (anim_frame_name(name, sizeof name, i) != 0) return -1;
  return str_path(out, dir, name);
}

/* One encoder: post-processing state, PNG writer and its scanlines. */
typedef struct {
  cp_post *post;
  cp_png_enc *enc;
  uint8_t *out;           /* the frame is post-processed straight into the PNG scanlines */
  size_t stride;
  cp_str path;
  char err[1024];
} encoder;

static void encoder_free(encoder *e) {
  render_post_destroy(e->post);
  cp_png_enc_destroy(e->enc);
  str_free(&e->path);
  memset(e, 0, sizeof *e);
}

/* 0, or -1 with the pipeline failed */
static int encoder_init(encoder *e, pipeline *p) {
  cp_png_opts po = {p->o->png_level, p->o->png_filter};
  memset(e, 0, sizeof *e);
  e->post = render_post_create(p->o, e->err, sizeof e->err);
  e->enc = e->post ? cp_png_enc_create(&po, e->err, sizeof e->err) : NULL;
  e->out = e->enc ? cp_png_enc_rows(e->enc, p->o->width, p->o->height, &e->stride) : NULL;
  if (e->out) return 0;
  pthread_mutex_lock(&p->mu);
  fail_locked(p, e->post && e->enc ? "animation: out of memory for an encoder buffer" : e->err);
  pthread_mutex_unlock(&p->mu);
  encoder_free(e);
  return -1;
}

/* the oldest filled slot, taken off the queue (lock held; nready > 0) */
static int take_ready_locked(pipeline *p) {
  int s = p->ready[p->rhead];
  p->rhead = (p->rhead + 1) % p->nslots;
  p->nready--;
  return s;
}

/* Post-process and write the frame in slot s, handing the slot back as
 * soon as it has been read.  0, or -1 with the pipeline failed. */
static int encode_slot(pipeline *p, encoder *e, int s) {
  long i = p->slots[s].index;
  double t0 = cp_now(), t1, t2;
  int rc = render_post_apply(e->post, &p->frames[i], &p->slots[s].raw, e->out, e->stride, e->err, sizeof e->err);
  t1 = cp_now();
  pthread_mutex_lock(&p->mu);
  p->freelist[p->nfree++] = s;
  pthread_cond_broadcast(&p->cv);
  pthread_mutex_unlock(&p->mu);
  if (rc == 0 && frame_path(&e->path, p->outdir, i) != 0) {
    snprintf(e->err, sizeof e->err, "animation: out of memory for a frame path in %s", p->outdir);
    rc = -1;
  }
  if (rc == 0) rc = cp_png_enc_write_rows(e->enc, e->path.s, p->o->width, p->o->height, e->err, sizeof e->err);
  t2 = cp_now();
  pthread_mutex_lock(&p->mu);
  if (rc != 0) {
    fail_locked(p, e->err);
  } else {
    p->written[i] = 1;
    p->completed++;
    p->post_s += t1 - t0;
    p->encode_s += t2 - t1;
    p->bytes += (double)cp_png_enc_bytes(e->enc);
    pthread_cond_broadcast(&p->cv);
  }
  pthread_mutex_unlock(&p->mu);
  return rc;
}

static void *worker_main(void *arg) {
  pipeline *p = arg;
  encoder e;
  if (encoder_init(&e, p) != 0) return NULL;
  for (;;) {
    int s;
    pthread_mutex_lock(&p->mu);
    while (!p->nready && !p->done && !p->failed) pthread_cond_wait(&p->cv, &p->mu);
    if (p->failed || !p->nready) {
      pthread_mutex_unlock(&p->mu);
      break;
    }
    s = take_ready_locked(p);
    pthread_mutex_unlock(&p->mu);
    if (encode_slot(p, &e, s) != 0) break;
  }
  encoder_free(&e);
  return NULL;
}

/* Encoder threads: one per core of the run's budget (cores.h: -j N, else
 * the online CPUs) but the render thread's (at least 1, at most 8), or
 * $CARTPEND_ENCODERS.  The render thread rasterises itself
 * (glctx.c) and, whenever no buffer is free, encodes a frame too: so 2
 * cores run 2 threads, both busy, without the time slicing (and the cache
 * refills) of a third. */
static int encoder_count(void) {
  const char *e = getenv("CARTPEND_ENCODERS");
  long n = e && e[0] ? strtol(e, NULL, 10) : cores_total() - 1;
  if (n < 1) n = 1;
  if (n > 8) n = 8;
  return (int)n;
}

static void progress(long done, long total, double t0, int final) {
  double el = cp_now() - t0, fps = el > 0 ? (double)done / el : 0;
  double eta = fps > 0 ? (double)(total - done) / fps : 0;
  fprintf(stderr, "\rrender: frame %ld/%ld  %.1f frames/s  ETA %.0f s   %s", done, total, fps, eta,
          final ? "\n" : "");
  fflush(stderr);
}

int anim_write_frames(const cp_anim_opts *o, const cp_scene *s, const cp_frame *frames, long n,
                      const char *outdir, cp_anim_stats *stats, char *err, size_t errsz) {
  pipeline p;
  encoder helper;         /* the render thread's, made when first needed */
  worker *w = NULL;
  cp_render *r = NULL;
  int nw = encoder_count(), rc = -1, tty = isatty(2);
  double t0 = cp_now(), last_progress = 0, draw_s = 0, read_s = 0;
  long produced = 0;
  char backend[16] = "";
  if (stats) memset(stats, 0, sizeof *stats);
  if (!frames && n > 0) {
    snprintf(err, errsz, "animation: no frame states given");
    return -1;
  }
  if (anim_check(o, n, outdir, err, errsz) != 0) return -1;
  if (fs_mkdirs(outdir, err, errsz) != 0) return -1;
  memset(&p, 0, sizeof p);
  memset(&helper, 0, sizeof helper);
  p.o = o;
  p.frames = frames;
  p.outdir = outdir;
  p.npix = (size_t)o->width * (size_t)o->height;
  p.nslots = nw + 2;
  pthread_mutex_init(&p.mu, NULL);
  pthread_cond_init(&p.cv, NULL);
  p.slots = calloc((size_t)p.nslots, sizeof *p.slots);
  p.freelist = calloc((size_t)p.nslots, sizeof *p.freelist);
  p.ready = calloc((size_t)p.nslots, sizeof *p.ready);
  p.written = calloc((size_t)n, 1);
  w = calloc((size_t)nw, sizeof *w);
  if (!p.slots || !p.freelist || !p.ready || !p.written || !w) {
    snprintf(err, errsz, "animation: out of memory");
    goto cleanup;
  }
  for (int i = 0; i < p.nslots; i++) {
    if (!(p.slots[i].raw.rgba = malloc(p.npix * CP_RAW_BPP))) {
      snprintf(err, errsz, "animation: out of memory for %d frame buffers", p.nslots);
      goto cleanup;
    }
    p.freelist[p.nfree++] = i;
  }
  if (!(r = render_create(NULL, o, s, err, errsz))) goto cleanup;
  snprintf(backend, sizeof backend, "%s", render_backend(r));
  for (int i = 0; i < nw; i++) {
    w[i].p = &p;
    if (pthread_create(&w[i].tid, NULL, worker_main, &p) != 0) {
      pthread_mutex_lock(&p.mu);
      fail_locked(&p, "pthread_create: cannot start an encoder thread");
      pthread_mutex_unlock(&p.mu);
      break;
    }
    w[i].started = 1;
  }
  /* produce: draw each frame into a free slot and queue it */
  for (long i = 0; i < n; i++) {
    int sl;
    char rerr[1024];
    pthread_mutex_lock(&p.mu);
    while (!p.nfree && !p.failed) {
      /* no buffer to draw into: encode the oldest drawn frame meanwhile */
      if (p.nready) {
        int s2 = take_ready_locked(&p);
        pthread_mutex_unlock(&p.mu);
        /* either failing fails the pipeline, which ends this loop */
        if (helper.out || encoder_init(&helper, &p) == 0) encode_slot(&p, &helper, s2);
        pthread_mutex_lock(&p.mu);
        continue;
      }
      pthread_cond_wait(&p.cv, &p.mu);
    }
    if (p.failed) {
      pthread_mutex_unlock(&p.mu);
      break;
    }
    sl = p.freelist[--p.nfree];
    pthread_mutex_unlock(&p.mu);
    if (render_frame_raw(r, &frames[i], &p.slots[sl].raw, rerr, sizeof rerr) != 0) {
      char msg[1100];
      snprintf(msg, sizeof msg, "frame %ld: %.1000s", i + 1, rerr);
      pthread_mutex_lock(&p.mu);
      fail_locked(&p, msg);
      pthread_mutex_unlock(&p.mu);
      break;
    }
    {
      cp_render_times t = render_last_times(r);
      draw_s += t.draw_s;
      read_s += t.readback_s;
    }
    p.slots[sl].index = i;
    pthread_mutex_lock(&p.mu);
    p.ready[(p.rhead + p.nready) % p.nslots] = sl;
    p.nready++;
    pthread_cond_broadcast(&p.cv);
    produced = p.completed;
    pthread_mutex_unlock(&p.mu);
    if (tty && cp_now() - last_progress > 0.25) {
      progress(produced, n, t0, 0);
      last_progress = cp_now();
    }
  }
  pthread_mutex_lock(&p.mu);
  p.done = 1;
  pthread_cond_broadcast(&p.cv);
  pthread_mutex_unlock(&p.mu);
  for (int i = 0; i < nw; i++)
    if (w[i].started) pthread_join(w[i].tid, NULL);
  if (p.failed) {
    snprintf(err, errsz, "%s", p.err);
    goto cleanup;
  }
  if (tty) progress(p.completed, n, t0, 1);
  /* frames of an earlier, longer run would be mistaken for this one's */
  {
    cp_str path = {0};
    long stale = 0;
    for (long i = n; frame_path(&path, outdir, i) == 0 && fs_exists(path.s); i++) {
      if (unlink(path.s) != 0) break;
      stale++;
    }
    str_free(&path);
    if (stale) log_info("render", "removed %ld stale frames numbered past %ld in %s", stale, n, outdir);
  }
  rc = 0;
  {
    double wall = cp_now() - t0;
    log_info("render", "%ld frames %dx%d in %.2f s (%.1f frames/s, %s, %d encoders), %.1f MB in %s", n, o->width,
             o->height, wall, wall > 0 ? (double)n / wall : 0, backend, nw, p.bytes / 1e6, outdir);
    if (stats) {
      stats->frames = n;
      stats->workers = nw;
      stats->wall_s = wall;
      stats->fps = wall > 0 ? (double)n / wall : 0;
      stats->draw_s = draw_s;
      stats->readback_s = read_s;
      stats->post_s = p.post_s;
      stats->encode_s = p.encode_s;
      stats->bytes = p.bytes;
      snprintf(stats->backend, sizeof stats->backend, "%s", backend);
    }
  }
cleanup:
  /* on failure: no frame of this run stays behind */
  if (rc != 0 && p.written) {
    cp_str path = {0};
    long removed = 0;
    for (long i = 0; i < n; i++)
      if (p.written[i] && frame_path(&path, outdir, i) == 0 && unlink(path.s) == 0) removed++;
    str_free(&path);
    if (removed) log_warn("render", "removed the %ld frames written before the failure", removed);
  }
  render_destroy(r);
  encoder_free(&helper);
  if (p.slots)
    for (int i = 0; i < p.nslots; i++) free(p.slots[i].raw.rgba);
  free(p.slots);
  free(p.freelist);
  free(p.ready);
  free(p.written);
  free(w);
  pthread_cond_destroy(&p.cv);
  pthread_mutex_destroy(&p.mu);
  return rc;
}

int anim_write_still(const cp_anim_opts *o, const cp_scene *s, const cp_frame *f, const char *path, char *err,
                     size_t errsz) {
  cp_render *r;
  uint8_t *rgb;
  cp_png_opts po = {o->png_level, o->png_filter};
  int rc = -1;
  if (check_picture(o, err, errsz) != 0) return -1;
  if (!(r = render_create(NULL, o, s, err, errsz))) return -1;
  rgb = malloc((size_t)o->width * (size_t)o->height * 3);
  if (!rgb)
    snprintf(err, errsz, "still: out of memory");
  else if (render_frame(r, f, rgb, err, errsz) == 0 && cp_png_write_rgb(path, rgb, o->width, o->height, &po, err, errsz) == 0)
    rc = 0;
  free(rgb);
  render_destroy(r);
  if (rc == 0) log_info("render", "still %dx%d -> %s", o->width, o->height, path);
  return rc;
}

/* One label with a white halo, centred on (x, y) pixels. */
static void draw_label(cairo_t *cr, PangoLayout *lay, const char *markup, double x, double y) {
  int w, h;
  pango_layout_set_markup(lay, markup, -1);
  pango_layout_get_pixel_size(lay, &w, &h);
  cairo_move_to(cr, x - 0.5 * w, y - 0.5 * h);
  pango_cairo_layout_path(cr, lay);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_set_line_width(cr, 0.35 * (double)h / 4.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_stroke(cr);
  cairo_move_to(cr, x - 0.5 * w, y - 0.5 * h);
  cairo_set_source_rgb(cr, 0.08, 0.08, 0.10);
  pango_cairo_show_layout(cr, lay);
}

int anim_write_labelled_still(const cp_anim_opts *o, const cp_scene *s, const cp_frame *f, const char *path,
                              char *err, size_t errsz) {
  cp_anim_opts q = *o;
  q.overlay = 0;
  cp_render *r;
  cp_png_opts po = {q.png_level, q.png_filter};
  int rc = -1, W = q.width, H = q.height;
  if (check_picture(&q, err, errsz) != 0) return -1;
  if (!(r = render_create(NULL, &q, s, err, errsz))) return -1;
  uint8_t *rgb = malloc((size_t)W * (size_t)H * 3);
  cairo_surface_t *cs = NULL;
  cairo_t *cr = NULL;
  PangoLayout *lay = NULL;
  if (!rgb) {
    snprintf(err, errsz, "still: out of memory");
    goto done;
  }
  if (render_frame(r, f, rgb, err, errsz) != 0) goto done;
  /* the frame into a cairo surface (xRGB), labels drawn, and back */
  cs = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
  if (cairo_surface_status(cs) != CAIRO_STATUS_SUCCESS) {
    snprintf(err, errsz, "cairo_image_surface_create: %s", cairo_status_to_string(cairo_surface_status(cs)));
    goto done;
  }
  int stride = cairo_image_surface_get_stride(cs);
  unsigned char *px = cairo_image_surface_get_data(cs);
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      const uint8_t *p = rgb + 3 * ((size_t)y * (size_t)W + (size_t)x);
      uint32_t v = (uint32_t)p[0] << 16 | (uint32_t)p[1] << 8 | p[2];
      memcpy(px + (size_t)y * (size_t)stride + 4 * (size_t)x, &v, 4);
    }
  cairo_surface_mark_dirty(cs);
  cr = cairo_create(cs);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    snprintf(err, errsz, "cairo_create: %s", cairo_status_to_string(cairo_status(cr)));
    goto done;
  }
  lay = pango_cairo_create_layout(cr);
  PangoFontDescription *fd = pango_font_description_from_string("DejaVu Sans");
  pango_font_description_set_absolute_size(fd, (double)H / 26.0 * PANGO_SCALE);
  pango_layout_set_font_description(lay, fd);
  pango_font_description_free(fd);

  /* anchor points in the scene (m), projected with the renderer's camera */
  double xs = s->x_scale * f->X_m, cw = s->cart_w_m, ch = s->cart_h_m, l = s->l_m;
  double c[3], h[3], e[3], mid[3], sp[3], dp[3], px2[2], a[2], b[2];
  render_cart_center(r, f->X_m, c);
  render_hinge_pos(r, f->X_m, h);
  for (int i = 0; i < 3; i++) e[i] = h[i];
  e[0] += l * sin(f->theta);
  e[1] -= l * cos(f->theta);
  for (int i = 0; i < 3; i++) mid[i] = 0.5 * (h[i] + e[i]);
  double xwall = -0.5 * cw - s->spring_rest_m, xleft = xs - 0.5 * cw;
  sp[0] = 0.5 * (xwall + xleft), sp[1] = c[1] + 0.45 * ch, sp[2] = c[2];
  dp[0] = sp[0], dp[1] = c[1] - 0.05 * ch, dp[2] = c[2];
  double u = (double)H / 22.0; /* label offset, pixels */
  render_project(r, c, px2);
  draw_label(cr, lay, "<i>M</i>", px2[0], px2[1] - 2.2 * u);
  render_project(r, sp, px2);
  draw_label(cr, lay, "<i>k</i>", px2[0], px2[1] - 1.2 * u);
  render_project(r, dp, px2);
  draw_label(cr, lay, "<i>b</i>₁", px2[0], px2[1] + 1.1 * u);
  render_project(r, h, a);
  draw_label(cr, lay, "<i>b</i>₂", a[0] + 1.3 * u, a[1] - 0.6 * u);
  render_project(r, mid, px2);
  double side = sin(f->theta) >= 0 ? 1.0 : -1.0; /* outside the angle theta */
  draw_label(cr, lay, "<i>m</i>, <i>l</i>", px2[0] + side * 1.9 * u, px2[1]);
  render_project(r, e, b);
  /* theta between the vertical through the hinge and the link */
  double r_arc = 2.6 * u, down = M_PI / 2, ang = atan2(b[1] - a[1], b[0] - a[0]);
  cairo_set_source_rgb(cr, 0.08, 0.08, 0.10);
  cairo_set_line_width(cr, (double)H / 500.0 + 0.5);
  cairo_move_to(cr, a[0], a[1]);
  cairo_line_to(cr, a[0], a[1] + 1.35 * r_arc);
  cairo_stroke(cr);
  if (ang < down)
    cairo_arc(cr, a[0], a[1], r_arc, ang, down);
  else
    cairo_arc(cr, a[0], a[1], r_arc, down, ang);
  cairo_stroke(cr);
  double am = 0.5 * (ang + down);
  draw_label(cr, lay, "<i>θ</i>", a[0] + 1.45 * r_arc * cos(am), a[1] + 1.45 * r_arc * sin(am));
  if (f->force_max_N > 0) {
    double dir = f->force_N >= 0 ? 1.0 : -1.0;
    draw_label(cr, lay, "<i>F</i>(<i>t</i>)", b[0] + dir * 3.2 * u, b[1] + 1.1 * u);
  }
  cairo_surface_flush(cs);
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    snprintf(err, errsz, "cairo: %s", cairo_status_to_string(cairo_status(cr)));
    goto done;
  }
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      uint32_t v;
      memcpy(&v, px + (size_t)y * (size_t)stride + 4 * (size_t)x, 4);
      uint8_t *p = rgb + 3 * ((size_t)y * (size_t)W + (size_t)x);
      p[0] = (uint8_t)(v >> 16), p[1] = (uint8_t)(v >> 8), p[2] = (uint8_t)v;
    }
  if (cp_png_write_rgb(path, rgb, W, H, &po, err, errsz) != 0) goto done;
  rc = 0;
  log_info("render", "labelled still %dx%d -> %s", W, H, path);
done:
  if (lay) g_object_unref(lay);
  if (cr) cairo_destroy(cr);
  if (cs) cairo_surface_destroy(cs);
  free(rgb);
  render_destroy(r);
  return rc;
}

/* ffmpeg on PATH? (searched by hand so that "not installed" is told apart
 * from "failed") */
static int have_program(const char *name) {
  const char *path = getenv("PATH");
  cp_str buf = {0};
  int found = 0;
  while (!found && path && *path) {
    const char *c = strchr(path, ':');
    size_t len = c ? (size_t)(c - path) : strlen(path);
    str_clear(&buf);
    if (len > 0 && len <= INT_MAX && str_addf(&buf, "%.*s/%s", (int)len, path, name) == 0)
      found = access(buf.s, X_OK) == 0;
    path = c ? c + 1 : NULL;
  }
  str_free(&buf);
  return found;
}

int anim_make_video(const char *outdir, double fps, const char *path, char *err, size_t errsz) {
  char rate[32];
  const char *slash = strrchr(path, '/');
  pid_t pid;
  int status = 0, e, rc = -1;
  if (!have_program("ffmpeg")) {
    snprintf(err, errsz, "ffmpeg is not installed: no video made (the PNG frames are in %s)", outdir);
    return 1;
  }
  cp_str pat = {0}, tmps = {0};
  if (!(fps > 0)) {
    snprintf(err, errsz, "video: bad fps %g", fps);
    return -1;
  }
  /* the frames, and a temporary sibling renamed when ffmpeg succeeds */
  if (str_path(&pat, outdir, ANIM_FRAME_PATTERN) != 0 ||
      (slash ? str_addf(&tmps, "%.*s/.%s.tmp.%ld.mp4", (int)(slash - path), path, slash + 1, (long)getpid())
             : str_addf(&tmps, ".%s.tmp.%ld.mp4", path, (long)getpid())) != 0) {
    snprintf(err, errsz, "video: out of memory");
    goto done;
  }
  snprintf(rate, sizeof rate, "%.6g", fps);
  {
    char *argv[] = {"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", rate, "-i", pat.s,
                    "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18", "-f", "mp4", tmps.s, NULL};
    e = posix_spawnp(&pid, "ffmpeg", NULL, NULL, argv, environ);
  }
  if (e != 0) {
    snprintf(err, errsz, "posix_spawnp(ffmpeg): %s", strerror(e));
    goto done;
  }
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    unlink(tmps.s);
    snprintf(err, errsz, "ffmpeg failed (status %d) encoding %s", status, pat.s);
    goto done;
  }
  if (rename(tmps.s, path) != 0) {
    snprintf(err, errsz, "rename %s -> %s: %s", tmps.s, path, strerror(errno));
    unlink(tmps.s);
    goto done;
  }
  log_info("render", "video %s (%g frames/s)", path, fps);
  rc = 0;
done:
  str_free(&pat);
  str_free(&tmps);
  return rc;
}
