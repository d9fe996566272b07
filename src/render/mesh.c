/* mesh.c: primitive shapes and matrix helpers for the scene. */
#include "mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "buf.h"

void mesh_free(cp_mesh *m) {
  if (!m) return;
  free(m->v);
  memset(m, 0, sizeof *m);
}

void mesh_clear(cp_mesh *m) { m->n = 0; }

static void put(cp_mesh *m, double x, double y, double z, double nx, double ny, double nz) {
  float *p;
  if (buf_grow((void **)&m->v, &m->cap, m->n + 1, 6 * sizeof *m->v) != 0) { /* 6 floats a vertex */
    m->oom = 1;
    return;
  }
  p = m->v + 6 * m->n++;
  p[0] = (float)x; p[1] = (float)y; p[2] = (float)z;
  p[3] = (float)nx; p[4] = (float)ny; p[5] = (float)nz;
}

/* one flat quad a-b-c-d (counter-clockwise seen from outside) */
static void quad(cp_mesh *m, const double a[3], const double b[3], const double c[3], const double d[3],
                 const double n[3]) {
  const double *q[6] = {a, b, c, a, c, d};
  for (int i = 0; i < 6; i++) put(m, q[i][0], q[i][1], q[i][2], n[0], n[1], n[2]);
}

void mesh_cube(cp_mesh *m) {
  /* each face: normal axis k with sign s; u, v span the face so u x v = n */
  for (int k = 0; k < 3; k++) {
    for (int s = -1; s <= 1; s += 2) {
      int u = (k + 1) % 3, w = (k + 2) % 3;
      double n[3] = {0, 0, 0}, a[3], b[3], c[3], d[3];
      n[k] = s;
      a[k] = b[k] = c[k] = d[k] = 0.5 * s;
      /* corners in (u, w) order chosen so the winding faces outward */
      double cu[4] = {-0.5, 0.5, 0.5, -0.5}, cw[4] = {-0.5, -0.5, 0.5, 0.5};
      if (s < 0) {
        cu[1] = -0.5; cu[3] = 0.5;
        cw[1] = 0.5; cw[3] = -0.5;
      }
      a[u] = cu[0]; a[w] = cw[0];
      b[u] = cu[1]; b[w] = cw[1];
      c[u] = cu[2]; c[w] = cw[2];
      d[u] = cu[3]; d[w] = cw[3];
      quad(m, a, b, c, d, n);
    }
  }
}

void mesh_cylinder_x(cp_mesh *m, int nseg) {
  for (int i = 0; i < nseg; i++) {
    double a0 = 2 * M_PI * i / nseg, a1 = 2 * M_PI * (i + 1) / nseg;
    double y0 = cos(a0), z0 = sin(a0), y1 = cos(a1), z1 = sin(a1);
    /* side: smooth normals (y, z) */
    put(m, 0, y0, z0, 0, y0, z0); put(m, 1, y1, z1, 0, y1, z1); put(m, 1, y0, z0, 0, y0, z0);
    put(m, 0, y0, z0, 0, y0, z0); put(m, 0, y1, z1, 0, y1, z1); put(m, 1, y1, z1, 0, y1, z1);
    /* caps */
    put(m, 1, 0, 0, 1, 0, 0); put(m, 1, y0, z0, 1, 0, 0); put(m, 1, y1, z1, 1, 0, 0);
    put(m, 0, 0, 0, -1, 0, 0); put(m, 0, y1, z1, -1, 0, 0); put(m, 0, y0, z0, -1, 0, 0);
  }
}

void mesh_cone_x(cp_mesh *m, int nseg) {
  /* slant normal of a cone with base radius 1 and height 1: (1, y, z)/sqrt 2 */
  const double k = 1.0 / sqrt(2.0);
  for (int i = 0; i < nseg; i++) {
    double a0 = 2 * M_PI * i / nseg, a1 = 2 * M_PI * (i + 1) / nseg, am = 0.5 * (a0 + a1);
    double y0 = cos(a0), z0 = sin(a0), y1 = cos(a1), z1 = sin(a1);
    put(m, 0, y0, z0, k, k * y0, k * z0);
    put(m, 0, y1, z1, k, k * y1, k * z1);
    put(m, 1, 0, 0, k, k * cos(am), k * sin(am));
    put(m, 0, 0, 0, -1, 0, 0); put(m, 0, y1, z1, -1, 0, 0); put(m, 0, y0, z0, -1, 0, 0);
  }
}

