/* test_render.c: the renderer measured from its pixels.
 *
 * Geometry in the test mode (flat identification colours, no AA, an
 * orthographic front camera, so metres map linearly to pixels): the cart's
 * centroid moves by x_scale * dX * pixels-per-metre to the right, the link's
 * angle read from its pixels matches theta within 1 degree, the force arrow
 * points along the sign of F with a length proportional to |F|.  Then the
 * overlay's place and switch, determinism (also with llvmpipe's own two
 * rasteriser threads, LP_NUM_THREADS=2, in a child process: the default
 * rasterises on the calling thread), picture size, PNG validity, the broken-shader error, bad
 * inputs.  Exits 77 (skipped) only when no OpenGL context can be made
 * (render_gate.h); any later failure, a broken shader included, fails. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fs.h"
#include "pngio.h"
#include "render.h"
#include "render_gate.h"

#define W 640
#define H 360
#define L_M 0.5          /* link length, m */
#define ORTHO_H 1.2      /* metres visible vertically */
#define PX_PER_M (H / ORTHO_H)

static void test_opts(cp_anim_opts *o, const cp_render *probe) {
  double hinge[3];
  render_opts_defaults(o);
  o->width = W;
  o->height = H;
  o->msaa = 0;
  o->overlay = 0;
  o->fov_deg = 0;
  o->ortho_height = ORTHO_H;
  /* front view centred on the hinge at X = 0 */
  if (probe) {
    render_hinge_pos(probe, 0, hinge);
    o->cam_eye[0] = 0; o->cam_eye[1] = hinge[1]; o->cam_eye[2] = 10;
    o->cam_target[0] = 0; o->cam_target[1] = hinge[1]; o->cam_target[2] = 0;
  }
}

/* pixels of exactly colour id: count, centroid, x extent */
typedef struct {
  long n;
  double cx, cy;
  int xmin, xmax;
} blob;

static blob find(const uint8_t *p, unsigned id) {
  blob b = {0, 0, 0, W, -1};
  uint8_t r = (uint8_t)(id >> 16), g = (uint8_t)(id >> 8), bl = (uint8_t)id;
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      const uint8_t *q = p + 3 * ((size_t)y * W + (size_t)x);
      if (q[0] == r && q[1] == g && q[2] == bl) {
        b.n++;
        b.cx += x + 0.5;
        b.cy += y + 0.5;
        if (x < b.xmin) b.xmin = x;
        if (x > b.xmax) b.xmax = x;
      }
    }
  if (b.n) {
    b.cx /= (double)b.n;
    b.cy /= (double)b.n;
  }
  return b;
}

static cp_frame frame(double X, double th, double F) {
  cp_frame f;
  memset(&f, 0, sizeof f);
  f.X_m = X;
  f.theta = th;
  f.force_N = F;
  f.force_max_N = 1.0;
  f.xi = X / L_M;
  f.label = "test";
  return f;
}

static int render_one(cp_render *r, const cp_frame *f, uint8_t *buf) {
  char err[1024];
  if (render_frame(r, f, buf, err, sizeof err) != 0) {
    fprintf(stderr, "render_frame: %s\n", err);
    return -1;
  }
  return 0;
}

/* the normal (lit, anti-aliased, overlay) picture used for determinism */
static int dump(const char *path) {
  cp_anim_opts o;
  cp_scene s;
  cp_render *r;
  char err[2048];
  uint8_t *buf = malloc(W * H * 3);
  cp_frame f = frame(0.07, 0.8, -0.6);
  cp_png_opts po = {1, 0};
  int rc = 1;
  render_scene_defaults(&s, L_M);
  render_opts_defaults(&o);
  o.width = W;
  o.height = H;
  if (buf && (r = render_create(NULL, &o, &s, err, sizeof err))) {
    if (render_one(r, &f, buf) == 0 && cp_png_write_rgb(path, buf, W, H, &po, err, sizeof err) == 0) rc = 0;
    render_destroy(r);
  }
  if (rc) fprintf(stderr, "dump: %s\n", err);
  free(buf);
  return rc;
}

