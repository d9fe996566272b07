#version 330 core
// ground.frag: floor position -> floor colour fading into the background
// with distance from the scene, so the picture has no horizon line.

// ---- inputs -------------------------------------------------------------
in vec3 v_world;           // world position, m (y = 0)
in vec3 v_normal;          // unused: the floor is flat

// ---- uniforms -----------------------------------------------------------
uniform vec4 u_color;      // floor colour (sRGB, already lit)
uniform vec3 u_bg;         // background colour (sRGB)
uniform vec3 u_fade;       // centre x, centre z, radius of the fade (m)

// ---- outputs ------------------------------------------------------------
out vec4 frag_color;

void main() {
  float r = length(v_world.xz - u_fade.xy);
  float k = smoothstep(0.45 * u_fade.z, u_fade.z, r);
  frag_color = vec4(mix(u_color.rgb, u_bg, k), 1.0);
}
