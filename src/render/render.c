/* render.c: the cart-pendulum scene drawn off screen with OpenGL 3.3 core. */
#include "render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fs.h"
#include "glctx.h"
#include "glfn.h"
#include "log.h"
#include "mesh.h"
#include "aa.h"
#include "overlay.h"
#include "shader.h"
#include "version.h"

#ifndef CP_SHADER_INSTALL_DIR
#define CP_SHADER_INSTALL_DIR "/usr/local/share/cartpend/shaders"
#endif

/* Anti-aliasing: opts->msaa >= 2 multisamples on the GL side (slow on
 * llvmpipe), 1 runs FXAA on the CPU after the read-back (aa.h: the fast
 * default), 0 none (the test mode's flat colours). */
enum { AA_NONE, AA_FXAA, AA_MSAA };

/* Static shapes, ranges in the static vertex buffer. */
enum { SH_CUBE, SH_CYL, SH_CONE, SH_COUNT, SH_HELIX = SH_COUNT };

/* One thing to draw this frame. */
typedef struct {
  int shape;          /* SH_* */
  cp_m4 model;        /* model -> world */
  float rgb[3];       /* sRGB albedo */
  unsigned id;        /* CP_ID_* colour of the test mode */
  int shadow;         /* casts a ground shadow */
  float shine;        /* Blinn-Phong exponent */
} item;

#define MAX_ITEMS 48

/* A linked program and its uniforms (-1 where the shader has none). */
typedef struct {
  GLuint id;
  GLint model, normal, viewproj, color, eye, light, shine;
} cp_prog;

struct cp_render {
  cp_glctx ctx;
  cp_gl gl;
  cp_anim_opts o;
  cp_scene s;
  int w, h;                       /* pixels */
  int aa;                         /* AA_NONE, AA_FXAA or AA_MSAA */
  int samples;                    /* MSAA samples actually used (1 = none) */
  GLuint fbo_draw, rb_color, rb_depth;  /* drawn into (multisampled with AA_MSAA) */
  GLuint fbo_res, rb_res;         /* single-sample result of the MSAA resolve */
  uint8_t *raw;                   /* read-back before post-processing (w*h*4 RGBA) */
  cp_post *post;                  /* CPU anti-aliasing and overlay of render_frame */
  cp_prog lit, flat;              /* scene.frag, flat.frag */
  GLuint vao, vbo_static, vbo_dyn;
  GLint first[SH_COUNT];          /* first vertex of each static shape */
  GLsizei count[SH_COUNT];        /* vertices of each static shape */
  size_t dyn_cap;                 /* vertices the dynamic buffer holds */
  cp_mesh helix;                  /* rebuilt every frame */
  cp_m4 viewproj;                 /* world -> clip, y flipped */
  double eye[3];                  /* camera position, m */
  double light[3];                /* unit vector towards the key light */
  int id_mode;
  cp_render_times times;
  char renderer[160];
};

/* The context bound to this thread, so render_frame switches only if needed. */
static _Thread_local const cp_render *tl_current = NULL;

void render_scene_defaults(cp_scene *s, double l_m) {
  if (!(l_m > 0)) l_m = 1.0;
  s->l_m = l_m;
  s->cart_w_m = 0.5 * l_m;
  s->cart_h_m = 0.22 * l_m;
  s->cart_d_m = 0.30 * l_m;
  s->spring_rest_m = 1.0 * l_m;
  s->x_scale = 1.0;
  s->coils = 10;
}

void render_opts_defaults(cp_anim_opts *o) { case_anim_defaults(o); }

int render_shader_dir(char *out, size_t outsz) {
  const char *env = getenv("CARTPEND_SHADER_DIR");
  const char *cand[2] = {CP_SOURCE_DIR "/shaders", CP_SHADER_INSTALL_DIR};
  char p[1200];
  /* an explicit directory is used as given, so a wrong one is reported */
  if (env && env[0]) {
    snprintf(out, outsz, "%s", env);
    return 0;
  }
  for (int i = 0; i < 2; i++) {
    if (fs_join(p, sizeof p, cand[i], "scene.vert") == 0 && fs_exists(p)) {
      snprintf(out, outsz, "%s", cand[i]);
      return 0;
    }
  }
  snprintf(out, outsz, "%s", cand[1]);
  return -1;
}

/* ---- scene layout (m) ---------------------------------------------------- */

