// The report's pictures show names, labels and paths as written: gnuplot's enhanced text would
// turn "hidden_cook" into "hidden" with a subscript, and a quote in the output folder would end
// the script's string. write_plots on a small hand-made result, the SVG text read back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fem_test_util.hpp"
#include "report/report_plots.hpp"
#include "test_temp_path.hpp"

namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

stvkc::ReportResult small_result(const std::string& name, const std::string& label) {
  stvkc::ReportResult res;
  res.scene_name = name;
  res.steps = 2;
  res.dt = 0.5;
  res.tracked_vertex = 2;
  stvkc::ReportRow full;
  full.method = "full space";
  full.step_us = 100;
  res.rows.push_back(full);
  for (int r : {5, 10}) {
    stvkc::ReportRow row;
    row.method = "generated (table)";
    row.basis = label;
    row.r = r;
    row.step_us = 0.1 * r;
    row.trajectory_error = 1.0 / r;
    res.rows.push_back(row);
  }
  res.tracked.push_back({"full space", {0.0, -0.1, -0.2}});
  res.tracked.push_back({label + ", r = 10", {0.0, -0.1, -0.19}});
  // One triangle, two frames: the animation's titles too.
  res.rest.resize(2, 3);
  res.rest << 0, 1, 0, 0, 0, 1;
  res.elements.resize(3, 1);
  res.elements << 0, 1, 2;
  res.frame_steps = {0, 2};
  for (int f = 0; f < 2; ++f) {
    res.frames_full.push_back(Eigen::VectorXd::Constant(6, 0.01 * f));
    res.frames_reduced.push_back(Eigen::VectorXd::Constant(6, 0.01 * f));
  }
  res.reduced_label = label + ", r = 10";
  return res;
}

TEST(ReportPlots, NamesLabelsAndPathsAreDrawnAsWritten) {
  const std::string name = "hidden_cook^2{x}@y";
  const std::string label = "my_basis^{k}@'v'";
  const fs::path dir = test_temp_path("stvkc_plots_a'b@c_d");
  fs::remove_all(dir);
  const auto written = stvkc::write_plots(small_result(name, label), dir);
  ASSERT_EQ(written.size(), 6u);
  for (const fs::path& f : written) EXPECT_TRUE(fs::exists(f)) << f;
  const std::string errors = read(dir / "error_vs_time.svg");
  const std::string tracked = read(dir / "tracked_vertex.svg");
  // The title, the key entries and the curve labels, each in one piece of text.
  EXPECT_NE(errors.find("stvkc report: " + name + " —"), std::string::npos);
  EXPECT_NE(errors.find(label), std::string::npos);
  EXPECT_NE(tracked.find("stvkc report: " + name + " —"), std::string::npos);
  EXPECT_NE(tracked.find(label + ", r = 10"), std::string::npos);
  // The intended markup stays: u_{full} in the error axis label is a subscript.
  EXPECT_EQ(errors.find("u_{full}"), std::string::npos);
  fs::remove_all(dir);
}

TEST(ReportPlots, SmallDisplacementsAreMagnifiedAndSaySo) {
  // The frames move 0.014 on a body of size 1 (1.4 %): magnified 5 times (to 7 %), and the factor
  // is in every frame's title and in the picture of the largest displacement.
  const fs::path dir = test_temp_path("stvkc_plots_scale");
  fs::remove_all(dir);
  const auto written = stvkc::write_plots(small_result("cook", "md"), dir);
  EXPECT_TRUE(fs::exists(dir / "largest_displacement.png"));
  const std::string animation = read(dir / "animation.gp");
  size_t titles = 0;
  for (size_t at = 0; (at = animation.find("displacement × 5'", at)) != std::string::npos; ++at)
    ++titles;
  EXPECT_EQ(titles, 2u);  // both frames
  EXPECT_NE(read(dir / "largest_displacement.gp").find("displacement × 5'"), std::string::npos);
  fs::remove_all(dir);
}

// The labels block of error_vs_time.dat (its last block): the "r=k" texts drawn.
std::vector<std::string> drawn_labels(const fs::path& dat) {
  std::ifstream in(dat);
  std::vector<std::string> texts;
  bool in_labels = false;
  for (std::string line; std::getline(in, line);) {
    if (line == "# labels") in_labels = true;
    if (!in_labels || line.empty() || line[0] == '#') continue;
    texts.push_back(line.substr(line.rfind(' ') + 1));
  }
  return texts;
}

TEST(ReportPlots, CloseLabelsOfOneSizeAreDrawnOnce) {
  // Two bases at r = 5 and 10 (same step times, as in a report): at r = 5 the errors agree to
  // 2 % (one label), at r = 10 they are two decades apart (a label each).
  stvkc::ReportResult res = small_result("cook", "md");
  for (auto [r, error] : {std::pair{5, 0.204}, std::pair{10, 0.001}}) {
    stvkc::ReportRow row;
    row.method = "generated (table)";
    row.basis = "lma";
    row.r = r;
    row.step_us = 0.1 * r;
    row.trajectory_error = error;
    res.rows.push_back(row);
  }
  const fs::path dir = test_temp_path("stvkc_plots_labels");
  fs::remove_all(dir);
  stvkc::write_plots(res, dir);
  const std::vector<std::string> labels = drawn_labels(dir / "error_vs_time.dat");
  EXPECT_EQ(std::count(labels.begin(), labels.end(), "r=5"), 1);
  EXPECT_EQ(std::count(labels.begin(), labels.end(), "r=10"), 2);
  fs::remove_all(dir);
}

}  // namespace

