#include "view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace {

// mode 0: filled, coloured by |u| (a blue-cyan-yellow-red ramp); 1: edges; 2: the spring.
constexpr const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 position;
layout(location = 1) in float magnitude;
uniform vec2 scale;
uniform vec2 center;
out float v_magnitude;
void main() {
  v_magnitude = magnitude;
  gl_Position = vec4((position - center) * scale, 0.0, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(#version 330 core
in float v_magnitude;
uniform float color_max;
uniform int mode;
out vec4 color;
vec3 ramp(float t) {
  t = clamp(t, 0.0, 1.0);
  vec3 c0 = vec3(0.16, 0.35, 0.85), c1 = vec3(0.20, 0.80, 0.85);
  vec3 c2 = vec3(0.95, 0.85, 0.25), c3 = vec3(0.90, 0.20, 0.15);
  if (t < 1.0 / 3.0) return mix(c0, c1, 3.0 * t);
  if (t < 2.0 / 3.0) return mix(c1, c2, 3.0 * t - 1.0);
  return mix(c2, c3, 3.0 * t - 2.0);
}
void main() {
  if (mode == 0) color = vec4(ramp(v_magnitude / max(color_max, 1e-30)), 1.0);
  else if (mode == 1) color = vec4(0.08, 0.10, 0.16, 0.55);
  else color = vec4(0.95, 0.95, 0.95, 1.0);
}
)";

GLuint compile(GLenum kind, const char* source) {
  const GLuint s = glCreateShader(kind);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(fmt::format("shader does not compile: {}", log));
  }
  return s;
}

}  // namespace

void Camera::fit(const std::vector<double>& rest, int viewport_x0, int viewport_width,
                 int fb_height) {
  double lo[2] = {rest[0], rest[1]}, hi[2] = {rest[0], rest[1]};
  for (std::size_t i = 0; i < rest.size(); i += 2)
    for (int d = 0; d < 2; ++d)
      lo[d] = std::min(lo[d], rest[i + d]), hi[d] = std::max(hi[d], rest[i + d]);
  // Room around the body to pull it: 35 % of its larger extent on each side.
  const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
  const double aspect = static_cast<double>(viewport_width) / std::max(1, fb_height);
  for (int d = 0; d < 2; ++d) center[d] = 0.5 * (lo[d] + hi[d]);
  half_height = std::max(0.5 * (hi[1] - lo[1]), 0.5 * (hi[0] - lo[0]) / aspect) + 0.35 * extent;
  x0 = viewport_x0;
  width = viewport_width;
  height = fb_height;
  scale[0] = static_cast<float>(1.0 / (half_height * aspect));
  scale[1] = static_cast<float>(1.0 / half_height);
}

void Camera::to_pixels(const double* w, double* px) const {
  px[0] = x0 + (0.5 + 0.5 * (w[0] - center[0]) * scale[0]) * width;
  px[1] = (0.5 - 0.5 * (w[1] - center[1]) * scale[1]) * height;
}

void Camera::from_pixels(const double* px, double* w) const {
  w[0] = center[0] + ((px[0] - x0) / width - 0.5) * 2.0 / scale[0];
  w[1] = center[1] + (0.5 - px[1] / height) * 2.0 / scale[1];
}

