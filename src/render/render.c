/* render.c: the cart-pendulum scene drawn off screen with OpenGL 3.3 core. */
#include "render_int.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"
#include "fs.h"
#include "log.h"
#include "aa.h"
#include "shader.h"
#include "version.h"

#ifndef CP_SHADER_INSTALL_DIR
#define CP_SHADER_INSTALL_DIR "/usr/local/share/cartpend/shaders"
#endif

/* The context bound to this thread, so render_frame switches only if needed. */
static _Thread_local const cp_render *tl_current = NULL;

int render_shader_dir(cp_str *out) {
  const char *env = getenv("CARTPEND_SHADER_DIR");
  const char *cand[2] = {CP_SOURCE_DIR "/shaders", CP_SHADER_INSTALL_DIR};
  cp_str p = {0};
  int rc = -1;
  str_clear(out);
  /* an explicit directory is used as given, so a wrong one is reported */
  if (env && env[0]) return str_add(out, env);
  for (int i = 0; i < 2 && rc != 0; i++) {
    str_clear(&p);
    if (str_path(&p, cand[i], "scene.vert") == 0 && fs_exists(p.s)) rc = str_add(out, cand[i]);
  }
  str_free(&p);
  if (rc != 0) str_add(out, cand[1]);
  return rc;
}

/* ---- GL set-up ----------------------------------------------------------- */

static int gl_check(cp_render *r, const char *what, char *err, size_t errsz) {
  GLenum e = r->gl.GetError();
  if (e != GL_NO_ERROR) {
    snprintf(err, errsz, "%s: %s", what, glfn_error_name(e));
    return -1;
  }
  return 0;
}

/* A framebuffer with a colour renderbuffer and optionally a depth-stencil
 * renderbuffer, samples > 1 multisampled. */
static int make_fbo(cp_render *r, GLuint *fbo, GLuint *color, GLuint *depth, int samples,
                    char *err, size_t errsz) {
  const cp_gl *gl = &r->gl;
  GLsizei ns = samples > 1 ? samples : 0;
  GLenum st;
  gl->GenFramebuffers(1, fbo);
  gl->BindFramebuffer(GL_FRAMEBUFFER, *fbo);
  {
    gl->GenRenderbuffers(1, color);
    gl->BindRenderbuffer(GL_RENDERBUFFER, *color);
    gl->RenderbufferStorageMultisample(GL_RENDERBUFFER, ns, GL_RGBA8, r->w, r->h);
    gl->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, *color);
  }
  if (depth) {
    gl->GenRenderbuffers(1, depth);
    gl->BindRenderbuffer(GL_RENDERBUFFER, *depth);
    gl->RenderbufferStorageMultisample(GL_RENDERBUFFER, ns, GL_DEPTH24_STENCIL8, r->w, r->h);
    gl->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, *depth);
  }
  if (gl_check(r, "glRenderbufferStorageMultisample", err, errsz) != 0) return -1;
  st = gl->CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (st != GL_FRAMEBUFFER_COMPLETE) {
    snprintf(err, errsz, "glCheckFramebufferStatus: framebuffer incomplete (0x%x) at %dx%d, %d samples",
             (unsigned)st, r->w, r->h, samples);
    return -1;
  }
  return 0;
}

static int upload_static(cp_render *r, char *err, size_t errsz) {
  const cp_gl *gl = &r->gl;
  cp_mesh m = {0};
  size_t start;
  start = m.n; mesh_cube(&m); r->first[SH_CUBE] = (GLint)start; r->count[SH_CUBE] = (GLsizei)(m.n - start);
  start = m.n; mesh_cylinder_x(&m, 32); r->first[SH_CYL] = (GLint)start; r->count[SH_CYL] = (GLsizei)(m.n - start);
  start = m.n; mesh_cone_x(&m, 32); r->first[SH_CONE] = (GLint)start; r->count[SH_CONE] = (GLsizei)(m.n - start);
  if (m.oom) {
    mesh_free(&m);
    snprintf(err, errsz, "render: out of memory building meshes");
    return -1;
  }
  gl->GenVertexArrays(1, &r->vao);
  gl->BindVertexArray(r->vao);
  gl->GenBuffers(1, &r->vbo_static);
  gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_static);
  gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(m.n * 6 * sizeof(float)), m.v, GL_STATIC_DRAW);
  mesh_free(&m);
  gl->GenBuffers(1, &r->vbo_dyn);
  return gl_check(r, "glBufferData (static meshes)", err, errsz);
}

