/* pngio.c: PNG writer (row filters here, DEFLATE by libdeflate) and libpng reader. */
#include "pngio.h"

#include <errno.h>
#include <libdeflate.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"

/* ---- writer ----------------------------------------------------------------- */

struct cp_png_enc {
  cp_png_opts o;
  struct libdeflate_compressor *c;
  uint8_t *rows;          /* filtered scanlines: a filter-type byte, then 3w bytes, per row */
  size_t rows_cap;
  uint8_t *file;          /* the whole file: signature, IHDR, IDAT, IEND */
  size_t file_cap;
  uint8_t *trial;         /* CP_PNG_FILTER_ALL: one row per filter type */
  size_t trial_cap;
  size_t bytes;           /* size of the last file */
};

cp_png_enc *cp_png_enc_create(const cp_png_opts *o, char *err, size_t errsz) {
  cp_png_enc *e;
  int level = o ? o->level : 1, filter = o ? o->filter : 0;
  if (level < 0 || level > 9 || filter < 0 || filter > CP_PNG_FILTER_ALL) {
    snprintf(err, errsz, "cp_png_write_rgb: level %d (0..9) or filter %d (0..5) out of range", level, filter);
    return NULL;
  }
  if (!(e = calloc(1, sizeof *e)) || !(e->c = libdeflate_alloc_compressor(level))) {
    snprintf(err, errsz, "cp_png_enc_create: out of memory");
    free(e);
    return NULL;
  }
  e->o.level = level;
  e->o.filter = filter;
  return e;
}

void cp_png_enc_destroy(cp_png_enc *e) {
  if (!e) return;
  libdeflate_free_compressor(e->c);
  free(e->rows);
  free(e->file);
  free(e->trial);
  free(e);
}

size_t cp_png_enc_bytes(const cp_png_enc *e) { return e->bytes; }

