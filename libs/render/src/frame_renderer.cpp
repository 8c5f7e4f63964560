#include "throng/render/frame_renderer.hpp"

#include "gl_shaders.hpp"
#include "throng/render/gl_context.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

namespace throng::render {

namespace {

GLuint compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader does not compile: ") + log);
  }
  return shader;
}

GLuint link(const char* vertex, const char* fragment) {
  const GLuint program = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader program does not link: ") + log);
  }
  return program;
}

// A vertex array of positions and colours (and normals when lit), kept on the GPU side.
struct Primitives {
  GLuint vao = 0, positions = 0, colours = 0, normals = 0;
  GLsizei count = 0;

  void create(bool lit) {
    glGenVertexArrays(1, &vao);
    glGenBuffers(1, &positions);
    glGenBuffers(1, &colours);
    glBindVertexArray(vao);
    glBindBuffer(GL_ARRAY_BUFFER, positions);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    // Lit programs read colours at location 2 (normals at 1); flat ones at 1.
    const GLuint colour_location = lit ? 2 : 1;
    glBindBuffer(GL_ARRAY_BUFFER, colours);
    glEnableVertexAttribArray(colour_location);
    glVertexAttribPointer(colour_location, 4, GL_UNSIGNED_BYTE, GL_TRUE, 0, nullptr);
    if (lit) {
      glGenBuffers(1, &normals);
      glBindBuffer(GL_ARRAY_BUFFER, normals);
      glEnableVertexAttribArray(1);
      glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    }
    glBindVertexArray(0);
  }

  void upload(std::span<const Vec3f> p, std::span<const Rgba> c, std::span<const Vec3f> n = {}) {
    count = static_cast<GLsizei>(p.size());
    glBindBuffer(GL_ARRAY_BUFFER, positions);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(p.size_bytes()), p.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, colours);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(c.size_bytes()), c.data(), GL_STATIC_DRAW);
    if (normals) {
      glBindBuffer(GL_ARRAY_BUFFER, normals);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(n.size_bytes()), n.data(), GL_STATIC_DRAW);
    }
  }

  void destroy() {
    const GLuint buffers[] = {positions, colours, normals};
    glDeleteBuffers(normals ? 3 : 2, buffers);
    glDeleteVertexArrays(1, &vao);
  }
};

// The unit shapes agents are drawn with: vertex (xyz) and normal per vertex.
struct Shape {
  std::vector<Vec3f> vertices, normals;
};

Shape unit_cylinder(int segments) {
  Shape s;
  const auto ring = [&](int i) {
    const double a = 2 * std::numbers::pi * i / segments;
    return Vec3f(static_cast<float>(std::cos(a)), static_cast<float>(std::sin(a)), 0.0f);
  };
  for (int i = 0; i < segments; ++i) {
    const Vec3f a = ring(i), b = ring(i + 1);
    const Vec3f up(0, 0, 1);
    const Vec3f corners[6] = {a, b, b + up, a, b + up, a + up};
    for (const Vec3f& c : corners) {
      s.vertices.push_back(c);
      s.normals.push_back(Vec3f(c.x(), c.y(), 0).normalized());
    }
    const Vec3f cap[3] = {up, a + up, b + up};
    for (const Vec3f& c : cap) {
      s.vertices.push_back(c);
      s.normals.push_back(up);
    }
  }
  return s;
}

Shape unit_quad() {
  Shape s;
  const Vec3f corners[6] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  for (const Vec3f& c : corners) {
    s.vertices.push_back(c);
    s.normals.push_back(Vec3f(0, 0, 1));
  }
  return s;
}

struct ShapeArray {
  GLuint vao = 0, vertices = 0, normals = 0;
  GLsizei count = 0;
};

Eigen::Matrix4f to_float(const Eigen::Matrix4d& m) { return m.cast<float>(); }

}  // namespace

struct FrameRenderer::Impl {
  OffscreenGl gl;
  int width, height, supersample;
  GLuint lit = 0, flat = 0, agents = 0, resolve = 0;
  // Supersampling: the scene is drawn into this framebuffer at `supersample`
  // times the size, then averaged into the context's buffer.
  GLuint large_fbo = 0, large_colour = 0, large_depth = 0, empty_vao = 0;
  Primitives model, areas, lines, dynamic_lines;
  ShapeArray cylinder, disc;
  GLuint instances = 0;
  Rgba background{214, 222, 230, 255};
  float line_width = 1;

  Impl(int w, int h, int ss) : gl(w, h), width(w), height(h), supersample(ss) {}

