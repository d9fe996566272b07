#version 330 core
// scene.frag: surface colour -> lit pixel.  Blinn-Phong with a key light, a
// fill light and a sky/floor hemisphere ambient.  Kept short on purpose:
// llvmpipe runs every instruction for every pixel, so the flat-colour and
// ground cases have their own shaders (flat.frag, ground.frag).

// ---- inputs -------------------------------------------------------------
in vec3 v_world;           // world position, m
in vec3 v_normal;          // world normal

// ---- uniforms -----------------------------------------------------------
uniform vec4 u_color;      // albedo (sRGB, lit as is) and alpha
uniform vec3 u_eye;        // camera position, world, m
uniform vec3 u_light;      // unit vector towards the key light
uniform float u_shine;     // Blinn-Phong exponent

// ---- outputs ------------------------------------------------------------
out vec4 frag_color;

void main() {
  const vec3 fill = vec3(0.6616, 0.3308, 0.5671);  // unit, from the right front
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_world);
  vec3 h = normalize(u_light + v);
  float kd = max(dot(n, u_light), 0.0);
  float fd = max(dot(n, fill), 0.0);
  // Schlick's rational form of pow(x, shine): one division instead of the
  // exp2/log2 pair, which llvmpipe evaluates for every pixel
  float x = max(dot(n, h), 0.0);
  float ks = x / (u_shine - u_shine * x + x) * step(0.0, kd);
  // hemisphere ambient: brighter from the sky than from the floor
  float amb = 0.38 + 0.16 * n.y;
  vec3 c = u_color.rgb * (amb + 0.55 * kd + 0.18 * fd) + vec3(0.25 * ks);
  frag_color = vec4(min(c, vec3(1.0)), u_color.a);
}
