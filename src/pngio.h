/* pngio.h: RGB pixels -> PNG file (8-bit RGB), written atomically; PNG -> RGB.
 *
 * Writing: the PNG rows are filtered here and compressed with libdeflate
 * (zlib format, the same 0..9 level scale as zlib), the chunks written
 * around them.  libpng can only compress with zlib, which took 6-7 ms of a
 * 1280x720 frame at level 1 against libdeflate's 3.5-4 (and 16 % smaller
 * files): the encoder was the most expensive stage of a frame.  Speed is the
 * default: level 1 and no row filter; both are options for smaller files.
 * Reading (tests, checks) is libpng's, so a written file is also checked
 * by an independent decoder. */
#ifndef CP_PNGIO_H
#define CP_PNGIO_H

#include <stddef.h>
#include <stdint.h>

/* Row filter choice: none, sub, up, average, Paeth, or let libpng try all. */
enum { CP_PNG_FILTER_NONE = 0, CP_PNG_FILTER_SUB, CP_PNG_FILTER_UP, CP_PNG_FILTER_AVG, CP_PNG_FILTER_PAETH,
       CP_PNG_FILTER_ALL };

/* Encoding options. */
typedef struct {
  int level;    /* zlib level 0..9 */
  int filter;   /* CP_PNG_FILTER_* */
} cp_png_opts;

/* Write rgb (w*h*3 bytes, top row first) to path through a temporary file
 * renamed into place.  Returns 0, or -1 with the failing call in err; on
 * failure no file is left at path's temporary name and path is unchanged. */
int cp_png_write_rgb(const char *path, const uint8_t *rgb, int w, int h, const cp_png_opts *o, char *err,
                     size_t errsz);

/* A reusable writer (one per thread; not shared): the compressor and the
 * buffers stay allocated between pictures, which a frame sequence wants.
 * Same output as cp_png_write_rgb.  create: NULL + err on a bad option or
 * out of memory. */
typedef struct cp_png_enc cp_png_enc;
cp_png_enc *cp_png_enc_create(const cp_png_opts *o, char *err, size_t errsz);
int cp_png_enc_write(cp_png_enc *e, const char *path, const uint8_t *rgb, int w, int h, char *err, size_t errsz);
/* Zero-copy form: the scanline buffer for a w x h picture, for the caller
 * to fill; row y's w*3 RGB bytes start at the returned pointer + y * *stride
 * (the byte before each row is PNG's filter type, set when written).  NULL
 * when out of memory.  Then cp_png_enc_write_rows writes it (filtering it
 * in place); the contents are undefined afterwards. */
uint8_t *cp_png_enc_rows(cp_png_enc *e, int w, int h, size_t *stride);
int cp_png_enc_write_rows(cp_png_enc *e, const char *path, int w, int h, char *err, size_t errsz);
/* Bytes of the last file written (0 before the first). */
size_t cp_png_enc_bytes(const cp_png_enc *e);
void cp_png_enc_destroy(cp_png_enc *e);

/* Read an 8-bit RGB PNG (as written by cp_png_write_rgb) with libpng, for tests and checks.
 * Caller frees *rgb.  Returns 0 or -1 + err. */
int cp_png_read_rgb(const char *path, uint8_t **rgb, int *w, int *h, char *err, size_t errsz);

#endif