/* point the two attributes at buffer b */
static void bind_attribs(const cp_gl *gl, GLuint b) {
  gl->BindBuffer(GL_ARRAY_BUFFER, b);
  gl->VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (const void *)0);
  gl->VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), (const void *)(3 * sizeof(float)));
  gl->EnableVertexAttribArray(0);
  gl->EnableVertexAttribArray(1);
}

int render_check_size(int w, int h, char *err, size_t errsz) {
  if (w < CP_RENDER_MIN_DIM || h < CP_RENDER_MIN_DIM || w > CP_RENDER_MAX_DIM || h > CP_RENDER_MAX_DIM) {
    snprintf(err, errsz, "render: picture size %dx%d outside %d..%d pixels per side", w, h, CP_RENDER_MIN_DIM,
             CP_RENDER_MAX_DIM);
    return -1;
  }
  if ((double)w * (double)h > (double)CP_RENDER_MAX_PIXELS) {
    snprintf(err, errsz, "render: picture size %dx%d has more than %d pixels (8K UHD)", w, h, CP_RENDER_MAX_PIXELS);
    return -1;
  }
  return 0;
}

/* build scene.vert + fs into p and look up its uniforms */
static int load_prog(cp_render *r, const char *dir, const char *fs, cp_prog *p, char *err, size_t errsz) {
  const cp_gl *gl = &r->gl;
  if (shader_build(gl, dir, "scene.vert", fs, &p->id, err, errsz) != 0) return -1;
  p->model = gl->GetUniformLocation(p->id, "u_model");
  p->normal = gl->GetUniformLocation(p->id, "u_normal");
  p->viewproj = gl->GetUniformLocation(p->id, "u_viewproj");
  p->color = gl->GetUniformLocation(p->id, "u_color");
  p->eye = gl->GetUniformLocation(p->id, "u_eye");
  p->light = gl->GetUniformLocation(p->id, "u_light");
  p->shine = gl->GetUniformLocation(p->id, "u_shine");
  if (p->model < 0 || p->viewproj < 0 || p->color < 0) {
    snprintf(err, errsz, "%s/scene.vert + %s: uniforms u_model, u_viewproj and u_color must be used", dir, fs);
    return -1;
  }
  return 0;
}