/* Heights and offsets derived from the link length. */
typedef struct {
  double l, cw, ch, cd;
  double beam_top, beam_h, beam_d;
  double rail_r, wheel_r, wheel_t, wheel_z;
  double yc;           /* cart body centre height */
  double zl;           /* plane of the link */
  double xw;           /* wall face (right side of the wall) */
  double xend;         /* right end of the rail */
  double ys, yd;       /* heights of spring and dashpot axes */
} layout;

static void get_layout(const cp_scene *s, layout *L) {
  double l = s->l_m;
  L->l = l;
  L->cw = s->cart_w_m;
  L->ch = s->cart_h_m;
  L->cd = s->cart_d_m;
  L->beam_top = 1.25 * l;
  L->beam_h = 0.07 * l;
  L->beam_d = L->cd + 0.12 * l;
  L->rail_r = 0.012 * l;
  L->wheel_r = 0.055 * l;
  L->wheel_t = 0.025 * l;
  L->wheel_z = 0.5 * L->cd + 0.02 * l;
  L->yc = L->beam_top + 2 * L->rail_r + L->wheel_r - 0.01 * l + 0.5 * L->ch;
  /* the link swings in front of the beam, clear of the front wheels */
  L->zl = 0.5 * L->beam_d + 0.04 * l;
  L->xw = -0.5 * L->cw - s->spring_rest_m;
  L->xend = 0.5 * L->cw + 1.0 * l;
  L->ys = L->yc + 0.045 * l;
  L->yd = L->yc - 0.055 * l;
}

void render_hinge_pos(const cp_render *r, double X_m, double p[3]) {
  layout L;
  get_layout(&r->s, &L);
  p[0] = r->s.x_scale * X_m;
  p[1] = L.yc;
  p[2] = L.zl;
}

void render_cart_center(const cp_render *r, double X_m, double p[3]) {
  layout L;
  get_layout(&r->s, &L);
  p[0] = r->s.x_scale * X_m;
  p[1] = L.yc;
  p[2] = 0;
}

/* model matrix of a box centred at c with sizes sz */
static void box_at(cp_m4 m, double cx, double cy, double cz, double sx, double sy, double sz) {
  cp_m4 t, s;
  m4_translate(t, cx, cy, cz);
  m4_scale(s, sx, sy, sz);
  m4_mul(m, t, s);
}

/* model matrix of a +x cylinder/cone from x0 (length len, radius rad) at (y, z) */
static void xcyl_at(cp_m4 m, double x0, double len, double rad, double y, double z) {
  cp_m4 t, s;
  m4_translate(t, x0, y, z);
  m4_scale(s, len, rad, rad);
  m4_mul(m, t, s);
}

/* model matrix of a cylinder along +z from z0 (length len, radius rad) at (x, y) */
static void zcyl_at(cp_m4 m, double x, double y, double z0, double len, double rad) {
  cp_m4 t, rot, s, tmp;
  m4_translate(t, x, y, z0);
  m4_rot_y(rot, -M_PI / 2); /* +x -> +z */
  m4_scale(s, len, rad, rad);
  m4_mul(tmp, rot, s);
  m4_mul(m, t, tmp);
}

static void set_rgb(float out[3], const double c[3]) {
  for (int i = 0; i < 3; i++) out[i] = (float)c[i];
}

static item *add(item *it, int *n, int shape, unsigned id, const double rgb[3], int shadow, float shine) {
  item *p = &it[(*n)++];
  p->shape = shape;
  p->id = id;
  set_rgb(p->rgb, rgb);
  p->shadow = shadow;
  p->shine = shine;
  return p;
}