static uint8_t paeth(int a, int b, int c) {
  int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
  return (uint8_t)(pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
}

/* Row cur (n bytes, 3 per pixel) filtered with type t (PNG spec 9.2) into
 * dst; prev is the row above (NULL for the first: zeros).  dst may be cur
 * itself: every byte is computed from the bytes to its left and above,
 * so the loops run from right to left. */
static void filter_row(int t, const uint8_t *cur, const uint8_t *prev, uint8_t *dst, size_t n) {
  enum { BPP = 3 };
  switch (t) {
    case CP_PNG_FILTER_NONE:
      if (dst != cur) memcpy(dst, cur, n);
      break;
    case CP_PNG_FILTER_SUB:
      for (size_t i = n; i-- > 0;) dst[i] = (uint8_t)(cur[i] - (i >= BPP ? cur[i - BPP] : 0));
      break;
    case CP_PNG_FILTER_UP:
      for (size_t i = n; i-- > 0;) dst[i] = (uint8_t)(cur[i] - (prev ? prev[i] : 0));
      break;
    case CP_PNG_FILTER_AVG:
      for (size_t i = n; i-- > 0;)
        dst[i] = (uint8_t)(cur[i] - (((i >= BPP ? cur[i - BPP] : 0) + (prev ? prev[i] : 0)) >> 1));
      break;
    default:
      for (size_t i = n; i-- > 0;)
        dst[i] = (uint8_t)(cur[i] - paeth(i >= BPP ? cur[i - BPP] : 0, prev ? prev[i] : 0,
                                          i >= BPP && prev ? prev[i - BPP] : 0));
      break;
  }
}

/* libpng's choice for "all filters": the type whose bytes, read as signed,
 * have the smallest sum of magnitudes (the first such type on a tie). */
static int best_filter(cp_png_enc *e, const uint8_t *cur, const uint8_t *prev, size_t n) {
  int best = 0;
  unsigned long best_sum = 0;
  for (int t = CP_PNG_FILTER_NONE; t <= CP_PNG_FILTER_PAETH; t++) {
    uint8_t *d = e->trial + (size_t)t * n;
    unsigned long sum = 0;
    filter_row(t, cur, prev, d, n);
    for (size_t i = 0; i < n; i++) sum += d[i] < 128 ? d[i] : 256u - d[i];
    if (t == 0 || sum < best_sum) best = t, best_sum = sum;
  }
  return best;
}

static void put32(uint8_t *p, uint32_t v) {
  p[0] = (uint8_t)(v >> 24), p[1] = (uint8_t)(v >> 16), p[2] = (uint8_t)(v >> 8), p[3] = (uint8_t)v;
}

/* chunk at p: length, type and data (len bytes, already in place at p + 8), then CRC over type and data */
static size_t close_chunk(uint8_t *p, const char *type, size_t len) {
  put32(p, (uint32_t)len);
  memcpy(p + 4, type, 4);
  put32(p + 8 + len, (uint32_t)libdeflate_crc32(0, p + 4, len + 4));
  return 12 + len;
}

uint8_t *cp_png_enc_rows(cp_png_enc *e, int w, int h, size_t *stride) {
  size_t st = (size_t)w * 3 + 1;
  if (w <= 0 || h <= 0 || buf_grow((void **)&e->rows, &e->rows_cap, st * (size_t)h, 1) != 0) return NULL;
  *stride = st;
  return e->rows + 1;
}

int cp_png_enc_write_rows(cp_png_enc *e, const char *path, int w, int h, char *err, size_t errsz) {
  static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  size_t stride, nrows, bound, at, z;
  uint8_t *ihdr;
  if (w <= 0 || h <= 0 || !e->rows || e->rows_cap < ((size_t)w * 3 + 1) * (size_t)h) {
    snprintf(err, errsz, "cp_png_write_rgb: %s: bad image %dx%d", path, w, h);
    return -1;
  }
  stride = (size_t)w * 3;
  nrows = (stride + 1) * (size_t)h;
  bound = libdeflate_zlib_compress_bound(e->c, nrows);
  if (buf_grow((void **)&e->file, &e->file_cap, 8 + 25 + 12 + bound + 12, 1) != 0 ||
      (e->o.filter == CP_PNG_FILTER_ALL && buf_grow((void **)&e->trial, &e->trial_cap, 5 * stride, 1) != 0)) {
    snprintf(err, errsz, "cp_png_write_rgb: %s: out of memory for a %dx%d picture", path, w, h);
    return -1;
  }
  /* in place, last row first: the row above is still unfiltered */
  for (int y = h; y-- > 0;) {
    uint8_t *d = e->rows + (size_t)y * (stride + 1);
    const uint8_t *prev = y ? d - stride : NULL;
    int t = e->o.filter;
    if (t == CP_PNG_FILTER_ALL) {
      t = best_filter(e, d + 1, prev, stride);
      memcpy(d + 1, e->trial + (size_t)t * stride, stride);
    } else {
      filter_row(t, d + 1, prev, d + 1, stride);
    }
    d[0] = (uint8_t)t;
  }
  /* signature; IHDR: size, 8-bit RGB, deflate, adaptive filtering, no interlace */
  memcpy(e->file, sig, 8);
  ihdr = e->file + 8;
  put32(ihdr + 8, (uint32_t)w);
  put32(ihdr + 12, (uint32_t)h);
  memcpy(ihdr + 16, "\x08\x02\x00\x00\x00", 5);
  at = 8 + close_chunk(ihdr, "IHDR", 13);
  z = libdeflate_zlib_compress(e->c, e->rows, nrows, e->file + at + 8, bound);
  if (z == 0 || z > 0x7fffffffu) {
    snprintf(err, errsz, "libdeflate_zlib_compress: %s: %zu bytes do not fit the bound %zu", path, nrows, bound);
    return -1;
  }
  at += close_chunk(e->file + at, "IDAT", z);
  at += close_chunk(e->file + at, "IEND", 0);
  if (fs_write_atomic(path, e->file, at, err, errsz) != 0) return -1;
  e->bytes = at;
  return 0;
}

int cp_png_enc_write(cp_png_enc *e, const char *path, const uint8_t *rgb, int w, int h, char *err, size_t errsz) {
  size_t stride;
  uint8_t *rows;
  if (w <= 0 || h <= 0 || !rgb) {
    snprintf(err, errsz, "cp_png_write_rgb: %s: bad image %dx%d", path, w, h);
    return -1;
  }
  if (!(rows = cp_png_enc_rows(e, w, h, &stride))) {
    snprintf(err, errsz, "cp_png_write_rgb: %s: out of memory for a %dx%d picture", path, w, h);
    return -1;
  }
  for (int y = 0; y < h; y++) memcpy(rows + (size_t)y * stride, rgb + (size_t)y * (size_t)w * 3, (size_t)w * 3);
  return cp_png_enc_write_rows(e, path, w, h, err, errsz);
}

int cp_png_write_rgb(const char *path, const uint8_t *rgb, int w, int h, const cp_png_opts *o, char *err,
                     size_t errsz) {
  cp_png_enc *e = cp_png_enc_create(o, err, errsz);
  int rc;
  if (!e) return -1;
  rc = cp_png_enc_write(e, path, rgb, w, h, err, errsz);
  cp_png_enc_destroy(e);
  return rc;
}

/* ---- reader ----------------------------------------------------------------- */

/* libpng reports through these; the message is kept for err */
typedef struct {
  char msg[256];
} png_errbuf;

static void on_error(png_structp png, png_const_charp msg) {
  png_errbuf *e = png_get_error_ptr(png);
  snprintf(e->msg, sizeof e->msg, "%s", msg);
  png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg) {
  (void)png;
  (void)msg;
}

int cp_png_read_rgb(const char *path, uint8_t **rgb, int *w, int *h, char *err, size_t errsz) {
  png_errbuf e = {""};
  png_structp png = NULL;
  png_infop info = NULL;
  FILE *volatile fp = NULL;
  uint8_t *volatile buf = NULL;
  png_bytep *volatile rows = NULL;
  png_uint_32 pw, ph;
  int depth, ctype;
  *rgb = NULL;
  fp = fopen(path, "rb");
  if (!fp) {
    snprintf(err, errsz, "fopen: %s: %s", path, strerror(errno));
    return -1;
  }
  png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &e, on_error, on_warning);
  if (!png || !(info = png_create_info_struct(png))) {
    snprintf(err, errsz, "png_create_read_struct: %s: out of memory", path);
    goto fail;
  }
  if (setjmp(png_jmpbuf(png))) {
    snprintf(err, errsz, "libpng: %s: %s", path, e.msg);
    goto fail;
  }
  png_init_io(png, fp);
  png_read_info(png, info);
  png_get_IHDR(png, info, &pw, &ph, &depth, &ctype, NULL, NULL, NULL);
  if (depth != 8 || ctype != PNG_COLOR_TYPE_RGB) {
    snprintf(err, errsz, "%s: not 8-bit RGB (depth %d, colour type %d)", path, depth, ctype);
    goto fail;
  }
  buf = malloc((size_t)pw * ph * 3);
  rows = malloc(ph * sizeof *rows);
  if (!buf || !rows) {
    snprintf(err, errsz, "cp_png_read_rgb: %s: out of memory", path);
    goto fail;
  }
  for (png_uint_32 y = 0; y < ph; y++) rows[y] = buf + (size_t)y * pw * 3;
  png_read_image(png, rows);
  png_read_end(png, NULL);
  png_destroy_read_struct(&png, &info, NULL);
  free(rows);
  fclose(fp);
  *rgb = buf;
  *w = (int)pw;
  *h = (int)ph;
  return 0;
fail:
  if (png) png_destroy_read_struct(&png, info ? &info : NULL, NULL);
  free(rows);
  free(buf);
  fclose(fp);
  return -1;
}
