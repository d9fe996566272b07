/* render_post.c: CPU post-processing of a read-back frame: FXAA (aa.h) and
 * the text overlay (overlay.h), run in the frame writer's encoder threads. */
#include "render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "aa.h"
#include "overlay.h"

/* ---- CPU post-processing: anti-aliasing and text ------------------------- */

struct cp_post {
  cp_anim_opts o;        /* copy: overlay flag, time unit, AA choice */
  int w, h;              /* pixels */
  uint8_t *luma;         /* FXAA scratch, w*h */
  cp_overlay *ov;        /* NULL when the overlay is off */
};

cp_post *render_post_create(const cp_anim_opts *opts, char *err, size_t errsz) {
  cp_post *p = calloc(1, sizeof *p);
  if (!p) {
    snprintf(err, errsz, "render: out of memory");
    return NULL;
  }
  p->o = *opts;
  p->w = opts->width;
  p->h = opts->height;
  if (opts->msaa == 1 && !(p->luma = malloc((size_t)p->w * (size_t)p->h))) {
    snprintf(err, errsz, "render: out of memory for the anti-aliasing buffer");
    render_post_destroy(p);
    return NULL;
  }
  if (opts->overlay && !(p->ov = overlay_create(p->w, p->h, err, errsz))) {
    render_post_destroy(p);
    return NULL;
  }
  return p;
}

/* overlay text for frame f */
static void overlay_text(const cp_post *p, const cp_frame *f, char *out, size_t n) {
  char tline[64];
  if (p->o.time_in_tau)
    snprintf(tline, sizeof tline, "\xcf\x84 = %.2f", f->tau);
  else
    snprintf(tline, sizeof tline, "t = %.3f s", f->t_s);
  snprintf(out, n, "%s\n\xce\xbe = %+.4f\n\xce\xb8 = %+.2f\xc2\xb0%s%s", tline, f->xi, f->theta * 180 / M_PI,
           f->label && f->label[0] ? "\n" : "", f->label ? f->label : "");
}

int render_post_apply(cp_post *p, const cp_frame *f, const cp_raw *raw, uint8_t *rgb_out, size_t out_stride,
                      char *err, size_t errsz) {
  size_t row = (size_t)p->w * 3;
  const int *box = raw->known ? raw->box : NULL;
  if (!out_stride) out_stride = row;
  if (p->luma)
    aa_fxaa_rgba(raw->rgba, rgb_out, out_stride, p->luma, p->w, p->h, box, raw->bg);
  else
    aa_rgb_copy(raw->rgba, rgb_out, out_stride, p->w, p->h, box, raw->bg);
  if (p->ov) {
    char text[512];
    overlay_text(p, f, text, sizeof text);
    if (overlay_draw(p->ov, rgb_out, out_stride, text, NULL, err, errsz) != 0) return -1;
  }
  return 0;
}

void render_post_destroy(cp_post *p) {
  if (!p) return;
  overlay_destroy(p->ov);
  free(p->luma);
  free(p);
}