cp_render *render_create(const char *backend, const cp_anim_opts *opts, const cp_scene *scene, char *err,
                         size_t errsz) {
  cp_render *r;
  cp_str dir = {0};
  const char *ver, *ren;
  GLint major = 0, minor = 0, maxs = 1, maxrb = 0;
  if (render_check_size(opts->width, opts->height, err, errsz) != 0) return NULL;
  if (!(scene->l_m > 0) || !isfinite(scene->x_scale) || !(scene->spring_rest_m > 0)) {
    snprintf(err, errsz, "render: scene needs link length > 0, spring rest length > 0, finite x_scale");
    return NULL;
  }
  r = calloc(1, sizeof *r);
  if (!r) {
    snprintf(err, errsz, "render: out of memory");
    return NULL;
  }
  r->o = *opts;
  r->s = *scene;
  r->w = opts->width;
  r->h = opts->height;
  if (!backend || !backend[0]) backend = opts->backend;
  if (glctx_create(&r->ctx, backend, err, errsz) != 0) {
    free(r);
    return NULL;
  }
  tl_current = r;
  if (glfn_load(&r->gl, r->ctx.getproc, err, errsz) != 0) goto fail;
  /* the context must really be 3.3 core or later */
  ver = (const char *)r->gl.GetString(GL_VERSION);
  ren = (const char *)r->gl.GetString(GL_RENDERER);
  r->gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  r->gl.GetIntegerv(GL_MINOR_VERSION, &minor);
  if (!ver || major * 10 + minor < 33) {
    snprintf(err, errsz, "%s: OpenGL 3.3 core needed, got GL_VERSION \"%s\"", r->ctx.name, ver ? ver : "(null)");
    goto fail;
  }
  snprintf(r->renderer, sizeof r->renderer, "%s", ren ? ren : "unknown");
  r->gl.GetIntegerv(GL_MAX_SAMPLES, &maxs);
  r->gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxrb);
  if (r->w > maxrb || r->h > maxrb) {
    snprintf(err, errsz, "render: %dx%d exceeds GL_MAX_RENDERBUFFER_SIZE %d", r->w, r->h, maxrb);
    goto fail;
  }
  r->aa = opts->msaa >= 2 ? AA_MSAA : opts->msaa == 1 ? AA_FXAA : AA_NONE;
  r->samples = opts->msaa >= 2 ? opts->msaa : 1;
  if (r->samples > maxs) {
    log_warn("render", "%d MSAA samples requested, %s supports %d: using %d", r->samples, r->renderer, maxs, maxs);
    r->samples = maxs;
    if (maxs < 2) r->aa = AA_FXAA;
  }
  /* shaders from files */
  if (render_shader_dir(&dir) != 0) {
    snprintf(err, errsz, "render: no shader directory: set CARTPEND_SHADER_DIR (looked in %s/shaders and %s)",
             CP_SOURCE_DIR, CP_SHADER_INSTALL_DIR);
    goto fail;
  }
  if (load_prog(r, dir.s, "scene.frag", &r->lit, err, errsz) != 0 ||
      load_prog(r, dir.s, "flat.frag", &r->flat, err, errsz) != 0)
    goto fail;
  /* framebuffers: draw target (multisampled when asked) and resolve target */
  if (make_fbo(r, &r->fbo_draw, &r->rb_color, &r->rb_depth, r->aa == AA_MSAA ? r->samples : 1, err,
               errsz) != 0)
    goto fail;
  if (r->aa == AA_MSAA && make_fbo(r, &r->fbo_res, &r->rb_res, NULL, 1, err, errsz) != 0) goto fail;
  if (upload_static(r, err, errsz) != 0) goto fail;
  r->clip = 1;
  if (!(r->raw.rgba = malloc((size_t)r->w * (size_t)r->h * CP_RAW_BPP)) ||
      !(r->post = render_post_create(opts, err, errsz))) {
    if (!r->raw.rgba) snprintf(err, errsz, "render: out of memory for a %dx%d frame", r->w, r->h);
    goto fail;
  }
  {
    double Lv[3] = {-0.25, 1.0, 0.3}, n = sqrt(Lv[0] * Lv[0] + Lv[1] * Lv[1] + Lv[2] * Lv[2]);
    for (int i = 0; i < 3; i++) r->light[i] = Lv[i] / n;
  }
  render_camera_setup(r);
  log_debug("render", "%s: %s, GL %s, %dx%d, %d samples, shaders from %s", r->ctx.name, r->renderer, ver, r->w,
            r->h, r->samples, dir.s);
  str_free(&dir);
  return r;
fail:
  str_free(&dir);
  render_destroy(r);
  return NULL;
}

int render_probe(const char *backend, char *err, size_t errsz) {
  cp_glctx c;
  int rc = glctx_create(&c, backend, err, errsz);
  if (rc == 0) glctx_destroy(&c);
  /* the probe's context was current: no renderer's is any more */
  tl_current = NULL;
  return rc;
}

void render_set_id_mode(cp_render *r, int on) { r->id_mode = on; }

void render_set_clip(cp_render *r, int on) { r->clip = on; }

cp_render_times render_last_times(const cp_render *r) { return r->times; }

const char *render_backend(const cp_render *r) { return r->ctx.name; }

const char *render_gl_renderer(const cp_render *r) { return r->renderer; }

/* ---- drawing -------------------------------------------------------------- */

static void id_rgb(unsigned id, float a[4]) {
  a[0] = (float)((id >> 16) & 255) / 255.0f;
  a[1] = (float)((id >> 8) & 255) / 255.0f;
  a[2] = (float)(id & 255) / 255.0f;
  a[3] = 1;
}

static void set_model(const cp_render *r, const cp_prog *p, const cp_m4 m) {
  float mf[16], nf[9];
  for (int i = 0; i < 16; i++) mf[i] = (float)m[i];
  r->gl.UniformMatrix4fv(p->model, 1, GL_FALSE, mf);
  if (p->normal >= 0) {
    m4_normal(nf, m);
    r->gl.UniformMatrix3fv(p->normal, 1, GL_FALSE, nf);
  }
}

