#include "sim/vtk_series.hpp"

#include <fmt/format.h>

#include <iterator>
#include <string_view>

#include "common/error.hpp"

namespace stvkc {

VtkSeries::VtkSeries(std::filesystem::path dir, std::string stem, const Mesh& mesh)
    : dir_(std::move(dir)), stem_(std::move(stem)), mesh_(mesh) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) fail("{}: cannot create the VTK folder: {}", dir_.string(), ec.message());
}

void VtkSeries::write(double time, const Eigen::VectorXd& u) {
  const std::string name = fmt::format("{}_{:06d}.vtu", stem_, frames_.size());
  fmt::memory_buffer out;
  const int nv = mesh_.num_vertices(), ne = mesh_.num_elements(), d = mesh_.dim;
  fmt::format_to(std::back_inserter(out),
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n"
                 "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                 nv, ne);
  fmt::format_to(
      std::back_inserter(out),
      "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (int v = 0; v < nv; ++v)
    fmt::format_to(std::back_inserter(out), "{} {} {}\n", mesh_.vertices(0, v),
                   mesh_.vertices(1, v), d == 3 ? mesh_.vertices(2, v) : 0.0);
  fmt::format_to(std::back_inserter(out),
                 "</DataArray>\n</Points>\n<Cells>\n"
                 "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e) {
    for (int a = 0; a <= d; ++a)
      fmt::format_to(std::back_inserter(out), "{} ", mesh_.elements(a, e));
    fmt::format_to(std::back_inserter(out), "\n");
  }
  fmt::format_to(std::back_inserter(out),
                 "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e) fmt::format_to(std::back_inserter(out), "{}\n", (e + 1) * (d + 1));
  fmt::format_to(std::back_inserter(out),
                 "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (int e = 0; e < ne; ++e)
    fmt::format_to(std::back_inserter(out), "{}\n", d == 2 ? 5 : 10);  // VTK_TRIANGLE, VTK_TETRA
  fmt::format_to(std::back_inserter(out),
                 "</DataArray>\n</Cells>\n<PointData Vectors=\"displacement\">\n"
                 "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" "
                 "format=\"ascii\">\n");
  for (int v = 0; v < nv; ++v)
    fmt::format_to(std::back_inserter(out), "{} {} {}\n", u[d * v], u[d * v + 1],
                   d == 3 ? u[d * v + 2] : 0.0);
  fmt::format_to(std::back_inserter(out),
                 "</DataArray>\n</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
  AtomicFile frame(dir_ / name, "VTK frame");
  frame.write(std::string_view(out.data(), out.size()));
  frame.close();
  pending_.push_back(std::move(frame));
  frames_.emplace_back(time, name);
}

void VtkSeries::finish() {
  if (finished_) return;
  finished_ = true;
  fmt::memory_buffer out;
  fmt::format_to(
      std::back_inserter(out),
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n");
  for (const auto& [t, name] : frames_)
    fmt::format_to(std::back_inserter(out),
                   "<DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, name);
  fmt::format_to(std::back_inserter(out), "</Collection>\n</VTKFile>\n");
  AtomicFile index(dir_ / (stem_ + ".pvd"), "VTK index");
  index.write(std::string_view(out.data(), out.size()));
  // The frames first: an index is never in place before the frames it lists.
  for (AtomicFile& frame : pending_) frame.commit();
  pending_.clear();
  index.commit();
  remove_stale_frames();
}

// An earlier, longer run into the same folder left frames past this run's last: they are of
// the same name pattern and no index lists them, so ParaView's file-series reader would mix them
// in. Only this series' own pattern (<stem>_NNNNNN.vtu) is touched, never other files.
void VtkSeries::remove_stale_frames() const {
  std::error_code ec;
  const std::string prefix = stem_ + "_";
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with(prefix) || !name.ends_with(".vtu")) continue;
    const std::string_view number =
        std::string_view(name).substr(prefix.size(), name.size() - prefix.size() - 4);
    if (number.size() < 6 || number.size() > 9 ||
        number.find_first_not_of("0123456789") != std::string_view::npos)
      continue;
    if (std::stoul(std::string(number)) >= frames_.size()) {
      std::error_code removed;
      std::filesystem::remove(entry.path(), removed);
    }
  }
}

}  // namespace stvkc