  void make_large_framebuffer() {
    const int w = width * supersample, h = height * supersample;
    if (w > OffscreenGl::max_size() || h > OffscreenGl::max_size())
      throw std::runtime_error("supersampled frame " + std::to_string(w) + "x" + std::to_string(h) + " is too large");
    glGenTextures(1, &large_colour);
    glBindTexture(GL_TEXTURE_2D, large_colour);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glGenRenderbuffers(1, &large_depth);
    glBindRenderbuffer(GL_RENDERBUFFER, large_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glGenFramebuffers(1, &large_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, large_fbo);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, large_colour, 0);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, large_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("OpenGL cannot make a " + std::to_string(w) + "x" + std::to_string(h) +
                               " framebuffer for supersampling");
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glGenVertexArrays(1, &empty_vao);
  }

  void make_shape(ShapeArray& array, const Shape& shape) {
    glGenVertexArrays(1, &array.vao);
    glGenBuffers(1, &array.vertices);
    glGenBuffers(1, &array.normals);
    glBindVertexArray(array.vao);
    glBindBuffer(GL_ARRAY_BUFFER, array.vertices);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(shape.vertices.size() * sizeof(Vec3f)),
                 shape.vertices.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, array.normals);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(shape.normals.size() * sizeof(Vec3f)),
                 shape.normals.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    // Per instance: centre and radius, then colour.
    glBindBuffer(GL_ARRAY_BUFFER, instances);
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(AgentInstance), nullptr);
    glVertexAttribDivisor(2, 1);
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(AgentInstance),
                          reinterpret_cast<const void*>(offsetof(AgentInstance, colour)));
    glVertexAttribDivisor(3, 1);
    glBindVertexArray(0);
    array.count = static_cast<GLsizei>(shape.vertices.size());
  }

  void draw_model(const Eigen::Matrix4f& view_projection);
  void draw_overlays(const Eigen::Matrix4f& view_projection);
  void draw_agents(const CameraView& camera, const Eigen::Matrix4f& view_projection,
                   std::span<const AgentInstance> crowd, const AgentStyle& style);
  void resolve_supersampling();

  void set_matrix(GLuint program, const Eigen::Matrix4f& m) {
    glUniformMatrix4fv(glGetUniformLocation(program, "u_view_projection"), 1, GL_FALSE, m.data());
  }
};

static_assert(sizeof(AgentInstance) == 20 && offsetof(AgentInstance, colour) == 16,
              "the instance layout the agent shader reads");

FrameRenderer::FrameRenderer(int width, int height, int supersample) {
  if (supersample < 1 || supersample > 4) throw std::runtime_error("supersampling must be 1..4");
  impl_ = std::make_unique<Impl>(width, height, supersample);
  Impl& r = *impl_;
  r.lit = link(shaders::kLitVertex, shaders::kLitFragment);
  r.flat = link(shaders::kFlatVertex, shaders::kFlatFragment);
  r.agents = link(shaders::kAgentVertex, shaders::kAgentFragment);
  if (supersample > 1) {
    const std::string resolve = "#version 330 core\nconst int u_factor = " + std::to_string(supersample) + ";\n" +
                                shaders::kResolveFragment;
    r.resolve = link(shaders::kResolveVertex, resolve.c_str());
    r.make_large_framebuffer();
  }
  r.model.create(true);
  r.areas.create(false);
  r.lines.create(false);
  r.dynamic_lines.create(false);
  glGenBuffers(1, &r.instances);
  r.make_shape(r.cylinder, unit_cylinder(12));
  r.make_shape(r.disc, unit_quad());
  GLfloat range[2] = {1, 1};
  glGetFloatv(GL_ALIASED_LINE_WIDTH_RANGE, range);
  r.line_width = std::clamp(1.5f * static_cast<float>(supersample), range[0], range[1]);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OpenGL set-up failed (error 0x" + std::to_string(e) + ")");
}

FrameRenderer::~FrameRenderer() {
  if (!impl_) return;
  Impl& r = *impl_;
  r.model.destroy();
  r.areas.destroy();
  r.lines.destroy();
  r.dynamic_lines.destroy();
  for (ShapeArray* s : {&r.cylinder, &r.disc}) {
    const GLuint buffers[] = {s->vertices, s->normals};
    glDeleteBuffers(2, buffers);
    glDeleteVertexArrays(1, &s->vao);
  }
  glDeleteBuffers(1, &r.instances);
  glDeleteProgram(r.lit);
  glDeleteProgram(r.flat);
  glDeleteProgram(r.agents);
  if (r.resolve) {
    glDeleteProgram(r.resolve);
    glDeleteFramebuffers(1, &r.large_fbo);
    glDeleteTextures(1, &r.large_colour);
    glDeleteRenderbuffers(1, &r.large_depth);
    glDeleteVertexArrays(1, &r.empty_vao);
  }
}

void FrameRenderer::set_scene(const StaticScene& scene) {
  Impl& r = *impl_;
  r.model.upload(scene.model.positions, scene.model.colours, scene.model.normals);
  r.areas.upload(scene.areas.positions, scene.areas.colours);
  r.lines.upload(scene.lines.positions, scene.lines.colours);
  r.background = scene.background;
}