static void draw_shape(const cp_render *r, int shape) {
  if (shape == SH_HELIX)
    r->gl.DrawArrays(GL_TRIANGLES, 0, (GLsizei)r->helix.n);
  else
    r->gl.DrawArrays(GL_TRIANGLES, r->first[shape], r->count[shape]);
}

/* bind the buffer holding shape's vertices if it differs from the current one */
static void use_buffer(const cp_render *r, int shape, int *bound) {
  int want = shape == SH_HELIX;
  if (*bound != want) {
    bind_attribs(&r->gl, want ? r->vbo_dyn : r->vbo_static);
    *bound = want;
  }
}

/* make p current and give it the per-frame uniforms */
static void use_prog(const cp_render *r, const cp_prog *p) {
  const cp_gl *gl = &r->gl;
  float vp[16];
  for (int i = 0; i < 16; i++) vp[i] = (float)r->viewproj[i];
  gl->UseProgram(p->id);
  gl->UniformMatrix4fv(p->viewproj, 1, GL_FALSE, vp);
  if (p->eye >= 0) {
    float e[3] = {(float)r->eye[0], (float)r->eye[1], (float)r->eye[2]};
    gl->Uniform3fv(p->eye, 1, e);
  }
  if (p->light >= 0) {
    float lf[3] = {(float)r->light[0], (float)r->light[1], (float)r->light[2]};
    gl->Uniform3fv(p->light, 1, lf);
  }
}

/* Parts (base plate included), then the shadows blended onto the floor. */
static void draw_scene(cp_render *r, const item *it, int n) {
  const cp_gl *gl = &r->gl;
  const cp_prog *parts = r->id_mode ? &r->flat : &r->lit;
  layout L;
  float c[4];
  int bound = -1;
  render_layout_get(&r->s, &L);
  /* the winding flips with the y-flipped projection */
  gl->Enable(GL_DEPTH_TEST);
  gl->DepthFunc(GL_LESS);
  gl->Enable(GL_CULL_FACE);
  gl->CullFace(GL_BACK);
  gl->FrontFace(GL_CW);
  gl->DepthMask(GL_TRUE);
  gl->Disable(GL_BLEND);
  gl->Disable(GL_STENCIL_TEST);

  /* the parts, lit (or flat in the test mode) */
  use_prog(r, parts);
  for (int i = 0; i < n; i++) {
    if (r->id_mode) {
      id_rgb(it[i].id, c);
    } else {
      c[0] = it[i].rgb[0]; c[1] = it[i].rgb[1]; c[2] = it[i].rgb[2]; c[3] = 1;
    }
    use_buffer(r, it[i].shape, &bound);
    gl->Uniform4fv(parts->color, 1, c);
    if (parts->shine >= 0) gl->Uniform1f(parts->shine, it[i].shine);
    set_model(r, parts, it[i].model);
    draw_shape(r, it[i].shape);
  }

  if (r->id_mode) return;

  /* planar shadows on the floor plane y = 0 (the base plate's top, and
   * beyond it the background acts as a seamless floor), blended once per
   * pixel (stencil).  Culling stays on: a closed mesh flattened onto the
   * plane covers its shadow twice, once per winding, and one is enough. */
  {
    cp_m4 sh, m;
    m4_shadow(sh, r->light, 0.0);
    use_prog(r, &r->flat);
    gl->DepthMask(GL_FALSE);
    gl->DepthFunc(GL_LEQUAL);
    gl->Enable(GL_POLYGON_OFFSET_FILL);
    gl->PolygonOffset(-1.0f, -1.0f);
    gl->Enable(GL_BLEND);
    gl->BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    gl->Enable(GL_STENCIL_TEST);
    gl->StencilFunc(GL_EQUAL, 0, 0xff);
    gl->StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
    c[0] = 0.10f; c[1] = 0.10f; c[2] = 0.12f; c[3] = 0.16f;
    gl->Uniform4fv(r->flat.color, 1, c);
    for (int i = 0; i < n; i++) {
      if (!it[i].shadow) continue;
      use_buffer(r, it[i].shape, &bound);
      m4_mul(m, sh, it[i].model);
      set_model(r, &r->flat, m);
      draw_shape(r, it[i].shape);
    }
    gl->Disable(GL_STENCIL_TEST);
    gl->Disable(GL_BLEND);
    gl->Disable(GL_POLYGON_OFFSET_FILL);
    gl->DepthMask(GL_TRUE);
    gl->DepthFunc(GL_LESS);
  }
}

