#version 330 core
// scene.frag: surface colour -> lit pixel.  Blinn-Phong with a key light, a
// fill light and a sky/ground hemisphere ambient, computed in linear light
// (colours are given in sRGB).  Modes: lit parts, flat colour (shadows and
// the test mode's identification colours) and the ground, which fades into
// the background so that the picture has no horizon line.

// ---- inputs -------------------------------------------------------------
in vec3 v_world;           // world position, m
in vec3 v_normal;          // world normal

// ---- uniforms -----------------------------------------------------------
uniform vec4 u_color;      // sRGB albedo and alpha
uniform int u_mode;        // 0 lit, 1 flat u_color, 2 ground
uniform vec3 u_eye;        // camera position, world, m
uniform vec3 u_light;      // unit vector towards the key light
uniform vec3 u_bg;         // background, sRGB
uniform vec3 u_fade;       // ground fade: centre x, centre z, radius (m)
uniform float u_shine;     // Blinn-Phong exponent

// ---- outputs ------------------------------------------------------------
out vec4 frag_color;

vec3 to_linear(vec3 c) { return pow(c, vec3(2.2)); }
vec3 to_srgb(vec3 c) { return pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)); }

void main() {
  if (u_mode == 1) {
    frag_color = u_color;
    return;
  }
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  vec3 fill = normalize(vec3(0.7, 0.35, 0.6));
  vec3 albedo = to_linear(u_color.rgb);
  // hemisphere ambient: brighter from the sky than from the floor
  vec3 amb = mix(vec3(0.16), vec3(0.34), 0.5 + 0.5 * n.y);
  float kd = max(dot(n, u_light), 0.0);
  float fd = max(dot(n, fill), 0.0);
  vec3 h = normalize(u_light + v);
  float ks = kd > 0.0 ? pow(max(dot(n, h), 0.0), u_shine) : 0.0;
  vec3 c = albedo * (amb + 0.85 * kd + 0.25 * fd) + vec3(0.22 * ks);
  if (u_mode == 2) {
    float r = length(v_world.xz - u_fade.xy);
    c = mix(to_srgb(c), u_bg, smoothstep(0.45 * u_fade.z, u_fade.z, r));
    frag_color = vec4(c, 1.0);
    return;
  }
  frag_color = vec4(to_srgb(c), u_color.a);
}
