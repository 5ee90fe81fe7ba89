#include "script.hpp"

#include <epoxy/gl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <stb_image_write.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdlib>

Script parse_script(int argc, char** argv, const std::vector<std::string>& names) {
  Script s;
  CLI::App app{
      "The generated reduced StVK solvers in a window: drag the model with the left mouse button, "
      "R resets, the panel switches models. With --frames it runs a scripted session and exits."};
  app.add_flag("--list-models", s.list_models, "print the compiled models and exit");
  app.add_option("--model", s.model, "the model to start with")->check(CLI::IsMember(names));
  app.add_option("--frames", s.frames, "run this many frames, then write the summary and exit")
      ->check(CLI::PositiveNumber);
  std::vector<double> drag;
  app.add_option("--drag", drag,
                 "AX,AY,BX,BY: grab the surface vertex nearest A and pull it to B, in units of the "
                 "rest bounding box ((0, 0) its lower left, (1, 1) its upper right corner)")
      ->expected(4)
      ->delimiter(',');
  std::vector<int> when;
  app.add_option("--drag-frames", when,
                 "GRAB,REACH,RELEASE: grab at A at frame GRAB, move to B by REACH, release at "
                 "RELEASE")
      ->expected(3)
      ->delimiter(',');
  app.add_option("--screenshot", s.screenshots, "frames after which to save the window as PNG")
      ->delimiter(',');
  app.add_option("--out", s.out_dir, "folder for the screenshots and summary.json");
  app.add_option("--width", s.width, "window width in pixels")->check(CLI::Range(320, 4096));
  app.add_option("--height", s.height, "window height in pixels")->check(CLI::Range(240, 4096));
  app.add_flag("--no-drag-force", s.no_drag_force,
               "draw the drag but apply no force (shows that the headless test can fail)");
  try {
    app.parse(argc, argv);
    if (!drag.empty() != !when.empty())
      throw CLI::ValidationError("--drag and --drag-frames", "are given together or not at all");
    if (!when.empty() && !(when[0] >= 0 && when[0] <= when[1] && when[1] <= when[2]))
      throw CLI::ValidationError("--drag-frames", "needs GRAB <= REACH <= RELEASE, all >= 0");
  } catch (const CLI::ParseError& e) {
    std::exit(app.exit(e));
  }
  if (!drag.empty()) {
    s.drag = true;
    s.from[0] = drag[0], s.from[1] = drag[1], s.to[0] = drag[2], s.to[1] = drag[3];
    s.grab_frame = when[0], s.reach_frame = when[1], s.release_frame = when[2];
  }
  std::sort(s.screenshots.begin(), s.screenshots.end());
  return s;
}

void scripted_target(const Script& s, int frame, double* xy) {
  const double span = std::max(1, s.reach_frame - s.grab_frame);
  const double t = std::clamp((frame - s.grab_frame) / span, 0.0, 1.0);
  for (int d = 0; d < 2; ++d) xy[d] = s.from[d] + t * (s.to[d] - s.from[d]);
}

bool save_screenshot(const std::string& path, int width, int height) {
  std::vector<unsigned char> pixels(static_cast<std::size_t>(3 * width * height));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  stbi_flip_vertically_on_write(1);  // OpenGL's first row is the bottom one
  return stbi_write_png(path.c_str(), width, height, 3, pixels.data(), 3 * width) != 0;
}