static void test_geometry(cp_render *r) {
  uint8_t *a = malloc(W * H * 3), *b = malloc(W * H * 3);
  /* cart centroid moves by dX * px/m to the right */
  {
    cp_frame f0 = frame(0, 0, 0), f1 = frame(0.1, 0, 0), f2 = frame(-0.08, 0, 0);
    blob c0, c1, c2;
    render_one(r, &f0, a);
    c0 = find(a, CP_ID_CART);
    render_one(r, &f1, b);
    c1 = find(b, CP_ID_CART);
    render_one(r, &f2, b);
    c2 = find(b, CP_ID_CART);
    CHECK_MSG(c0.n > 1000, "cart pixels: %ld", c0.n);
    CHECK_NEAR(c1.cx - c0.cx, 0.1 * PX_PER_M, 0.5);
    printf("cart: centroid shift %.3f px for 0.1 m (expected %.3f)\n", c1.cx - c0.cx, 0.1 * PX_PER_M);
    CHECK_NEAR(c2.cx - c0.cx, -0.08 * PX_PER_M, 0.5);
    CHECK_NEAR(c1.cy, c0.cy, 0.25);
    CHECK(c1.n == c0.n); /* moved, not deformed */
    /* the spring stretches: its pixel extent grows with X */
    {
      blob s0 = find(a, CP_ID_SPRING), s1;
      render_one(r, &f1, b);
      s1 = find(b, CP_ID_SPRING);
      CHECK_NEAR((s1.xmax - s1.xmin) - (s0.xmax - s0.xmin), 0.1 * PX_PER_M, 2.0);
    }
  }
  /* link angle from the pixels: centroid direction seen from the hinge */
  {
    const double deg[] = {0, 12, -25, 47, -80, 135, 180};
    for (size_t k = 0; k < sizeof deg / sizeof deg[0]; k++) {
      double th = deg[k] * M_PI / 180, hinge[3], hp[2], meas;
      cp_frame f = frame(0.03, th, 0);
      blob g;
      render_one(r, &f, a);
      g = find(a, CP_ID_LINK);
      render_hinge_pos(r, f.X_m, hinge);
      render_project(r, hinge, hp);
      /* image y points down; theta = 0 hangs down: direction (sin th, cos th) */
      meas = atan2(g.cx - hp[0], g.cy - hp[1]) * 180 / M_PI;
      if (meas - deg[k] > 180) meas -= 360;
      if (meas - deg[k] < -180) meas += 360;
      CHECK_MSG(g.n > 500, "link pixels at %g deg: %ld", deg[k], g.n);
      CHECK_MSG(fabs(meas - deg[k]) < 1.0, "theta %g deg measured %.3f deg", deg[k], meas);
      printf("link: theta %7.2f deg, measured %8.3f deg (%ld pixels)\n", deg[k], meas, g.n);
    }
  }
  /* force arrow: from the link's lower end along sign(F), length ~ |F| */
  {
    const double F[] = {1.0, -1.0, 0.5, -0.5};
    double hinge[3], tip[3], tp[2];
    render_hinge_pos(r, 0, hinge);
    tip[0] = hinge[0];
    tip[1] = hinge[1] - L_M;
    tip[2] = hinge[2];
    render_project(r, tip, tp);
    for (int k = 0; k < 4; k++) {
      cp_frame f = frame(0, 0, F[k]);
      blob bl;
      double len = 0.5 * L_M * fabs(F[k]) * PX_PER_M;
      render_one(r, &f, a);
      bl = find(a, CP_ID_ARROW);
      CHECK_MSG(bl.n > 50, "arrow pixels for F = %g: %ld", F[k], bl.n);
      if (F[k] > 0) {
        CHECK(bl.cx > tp[0]);
        CHECK_NEAR(bl.xmin, tp[0], 2.0);
        CHECK_NEAR(bl.xmax + 1, tp[0] + len, 2.0);
      } else {
        CHECK(bl.cx < tp[0]);
        CHECK_NEAR(bl.xmax + 1, tp[0], 2.0);
        CHECK_NEAR(bl.xmin, tp[0] - len, 2.0);
      }
    }
    /* no force, no arrow */
    {
      cp_frame f = frame(0, 0, 0);
      render_one(r, &f, a);
      CHECK(find(a, CP_ID_ARROW).n == 0);
    }
  }
  free(a);
  free(b);
}

