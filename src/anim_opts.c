/* anim_opts.c: the animation options' defaults, shared by case files
 * (case_defaults) and the renderer (render_opts_defaults); in cp_util so
 * that the renderer needs no case-file parser. */
#include <string.h>

#include "case.h"

void case_anim_defaults(cp_anim_opts *n) {
  static const double bg[3] = {0.97, 0.97, 0.96}, cart[3] = {0.20, 0.42, 0.72}, link[3] = {0.85, 0.50, 0.15},
                      spring[3] = {0.55, 0.57, 0.60}, arrow[3] = {0.80, 0.12, 0.12};
  memset(n, 0, sizeof *n);
  n->width = 1280;
  n->height = 720;
  n->fps = 30.0;
  n->t_end = 10.0;
  n->still_at = -1.0;
  n->msaa = 1; /* FXAA after read-back (fast); >= 2: multisampled FBO */
  n->overlay = 1;
  n->x_scale = 1.0;
  n->fov_deg = 30.0; /* with eye == target (all zero): the renderer's automatic camera */
  memcpy(n->bg, bg, sizeof bg);
  memcpy(n->cart_rgb, cart, sizeof cart);
  memcpy(n->link_rgb, link, sizeof link);
  memcpy(n->spring_rgb, spring, sizeof spring);
  memcpy(n->arrow_rgb, arrow, sizeof arrow);
  n->png_level = 1;
  n->png_filter = 0;
  n->max_frames = 20000;
}
