/* mesh.h: shape parameters -> triangle lists (position + normal) and 4x4 maths.
 *
 * Shapes are unit primitives (cube, cylinder and cone along +x)
 * placed by model matrices, plus the helix of the spring, rebuilt each frame
 * so that its coils stretch with the cart while the wire keeps its radius.
 * Matrices are column-major doubles, as OpenGL expects after conversion. */
#ifndef CP_MESH_H
#define CP_MESH_H

#include <stddef.h>

/* A growing array of vertices, 6 floats each: x, y, z, nx, ny, nz. */
typedef struct {
  float *v;       /* 6 * n floats */
  size_t n;       /* vertices */
  size_t cap;     /* vertices allocated */
  int oom;        /* an allocation failed: the mesh is incomplete */
} cp_mesh;

/* Column-major 4x4 matrix. */
typedef double cp_m4[16];

/* Free the vertices and zero m (accepts a zeroed m). */
void mesh_free(cp_mesh *m);
/* Drop the vertices but keep the allocation (for per-frame rebuilds). */
void mesh_clear(cp_mesh *m);

/* Unit cube [-0.5, 0.5]^3, flat normals, counter-clockwise outside. */
void mesh_cube(cp_mesh *m);
/* Cylinder of radius 1 along +x from x = 0 to 1, nseg sides, with end caps. */
void mesh_cylinder_x(cp_mesh *m, int nseg);
/* Cone along +x: base radius 1 at x = 0 (capped), apex at x = 1. */
void mesh_cone_x(cp_mesh *m, int nseg);
/* Tube of wire radius r along a helix of coil radius R about the x axis from
 * x0 to x1 (m, any order), ncoil turns, seg segments per turn, sides around. */
void mesh_helix_x(cp_mesh *m, double x0, double x1, double R, double r, double ncoil, int seg, int sides);

/* a = identity. */
void m4_identity(cp_m4 a);
/* out = a * b (out may alias a or b). */
void m4_mul(cp_m4 out, const cp_m4 a, const cp_m4 b);
/* a = translation by (x, y, z), m. */
void m4_translate(cp_m4 a, double x, double y, double z);
/* a = scaling by (x, y, z) along the axes. */
void m4_scale(cp_m4 a, double x, double y, double z);
/* Rotation by angle (rad) about the z, y or x axis, right-handed. */
void m4_rot_z(cp_m4 a, double ang);
void m4_rot_y(cp_m4 a, double ang);
void m4_rot_x(cp_m4 a, double ang);
/* Perspective projection, vertical field of view fovy (rad). */
void m4_perspective(cp_m4 a, double fovy, double aspect, double znear, double zfar);
/* Orthographic projection of the box [l,r] x [b,t] x [-n,-f] in eye space. */
void m4_ortho(cp_m4 a, double l, double r, double b, double t, double n, double f);
/* View matrix looking from eye at target, y up. */
void m4_lookat(cp_m4 a, const double eye[3], const double target[3]);
/* Projection onto the plane y = y0 along the light direction L (L[1] > 0). */
void m4_shadow(cp_m4 a, const double L[3], double y0);
/* Normal matrix: inverse transpose of the upper 3x3 of m (column-major 3x3). */
void m4_normal(float out[9], const cp_m4 m);
/* Transform point p (w = 1) by m. */
void m4_apply(const cp_m4 m, const double p[3], double out[3]);

#endif