View::View() {
  program_ = glCreateProgram();
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  glAttachShader(program_, vs);
  glAttachShader(program_, fs);
  glLinkProgram(program_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("the shader program does not link");
  u_scale_ = glGetUniformLocation(program_, "scale");
  u_center_ = glGetUniformLocation(program_, "center");
  u_color_max_ = glGetUniformLocation(program_, "color_max");
  u_mode_ = glGetUniformLocation(program_, "mode");
  glGenVertexArrays(1, &vao_);
  glGenBuffers(1, &vbo_pos_);
  glGenBuffers(1, &vbo_mag_);
  glGenBuffers(1, &ebo_tri_);
  glGenBuffers(1, &ebo_edge_);
  glGenVertexArrays(1, &line_vao_);
  glGenBuffers(1, &line_vbo_);
  glBindVertexArray(line_vao_);
  glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
  glBufferData(GL_ARRAY_BUFFER, 4 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glVertexAttrib1f(1, 0.0f);
  glBindVertexArray(0);
}

View::~View() {
  glDeleteBuffers(1, &vbo_pos_);
  glDeleteBuffers(1, &vbo_mag_);
  glDeleteBuffers(1, &ebo_tri_);
  glDeleteBuffers(1, &ebo_edge_);
  glDeleteBuffers(1, &line_vbo_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteVertexArrays(1, &line_vao_);
  glDeleteProgram(program_);
}

void View::set_mesh(const std::vector<int>& triangles, const std::vector<double>& rest) {
  rest_ = rest;
  magnitude_.assign(rest.size() / 2, 0.0f);
  // Every edge once: (min, max) pairs of the triangles' sides.
  std::vector<std::pair<int, int>> edges;
  for (std::size_t t = 0; t < triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles[t + k], b = triangles[t + (k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<GLuint> edge_indices;
  for (const auto& [a, b] : edges) edge_indices.push_back(a), edge_indices.push_back(b);
  const std::vector<GLuint> tri_indices(triangles.begin(), triangles.end());
  num_tri_indices_ = static_cast<int>(tri_indices.size());
  num_edge_indices_ = static_cast<int>(edge_indices.size());
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_pos_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(rest.size() * sizeof(float)), nullptr,
               GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_mag_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(magnitude_.size() * sizeof(float)), nullptr,
               GL_DYNAMIC_DRAW);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 1, GL_FLOAT, GL_FALSE, 0, nullptr);
  // Element buffers are state of the bound vertex array (core profile): both are filled with it
  // bound, the triangles' left as its own.
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_edge_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(edge_indices.size() * sizeof(GLuint)), edge_indices.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_tri_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(tri_indices.size() * sizeof(GLuint)), tri_indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
}

void View::draw(const Camera& cam, const std::vector<float>& x, float color_max,
                const double* spring_from, const double* spring_to) {
  for (std::size_t v = 0; v < magnitude_.size(); ++v)
    magnitude_[v] =
        static_cast<float>(std::hypot(x[2 * v] - rest_[2 * v], x[2 * v + 1] - rest_[2 * v + 1]));
  glViewport(cam.x0, 0, cam.width, cam.height);
  glUseProgram(program_);
  glUniform2f(u_scale_, cam.scale[0], cam.scale[1]);
  glUniform2f(u_center_, static_cast<float>(cam.center[0]), static_cast<float>(cam.center[1]));
  glUniform1f(u_color_max_, color_max);
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_pos_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(x.size() * sizeof(float)), x.data());
  glBindBuffer(GL_ARRAY_BUFFER, vbo_mag_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(magnitude_.size() * sizeof(float)),
                  magnitude_.data());
  glUniform1i(u_mode_, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_tri_);
  glDrawElements(GL_TRIANGLES, num_tri_indices_, GL_UNSIGNED_INT, nullptr);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUniform1i(u_mode_, 1);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_edge_);
  glDrawElements(GL_LINES, num_edge_indices_, GL_UNSIGNED_INT, nullptr);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo_tri_);  // the VAO's own element buffer again
  glBindVertexArray(0);
  if (spring_from && spring_to) {
    const float line[4] = {static_cast<float>(spring_from[0]), static_cast<float>(spring_from[1]),
                           static_cast<float>(spring_to[0]), static_cast<float>(spring_to[1])};
    glBindVertexArray(line_vao_);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo_);
    glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof line, line);
    glUniform1i(u_mode_, 2);
    glDrawArrays(GL_LINES, 0, 2);
    glBindVertexArray(0);
  }
  glDisable(GL_BLEND);
}
