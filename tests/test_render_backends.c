/* test_render_backends.c: OSMesa and EGL (surfaceless) give the same frame.
 *
 * Both run llvmpipe on Debian 12, so the pixels are expected to agree
 * exactly; the tolerance allowed is a channel difference of at most 2 on at
 * most 0.1 % of the bytes (a driver update could change rounding in one
 * back end first).  Exits 77 (skipped) when either back end cannot make a
 * context on this machine, saying which and why (render_gate.h); a renderer
 * that fails after that fails the test. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "glctx.h"
#include "render.h"
#include "render_gate.h"

#define W 480
#define H 270

static int draw(const char *backend, uint8_t *out, char *err, size_t errsz) {
  cp_anim_opts o;
  cp_scene s;
  cp_render *r;
  cp_frame f;
  int rc;
  render_opts_defaults(&o);
  render_scene_defaults(&s, 0.6);
  o.width = W;
  o.height = H;
  memset(&f, 0, sizeof f);
  f.X_m = 0.05;
  f.theta = -0.7;
  f.force_N = 0.8;
  f.force_max_N = 1;
  f.t_s = 1.25;
  f.label = "backends";
  if (!(r = render_create(backend, &o, &s, err, errsz))) return -1;
  printf("%s: %s\n", render_backend(r), render_gl_renderer(r));
  CHECK(!strcmp(render_backend(r), backend));
  rc = render_frame(r, &f, out, err, errsz);
  render_destroy(r);
  return rc;
}

int main(void) {
  uint8_t *a = malloc(W * H * 3), *b = malloc(W * H * 3);
  char err[2048];
  long ndiff = 0;
  int maxd = 0;
  /* a back end's library is opened when first used: a missing one is named,
   * with the back end and the package to install (no GL needed for this) */
  {
    static const char *const libs[] = {"libcartpend-nonesuch.so.0", NULL};
    static const char *const names[] = {"glClear"};
    cp_glproc f[1];
    glctx_lib l = {"osmesa", "libosmesa6", libs, names, 1, f, 0, ""};
    CHECK(glctx_lib_open(&l, err, sizeof err) == -1);
    CHECK_STR_CONTAINS(err, "osmesa back end: cannot load its library (libcartpend-nonesuch.so.0");
    CHECK_STR_CONTAINS(err, "install libosmesa6");
    /* the same reason again, without a second dlopen */
    err[0] = '\0';
    CHECK(glctx_lib_open(&l, err, sizeof err) == -1 && l.state == -1);
    CHECK_STR_CONTAINS(err, "install libosmesa6");
  }
  render_gate("osmesa");
  render_gate("egl");
  if (draw("osmesa", a, err, sizeof err) != 0) {
    printf("FAIL: osmesa: %s\n", err);
    return 1;
  }
  if (draw("egl", b, err, sizeof err) != 0) {
    printf("FAIL: egl: %s\n", err);
    return 1;
  }
  for (size_t i = 0; i < (size_t)W * H * 3; i++) {
    int d = abs((int)a[i] - (int)b[i]);
    if (d) ndiff++;
    if (d > maxd) maxd = d;
  }
  printf("osmesa vs egl: %ld of %d bytes differ, max difference %d\n", ndiff, W * H * 3, maxd);
  CHECK(maxd <= 2);
  CHECK(ndiff <= W * H * 3 / 1000);
  /* a second OSMesa renderer after EGL still works (contexts switch cleanly) */
  CHECK(draw("osmesa", b, err, sizeof err) == 0);
  CHECK(memcmp(a, b, W * H * 3) == 0);
  /* the two back ends are not alive together (glvnd patches the GL entry
   * points OSMesa uses): the second is refused, and two of one kind work */
  {
    cp_anim_opts o;
    cp_scene s;
    cp_render *r1, *r2, *r3;
    cp_frame f;
    uint8_t *c = malloc(64 * 64 * 3), *d = malloc(64 * 64 * 3);
    render_opts_defaults(&o);
    render_scene_defaults(&s, 0.6);
    o.width = o.height = 64;
    memset(&f, 0, sizeof f);
    f.theta = 0.4;
    r1 = render_create("osmesa", &o, &s, err, sizeof err);
    r2 = render_create("egl", &o, &s, err, sizeof err);
    CHECK(r1 != NULL && r2 == NULL);
    CHECK_STR_CONTAINS(err, "cannot create an EGL context while an OSMesa renderer is alive");
    r3 = render_create("", &o, &s, err, sizeof err); /* automatic: the live kind */
    CHECK(r3 && !strcmp(render_backend(r3), "osmesa"));
    if (r1 && r3 && c && d) {
      CHECK(render_frame(r1, &f, c, err, sizeof err) == 0);
      CHECK(render_frame(r3, &f, d, err, sizeof err) == 0);
      CHECK(memcmp(c, d, 64 * 64 * 3) == 0);
      render_destroy(r3);
      r3 = NULL;
      memset(d, 0, 64 * 64 * 3);
      CHECK_MSG(render_frame(r1, &f, d, err, sizeof err) == 0, "%s", err);
      CHECK(memcmp(c, d, 64 * 64 * 3) == 0);
    }
    render_destroy(r1);
    render_destroy(r3);
    /* after the last OSMesa renderer, EGL is allowed again */
    r2 = render_create("egl", &o, &s, err, sizeof err);
    CHECK_MSG(r2 != NULL, "%s", err);
    render_destroy(r2);
    free(c);
    free(d);
  }
  /* CARTPEND_GL picks the back end when the option is empty */
  setenv("CARTPEND_GL", "egl", 1);
  {
    cp_anim_opts o;
    cp_scene s;
    cp_render *r;
    render_opts_defaults(&o);
    render_scene_defaults(&s, 0.6);
    o.width = o.height = 32;
    r = render_create(NULL, &o, &s, err, sizeof err);
    CHECK_MSG(r && !strcmp(render_backend(r), "egl"), "%s", r ? render_backend(r) : err);
    render_destroy(r);
    setenv("CARTPEND_GL", "nonesuch", 1);
    CHECK(render_create(NULL, &o, &s, err, sizeof err) == NULL);
    CHECK_STR_CONTAINS(err, "'nonesuch' (expected \"osmesa\", \"egl\" or \"\") from CARTPEND_GL");
  }
  unsetenv("CARTPEND_GL");
  free(a);
  free(b);
  CHECK_DONE();
}
