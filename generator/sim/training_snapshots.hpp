#pragma once
// The snapshots of a POD basis (basis.kind = "pod"): the full-space run of the scene that
// basis.training_scene names, on the same mesh and constraints as the scene being reduced.
#include "reduced/precompute.hpp"

namespace stvkc {

// Every state of the training scene's run (its rest state and each step), over the free DOFs of
// `p`. Throws Error naming both scenes when the training scene's mesh or constraints differ.
Eigen::MatrixXd training_snapshots(const Problem& p, bool progress);

// For a POD basis, runs the training scene and hands its snapshots to the precompute; for any
// other basis it does nothing. Every command that precomputes from a scene calls it.
void add_training_snapshots(const Problem& p, PrecomputeOptions& options);

}  // namespace stvkc
