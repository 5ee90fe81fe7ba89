#pragma once
// The scripted session: what a run without a user does (which model, a drag from A to B over
// given frames, screenshots after given frames), and the summary it writes for the headless test.
#include <string>
#include <vector>

struct Script {
  std::string model;                                // empty: the first compiled model
  int frames = 0;                                   // 0: interactive, until the window closes
  bool drag = false;                                // a scripted drag
  double from[2] = {1.0, 0.5}, to[2] = {1.0, 1.5};  // in rest-box units: (0, 0) to (1, 1) spans it
  int grab_frame = 0, reach_frame = 0, release_frame = 0;
  std::vector<int> screenshots;  // frames after which the window is saved
  std::string out_dir = ".";
  int width = 1280, height = 720;
  bool no_drag_force = false;  // the drag is drawn but pulls with zero force (a check of the test)
  bool list_models = false;
};

// Parses the command line; exits with the usage on --help or a bad option.
Script parse_script(int argc, char** argv, const std::vector<std::string>& model_names);

// The drag target of frame `frame` in rest-box units (A until grab, then toward B until reach).
void scripted_target(const Script& s, int frame, double* box_xy);

// Writes DIR/screenshot PNG from the current framebuffer (RGB, top row first). False on failure.
bool save_screenshot(const std::string& path, int width, int height);