/* Everything to draw for frame f; also rebuilds the spring helix. */
static int build_items(cp_render *r, const cp_frame *f, item *it) {
  static const double wall_c[3] = {0.74, 0.74, 0.72}, steel[3] = {0.46, 0.48, 0.52},
                      dark[3] = {0.22, 0.22, 0.24}, housing[3] = {0.58, 0.60, 0.64},
                      rod[3] = {0.82, 0.82, 0.84}, plate_c[3] = {0.80, 0.80, 0.78};
  layout L;
  int n = 0;
  item *p;
  double xc, xcl, th = f->theta, len;
  get_layout(&r->s, &L);
  xc = r->s.x_scale * f->X_m;
  xcl = xc - 0.5 * L.cw;

  /* base plate: the floor under the apparatus (a full floor would cost
   * llvmpipe a shaded pixel over half the frame) */
  p = add(it, &n, SH_CUBE, CP_ID_BG, plate_c, 0, 4);
  box_at(p->model, 0.5 * (L.xw + L.xend) - 0.05 * L.l, -0.02 * L.l, 0.15 * L.l, L.xend - L.xw + 0.7 * L.l, 0.04 * L.l,
         1.5 * L.l);
  /* wall anchor, floor to above the cart */
  p = add(it, &n, SH_CUBE, CP_ID_OTHER, wall_c, 0, 8);
  box_at(p->model, L.xw - 0.04 * L.l, 0.8 * L.l, 0, 0.08 * L.l, 1.6 * L.l, 0.9 * L.l);
  /* rail beam from the wall to its end post, two rails on top */
  p = add(it, &n, SH_CUBE, CP_ID_OTHER, steel, 1, 24);
  box_at(p->model, 0.5 * (L.xw + L.xend), L.beam_top - 0.5 * L.beam_h, 0, L.xend - L.xw, L.beam_h, L.beam_d);
  p = add(it, &n, SH_CUBE, CP_ID_OTHER, steel, 1, 24);
  box_at(p->model, L.xend - 0.04 * L.l, 0.5 * (L.beam_top - L.beam_h), 0, 0.06 * L.l, L.beam_top - L.beam_h,
         0.08 * L.l);
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    p = add(it, &n, SH_CYL, CP_ID_OTHER, rod, 0, 48);
    xcyl_at(p->model, L.xw, L.xend - L.xw, L.rail_r, L.beam_top + L.rail_r, sgn * L.wheel_z);
  }
  /* cart body and four wheels */
  p = add(it, &n, SH_CUBE, CP_ID_CART, r->o.cart_rgb, 1, 32);
  box_at(p->model, xc, L.yc, 0, L.cw, L.ch, L.cd);
  for (int i = 0; i < 4; i++) {
    double wx = xc + (i & 1 ? 0.3 : -0.3) * L.cw, wz = (i & 2 ? 1 : -1) * L.wheel_z;
    p = add(it, &n, SH_CYL, CP_ID_CART, dark, 1, 16);
    zcyl_at(p->model, wx, L.beam_top + 2 * L.rail_r + L.wheel_r, wz - 0.5 * L.wheel_t, L.wheel_t, L.wheel_r);
  }
  /* dashpot: housing on the wall, piston rod from the cart */
  p = add(it, &n, SH_CYL, CP_ID_OTHER, housing, 1, 32);
  xcyl_at(p->model, L.xw, 0.45 * r->s.spring_rest_m, 0.035 * L.l, L.yd, 0);
  len = xcl - (L.xw + 0.15 * r->s.spring_rest_m);
  if (len > 0) {
    p = add(it, &n, SH_CYL, CP_ID_OTHER, rod, 1, 48);
    xcyl_at(p->model, L.xw + 0.15 * r->s.spring_rest_m, len, 0.011 * L.l, L.yd, 0);
  }
  /* spring: helix from the wall to the cart's left face, in world coordinates */
  mesh_clear(&r->helix);
  mesh_helix_x(&r->helix, L.xw, xcl, 0.04 * L.l, 0.009 * L.l, r->s.coils, 16, 6);
  if (r->helix.oom) return -1;
  p = add(it, &n, SH_HELIX, CP_ID_SPRING, r->o.spring_rgb, 1, 40);
  m4_translate(p->model, 0, L.ys, 0);
  /* hinge pin from the cart's front face through the link */
  p = add(it, &n, SH_CYL, CP_ID_OTHER, dark, 0, 32);
  zcyl_at(p->model, xc, L.yc, 0.5 * L.cd, L.zl - 0.5 * L.cd + 0.03 * L.l, 0.022 * L.l);
  /* the link: a slender box from the hinge, rotated by theta about z */
  {
    cp_m4 t, rz, b, tmp;
    double over = 0.04 * L.l; /* the bar reaches a little past the hinge */
    p = add(it, &n, SH_CUBE, CP_ID_LINK, r->o.link_rgb, 1, 32);
    m4_translate(t, xc, L.yc, L.zl);
    m4_rot_z(rz, th);
    box_at(b, 0, -0.5 * (L.l - over), 0, 0.045 * L.l, L.l + over, 0.03 * L.l);
    m4_mul(tmp, rz, b);
    m4_mul(p->model, t, tmp);
  }
  /* force arrow: tail at the link's lower end, horizontal, length ~ F */
  if (f->force_max_N > 0 && isfinite(f->force_N)) {
    double frac = fabs(f->force_N) / f->force_max_N;
    double alen, hl, hr, tip[3];
    if (frac > 1.25) frac = 1.25;
    alen = 0.5 * L.l * frac;
    if (alen > 1e-3 * L.l) {
      cp_m4 t, rot, s, tmp;
      double dir = f->force_N >= 0 ? 1 : -1;
      tip[0] = xc + L.l * sin(th);
      tip[1] = L.yc - L.l * cos(th);
      tip[2] = L.zl;
      hl = alen < 0.18 * L.l ? 0.5 * alen : 0.09 * L.l;
      hr = 0.4 * hl;
      m4_translate(t, tip[0], tip[1], tip[2]);
      m4_rot_y(rot, dir > 0 ? 0 : M_PI); /* +x -> -x for a negative force */
      p = add(it, &n, SH_CYL, CP_ID_ARROW, r->o.arrow_rgb, 1, 24);
      m4_scale(s, alen - hl, 0.012 * L.l, 0.012 * L.l);
      m4_mul(tmp, rot, s);
      m4_mul(p->model, t, tmp);
      p = add(it, &n, SH_CONE, CP_ID_ARROW, r->o.arrow_rgb, 1, 24);
      {
        cp_m4 t2, s2;
        m4_translate(t2, alen - hl, 0, 0);
        m4_scale(s2, hl, hr, hr);
        m4_mul(tmp, t2, s2);
        m4_mul(tmp, rot, tmp);
        m4_mul(p->model, t, tmp);
      }
    }
  }
  return n;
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

