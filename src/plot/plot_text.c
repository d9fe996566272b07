/* plot_text.c: Pango text for the figures: the context, markup with
 * <sub>/<sup>, measuring and drawing laid-out text. */
#include "plot_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "log.h"

/* ---- text --------------------------------------------------------------- */

int pli_text_begin(textctx *tc, cairo_t *cr, double font_pt, char *err, size_t errsz) {
  memset(tc, 0, sizeof *tc);
  tc->err = err;
  tc->errsz = errsz;
  tc->font_pt = font_pt;
  PangoFontMap *fm = pl_font_map();
  if (!fm) {
    cp_errf(err, errsz, "pango_cairo_font_map_new_for_font_type: no font map");
    return -1;
  }
  tc->pc = pango_font_map_create_context(fm);
  cairo_font_options_t *fo = cairo_font_options_create();
  tc->fd = pango_font_description_from_string("DejaVu Sans");
  if (!tc->pc || !fo || !tc->fd) {
    cp_errf(err, errsz, "pango_font_map_create_context: out of memory");
    if (fo) cairo_font_options_destroy(fo);
    return -1;
  }
  /* unhinted metrics: the same layout at every resolution and format */
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(fo, CAIRO_ANTIALIAS_GRAY);
  pango_cairo_context_set_font_options(tc->pc, fo);
  cairo_font_options_destroy(fo); /* the context keeps a copy */
  pango_cairo_context_set_resolution(tc->pc, 72.0);
  pango_context_set_round_glyph_positions(tc->pc, FALSE);
  /* the context's own font matters: <sub>/<sup> scale relative to it */
  PangoFontDescription *cfd = pango_font_description_copy(tc->fd);
  if (!cfd) {
    cp_errf(err, errsz, "pango_font_description_copy: out of memory");
    return -1;
  }
  pango_font_description_set_size(cfd, (gint)lround(font_pt * PANGO_SCALE));
  pango_context_set_font_description(tc->pc, cfd);
  pango_font_description_free(cfd);
  pango_cairo_update_context(cr, tc->pc);
  return 0;
}

void pli_text_end(textctx *tc) {
  if (tc->fd) pango_font_description_free(tc->fd);
  if (tc->pc) g_object_unref(tc->pc);
  tc->fd = NULL;
  tc->pc = NULL;
}

/* Copy of markup with <sub>, <sup> and their end tags replaced by spans
 * (caller frees); NULL when out of memory. */
static char *rewrite_scripts(const char *markup, double pt) {
  char sub[96], sup[96];
  snprintf(sub, sizeof sub, "<span size=\"%d\" rise=\"%d\">", (int)lround(0.7 * pt * PANGO_SCALE),
           -(int)lround(0.18 * pt * PANGO_SCALE));
  snprintf(sup, sizeof sup, "<span size=\"%d\" rise=\"%d\">", (int)lround(0.7 * pt * PANGO_SCALE),
           (int)lround(0.38 * pt * PANGO_SCALE));
  cp_str out = {0};
  size_t n = strlen(markup), i = 0, run = 0;
  int rc = str_addn(&out, "", 0);
  while (rc == 0 && i < n) {
    const char *rep = NULL;
    size_t skip = 0;
    if (strncmp(markup + i, "<sub>", 5) == 0) rep = sub, skip = 5;
    else if (strncmp(markup + i, "<sup>", 5) == 0) rep = sup, skip = 5;
    else if (strncmp(markup + i, "</sub>", 6) == 0 || strncmp(markup + i, "</sup>", 6) == 0)
      rep = "</span>", skip = 6;
    if (!rep) {
      i++;
      continue;
    }
    /* the plain run before the tag, then its replacement */
    rc = str_addn(&out, markup + run, i - run);
    if (rc == 0) rc = str_add(&out, rep);
    i += skip;
    run = i;
  }
  if (rc == 0) rc = str_addn(&out, markup + run, n - run);
  if (rc != 0) {
    str_free(&out);
    return NULL;
  }
  return out.s;
}

/* Lay out markup at size pt (bold/italic flags).  Returns 0 or -1 + err. */
int pli_text_make(textctx *tc, const char *markup, double pt, int bold, text *t) {
  PangoAttrList *attrs = NULL;
  char *plain = NULL;
  GError *ge = NULL;
  t->l = NULL;
  t->w = t->h = 0.0;
  /* <sub>/<sup> as explicit size and rise: Pango 1.50's font_scale for them
   * ignores the layout's font size */
  char *mk = rewrite_scripts(markup, pt);
  if (!mk) {
    cp_errf(tc->err, tc->errsz, "text_make: out of memory");
    return -1;
  }
  int ok = pango_parse_markup(mk, -1, 0, &attrs, &plain, NULL, &ge);
  free(mk);
  if (!ok) {
    cp_errf(tc->err, tc->errsz, "pango_parse_markup: label \"%s\": %s", markup,
            ge ? ge->message : "invalid markup");
    if (ge) g_error_free(ge);
    return -1;
  }
  t->l = pango_layout_new(tc->pc);
  if (!t->l) {
    cp_errf(tc->err, tc->errsz, "pango_layout_new failed");
    pango_attr_list_unref(attrs);
    g_free(plain);
    return -1;
  }
  PangoFontDescription *fd = pango_font_description_copy(tc->fd);
  pango_font_description_set_size(fd, (gint)lround(pt * PANGO_SCALE));
  if (bold) pango_font_description_set_weight(fd, PANGO_WEIGHT_BOLD);
  pango_layout_set_font_description(t->l, fd);
  pango_font_description_free(fd);
  pango_layout_set_text(t->l, plain, -1);
  pango_layout_set_attributes(t->l, attrs);
  pango_attr_list_unref(attrs);
  g_free(plain);
  PangoRectangle log;
  pango_layout_get_extents(t->l, NULL, &log);
  t->w = (double)log.width / PANGO_SCALE;
  t->h = (double)log.height / PANGO_SCALE;
  return 0;
}

void pli_text_free(text *t) {
  if (t->l) g_object_unref(t->l);
  t->l = NULL;
}

/* Measure markup; returns 0 or -1 + err. */
int pli_text_size(textctx *tc, const char *markup, double pt, double *w, double *h) {
  text t;
  if (pli_text_make(tc, markup, pt, 0, &t)) return -1;
  *w = t.w;
  *h = t.h;
  pli_text_free(&t);
  return 0;
}

/* Draw a laid-out text with its anchor (ax, ay in 0..1 of its box) at (x, y),
 * rotated by rot radians about the anchor. */
void pli_text_draw(cairo_t *cr, const text *t, double x, double y, double ax, double ay,
                      double rot) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (rot != 0.0) cairo_rotate(cr, rot);
  cairo_move_to(cr, -ax * t->w, -ay * t->h);
  pango_cairo_show_layout(cr, t->l);
  cairo_restore(cr);
}

/* Make, draw and free in one go. */
int pli_text_put(textctx *tc, cairo_t *cr, const char *markup, double pt, int bold, double x,
                    double y, double ax, double ay, double rot) {
  text t;
  if (pli_text_make(tc, markup, pt, bold, &t)) return -1;
  pli_text_draw(cr, &t, x, y, ax, ay, rot);
  pli_text_free(&t);
  return 0;
}
