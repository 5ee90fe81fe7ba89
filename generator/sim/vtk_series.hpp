#pragma once
// A ParaView time series: one ASCII .vtu per frame (rest positions, triangles or tetrahedra,
// displacement as a point field) and a .pvd index that lists them with their times. Frames wait as
// temporaries beside their names until finish(): a failing run leaves an earlier series untouched.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "common/atomic_file.hpp"
#include "mesh/mesh.hpp"

namespace stvkc {

class VtkSeries {
 public:
  VtkSeries(std::filesystem::path dir, std::string stem, const Mesh& mesh);
  void write(double time, const Eigen::VectorXd& u);
  // Puts the frames and the .pvd in place, and removes the frames of an earlier, longer series of
  // the same name in the folder; without it nothing is written.
  void finish();

 private:
  void remove_stale_frames() const;
  std::filesystem::path dir_;
  std::string stem_;
  const Mesh& mesh_;
  std::vector<std::pair<double, std::string>> frames_;
  std::vector<AtomicFile> pending_;
  bool finished_ = false;
};

}  // namespace stvkc