static void test_overlay(const cp_scene *s) {
  cp_anim_opts on, off;
  cp_render *ron, *roff;
  char err[2048];
  uint8_t *a = malloc(W * H * 3), *b = malloc(W * H * 3), *c = malloc(W * H * 3);
  cp_frame f = frame(0.02, 0.3, 0.4), g = frame(0.02, 0.3, 0.4);
  render_opts_defaults(&on);
  on.width = W;
  on.height = H;
  on.msaa = 0;
  off = on;
  off.overlay = 0;
  g.t_s = 12.5;
  g.label = "another label";
  ron = render_create(NULL, &on, s, err, sizeof err);
  roff = render_create(NULL, &off, s, err, sizeof err);
  CHECK_MSG(ron && roff, "%s", err);
  if (ron && roff) {
    long ndiff = 0;
    int x0 = W, x1 = -1, y0 = H, y1 = -1;
    render_one(ron, &f, a);
    render_one(roff, &f, b);
    for (int y = 0; y < H; y++)
      for (int x = 0; x < W; x++) {
        size_t i = 3 * ((size_t)y * W + (size_t)x);
        if (memcmp(a + i, b + i, 3)) {
          ndiff++;
          if (x < x0) x0 = x;
          if (x > x1) x1 = x;
          if (y < y0) y0 = y;
          if (y > y1) y1 = y;
        }
      }
    /* text is there, in the top-right corner, and nowhere else */
    CHECK_MSG(ndiff > 300, "overlay changed %ld pixels", ndiff);
    CHECK_MSG(x0 > W / 2 && x1 < W && y0 >= 0 && y1 < H / 2, "overlay box x %d..%d y %d..%d", x0, x1, y0, y1);
    /* switched off: other text, same pixels */
    render_one(roff, &g, c);
    CHECK(memcmp(b, c, W * H * 3) == 0);
    /* switched on: other text, other pixels */
    render_one(ron, &g, c);
    CHECK(memcmp(a, c, W * H * 3) != 0);
  }
  render_destroy(ron);
  render_destroy(roff);
  free(a);
  free(b);
  free(c);
}

static void test_determinism(const char *self, const char *dir) {
  char p1[600], p2[600], p3[600], cmd[2000], err[512];
  char *a = NULL, *b = NULL, *c = NULL;
  size_t na = 0, nb = 0, nc = 0;
  uint8_t *rgb = NULL;
  int w = 0, h = 0;
  snprintf(p1, sizeof p1, "%s/d1.png", dir);
  snprintf(p2, sizeof p2, "%s/d2.png", dir);
  snprintf(p3, sizeof p3, "%s/d3.png", dir);
  CHECK(dump(p1) == 0);
  CHECK(dump(p2) == 0);
  /* a child with two llvmpipe rasteriser threads, tiles split between them
   * (the variable is read at start-up) */
  snprintf(cmd, sizeof cmd, "LP_NUM_THREADS=2 '%s' --dump '%s'", self, p3);
  CHECK_MSG(system(cmd) == 0, "%s", cmd);
  CHECK(fs_read_all(p1, &a, &na, err, sizeof err) == 0);
  CHECK(fs_read_all(p2, &b, &nb, err, sizeof err) == 0);
  CHECK(fs_read_all(p3, &c, &nc, err, sizeof err) == 0);
  CHECK_MSG(na == nb && a && b && memcmp(a, b, na) == 0, "same input, different PNG bytes");
  CHECK_MSG(na == nc && a && c && memcmp(a, c, na) == 0, "LP_NUM_THREADS=2 gives different PNG bytes");
  /* size and validity */
  CHECK(cp_png_read_rgb(p1, &rgb, &w, &h, err, sizeof err) == 0);
  CHECK(w == W && h == H);
  snprintf(cmd, sizeof cmd, "pngcheck -q '%s' >/dev/null", p1);
  CHECK_MSG(system(cmd) == 0, "pngcheck rejected %s", p1);
  free(rgb);
  free(a);
  free(b);
  free(c);
}

/* Frames are read back only inside their rectangle, and post-processed
 * (FXAA, overlay) from its background outside it: the same RGBA bytes and
 * the same RGB output as whole frames, for swings over the top, strong
 * forces, no arrow, the test mode's other background between them (one
 * buffer throughout, so the background refill of the last rectangle is
 * exercised), and a camera between the wall and the cart, where corners
 * lie behind the eye and the whole frame is drawn. */
