/* overlay.c: Pango/cairo text onto the read-back frame. */
#include "overlay.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo.h>
#include <pango/pangocairo.h>

struct cp_overlay {
  int width, height;          /* frame, pixels */
  int margin;                 /* distance of the text from the corner, pixels */
  int sw, sh;                 /* scratch surface size, pixels */
  cairo_surface_t *surf;      /* RGB24 scratch for the text box */
  cairo_t *cr;
  PangoLayout *layout;
};

void overlay_destroy(cp_overlay *o) {
  if (!o) return;
  if (o->layout) g_object_unref(o->layout);
  if (o->cr) cairo_destroy(o->cr);
  if (o->surf) cairo_surface_destroy(o->surf);
  free(o);
}

cp_overlay *overlay_create(int width, int height, char *err, size_t errsz) {
  cp_overlay *o = calloc(1, sizeof *o);
  PangoFontDescription *fd;
  cairo_font_options_t *fo;
  cairo_status_t st;
  if (!o) {
    snprintf(err, errsz, "overlay: out of memory");
    return NULL;
  }
  o->width = width;
  o->height = height;
  o->margin = height / 40 + 2;
  o->sw = width;
  o->sh = height;
  o->surf = cairo_image_surface_create(CAIRO_FORMAT_RGB24, o->sw, o->sh);
  if ((st = cairo_surface_status(o->surf)) != CAIRO_STATUS_SUCCESS) {
    snprintf(err, errsz, "cairo_image_surface_create: %s", cairo_status_to_string(st));
    goto fail;
  }
  o->cr = cairo_create(o->surf);
  if ((st = cairo_status(o->cr)) != CAIRO_STATUS_SUCCESS) {
    snprintf(err, errsz, "cairo_create: %s", cairo_status_to_string(st));
    goto fail;
  }
  o->layout = pango_cairo_create_layout(o->cr);
  if (!o->layout) {
    snprintf(err, errsz, "pango_cairo_create_layout failed");
    goto fail;
  }
  pango_layout_set_alignment(o->layout, PANGO_ALIGN_RIGHT);
  /* unhinted grey antialiasing: identical pixels on every run and machine
   * with the same fonts (fonts-dejavu-core) */
  fo = cairo_font_options_create();
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  pango_cairo_context_set_font_options(pango_layout_get_context(o->layout), fo);
  cairo_font_options_destroy(fo);
  pango_layout_context_changed(o->layout);
  fd = pango_font_description_from_string("DejaVu Sans");
  pango_font_description_set_absolute_size(fd, (double)(height / 30 + 6) * PANGO_SCALE);
  pango_layout_set_font_description(o->layout, fd);
  pango_font_description_free(fd);
  return o;
fail:
  overlay_destroy(o);
  return NULL;
}

int overlay_draw(cp_overlay *o, uint8_t *rgb, size_t rstride, const char *text, int box[4], char *err, size_t errsz) {
  int tw, th, bx, by, bw, bh, stride;
  PangoRectangle ink, logical;
  unsigned char *px;
  cairo_status_t st;
  pango_layout_set_text(o->layout, text, -1);
  pango_layout_get_pixel_extents(o->layout, &ink, &logical);
  tw = logical.width + 2;
  th = logical.height + 2;
  /* the box the text may touch, clipped to the frame */
  /* top-right corner: the default camera leaves it empty (wall at the left) */
  bw = tw < o->width - 2 * o->margin ? tw : o->width - 2 * o->margin;
  bh = th < o->height - 2 * o->margin ? th : o->height - 2 * o->margin;
  bx = o->width - o->margin - bw;
  by = o->margin;
  if (bw <= 0 || bh <= 0) {
    if (box) box[0] = box[1] = box[2] = box[3] = 0;
    return 0;
  }
  /* frame pixels -> scratch (xRGB), text on top, scratch -> frame */
  cairo_surface_flush(o->surf);
  px = cairo_image_surface_get_data(o->surf);
  stride = cairo_image_surface_get_stride(o->surf);
  for (int y = 0; y < bh; y++) {
    const uint8_t *s = rgb + (size_t)(by + y) * rstride + (size_t)bx * 3;
    uint32_t *d = (uint32_t *)(void *)(px + (size_t)y * (size_t)stride);
    for (int x = 0; x < bw; x++, s += 3) d[x] = ((uint32_t)s[0] << 16) | ((uint32_t)s[1] << 8) | s[2];
  }
  cairo_surface_mark_dirty(o->surf);
  cairo_set_source_rgb(o->cr, 0.12, 0.12, 0.14);
  cairo_move_to(o->cr, (double)(bw - tw) + 1.0 - logical.x, 1.0 - logical.y);
  pango_cairo_show_layout(o->cr, o->layout);
  if ((st = cairo_status(o->cr)) != CAIRO_STATUS_SUCCESS) {
    snprintf(err, errsz, "pango_cairo_show_layout: %s", cairo_status_to_string(st));
    return -1;
  }
  cairo_surface_flush(o->surf);
  for (int y = 0; y < bh; y++) {
    uint8_t *d = rgb + (size_t)(by + y) * rstride + (size_t)bx * 3;
    const uint32_t *s = (const uint32_t *)(const void *)(px + (size_t)y * (size_t)stride);
    for (int x = 0; x < bw; x++, d += 3) {
      d[0] = (uint8_t)(s[x] >> 16);
      d[1] = (uint8_t)(s[x] >> 8);
      d[2] = (uint8_t)s[x];
    }
  }
  if (box) {
    box[0] = bx; box[1] = by; box[2] = bw; box[3] = bh;
  }
  return 0;
}
