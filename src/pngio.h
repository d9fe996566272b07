/* pngio.h: RGB pixels -> PNG file (libpng, 8-bit RGB), written atomically.
 *
 * Speed is the default: zlib level 1 and no row filter encode a 1280x720
 * frame in a few milliseconds; both are options for smaller files. */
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

/* Read an 8-bit RGB PNG (as written by cp_png_write_rgb) for tests and checks.
 * Caller frees *rgb.  Returns 0 or -1 + err. */
int cp_png_read_rgb(const char *path, uint8_t **rgb, int *w, int *h, char *err, size_t errsz);

#endif