/* ---- the frame's rectangle --------------------------------------------- */

/* Grow the pixel bounds b (min x, min y, max x, max y) by the corners of
 * the box lo..hi placed by m.  -1 when a corner is behind the eye (its
 * projection bounds nothing) or not finite. */
static int grow_bounds(const cp_render *r, const cp_m4 m, const double lo[3], const double hi[3], double b[4]) {
  cp_m4 c;
  m4_mul(c, r->viewproj, m);
  for (int k = 0; k < 8; k++) {
    double p[3] = {k & 1 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 4 ? hi[2] : lo[2]}, q[4], x, y;
    for (int i = 0; i < 4; i++) q[i] = c[i] * p[0] + c[4 + i] * p[1] + c[8 + i] * p[2] + c[12 + i];
    if (!(q[3] > 0)) return -1;
    x = (q[0] / q[3] * 0.5 + 0.5) * r->w;
    y = (q[1] / q[3] * 0.5 + 0.5) * r->h;
    if (!isfinite(x) || !isfinite(y)) return -1;
    b[0] = x < b[0] ? x : b[0], b[1] = y < b[1] ? y : b[1];
    b[2] = x > b[2] ? x : b[2], b[3] = y > b[3] ? y : b[3];
  }
  return 0;
}

/* The rectangle (x, y, w, h; rows top first, which are GL's rows too: the
 * projection flips y) that holds every pixel the items (and their shadows)
 * can cover: the bounds of their boxes' projected corners, 2 pixels wider
 * than the pixel centres inside need.  -1: draw the whole frame. */
static int frame_box(const cp_render *r, const item *it, int n, int box[4]) {
  static const double cube_lo[3] = {-0.5, -0.5, -0.5}, cube_hi[3] = {0.5, 0.5, 0.5};
  static const double cyl_lo[3] = {0, -1, -1}, cyl_hi[3] = {1, 1, 1};
  double hlo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hhi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  double b[4] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  cp_m4 sh, m;
  int x0, y0, x1, y1;
  for (size_t v = 0; v < r->helix.n; v++)
    for (int i = 0; i < 3; i++) {
      double c = r->helix.v[6 * v + (size_t)i];
      hlo[i] = c < hlo[i] ? c : hlo[i];
      hhi[i] = c > hhi[i] ? c : hhi[i];
    }
  m4_shadow(sh, r->light, 0.0);
  for (int i = 0; i < n; i++) {
    const double *lo = it[i].shape == SH_CUBE ? cube_lo : it[i].shape == SH_HELIX ? hlo : cyl_lo;
    const double *hi = it[i].shape == SH_CUBE ? cube_hi : it[i].shape == SH_HELIX ? hhi : cyl_hi;
    if (it[i].shape == SH_HELIX && !r->helix.n) continue;
    if (grow_bounds(r, it[i].model, lo, hi, b) != 0) return -1;
    if (it[i].shadow && !r->id_mode) {
      m4_mul(m, sh, it[i].model);
      if (grow_bounds(r, m, lo, hi, b) != 0) return -1;
    }
  }
  /* nothing to draw: an empty rectangle */
  if (!(b[0] <= b[2])) {
    box[0] = box[1] = box[2] = box[3] = 0;
    return 0;
  }
  x0 = b[0] < 2 ? 0 : b[0] - 2 > r->w ? r->w : (int)floor(b[0] - 2);
  y0 = b[1] < 2 ? 0 : b[1] - 2 > r->h ? r->h : (int)floor(b[1] - 2);
  x1 = b[2] > r->w - 2 ? r->w : b[2] + 2 < 0 ? 0 : (int)ceil(b[2] + 2);
  y1 = b[3] > r->h - 2 ? r->h : b[3] + 2 < 0 ? 0 : (int)ceil(b[3] + 2);
  box[0] = x0, box[1] = y0;
  box[2] = x1 > x0 ? x1 - x0 : 0, box[3] = y1 > y0 ? y1 - y0 : 0;
  return 0;
}

