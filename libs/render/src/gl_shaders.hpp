#pragma once
// GLSL 3.30 core sources of the frame renderer's three programs.

namespace throng::render::shaders {

// The model: flat faces lit by a sun (both sides, models' windings vary)
// and a sky term that keeps walls facing away from the sun readable.
inline constexpr const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_colour;
uniform mat4 u_view_projection;
out vec3 v_normal;
out vec4 v_colour;
void main() {
  v_normal = a_normal;
  v_colour = a_colour;
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

inline constexpr const char* kLitFragment = R"(#version 330 core
in vec3 v_normal;
in vec4 v_colour;
uniform vec3 u_sun;
out vec4 o_colour;
void main() {
  vec3 n = normalize(v_normal);
  float sun = abs(dot(n, u_sun));
  float sky = 0.5 + 0.5 * abs(n.z);
  o_colour = vec4(v_colour.rgb * (0.18 + 0.32 * sky + 0.5 * sun), v_colour.a);
}
)";

// Overlays: colour as given, blended.
inline constexpr const char* kFlatVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_colour;
uniform mat4 u_view_projection;
out vec4 v_colour;
void main() {
  v_colour = a_colour;
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

inline constexpr const char* kFlatFragment = R"(#version 330 core
in vec4 v_colour;
out vec4 o_colour;
void main() { o_colour = v_colour; }
)";

// Agents, one instance each: a unit shape (cylinder of radius 1 and height 1,
// or a quad for a disc) scaled and moved per instance.
inline constexpr const char* kAgentVertex = R"(#version 330 core
layout(location = 0) in vec3 a_vertex;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_instance;
layout(location = 3) in vec4 a_colour;
uniform mat4 u_view_projection;
uniform float u_height;
uniform float u_min_radius;
uniform int u_disc;
out vec3 v_normal;
out vec4 v_colour;
out vec2 v_local;
void main() {
  vec3 p;
  if (u_disc == 1) {
    float r = max(a_instance.w, u_min_radius);
    p = vec3(a_instance.xy + a_vertex.xy * r, a_instance.z + u_height);
  } else {
    p = vec3(a_instance.xy + a_vertex.xy * a_instance.w, a_instance.z + a_vertex.z * u_height);
  }
  v_normal = a_normal;
  v_colour = a_colour;
  v_local = a_vertex.xy;
  gl_Position = u_view_projection * vec4(p, 1.0);
}
)";

inline constexpr const char* kAgentFragment = R"(#version 330 core
in vec3 v_normal;
in vec4 v_colour;
in vec2 v_local;
uniform vec3 u_sun;
uniform int u_disc;
out vec4 o_colour;
void main() {
  if (u_disc == 1) {
    float d = length(v_local);
    if (d > 1.0) discard;
    // A darker rim tells touching agents apart.
    o_colour = vec4(v_colour.rgb * (d > 0.72 ? 0.55 : 1.0), 1.0);
  } else {
    vec3 n = normalize(v_normal);
    float sun = max(dot(n, u_sun), 0.0);
    o_colour = vec4(v_colour.rgb * (0.45 + 0.55 * sun), 1.0);
  }
}
)";

// Supersampling's last pass: each final pixel the mean of its factor ×
// factor block of the large frame (a box filter), drawn with one triangle
// that covers the screen.
inline constexpr const char* kResolveVertex = R"(#version 330 core
void main() {
  vec2 corner = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
)";

// The factor is spliced in as a constant (after the version line) so the
// loops unroll: llvmpipe runs this for every final pixel.
inline constexpr const char* kResolveFragment = R"(
uniform sampler2D u_frame;
out vec4 o_colour;
void main() {
  ivec2 base = ivec2(gl_FragCoord.xy) * u_factor;
  vec4 sum = vec4(0.0);
  for (int j = 0; j < u_factor; ++j)
    for (int i = 0; i < u_factor; ++i) sum += texelFetch(u_frame, base + ivec2(i, j), 0);
  o_colour = sum / float(u_factor * u_factor);
}
)";

}  // namespace throng::render::shaders