static void test_clip(const cp_scene *s) {
  static const double st[][3] = {{0, 0, 0.3}, {0.09, 0.9, 1.4}, {-0.12, -2.0, -0.8}, {0.02, 3.14159, 0},
                                 {0.15, -3.0, -1.3}, {-0.2, 1.57, 0.6}, {0.0, 0.2, 0.05}};
  cp_anim_opts o;
  cp_scene sc = *s;
  char err[1024];
  size_t bytes = (size_t)W * H * CP_RAW_BPP;
  cp_raw a = {0}, b = {0};
  uint8_t *pa = malloc((size_t)W * H * 3), *pb = malloc((size_t)W * H * 3);
  cp_post *post;
  long clipped = 0;
  sc.x_scale = 2.0;
  render_opts_defaults(&o);
  o.width = W;
  o.height = H;
  a.rgba = malloc(bytes);
  b.rgba = malloc(bytes);
  post = render_post_create(&o, err, sizeof err);
  CHECK_MSG(post != NULL, "%s", err);
  CHECK(a.rgba && b.rgba && pa && pb);
  for (int cam = 0; cam < 2 && a.rgba && b.rgba && pa && pb && post; cam++) {
    cp_render *r;
    if (cam == 1) {
      /* inside the scene: looking at the cart from just right of the wall */
      o.cam_eye[0] = -0.4; o.cam_eye[1] = 0.7; o.cam_eye[2] = 0.05;
      o.cam_target[0] = 0; o.cam_target[1] = 0.6; o.cam_target[2] = 0;
    }
    r = render_create(NULL, &o, &sc, err, sizeof err);
    CHECK_MSG(r != NULL, "%s", err);
    if (!r) break;
    a.known = 0;
    for (size_t k = 0; k < sizeof st / sizeof st[0]; k++) {
      cp_frame f = frame(st[k][0], st[k][1], st[k][2]);
      int id = k == 4;
      if (k == 6) f.force_max_N = 0;
      render_set_id_mode(r, id);
      render_set_clip(r, 1);
      CHECK(render_frame_raw(r, &f, &a, err, sizeof err) == 0);
      if (cam == 0 && a.box[2] * a.box[3] < W * H * 3 / 4) clipped++;
      render_set_clip(r, 0);
      b.known = 0;
      CHECK(render_frame_raw(r, &f, &b, err, sizeof err) == 0);
      CHECK_MSG(memcmp(a.rgba, b.rgba, bytes) == 0, "camera %d, frame %zu: rectangle %d,%d %dx%d differs from the whole frame",
                cam, k, a.box[0], a.box[1], a.box[2], a.box[3]);
      CHECK(render_post_apply(post, &f, &a, pa, 0, err, sizeof err) == 0);
      CHECK(render_post_apply(post, &f, &b, pb, 0, err, sizeof err) == 0);
      CHECK_MSG(memcmp(pa, pb, (size_t)W * H * 3) == 0, "camera %d, frame %zu: post-processing differs", cam, k);
    }
    render_destroy(r);
  }
  /* the default camera's frames did use a rectangle, and a small one */
  CHECK_MSG(clipped >= 7, "only %ld of the frames were clipped", clipped);
  render_post_destroy(post);
  free(pa);
  free(pb);
  free(a.rgba);
  free(b.rgba);
}

static void test_size(const cp_scene *s) {
  cp_anim_opts o;
  cp_render *r;
  char err[1024];
  const int w = 333, h = 171; /* odd width: rows not 4-byte aligned */
  size_t n = (size_t)w * (size_t)h * 3;
  uint8_t *buf = malloc(n + 64);
  cp_frame f = frame(0, 0.2, 0.5);
  render_opts_defaults(&o);
  o.width = w;
  o.height = h;
  memset(buf, 0xAB, n + 64);
  r = render_create(NULL, &o, s, err, sizeof err);
  CHECK_MSG(r != NULL, "%s", err);
  if (r) {
    int beyond = 1;
    CHECK(render_frame(r, &f, buf, err, sizeof err) == 0);
    for (size_t i = n; i < n + 64; i++) beyond &= buf[i] == 0xAB;
    CHECK_MSG(beyond, "render_frame wrote past width*height*3");
    /* top row is background (sky), bottom row is floor: not flipped */
    CHECK(buf[0] > 200 && buf[1] > 200);
  }
  render_destroy(r);
  free(buf);
}