static void set_clear_color(const cp_render *r) {
  if (r->id_mode)
    r->gl.ClearColor(1, 1, 1, 1);
  else
    r->gl.ClearColor((GLfloat)r->o.bg[0], (GLfloat)r->o.bg[1], (GLfloat)r->o.bg[2], 1);
}

/* The background pixel of the current mode as GL stores it: one whole clear
 * and a one-pixel read, the first time (the draw framebuffer is bound). */
static int bg_pixel(cp_render *r, uint32_t *px, char *err, size_t errsz) {
  int m = r->id_mode != 0;
  if (!r->bgpx_known[m]) {
    uint8_t b[4];
    set_clear_color(r);
    r->gl.Clear(GL_COLOR_BUFFER_BIT);
    r->gl.BindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo_draw);
    r->gl.ReadBuffer(GL_COLOR_ATTACHMENT0);
    r->gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    r->gl.ReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, b);
    if (gl_check(r, "glReadPixels (background)", err, errsz) != 0) return -1;
    memcpy(&r->bgpx[m], b, 4);
    r->bgpx_known[m] = 1;
  }
  *px = r->bgpx[m];
  return 0;
}

/* n pixels of value v from p */
static void fill_px(uint8_t *p, size_t n, uint32_t v) {
  for (size_t i = 0; i < n; i++) memcpy(p + 4 * i, &v, 4);
}

/* Background into out where its last frame reached and box does not (all
 * of it when nothing is known or the background changed). */
static void fill_background(const cp_render *r, cp_raw *out, const int box[4], uint32_t bg) {
  const size_t w = (size_t)r->w;
  const int *o = out->box;
  if (!out->known || out->bg != bg) {
    fill_px(out->rgba, w * (size_t)r->h, bg);
    return;
  }
  for (int y = o[1]; y < o[1] + o[3]; y++) {
    uint8_t *row = out->rgba + 4 * (size_t)y * w;
    int a = o[0], e = o[0] + o[2];
    if (y < box[1] || y >= box[1] + box[3] || box[2] == 0) {
      fill_px(row + 4 * (size_t)a, (size_t)(e - a), bg);
      continue;
    }
    /* left and right of the new rectangle */
    if (a < box[0]) fill_px(row + 4 * (size_t)a, (size_t)((e < box[0] ? e : box[0]) - a), bg);
    if (e > box[0] + box[2]) {
      int s = a > box[0] + box[2] ? a : box[0] + box[2];
      fill_px(row + 4 * (size_t)s, (size_t)(e - s), bg);
    }
  }
}

