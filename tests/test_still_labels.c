/* test_still_labels.c: the labelled still (the paper's Fig. 1): same picture
 * as the plain still except for the labels, which sit where the parts are
 * (M above the cart, F(t) beside the arrow's end), and it is reproducible.
 * Exits 77 (skipped) only when no OpenGL context can be made (render_gate.h). */
#include <stdlib.h>
#include <unistd.h>

#include "anim.h"
#include "check.h"
#include "pngio.h"
#include "render.h"
#include "render_gate.h"

/* changed pixels in the box [x0,x1) x [y0,y1) */
static int changed(const uint8_t *a, const uint8_t *b, int w, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0 < 0 ? 0 : y0; y < y1; y++)
    for (int x = x0 < 0 ? 0 : x0; x < x1 && x < w; x++) {
      const uint8_t *p = a + 3 * ((size_t)y * (size_t)w + (size_t)x), *q = b + 3 * ((size_t)y * (size_t)w + (size_t)x);
      n += p[0] != q[0] || p[1] != q[1] || p[2] != q[2];
    }
  return n;
}

int main(void) {
  cp_anim_opts o;
  render_opts_defaults(&o);
  o.width = 640, o.height = 360;
  cp_scene s;
  render_scene_defaults(&s, 1.0);
  cp_frame f = {0.05, 0.4, 1.0, 1.0, 0, 0, 0.05, "test"};
  char err[512];
  render_gate(NULL);
  cp_render *r = render_create(NULL, &o, &s, err, sizeof err);
  CHECK_MSG(r != NULL, "%s", err);
  if (!r) CHECK_DONE();
  double c[3], px[2];
  render_cart_center(r, f.X_m, c);
  render_project(r, c, px);
  render_destroy(r);

  char dir[] = "/tmp/cp_still.XXXXXX", a[64], b[64], b2[64];
  if (!mkdtemp(dir)) return 1;
  snprintf(a, sizeof a, "%s/plain.png", dir);
  snprintf(b, sizeof b, "%s/labels.png", dir);
  snprintf(b2, sizeof b2, "%s/labels2.png", dir);
  CHECK_MSG(anim_write_still(&o, &s, &f, a, err, sizeof err) == 0, "%s", err);
  o.overlay = 0;
  CHECK_MSG(anim_write_still(&o, &s, &f, a, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(anim_write_labelled_still(&o, &s, &f, b, err, sizeof err) == 0, "%s", err);
  CHECK_MSG(anim_write_labelled_still(&o, &s, &f, b2, err, sizeof err) == 0, "%s", err);
  uint8_t *pa = NULL, *pb = NULL, *pb2 = NULL;
  int w, h, w2, h2, w3, h3;
  CHECK(cp_png_read_rgb(a, &pa, &w, &h, err, sizeof err) == 0);
  CHECK(cp_png_read_rgb(b, &pb, &w2, &h2, err, sizeof err) == 0);
  CHECK(cp_png_read_rgb(b2, &pb2, &w3, &h3, err, sizeof err) == 0);
  if (pa && pb && pb2 && w == w2 && h == h2) {
    int total = changed(pa, pb, w, 0, 0, w, h);
    /* "M" is drawn about 2.2 label units (h/22) above the cart's centre */
    int u = h / 22, mx = (int)px[0], my = (int)(px[1] - 2.2 * u);
    int near_m = changed(pa, pb, w, mx - u, my - u, mx + u, my + u);
    printf("labels changed %d pixels, %d of them around M at (%d, %d)\n", total, near_m, mx, my);
    CHECK(total > 200 && total < w * h / 10); /* labels, not a different picture */
    CHECK(near_m > 20);
    CHECK(changed(pb, pb2, w, 0, 0, w, h) == 0); /* reproducible */
  }
  free(pa);
  free(pb);
  free(pb2);
  unlink(a);
  unlink(b);
  unlink(b2);
  rmdir(dir);
  CHECK_DONE();
}
