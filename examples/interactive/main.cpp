// The interactive app: the compiled cantilever models in a window. The left mouse button grabs
// the surface vertex nearest the cursor and pulls it with a spring to the cursor; releasing lets
// it swing back. The simulation runs in real time: each frame takes as many steps of the scene's
// dt as the clock asks, at most kMaxStepsPerFrame, and the time it could not catch up is shown as
// lag. With --frames it runs a scripted session (tests/interactive/check_interactive.py).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <fmt/format.h>
#include <fmt/os.h>
#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "app_model.hpp"
#include "script.hpp"
#include "view.hpp"

namespace {

constexpr int kPanelWidth = 340;
// A frame may take at most this many steps: 0.1 s of simulated time at dt = 1 ms, so a slow
// frame (a window drag, a debugger) costs lag instead of a spiral of ever longer frames.
constexpr int kMaxStepsPerFrame = 100;
constexpr double kFramePeriod = 1.0 / 60.0;  // the frame limiter, where no vsync is (Xvfb)
constexpr double kPickRadiusPx = 40.0;

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Keeps the last n samples for the panel's medians.
struct Window {
  std::vector<double> values;
  std::size_t next = 0, n;
  explicit Window(std::size_t n_) : n(n_) {}
  void add(double x) {
    if (values.size() < n)
      values.push_back(x);
    else
      values[next] = x;
    next = (next + 1) % n;
  }
  double median() const { return ::median(values); }
};

// The surface vertex nearest the cursor, within `radius` pixels (-1: none).
int nearest_surface_vertex(const AppModel& m, const Camera& cam, const double* px, double radius) {
  int best = -1;
  double best_d = radius;
  for (int v : m.surface().vertices) {
    double x[2], p[2];
    m.vertex_position(v, x);
    cam.to_pixels(x, p);
    const double d = std::hypot(p[0] - px[0], p[1] - px[1]);
    if (d < best_d) best_d = d, best = v;
  }
  return best;
}

void rest_box(const std::vector<double>& rest, double* lo, double* hi) {
  lo[0] = hi[0] = rest[0];
  lo[1] = hi[1] = rest[1];
  for (std::size_t i = 0; i < rest.size(); i += 2)
    for (int d = 0; d < 2; ++d)
      lo[d] = std::min(lo[d], rest[i + d]), hi[d] = std::max(hi[d], rest[i + d]);
}

struct Stats {
  double wall = 0, sim = 0, lag = 0;
  long steps = 0;
  std::vector<double> step_us, frame_ms, steps_per_frame;
};

}  // namespace