int render_frame_raw(cp_render *r, const cp_frame *f, cp_raw *out, char *err, size_t errsz) {
  const cp_gl *gl = &r->gl;
  item it[MAX_ITEMS];
  int n, clip, box[4] = {0, 0, r->w, r->h};
  uint32_t bg = 0;
  double t0, t1;
  if (!isfinite(f->X_m) || !isfinite(f->theta)) {
    snprintf(err, errsz, "render: non-finite frame state (X = %g m, theta = %g rad)", f->X_m, f->theta);
    return -1;
  }
  if (tl_current != r) {
    if (r->ctx.make_current(r->ctx.impl, err, errsz) != 0) return -1;
    tl_current = r;
  }
  t0 = cp_now();
  n = render_items_build(r, f, it);
  if (n < 0) {
    snprintf(err, errsz, "render: out of memory building the spring");
    return -1;
  }
  /* dynamic buffer: the spring of this frame */
  gl->BindVertexArray(r->vao);
  gl->BindBuffer(GL_ARRAY_BUFFER, r->vbo_dyn);
  if (r->helix.n > r->dyn_cap) {
    gl->BufferData(GL_ARRAY_BUFFER, (GLsizeiptr)(r->helix.n * 6 * sizeof(float)), r->helix.v, GL_STREAM_DRAW);
    r->dyn_cap = r->helix.n;
  } else {
    gl->BufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)(r->helix.n * 6 * sizeof(float)), r->helix.v);
  }
  gl->BindFramebuffer(GL_FRAMEBUFFER, r->fbo_draw);
  gl->Viewport(0, 0, r->w, r->h);
  /* only the frame's rectangle is read (not with MSAA: the resolve is whole) */
  clip = r->clip && r->aa != AA_MSAA;
  if (clip && bg_pixel(r, &bg, err, errsz) != 0) return -1;
  if (clip && frame_box(r, it, n, box) != 0) {
    box[0] = box[1] = 0, box[2] = r->w, box[3] = r->h;
  }
  /* the whole frame is cleared and drawn: a scissored clear costs llvmpipe
   * a drawn quad, more than its tile clears (bench: +0.7 ms a frame) */
  set_clear_color(r);
  gl->StencilMask(0xff);
  gl->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  draw_scene(r, it, n);
  /* resolve the multisampled picture */
  if (r->aa == AA_MSAA) {
    gl->BindFramebuffer(GL_READ_FRAMEBUFFER, r->fbo_draw);
    gl->BindFramebuffer(GL_DRAW_FRAMEBUFFER, r->fbo_res);
    gl->BlitFramebuffer(0, 0, r->w, r->h, 0, 0, r->w, r->h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
  gl->Finish();
  if (gl_check(r, "drawing the scene (glDrawArrays/glBlitFramebuffer)", err, errsz) != 0) return -1;
  t1 = cp_now();
  if (clip) fill_background(r, out, box, bg);
  gl->BindFramebuffer(GL_READ_FRAMEBUFFER, r->aa == AA_MSAA ? r->fbo_res : r->fbo_draw);
  gl->ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl->PixelStorei(GL_PACK_ROW_LENGTH, r->w);
  if (box[2] > 0 && box[3] > 0)
    gl->ReadPixels(box[0], box[1], box[2], box[3], GL_RGBA, GL_UNSIGNED_BYTE,
                   out->rgba + CP_RAW_BPP * ((size_t)box[1] * (size_t)r->w + (size_t)box[0]));
  gl->PixelStorei(GL_PACK_ROW_LENGTH, 0);
  if (gl_check(r, "glReadPixels", err, errsz) != 0) return -1;
  memcpy(out->box, box, sizeof out->box);
  out->known = clip;
  out->bg = bg;
  r->times.draw_s = t1 - t0;
  r->times.readback_s = cp_now() - t1;
  r->times.post_s = 0;
  return 0;
}

int render_frame(cp_render *r, const cp_frame *f, uint8_t *rgb_out, char *err, size_t errsz) {
  double t0;
  if (render_frame_raw(r, f, &r->raw, err, errsz) != 0) return -1;
  t0 = cp_now();
  /* the test mode keeps its flat colours: no anti-aliasing, no text */
  if (r->id_mode) {
    aa_rgb_copy(r->raw.rgba, rgb_out, (size_t)r->w * 3, r->w, r->h, NULL, 0);
    return 0;
  }
  if (render_post_apply(r->post, f, &r->raw, rgb_out, 0, err, errsz) != 0) return -1;
  r->times.post_s = cp_now() - t0;
  return 0;
}

void render_destroy(cp_render *r) {
  if (!r) return;
  if (r->ctx.impl) {
    const cp_gl *gl = &r->gl;
    char e[256];
    /* GL objects belong to the context: make it current, delete, then drop it */
    if (gl->DeleteBuffers && r->ctx.make_current(r->ctx.impl, e, sizeof e) == 0) {
      if (r->vbo_static) gl->DeleteBuffers(1, &r->vbo_static);
      if (r->vbo_dyn) gl->DeleteBuffers(1, &r->vbo_dyn);
      if (r->vao) gl->DeleteVertexArrays(1, &r->vao);
      if (r->lit.id) gl->DeleteProgram(r->lit.id);
      if (r->flat.id) gl->DeleteProgram(r->flat.id);
      if (r->fbo_draw) gl->DeleteFramebuffers(1, &r->fbo_draw);
      if (r->fbo_res) gl->DeleteFramebuffers(1, &r->fbo_res);
      if (r->rb_color) gl->DeleteRenderbuffers(1, &r->rb_color);
      if (r->rb_depth) gl->DeleteRenderbuffers(1, &r->rb_depth);
      if (r->rb_res) gl->DeleteRenderbuffers(1, &r->rb_res);

    }
    glctx_destroy(&r->ctx);
  }
  /* whatever was current on this thread is not any more */
  tl_current = NULL;
  render_post_destroy(r->post);
  free(r->raw.rgba);
  mesh_free(&r->helix);
  free(r);
}
