/* overlay.h: text lines -> Pango/cairo text drawn onto an RGB frame.
 *
 * Drawn on the CPU after the read-back, only in the text's bounding box, so
 * it costs a fraction of a millisecond.  Hinting is off and antialiasing
 * grey, so the same text gives the same pixels on every run. */
#ifndef CP_OVERLAY_H
#define CP_OVERLAY_H

#include <stddef.h>
#include <stdint.h>

typedef struct cp_overlay cp_overlay;

/* Overlay for frames of width x height pixels; text size follows height.
 * Returns NULL with the cause in err.  Free with overlay_destroy. */
cp_overlay *overlay_create(int width, int height, char *err, size_t errsz);

/* Draw text (UTF-8, lines separated by '\n', right-aligned) in dark grey
 * near the top-right corner of rgb (height rows of width*3 bytes, stride
 * bytes apart, top row first).  The pixel box touched is
 * returned in box (x, y, w, h) when box is not NULL.  Returns 0 or -1 + err. */
int overlay_draw(cp_overlay *o, uint8_t *rgb, size_t stride, const char *text, int box[4], char *err, size_t errsz);

/* Free (accepts NULL). */
void overlay_destroy(cp_overlay *o);

#endif