namespace {

// The plots appear whole: drawn in a staging folder and moved into place, which leaves nothing
// behind; their scripts name files relatively, so the folder can be moved and a script re-run.
TEST(ReportPlots, OutputsAreStagedAndScriptsRelocatable) {
  const fs::path dir = test_temp_path("stvkc_plots_staged");
  const fs::path moved = test_temp_path("stvkc_plots_staged_moved");
  fs::remove_all(dir);
  fs::remove_all(moved);
  const std::vector<fs::path> written = stvkc::write_plots(small_result("beam", "md"), dir);
  ASSERT_FALSE(written.empty());
  for (const fs::path& p : written) EXPECT_GT(fs::file_size(p), 100u) << p;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().filename().string().rfind(".stvkc-plots-", 0), std::string::npos)
        << "staging folder left behind: " << e.path();
    if (e.path().extension() == ".gp") {
      EXPECT_EQ(read(e.path()).find(dir.string()), std::string::npos)
          << e.path() << " names its folder";
    }
  }
  fs::rename(dir, moved);
  fs::remove(moved / "tracked_vertex.png");
  const std::string cmd = "cd '" + moved.string() + "' && gnuplot tracked_vertex.gp 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_GT(fs::file_size(moved / "tracked_vertex.png"), 100u);
  fs::remove_all(moved);
}

}  // namespace

namespace {

// Scripts and data of one folder, by name: what a rerun must reproduce byte for byte.
std::vector<std::pair<std::string, std::string>> scripts_and_data(const fs::path& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".gp" || e.path().extension() == ".dat")
      files.emplace_back(e.path().filename().string(), read(e.path()));
  std::sort(files.begin(), files.end());
  return files;
}

// The 2D result with a box of 6 × 2 × 2 cubes (1 × 0.2 × 0.2) of tetrahedra instead of its
// triangle, bending down in z by up to 0.1 over three frames (not magnified: 10 % of its size).
stvkc::ReportResult box_result() {
  stvkc::ReportResult res = small_result("box_3d", "md");
  const stvkc::Mesh m = stvkc::testing::box_mesh(6, 2, 2, 1.0, 0.2, 0.2, 0.0);
  res.rest = m.vertices;
  res.elements = m.elements;
  res.tracked_component = 2;
  res.frame_steps = {0, 1, 2};
  res.frames_full.clear();
  res.frames_reduced.clear();
  for (int f = 0; f < 3; ++f) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * m.num_vertices());
    for (int v = 0; v < m.num_vertices(); ++v)
      u[3 * v + 2] = -0.05 * f * m.vertices(0, v) * m.vertices(0, v);
    res.frames_full.push_back(u);
    res.frames_reduced.push_back(0.9 * u);
  }
  return res;
}

// The data blocks (polygons) of the 3D animation's frames file: two blank lines end each.
size_t polygons(const std::string& frames) {
  size_t count = 0;
  for (size_t at = 0; (at = frames.find("\n\n\n", at)) != std::string::npos; at += 3) ++count;
  return count;
}

// In 3D the animation draws the boundary surface: every frame's panel holds one polygon per
// boundary triangle (two per face of a cube on the box's sides), no more (no interior face) and
// no less; the scripts name their files relatively and a rerun writes the same bytes.
TEST(ReportPlots, ThreeDimensionalAnimationDrawsTheBoundarySurface) {
  const stvkc::ReportResult res = box_result();
  const size_t triangles = 2 * 2 * (6 * 2 + 2 * 2 + 2 * 6);  // 56
  const fs::path dir = test_temp_path("stvkc_plots_3d");
  const fs::path again = test_temp_path("stvkc_plots_3d_again");
  fs::remove_all(dir);
  fs::remove_all(again);
  const std::vector<fs::path> written = stvkc::write_plots(res, dir);
  ASSERT_EQ(written.size(), 6u);
  for (const fs::path& p : written) EXPECT_GT(fs::file_size(p), 100u) << p;
  EXPECT_EQ(polygons(read(dir / "animation_frames.dat")), 2 * 3 * triangles);
  // Panel i of the animation is the blocks i·T … i·T + T − 1, the panels in order.
  std::istringstream script(read(dir / "animation.gp"));
  size_t panel = 0;
  for (std::string line; std::getline(script, line);) {
    if (line.rfind("splot ", 0) != 0) continue;
    const std::string range = line.substr(line.find(" index ") + 7);
    EXPECT_EQ(range.substr(0, range.find(' ')),
              std::to_string(panel * triangles) + ":" + std::to_string((panel + 1) * triangles - 1))
        << line;
    ++panel;
  }
  EXPECT_EQ(panel, 2 * 3u);
  // One camera: the view and the ranges are set before the first frame and never again.
  const std::string animation = read(dir / "animation.gp");
  const std::string frames = animation.substr(animation.find("set multiplot"));
  for (const char* camera : {"set view", "set xrange", "set yrange", "set zrange"}) {
    EXPECT_NE(animation.find(camera), std::string::npos) << camera;
    EXPECT_EQ(frames.find(camera), std::string::npos) << camera;
  }
  for (const auto& [name, text] : scripts_and_data(dir))
    EXPECT_EQ(text.find(dir.string()), std::string::npos) << name << " names its folder";
  EXPECT_NE(read(dir / "tracked_vertex.svg").find("(z-displacement)"), std::string::npos);
  stvkc::write_plots(res, again);
  EXPECT_EQ(scripts_and_data(dir), scripts_and_data(again));
  fs::remove_all(dir);
  fs::remove_all(again);
}

}  // namespace