void FrameRenderer::set_dynamic_lines(const ColouredPrimitives& lines) {
  impl_->dynamic_lines.upload(lines.positions, lines.colours);
}

namespace {

const Eigen::Vector3f& sun_direction() {
  static const Eigen::Vector3f sun = Eigen::Vector3f(0.35f, -0.45f, 0.82f).normalized();
  return sun;
}

}  // namespace

void FrameRenderer::Impl::draw_model(const Eigen::Matrix4f& view_projection) {
  if (model.count == 0) return;
  glUseProgram(lit);
  set_matrix(lit, view_projection);
  glUniform3fv(glGetUniformLocation(lit, "u_sun"), 1, sun_direction().data());
  glBindVertexArray(model.vao);
  glDrawArrays(GL_TRIANGLES, 0, model.count);
}

// Blended, drawn over coplanar floors (pulled towards the eye).
void FrameRenderer::Impl::draw_overlays(const Eigen::Matrix4f& view_projection) {
  glUseProgram(flat);
  set_matrix(flat, view_projection);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(-2.0f, -4.0f);
  if (areas.count > 0) {
    glBindVertexArray(areas.vao);
    glDrawArrays(GL_TRIANGLES, 0, areas.count);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);
  glLineWidth(line_width);
  for (const Primitives* p : {&lines, &dynamic_lines}) {
    if (p->count == 0) continue;
    glBindVertexArray(p->vao);
    glDrawArrays(GL_LINES, 0, p->count);
  }
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

void FrameRenderer::Impl::draw_agents(const CameraView& camera, const Eigen::Matrix4f& view_projection,
                                      std::span<const AgentInstance> crowd, const AgentStyle& style) {
  if (crowd.empty()) return;
  glBindBuffer(GL_ARRAY_BUFFER, instances);
  // Orphan the old storage so the driver need not wait for the last frame.
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(crowd.size_bytes()), nullptr, GL_STREAM_DRAW);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(crowd.size_bytes()), crowd.data());
  glUseProgram(agents);
  set_matrix(agents, view_projection);
  glUniform3fv(glGetUniformLocation(agents, "u_sun"), 1, sun_direction().data());
  const bool is_disc = style.shape == AgentShape::disc;
  glUniform1i(glGetUniformLocation(agents, "u_disc"), is_disc ? 1 : 0);
  glUniform1f(glGetUniformLocation(agents, "u_height"), style.height);
  // The smallest radius in metres that still spans min_radius_px final pixels.
  const Vec3 centre(crowd[0].x, crowd[0].y, crowd[0].z);
  const double ppm = camera.pixels_per_metre(centre);
  glUniform1f(glGetUniformLocation(agents, "u_min_radius"),
              ppm > 0 ? static_cast<float>(style.min_radius_px / ppm) : 0.0f);
  const ShapeArray& shape = is_disc ? disc : cylinder;
  glBindVertexArray(shape.vao);
  glDrawArraysInstanced(GL_TRIANGLES, 0, shape.count, static_cast<GLsizei>(crowd.size()));
}

// The supersampled frame box-filtered into the image.
void FrameRenderer::Impl::resolve_supersampling() {
  if (supersample <= 1) return;
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
  glDisable(GL_DEPTH_TEST);
  glUseProgram(resolve);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, large_colour);
  glUniform1i(glGetUniformLocation(resolve, "u_frame"), 0);
  glBindVertexArray(empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

Image FrameRenderer::draw(const CameraView& camera, std::span<const AgentInstance> agents, const AgentStyle& style) {
  Impl& r = *impl_;
  // The frame lands straight in the image's memory: no copy after drawing.
  Image image;
  image.width = r.width;
  image.height = r.height;
  image.pixels.resize(static_cast<std::size_t>(r.width) * r.height * 4);
  r.gl.set_target(image.pixels.data());
  const int w = r.width * r.supersample, h = r.height * r.supersample;
  glBindFramebuffer(GL_FRAMEBUFFER, r.large_fbo);  // 0, the context's buffer, without supersampling
  glViewport(0, 0, w, h);
  glClearColor(r.background[0] / 255.0f, r.background[1] / 255.0f, r.background[2] / 255.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  const Eigen::Matrix4f view_projection = to_float(camera.projection * camera.view);
  r.draw_model(view_projection);
  r.draw_overlays(view_projection);
  r.draw_agents(camera, view_projection, agents, style);
  r.resolve_supersampling();
  glBindVertexArray(0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("OpenGL drawing failed (error " + std::to_string(e) + ")");
  r.gl.finish();
  r.gl.set_target(nullptr);  // the image is the caller's now: nothing may write into it later
  return image;
}

int FrameRenderer::width() const { return impl_->width; }
int FrameRenderer::height() const { return impl_->height; }
int FrameRenderer::supersample() const { return impl_->supersample; }
std::string FrameRenderer::gl_description() const { return impl_->gl.renderer() + ", OpenGL " + impl_->gl.version(); }

}  // namespace throng::render
