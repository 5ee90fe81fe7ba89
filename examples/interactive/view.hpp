#pragma once
// Drawing a 2D model with OpenGL 3.3 core: filled triangles coloured by |u| (one colour bar from
// blue at rest to red at `color_max` metres), an edge overlay, and the drag spring as a line. The
// camera fits the rest mesh, with room around it to pull, into the part of the window left of the
// panel.
#include <epoxy/gl.h>

#include <vector>

struct Camera {
  double center[2] = {0, 0};
  double half_height = 1;             // world metres from the view's centre to its top
  int x0 = 0, width = 1, height = 1;  // the viewport, in framebuffer pixels (origin bottom-left)
  // World → normalized device coordinates: x_ndc = (x − c) · scale
  float scale[2] = {1, 1};
  void fit(const std::vector<double>& rest, int viewport_x0, int viewport_width, int fb_height);
  void to_pixels(const double* world, double* px) const;  // origin top-left, like a screenshot
  void from_pixels(const double* px, double* world) const;
};

class View {
 public:
  View();
  ~View();
  View(const View&) = delete;
  View& operator=(const View&) = delete;
  // Topology and rest shape of the model to draw; call again when the model changes.
  void set_mesh(const std::vector<int>& triangles, const std::vector<double>& rest);
  void draw(const Camera& cam, const std::vector<float>& positions, float color_max,
            const double* spring_from, const double* spring_to);

 private:
  GLuint program_ = 0, vao_ = 0, vbo_pos_ = 0, vbo_mag_ = 0, ebo_tri_ = 0, ebo_edge_ = 0;
  GLuint line_vao_ = 0, line_vbo_ = 0;
  GLint u_scale_ = -1, u_center_ = -1, u_color_max_ = -1, u_mode_ = -1;
  int num_tri_indices_ = 0, num_edge_indices_ = 0;
  std::vector<double> rest_;
  std::vector<float> magnitude_;
};
