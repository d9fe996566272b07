/* render.h: frame state (cart position, link angle, force, time) -> RGB pixels.
 *
 * Off-screen OpenGL 3.3 core rendering of the paper's Fig. 1 in 3D: floor
 * plate, wall, spring and dashpot, the cart on its rail, the hinged link and
 * the force arrow at its lower end, Blinn-Phong lit with planar shadows,
 * anti-aliased (FXAA on the CPU by default, or a multisample FBO resolved by
 * glBlitFramebuffer), with an optional Pango/cairo text overlay.  The
 * renderer sees only cp_frame, never solver types.
 *
 * Shaders are files, looked up at run time in: $CARTPEND_SHADER_DIR, else the
 * source tree's shaders/ (CP_SOURCE_DIR from version.h, for build-tree runs),
 * else <install prefix>/share/cartpend/shaders.
 *
 * Scene coordinates (m): x along the rail (cart displacement positive to the
 * right, away from the wall), y up (ground at y = 0), z towards the default
 * camera.  The link swings in the plane z = const; theta = 0 hangs down,
 * positive theta swings the lower end towards +x. */
#ifndef CP_RENDER_H
#define CP_RENDER_H

#include <stddef.h>
#include <stdint.h>

#include "buf.h"
#include "case.h"

/* One frame's state, already sampled at the frame time. */
typedef struct {
  double X_m;          /* cart displacement, m (scene units, before x_scale) */
  double theta;        /* link angle from the downward vertical, rad */
  double force_N;      /* F(t) at the link's lower end, signed (+x) */
  double force_max_N;  /* |F| that draws the longest arrow (<= 0: no arrow) */
  double t_s, tau;     /* physical time, s; dimensionless time omega1 t */
  double xi;           /* X / l, for the overlay */
  const char *label;   /* case label for the overlay (may be NULL) */
} cp_frame;

/* Scene geometry.  Fill with render_scene_defaults, then adjust. */
typedef struct {
  double l_m;            /* link length, m (sets the scale of everything) */
  double cart_w_m;       /* cart body along x, m */
  double cart_h_m;       /* cart body height, m */
  double cart_d_m;       /* cart body depth (z), m */
  double spring_rest_m;  /* wall to cart's left face at X = 0, m */
  double x_scale;        /* drawn cart offset = x_scale * X_m (visibility) */
  double coils;          /* turns of the spring helix */
} cp_scene;

/* Default proportions for a link of length l_m (> 0), x_scale 1. */
void render_scene_defaults(cp_scene *s, double l_m);

/* Suggested animation options (1280x720, msaa 1 = FXAA on the CPU, overlay
 * on, automatic camera, print-friendly colours, PNG level 1 without
 * filtering).  msaa: >= 2 multisampled FBO resolved by glBlitFramebuffer,
 * 1 FXAA after the read-back, 0 no anti-aliasing. */
void render_opts_defaults(cp_anim_opts *o);

/* Limits on the picture size, pixels: the case's (case.h, one definition). */
#define CP_RENDER_MIN_DIM CP_ANIM_MIN_SIDE
#define CP_RENDER_MAX_DIM CP_ANIM_MAX_SIDE
#define CP_RENDER_MAX_PIXELS ((int)CP_ANIM_MAX_PIXELS)

/* 0 if a w x h picture is within the limits above, else -1 with the size
 * and the limit in err. */
int render_check_size(int w, int h, char *err, size_t errsz);

typedef struct cp_render cp_render;

/* Timings of the last render_frame, seconds. */
typedef struct {
  double draw_s;        /* submit and finish the draw, including MSAA resolve */
  double readback_s;    /* glReadPixels into the caller's buffer */
  double post_s;        /* CPU anti-aliasing and text overlay */
} cp_render_times;

/* CPU post-processing of a read-back frame: FXAA (when opts->msaa == 1) and
 * the text overlay (when opts->overlay).  Separate from the renderer so the
 * frame writer can run it in its encoder threads: one cp_post per thread. */
typedef struct cp_post cp_post;

/* Create a renderer.  backend: "osmesa", "egl", or "" / NULL for
 * opts->backend, then $CARTPEND_GL, then OSMesa, then EGL.  Checks the
 * picture size, the OpenGL version (3.3 core or later), the sample count
 * and compiles the shaders; camera: cam_eye == cam_target (e.g. both zero)
 * picks an automatic view of the whole scene.  Returns NULL with the cause in
 * err.  Caller owns the result; free with render_destroy.  The context is
 * bound to the calling thread: use the renderer from that thread only. */
cp_render *render_create(const char *backend, const cp_anim_opts *opts, const cp_scene *scene,
                         char *err, size_t errsz);

