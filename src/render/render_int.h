/* render_int.h: internals shared by the renderer's files.
 *
 *   render.c        GL set-up, the frame loop (draw, read-back), tear-down
 *   render_scene.c  scene layout in metres, the items of a frame, the camera
 *   render_post.c   CPU post-processing: FXAA and the text overlay
 *
 * Nothing outside src/render includes this header. */
#ifndef CP_RENDER_INT_H
#define CP_RENDER_INT_H

#include "glctx.h"
#include "glfn.h"
#include "mesh.h"
#include "render.h"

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
  cp_raw raw;                      /* read-back of render_frame before post-processing */
  int clip;                       /* clear, draw and read only the frame's rectangle (render_set_clip) */
  uint32_t bgpx[2];               /* background pixel as read back, normal and test mode */
  int bgpx_known[2];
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

/* The layout of scene s. */
void render_layout_get(const cp_scene *s, layout *L);

/* The items of frame f into it (at most MAX_ITEMS); returns their count. */
int render_items_build(cp_render *r, const cp_frame *f, item *it);

/* r->viewproj and r->eye from the options' camera, or an automatic framing
 * of wall, cart and rail. */
void render_camera_setup(cp_render *r);

#endif