/* camera: the given one, or an automatic framing of wall, cart and rail */
static void setup_camera(cp_render *r) {
  layout L;
  double eye[3], tgt[3], aspect = (double)r->w / r->h, dist, W, H;
  cp_m4 view, proj;
  int autocam = r->o.cam_eye[0] == r->o.cam_target[0] && r->o.cam_eye[1] == r->o.cam_target[1] &&
                r->o.cam_eye[2] == r->o.cam_target[2];
  get_layout(&r->s, &L);
  /* frame the floor to the top of the link's reach (it may swing over) */
  W = (L.xend - L.xw) + 0.5 * L.l;
  H = L.yc + 1.1 * L.l;
  if (autocam) {
    tgt[0] = 0.5 * (L.xw + L.xend);
    tgt[1] = 0.47 * H;
    tgt[2] = 0;
    if (r->o.fov_deg > 0) {
      double tv = tan(0.5 * r->o.fov_deg * M_PI / 180), d[3] = {0.15, 0.32, 1.0}, n;
      dist = fmax(0.5 * H / tv, 0.5 * W / (tv * aspect)) * 1.05;
      n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int i = 0; i < 3; i++) eye[i] = tgt[i] + dist * d[i] / n;
    } else {
      eye[0] = tgt[0];
      eye[1] = tgt[1];
      eye[2] = tgt[2] + 10 * L.l;
    }
  } else {
    memcpy(eye, r->o.cam_eye, sizeof eye);
    memcpy(tgt, r->o.cam_target, sizeof tgt);
  }
  dist = sqrt((eye[0] - tgt[0]) * (eye[0] - tgt[0]) + (eye[1] - tgt[1]) * (eye[1] - tgt[1]) +
              (eye[2] - tgt[2]) * (eye[2] - tgt[2]));
  m4_lookat(view, eye, tgt);
  if (r->o.fov_deg > 0) {
    m4_perspective(proj, r->o.fov_deg * M_PI / 180, aspect, 0.05 * dist, 20 * dist + 20 * L.l);
  } else {
    double oh = r->o.ortho_height > 0 ? r->o.ortho_height : 1.1 * fmax(H, W / aspect);
    m4_ortho(proj, -0.5 * oh * aspect, 0.5 * oh * aspect, -0.5 * oh, 0.5 * oh, 0.05 * dist, 20 * dist + 20 * L.l);
  }
  /* flip y so that glReadPixels' bottom-up rows come out top row first */
  proj[1] = -proj[1]; proj[5] = -proj[5]; proj[9] = -proj[9]; proj[13] = -proj[13];
  m4_mul(r->viewproj, proj, view);
  memcpy(r->eye, eye, sizeof eye);
}