/* Can a context of this back end ("osmesa", "egl", "" / NULL automatic as
 * in render_create) be made on this machine?  Only the context: library,
 * driver, OpenGL 3.3 core; no shaders, no framebuffers.  So a test tells
 * "no back end here" (probe fails) from "broken shader or renderer" (probe
 * succeeds, render_create fails).  0, or -1 with the reason in err. */
int render_probe(const char *backend, char *err, size_t errsz);

/* Draw one frame into rgb_out (width*height*3 bytes, top row first),
 * post-processed (anti-aliasing, overlay).  Returns 0, or -1 with the
 * failing call in err. */
int render_frame(cp_render *r, const cp_frame *f, uint8_t *rgb_out, char *err, size_t errsz);

/* A read-back frame: width*height*CP_RAW_BPP bytes, RGBA (alpha
 * unspecified), top row first, and what the renderer knows of them.  A
 * frame is read back only inside the rectangle its geometry (shadows
 * included) can cover, box, about half the picture; the rest of the
 * buffer holds the background, which the renderer writes only where the
 * previous frame in this buffer reached, and the post-processing writes
 * there from its value without reading.  The pixels are those of a whole
 * frame (test_render).  Zero-initialise the bookkeeping with rgba set
 * (known = 0: the whole buffer is filled the first time); one cp_raw per
 * buffer and renderer. */
#define CP_RAW_BPP 4
typedef struct {
  uint8_t *rgba;    /* the pixels */
  int box[4];       /* x, y, w, h, pixels from the top-left: the part that may differ from the background */
  int known;        /* box and bg describe rgba (0: nothing known) */
  uint32_t bg;      /* the background pixel outside box, as read back */
} cp_raw;

/* As render_frame but without the CPU post-processing (GL work and the
 * read-back only) into out; finish with render_post_apply. */
int render_frame_raw(cp_render *r, const cp_frame *f, cp_raw *out, char *err, size_t errsz);

/* Test switch: 0 reads back whole frames (known = 0), 1 (the default)
 * only the frame's rectangle. */
void render_set_clip(cp_render *r, int on);

/* Post-processing state for frames of opts' size.  NULL + err on failure.
 * Caller owns it; free with render_post_destroy.  Not shared between threads. */
cp_post *render_post_create(const cp_anim_opts *opts, char *err, size_t errsz);

/* raw (from render_frame_raw; known = 0 for any whole RGBA frame) -> rgb_out
 * (height rows of width*3 bytes, out_stride bytes apart; 0 for width*3):
 * anti-alias, then draw the overlay text of f.  Outside raw's box only the
 * background is written, from its value.  A stride lets the frame land straight in a PNG
 * scanline buffer (cp_png_enc_rows).  raw and rgb_out must not overlap.
 * 0 or -1 + err. */
int render_post_apply(cp_post *p, const cp_frame *f, const cp_raw *raw, uint8_t *rgb_out, size_t out_stride,
                      char *err, size_t errsz);

/* Free (accepts NULL). */
void render_post_destroy(cp_post *p);

/* Test mode: 1 draws every part in a flat identification colour (no
 * lighting, shadow or overlay), see CP_ID_*; 0 restores normal drawing. */
void render_set_id_mode(cp_render *r, int on);

/* Flat colours of the test mode (sRGB bytes). */
#define CP_ID_CART 0xff0000u   /* cart body and wheels */
#define CP_ID_LINK 0x00ff00u   /* the link */
#define CP_ID_ARROW 0x0000ffu  /* force arrow */
#define CP_ID_SPRING 0xffff00u /* spring helix */
#define CP_ID_OTHER 0x808080u  /* wall, rail, dashpot, hinge */
#define CP_ID_BG 0xffffffu     /* background and floor plate */

/* Timings of the most recent render_frame. */
cp_render_times render_last_times(const cp_render *r);

/* Back end actually in use ("osmesa" or "egl") and the GL_RENDERER string. */
const char *render_backend(const cp_render *r);
const char *render_gl_renderer(const cp_render *r);

/* Project a scene point (m) to pixel coordinates (x right, y down, origin at
 * the top-left corner) with the renderer's camera; for tests and labels. */
void render_project(const cp_render *r, const double p[3], double px[2]);

/* Scene position of the link's hinge at cart displacement X_m (m, before
 * x_scale) and of the cart body's centre. */
void render_hinge_pos(const cp_render *r, double X_m, double p[3]);
void render_cart_center(const cp_render *r, double X_m, double p[3]);

/* Free everything (accepts NULL). */
void render_destroy(cp_render *r);

/* Directory the shaders are read from (see the header comment) into out
 * (replacing its text); 0, or -1 if none of the candidates holds scene.vert
 * (out then names the install folder) or out of memory. */
int render_shader_dir(cp_str *out);

#endif