int main(int argc, char** argv) {
  // The models are built before the window so that --list-models and --help need no display.
  std::vector<std::unique_ptr<AppModel>> models = make_models();
  std::vector<std::string> names;
  for (const auto& m : models) names.push_back(m->name());
  const Script script = parse_script(argc, argv, names);
  if (script.list_models) {
    for (const auto& m : models) fmt::print("{} (r = {}, {})\n", m->name(), m->r(), m->scalar());
    return 0;
  }
  if (!glfwInit()) {
    fmt::print(stderr,
               "interactive: cannot open a window (no display?); set DISPLAY or run under "
               "xvfb-run\n");
    return 2;
  }
  int current = 0;
  if (!script.model.empty())
    current = static_cast<int>(std::find(names.begin(), names.end(), script.model) - names.begin());

  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, script.frames > 0 ? GLFW_FALSE : GLFW_TRUE);
  GLFWwindow* window =
      glfwCreateWindow(script.width, script.height, "stvkc interactive", nullptr, nullptr);
  if (!window) {
    fmt::print(stderr, "interactive: no OpenGL 3.3 core context on this display\n");
    glfwTerminate();
    return 2;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the app
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  {
    View view;
    Camera cam;
    std::vector<float> x;
    Drag drag;
    Stats stats;
    Window step_us(120), frame_ms(120), steps_per_frame(120);
    int shot = 0;
    std::vector<std::string> shot_files;
    std::vector<std::array<double, 4>> track;  // frame, sim time, grabbed vertex x, y
    const char* last_status = "ok";
    double grab_position[2] = {0, 0};  // where the grabbed vertex was when it was grabbed
    double color_max = 0.1;
    auto select = [&](int index) {
      current = index;
      models[current]->reset();
      view.set_mesh(models[current]->triangles(), models[current]->rest());
      drag = Drag{};
    };
    select(current);
    double lo[2], hi[2];
    rest_box(models[current]->rest(), lo, hi);
    color_max = 0.25 * std::max(hi[0] - lo[0], hi[1] - lo[1]);

    using Clock = std::chrono::steady_clock;
    // The real-time clock starts when the first frame is on screen: start-up (shader compiles,
    // the first upload) is not lag.
    auto start = Clock::now();
    auto last = start;
    double accum = 0;
    int fb_w = 0, fb_h = 0;
    for (int frame = 0; !glfwWindowShouldClose(window); ++frame) {
      if (script.frames > 0 && frame >= script.frames) break;
      glfwPollEvents();
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      AppModel& m = *models[current];
      cam.fit(m.rest(), 0, std::max(1, fb_w - kPanelWidth), std::max(1, fb_h));

      // The cursor, or the script's, in framebuffer pixels.
      double cursor_px[2];
      bool pressed = false;
      if (script.frames > 0) {
        pressed = script.drag && frame >= script.grab_frame && frame < script.release_frame;
        double box[2], world[2];
        scripted_target(script, frame, box);
        for (int d = 0; d < 2; ++d) world[d] = lo[d] + box[d] * (hi[d] - lo[d]);
        cam.to_pixels(world, cursor_px);
      } else {
        double cx, cy;
        int win_w, win_h;
        glfwGetCursorPos(window, &cx, &cy);
        glfwGetWindowSize(window, &win_w, &win_h);
        cursor_px[0] = cx * fb_w / std::max(1, win_w);
        cursor_px[1] = cy * fb_h / std::max(1, win_h);
        pressed = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS &&
                  !ImGui::GetIO().WantCaptureMouse;
        if (glfwGetKey(window, GLFW_KEY_R) == GLFW_PRESS) m.reset(), drag = Drag{};
      }
      if (pressed && !drag.active) {
        // A script grabs whatever is nearest A; a user must point at the model.
        drag.vertex =
            nearest_surface_vertex(m, cam, cursor_px, script.frames > 0 ? INFINITY : kPickRadiusPx);
        drag.active = drag.vertex >= 0;
        if (drag.active) m.vertex_position(drag.vertex, grab_position);
      } else if (!pressed) {
        drag.active = false;
      }
      if (drag.active) cam.from_pixels(cursor_px, drag.target);

      // Real time: the steps the clock asks for, capped; what the cap drops is lag.
      const auto now = Clock::now();
      const double frame_dt = std::chrono::duration<double>(now - last).count();
      last = now;
      accum += frame_dt;
      int n = static_cast<int>(std::floor(accum / m.dt()));
      if (n > kMaxStepsPerFrame) {
        stats.lag += (n - kMaxStepsPerFrame) * m.dt();
        accum -= (n - kMaxStepsPerFrame) * m.dt();
        n = kMaxStepsPerFrame;
      }
      accum -= n * m.dt();
      Drag applied = drag;
      if (script.no_drag_force) applied.active = false;
      const StepReport rep = m.step(n, applied);
      if (rep.steps > 0) {
        step_us.add(1e6 * rep.seconds / rep.steps);
        stats.step_us.push_back(1e6 * rep.seconds / rep.steps);
        last_status = rep.status;
      }
      stats.steps += rep.steps;
      stats.sim += rep.steps * m.dt();
      steps_per_frame.add(rep.steps);
      stats.steps_per_frame.push_back(rep.steps);
      if (frame > 0) {
        frame_ms.add(1e3 * frame_dt);
        stats.frame_ms.push_back(1e3 * frame_dt);
      }

      m.positions(x);
      glViewport(0, 0, fb_w, fb_h);
      glClearColor(0.11f, 0.12f, 0.14f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      double grabbed[2] = {0, 0};
      if (drag.active) m.vertex_position(drag.vertex, grabbed);
      view.draw(cam, x, static_cast<float>(color_max), drag.active ? grabbed : nullptr,
                drag.active ? drag.target : nullptr);
      if (drag.vertex >= 0) {
        double p[2];
        m.vertex_position(drag.vertex, p);
        track.push_back({static_cast<double>(frame), m.time(), p[0], p[1]});
      }

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();
      ImGui::SetNextWindowPos(ImVec2(static_cast<float>(fb_w - kPanelWidth), 0));
      ImGui::SetNextWindowSize(ImVec2(kPanelWidth, static_cast<float>(fb_h)));
      ImGui::Begin(
          "stvkc", nullptr,
          ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
      if (ImGui::BeginCombo("model", names[current].c_str())) {
        for (int i = 0; i < static_cast<int>(models.size()); ++i)
          if (ImGui::Selectable(names[i].c_str(), i == current)) select(i);
        ImGui::EndCombo();
      }
      ImGui::Text("r = %d, %s", models[current]->r(), models[current]->scalar());
      ImGui::Text("step        %8.2f us (median)", step_us.median());
      ImGui::Text("steps/frame %8.0f", steps_per_frame.median());
      ImGui::Text("frame       %8.2f ms", frame_ms.median());
      ImGui::Text("sim time    %8.3f s", models[current]->time());
      ImGui::Text("lag         %8.3f s%s", stats.lag, stats.lag > 0 ? " (step cap hit)" : "");
      ImGui::Text("energy      %10.4g J", models[current]->energy());
      ImGui::Text("status      %s", last_status);
      ImGui::Text("fallbacks %d, diverged %d", models[current]->fallback_count(),
                  models[current]->diverged_count());
      if (ImGui::Button("reset (R)")) models[current]->reset(), drag = Drag{};
      ImGui::TextWrapped("Drag the model with the left mouse button.");
      ImGui::End();
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      while (shot < static_cast<int>(script.screenshots.size()) &&
             script.screenshots[shot] == frame) {
        // A screenshot pauses the clock: the PNG encoding is no part of the simulation's pace.
        const auto paused = Clock::now();
        const std::string file = fmt::format("frame_{:04d}.png", frame);
        if (!save_screenshot((std::filesystem::path(script.out_dir) / file).string(), fb_w, fb_h)) {
          fmt::print(stderr, "interactive: cannot write {} in {}\n", file, script.out_dir);
          return 1;
        }
        shot_files.push_back(file);
        ++shot;
        const auto pause = Clock::now() - paused;
        start += pause;
        last += pause;
      }
      glfwSwapBuffers(window);
      if (frame == 0) {
        start = last = Clock::now();
        stats.sim = stats.lag = accum = 0;  // what frame 0 stepped is before the clock started
      }
      // The frame limiter: vsync where there is one, the clock where there is none.
      const auto next = now + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(kFramePeriod));
      std::this_thread::sleep_until(next);
    }
    // Up to the last frame's stepping, which is what the simulated time and the lag account for
    // (sim + lag + what was left over = wall, exactly).
    stats.wall = std::chrono::duration<double>(last - start).count();

    if (script.frames > 0) {
      const AppModel& m = *models[current];
      double a[2], b[2];
      cam.to_pixels(lo, a);
      cam.to_pixels(hi, b);
      auto out =
          fmt::output_file((std::filesystem::path(script.out_dir) / "summary.json").string());
      out.print("{{\n  \"model\": \"{}\", \"r\": {}, \"scalar\": \"{}\",\n", m.name(), m.r(),
                m.scalar());
      out.print("  \"frames\": {}, \"steps\": {}, \"dt\": {},\n", script.frames, stats.steps,
                m.dt());
      out.print("  \"wall_seconds\": {}, \"sim_seconds\": {}, \"lag_seconds\": {},\n", stats.wall,
                stats.sim, stats.lag);
      out.print(
          "  \"step_us_median\": {}, \"frame_ms_median\": {}, \"steps_per_frame_median\": {},\n",
          median(stats.step_us), median(stats.frame_ms), median(stats.steps_per_frame));
      out.print("  \"width\": {}, \"height\": {}, \"panel_width\": {},\n", fb_w, fb_h, kPanelWidth);
      out.print("  \"rest_box_px\": [{}, {}, {}, {}],\n", std::min(a[0], b[0]),
                std::min(a[1], b[1]), std::max(a[0], b[0]), std::max(a[1], b[1]));
      out.print("  \"diverged\": {}, \"fallbacks\": {}, \"drag_vertex\": {},\n", m.diverged_count(),
                m.fallback_count(), drag.vertex);
      out.print("  \"grab_position\": [{}, {}],\n", grab_position[0], grab_position[1]);
      out.print("  \"screenshots\": [");
      for (std::size_t i = 0; i < shot_files.size(); ++i)
        out.print("{}{{\"frame\": {}, \"file\": \"{}\"}}", i ? ", " : "", script.screenshots[i],
                  shot_files[i]);
      out.print("],\n  \"track\": [");
      for (std::size_t i = 0; i < track.size(); ++i)
        out.print("{}[{}, {}, {}, {}]", i ? ", " : "", track[i][0], track[i][1], track[i][2],
                  track[i][3]);
      out.print("]\n}}\n");
    }
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return 0;
}