void mesh_helix_x(cp_mesh *m, double x0, double x1, double R, double r, double ncoil, int seg, int sides) {
  int ns = (int)ceil(ncoil * seg);
  double L = x1 - x0;
  if (ns < 1) ns = 1;
  for (int i = 0; i < ns; i++) {
    double s[2] = {(double)i / ns, (double)(i + 1) / ns};
    double c[2][3], nrm[2][3], bin[2][3];
    for (int k = 0; k < 2; k++) {
      /* centre line c(s) = (x0 + L s, R cos phi, R sin phi), phi = 2 pi ncoil s;
       * Frenet frame: the principal normal points to the axis */
      double phi = 2 * M_PI * ncoil * s[k], dphi = 2 * M_PI * ncoil;
      double t[3] = {L, -R * dphi * sin(phi), R * dphi * cos(phi)};
      double tl = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      c[k][0] = x0 + L * s[k]; c[k][1] = R * cos(phi); c[k][2] = R * sin(phi);
      for (int j = 0; j < 3; j++) t[j] /= tl;
      nrm[k][0] = 0; nrm[k][1] = -cos(phi); nrm[k][2] = -sin(phi);
      bin[k][0] = t[1] * nrm[k][2] - t[2] * nrm[k][1];
      bin[k][1] = t[2] * nrm[k][0] - t[0] * nrm[k][2];
      bin[k][2] = t[0] * nrm[k][1] - t[1] * nrm[k][0];
    }
    for (int j = 0; j < sides; j++) {
      double b0 = 2 * M_PI * j / sides, b1 = 2 * M_PI * (j + 1) / sides;
      double v[4][3], nv[4][3];
      int idx[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}}; /* (end k, angle) */
      for (int q = 0; q < 4; q++) {
        int k = idx[q][0];
        double b = idx[q][1] ? b1 : b0;
        for (int d = 0; d < 3; d++) {
          nv[q][d] = cos(b) * nrm[k][d] + sin(b) * bin[k][d];
          v[q][d] = c[k][d] + r * nv[q][d];
        }
      }
      /* (c(s1) - c(s0)) x d/db points inward (T x N = B, T x B = -N), so
       * this order winds counter-clockwise seen from outside for either sign of L */
      const int order[6] = {0, 2, 1, 0, 3, 2};
      for (int q = 0; q < 6; q++) {
        int o = order[q];
        put(m, v[o][0], v[o][1], v[o][2], nv[o][0], nv[o][1], nv[o][2]);
      }
    }
  }
}

void m4_identity(cp_m4 a) {
  memset(a, 0, sizeof(cp_m4));
  a[0] = a[5] = a[10] = a[15] = 1;
}

void m4_mul(cp_m4 out, const cp_m4 a, const cp_m4 b) {
  cp_m4 r;
  for (int c = 0; c < 4; c++)
    for (int rr = 0; rr < 4; rr++) {
      double s = 0;
      for (int k = 0; k < 4; k++) s += a[k * 4 + rr] * b[c * 4 + k];
      r[c * 4 + rr] = s;
    }
  memcpy(out, r, sizeof r);
}

void m4_translate(cp_m4 a, double x, double y, double z) {
  m4_identity(a);
  a[12] = x; a[13] = y; a[14] = z;
}

void m4_scale(cp_m4 a, double x, double y, double z) {
  m4_identity(a);
  a[0] = x; a[5] = y; a[10] = z;
}

void m4_rot_z(cp_m4 a, double ang) {
  m4_identity(a);
  a[0] = cos(ang); a[1] = sin(ang); a[4] = -sin(ang); a[5] = cos(ang);
}

void m4_rot_y(cp_m4 a, double ang) {
  m4_identity(a);
  a[0] = cos(ang); a[2] = -sin(ang); a[8] = sin(ang); a[10] = cos(ang);
}

void m4_rot_x(cp_m4 a, double ang) {
  m4_identity(a);
  a[5] = cos(ang); a[6] = sin(ang); a[9] = -sin(ang); a[10] = cos(ang);
}

