#version 330 core
// scene.vert: model-space vertices -> clip space, with world position and
// normal for lighting.  Shared by every part of the cart-pendulum scene and
// by the planar-shadow pass (u_model then includes the projection onto the
// ground).

// ---- inputs -------------------------------------------------------------
layout(location = 0) in vec3 a_pos;   // model space, m
layout(location = 1) in vec3 a_nrm;   // model space, unit

// ---- uniforms -----------------------------------------------------------
uniform mat4 u_model;      // model -> world
uniform mat3 u_normal;     // inverse transpose of u_model's upper 3x3
uniform mat4 u_viewproj;   // world -> clip; y is flipped so that the
                           // read-back comes out top row first

// ---- outputs ------------------------------------------------------------
out vec3 v_world;          // world position, m
out vec3 v_normal;         // world normal (not normalised)

void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_world = w.xyz;
  v_normal = u_normal * a_nrm;
  gl_Position = u_viewproj * w;
}