static void test_shader_errors(const cp_scene *s, const char *dir) {
  cp_anim_opts o;
  char sd[600], cmd[1500], path[700], err[4096], want[64];
  char *src = NULL;
  size_t n = 0;
  int line = 0;
  cp_render *r;
  render_opts_defaults(&o);
  o.width = 64;
  o.height = 64;
  snprintf(sd, sizeof sd, "%s/shaders", dir);
  snprintf(cmd, sizeof cmd, "cp -r '%s/shaders' '%s'", CP_SOURCE_DIR, sd);
  CHECK(system(cmd) == 0);
  snprintf(path, sizeof path, "%s/scene.frag", sd);
  CHECK(fs_read_all(path, &src, &n, err, sizeof err) == 0);
  if (!src) return;
  /* a syntax error on the line after "void main() {" */
  {
    char *m = strstr(src, "void main() {"), *nl;
    FILE *fp = fopen(path, "wb");
    CHECK(m != NULL && fp != NULL);
    if (!m || !fp) return;
    for (char *q = src; q <= m; q++) line += *q == '\n';
    line += 2; /* 1-based, and the next line */
    nl = strchr(m, '\n');
    fwrite(src, 1, (size_t)(nl + 1 - src), fp);
    fputs("  vec3 broken = ;\n", fp);
    fputs(nl + 1, fp);
    fclose(fp);
  }
  setenv("CARTPEND_SHADER_DIR", sd, 1);
  r = render_create(NULL, &o, s, err, sizeof err);
  CHECK(r == NULL);
  CHECK_STR_CONTAINS(err, "scene.frag");
  snprintf(want, sizeof want, "0:%d(", line);
  CHECK_STR_CONTAINS(err, want);
  render_destroy(r);
  /* a missing file is named too */
  snprintf(path, sizeof path, "%s/flat.frag", sd);
  CHECK(remove(path) == 0);
  snprintf(path, sizeof path, "%s/scene.frag", sd);
  CHECK(fs_write_atomic(path, src, n, err, sizeof err) == 0);
  r = render_create(NULL, &o, s, err, sizeof err);
  CHECK(r == NULL);
  CHECK_STR_CONTAINS(err, "flat.frag");
  render_destroy(r);
  unsetenv("CARTPEND_SHADER_DIR");
  free(src);
}

static void test_bad_inputs(const cp_scene *s) {
  cp_anim_opts o;
  char err[1024];
  cp_render *r;
  render_opts_defaults(&o);
  o.width = 0;
  r = render_create(NULL, &o, s, err, sizeof err);
  CHECK(r == NULL);
  CHECK_STR_CONTAINS(err, "picture size 0x720");
  o.width = 100000;
  CHECK(render_create(NULL, &o, s, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "outside");
  o.width = 64;
  o.height = 64;
  CHECK(render_create("vulkan", &o, s, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "unknown render back end 'vulkan'");
  /* a NaN state is refused, not drawn */
  if ((r = render_create(NULL, &o, s, err, sizeof err))) {
    uint8_t buf[64 * 64 * 3];
    cp_frame f = frame(NAN, 0, 0);
    CHECK(render_frame(r, &f, buf, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "non-finite");
    render_destroy(r);
  }
}

int main(int argc, char **argv) {
  cp_anim_opts o;
  cp_scene s;
  cp_render *probe, *r;
  char err[2048], dir[] = "/tmp/cp-test-render-XXXXXX";
  if (argc == 3 && !strcmp(argv[1], "--dump")) return dump(argv[2]);
  render_scene_defaults(&s, L_M);
  test_opts(&o, NULL);
  render_gate(NULL);
  probe = render_create(NULL, &o, &s, err, sizeof err);
  CHECK_MSG(probe != NULL, "%s", err);
  if (!probe) CHECK_DONE();
  printf("back end %s: %s\n", render_backend(probe), render_gl_renderer(probe));
  test_opts(&o, probe);
  render_destroy(probe);
  CHECK(mkdtemp(dir) != NULL);

  r = render_create(NULL, &o, &s, err, sizeof err);
  CHECK_MSG(r != NULL, "%s", err);
  if (r) {
    render_set_id_mode(r, 1);
    test_geometry(r);
    render_destroy(r);
  }
  /* x_scale exaggerates the displacement, and only that */
  {
    cp_scene s2 = s;
    s2.x_scale = 2.5;
    r = render_create(NULL, &o, &s2, err, sizeof err);
    if (r) {
      uint8_t *a = malloc(W * H * 3);
      cp_frame f0 = frame(0, 0, 0), f1 = frame(0.04, 0, 0);
      blob c0, c1;
      render_set_id_mode(r, 1);
      render_one(r, &f0, a);
      c0 = find(a, CP_ID_CART);
      render_one(r, &f1, a);
      c1 = find(a, CP_ID_CART);
      CHECK_NEAR(c1.cx - c0.cx, 2.5 * 0.04 * PX_PER_M, 0.5);
      free(a);
      render_destroy(r);
    }
  }
  test_overlay(&s);
  test_determinism(argv[0], dir);
  test_clip(&s);
  test_size(&s);
  test_shader_errors(&s, dir);
  test_bad_inputs(&s);
  fs_remove_tree(dir);
  CHECK_DONE();
}
