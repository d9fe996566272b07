/* pngio.c: libpng writer and reader; every libpng error lands in err. */
#include "pngio.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fs.h"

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

int cp_png_write_rgb(const char *path, const uint8_t *rgb, int w, int h, const cp_png_opts *o, char *err,
                  size_t errsz) {
  static const int filters[] = {PNG_FILTER_NONE, PNG_FILTER_SUB, PNG_FILTER_UP, PNG_FILTER_AVG,
                                PNG_FILTER_PAETH, PNG_ALL_FILTERS};
  cp_ofile of;
  png_errbuf e = {""};
  png_structp png = NULL;
  png_infop info = NULL;
  png_bytep *volatile rows = NULL;
  int level = o ? o->level : 1, filter = o ? o->filter : 0;
  if (w <= 0 || h <= 0 || !rgb) {
    snprintf(err, errsz, "cp_png_write_rgb: %s: bad image %dx%d", path, w, h);
    return -1;
  }
  if (level < 0 || level > 9 || filter < 0 || filter > CP_PNG_FILTER_ALL) {
    snprintf(err, errsz, "cp_png_write_rgb: level %d (0..9) or filter %d (0..5) out of range", level, filter);
    return -1;
  }
  if (ofile_open(&of, path, err, errsz) != 0) return -1;
  png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &e, on_error, on_warning);
  if (!png) {
    snprintf(err, errsz, "png_create_write_struct: %s: out of memory", path);
    goto fail;
  }
  info = png_create_info_struct(png);
  if (!info) {
    snprintf(err, errsz, "png_create_info_struct: %s: out of memory", path);
    goto fail;
  }
  rows = malloc((size_t)h * sizeof *rows);
  if (!rows) {
    snprintf(err, errsz, "cp_png_write_rgb: %s: out of memory", path);
    goto fail;
  }
  for (int y = 0; y < h; y++) rows[y] = (png_bytep)(uintptr_t)(rgb + (size_t)y * (size_t)w * 3);
  if (setjmp(png_jmpbuf(png))) {
    snprintf(err, errsz, "libpng: %s: %s", path, e.msg);
    goto fail;
  }
  png_init_io(png, of.fp);
  png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, filters[filter]);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  free(rows);
  rows = NULL;
  if (ferror(of.fp)) {
    snprintf(err, errsz, "fwrite: %s: %s", of.tmp, strerror(errno));
    ofile_abort(&of);
    return -1;
  }
  return ofile_commit(&of, err, errsz);
fail:
  if (png) png_destroy_write_struct(&png, info ? &info : NULL);
  free(rows);
  ofile_abort(&of);
  return -1;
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