void render_project(const cp_render *r, const double p[3], double px[2]) {
  double c[4];
  for (int i = 0; i < 4; i++)
    c[i] = r->viewproj[i] * p[0] + r->viewproj[4 + i] * p[1] + r->viewproj[8 + i] * p[2] + r->viewproj[12 + i];
  /* y is already flipped: clip y = -1 is the top row */
  px[0] = (c[0] / c[3] * 0.5 + 0.5) * r->w;
  px[1] = (c[1] / c[3] * 0.5 + 0.5) * r->h;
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
  char dir[1024];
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
  if (render_shader_dir(dir, sizeof dir) != 0) {
    snprintf(err, errsz, "render: no shader directory: set CARTPEND_SHADER_DIR (looked in %s/shaders and %s)",
             CP_SOURCE_DIR, CP_SHADER_INSTALL_DIR);
    goto fail;
  }
  if (load_prog(r, dir, "scene.frag", &r->lit, err, errsz) != 0 ||
      load_prog(r, dir, "flat.frag", &r->flat, err, errsz) != 0)
    goto fail;
  /* framebuffers: draw target (multisampled when asked) and resolve target */
  if (make_fbo(r, &r->fbo_draw, &r->rb_color, &r->rb_depth, r->aa == AA_MSAA ? r->samples : 1, err,
               errsz) != 0)
    goto fail;
  if (r->aa == AA_MSAA && make_fbo(r, &r->fbo_res, &r->rb_res, NULL, 1, err, errsz) != 0) goto fail;
  if (upload_static(r, err, errsz) != 0) goto fail;
  if (!(r->raw = malloc((size_t)r->w * (size_t)r->h * 4)) || !(r->post = render_post_create(opts, err, errsz))) {
    if (!r->raw) snprintf(err, errsz, "render: out of memory for a %dx%d frame", r->w, r->h);
    goto fail;
  }
  {
    double Lv[3] = {-0.25, 1.0, 0.3}, n = sqrt(Lv[0] * Lv[0] + Lv[1] * Lv[1] + Lv[2] * Lv[2]);
    for (int i = 0; i < 3; i++) r->light[i] = Lv[i] / n;
  }
  setup_camera(r);
  log_debug("render", "%s: %s, GL %s, %dx%d, %d samples, shaders from %s", r->ctx.name, r->renderer, ver, r->w,
            r->h, r->samples, dir);
  return r;
fail:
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
  get_layout(&r->s, &L);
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

int render_frame_raw(cp_render *r, const cp_frame *f, uint8_t *rgba_out, char *err, size_t errsz) {
  const cp_gl *gl = &r->gl;
  item it[MAX_ITEMS];
  int n;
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
  n = build_items(r, f, it);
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
  if (r->id_mode)
    gl->ClearColor(1, 1, 1, 1);
  else
    gl->ClearColor((GLfloat)r->o.bg[0], (GLfloat)r->o.bg[1], (GLfloat)r->o.bg[2], 1);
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
  gl->BindFramebuffer(GL_READ_FRAMEBUFFER, r->aa == AA_MSAA ? r->fbo_res : r->fbo_draw);
  gl->ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl->PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl->ReadPixels(0, 0, r->w, r->h, GL_RGBA, GL_UNSIGNED_BYTE, rgba_out);
  if (gl_check(r, "glReadPixels", err, errsz) != 0) return -1;
  r->times.draw_s = t1 - t0;
  r->times.readback_s = cp_now() - t1;
  r->times.post_s = 0;
  return 0;
}

int render_frame(cp_render *r, const cp_frame *f, uint8_t *rgb_out, char *err, size_t errsz) {
  double t0;
  if (render_frame_raw(r, f, r->raw, err, errsz) != 0) return -1;
  t0 = cp_now();
  /* the test mode keeps its flat colours: no anti-aliasing, no text */
  if (r->id_mode) {
    aa_rgba_to_rgb(r->raw, rgb_out, (size_t)r->w * (size_t)r->h);
    return 0;
  }
  if (render_post_apply(r->post, f, r->raw, rgb_out, 0, err, errsz) != 0) return -1;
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
  free(r->raw);
  mesh_free(&r->helix);
  free(r);
}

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

int render_post_apply(cp_post *p, const cp_frame *f, const uint8_t *raw, uint8_t *rgb_out, size_t out_stride,
                      char *err, size_t errsz) {
  size_t row = (size_t)p->w * 3;
  if (!out_stride) out_stride = row;
  if (p->luma)
    aa_fxaa_rgba(raw, rgb_out, out_stride, p->luma, p->w, p->h);
  else
    for (int y = 0; y < p->h; y++)
      aa_rgba_to_rgb(raw + (size_t)y * (size_t)p->w * 4, rgb_out + (size_t)y * out_stride, (size_t)p->w);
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
