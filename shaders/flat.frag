#version 330 core
// flat.frag: one colour -> pixel.  Planar shadows (a translucent dark grey)
// and the test mode's identification colours.

// ---- inputs -------------------------------------------------------------
in vec3 v_world;           // unused: same interface as scene.frag
in vec3 v_normal;          // unused

// ---- uniforms -----------------------------------------------------------
uniform vec4 u_color;      // sRGB and alpha

// ---- outputs ------------------------------------------------------------
out vec4 frag_color;

void main() {
  frag_color = u_color;
}
