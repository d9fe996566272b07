/* render_scene.c: the scene in metres: proportions from the link length,
 * the items (shape, placement, colour) of one frame, and the camera. */
#include "render_int.h"

#include <math.h>
#include <string.h>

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

/* ---- scene layout (m) ---------------------------------------------------- */

void render_layout_get(const cp_scene *s, layout *L) {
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
  render_layout_get(&r->s, &L);
  p[0] = r->s.x_scale * X_m;
  p[1] = L.yc;
  p[2] = L.zl;
}

void render_cart_center(const cp_render *r, double X_m, double p[3]) {
  layout L;
  render_layout_get(&r->s, &L);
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
int render_items_build(cp_render *r, const cp_frame *f, item *it) {
  static const double wall_c[3] = {0.74, 0.74, 0.72}, steel[3] = {0.46, 0.48, 0.52},
                      dark[3] = {0.22, 0.22, 0.24}, housing[3] = {0.58, 0.60, 0.64},
                      rod[3] = {0.82, 0.82, 0.84}, plate_c[3] = {0.80, 0.80, 0.78};
  layout L;
  int n = 0;
  item *p;
  double xc, xcl, th = f->theta, len;
  render_layout_get(&r->s, &L);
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

/* camera: the given one, or an automatic framing of wall, cart and rail */
void render_camera_setup(cp_render *r) {
  layout L;
  double eye[3], tgt[3], aspect = (double)r->w / r->h, dist, W, H;
  cp_m4 view, proj;
  int autocam = r->o.cam_eye[0] == r->o.cam_target[0] && r->o.cam_eye[1] == r->o.cam_target[1] &&
                r->o.cam_eye[2] == r->o.cam_target[2];
  render_layout_get(&r->s, &L);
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