void m4_perspective(cp_m4 a, double fovy, double aspect, double zn, double zf) {
  double f = 1.0 / tan(0.5 * fovy);
  memset(a, 0, sizeof(cp_m4));
  a[0] = f / aspect;
  a[5] = f;
  a[10] = (zf + zn) / (zn - zf);
  a[11] = -1;
  a[14] = 2 * zf * zn / (zn - zf);
}

void m4_ortho(cp_m4 a, double l, double r, double b, double t, double n, double f) {
  m4_identity(a);
  a[0] = 2 / (r - l);
  a[5] = 2 / (t - b);
  a[10] = -2 / (f - n);
  a[12] = -(r + l) / (r - l);
  a[13] = -(t + b) / (t - b);
  a[14] = -(f + n) / (f - n);
}

void m4_lookat(cp_m4 a, const double eye[3], const double target[3]) {
  double f[3], s[3], u[3], up[3] = {0, 1, 0}, n;
  for (int i = 0; i < 3; i++) f[i] = target[i] - eye[i];
  n = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (int i = 0; i < 3; i++) f[i] /= n;
  /* looking straight down: any horizontal up vector will do */
  if (fabs(f[1]) > 0.999) { up[1] = 0; up[2] = -1; }
  s[0] = f[1] * up[2] - f[2] * up[1];
  s[1] = f[2] * up[0] - f[0] * up[2];
  s[2] = f[0] * up[1] - f[1] * up[0];
  n = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (int i = 0; i < 3; i++) s[i] /= n;
  u[0] = s[1] * f[2] - s[2] * f[1];
  u[1] = s[2] * f[0] - s[0] * f[2];
  u[2] = s[0] * f[1] - s[1] * f[0];
  m4_identity(a);
  for (int i = 0; i < 3; i++) {
    a[i * 4 + 0] = s[i];
    a[i * 4 + 1] = u[i];
    a[i * 4 + 2] = -f[i];
  }
  a[12] = -(s[0] * eye[0] + s[1] * eye[1] + s[2] * eye[2]);
  a[13] = -(u[0] * eye[0] + u[1] * eye[1] + u[2] * eye[2]);
  a[14] = f[0] * eye[0] + f[1] * eye[1] + f[2] * eye[2];
}

void m4_shadow(cp_m4 a, const double L[3], double y0) {
  /* p' = p - L (p.y - y0) / L.y */
  m4_identity(a);
  a[4] = -L[0] / L[1];
  a[5] = 0;
  a[6] = -L[2] / L[1];
  a[12] = L[0] / L[1] * y0;
  a[13] = y0;
  a[14] = L[2] / L[1] * y0;
}

void m4_normal(float out[9], const cp_m4 m) {
  /* upper 3x3 as A[r][c] = m[c*4 + r]; normal matrix = cofactor(A) / det */
  double A[3][3], C[3][3], det;
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) A[r][c] = m[c * 4 + r];
  C[0][0] = A[1][1] * A[2][2] - A[1][2] * A[2][1];
  C[0][1] = A[1][2] * A[2][0] - A[1][0] * A[2][2];
  C[0][2] = A[1][0] * A[2][1] - A[1][1] * A[2][0];
  C[1][0] = A[0][2] * A[2][1] - A[0][1] * A[2][2];
  C[1][1] = A[0][0] * A[2][2] - A[0][2] * A[2][0];
  C[1][2] = A[0][1] * A[2][0] - A[0][0] * A[2][1];
  C[2][0] = A[0][1] * A[1][2] - A[0][2] * A[1][1];
  C[2][1] = A[0][2] * A[1][0] - A[0][0] * A[1][2];
  C[2][2] = A[0][0] * A[1][1] - A[0][1] * A[1][0];
  det = A[0][0] * C[0][0] + A[0][1] * C[0][1] + A[0][2] * C[0][2];
  if (det == 0) det = 1;
  /* inverse transpose = cofactor matrix / det; store column-major */
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) out[c * 3 + r] = (float)(C[r][c] / det);
}

void m4_apply(const cp_m4 m, const double p[3], double out[3]) {
  for (int r = 0; r < 3; r++) out[r] = m[r] * p[0] + m[4 + r] * p[1] + m[8 + r] * p[2] + m[12 + r];
}
