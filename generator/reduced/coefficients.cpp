#include "reduced/coefficients.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "common/error.hpp"
#include "common/pairs.hpp"
#include "common/progress.hpp"
#include "common/work_limits.hpp"
#include "fem/mode_gradients.hpp"

namespace stvkc {

Eigen::Matrix3d feature_factor(const Lame& l) {
  Eigen::Matrix3d W;
  W << l.mu + 0.5 * l.lambda, 0.5 * l.lambda, 0.0,  //
      0.5 * l.lambda, l.mu + 0.5 * l.lambda, 0.0,   //
      0.0, 0.0, 2.0 * l.mu;
  Eigen::LLT<Eigen::Matrix3d> llt(W);
  if (llt.info() != Eigen::Success)
    fail("the material metric is not positive definite (μ = {}, λ = {}); check the Poisson ratio",
         l.mu, l.lambda);
  return llt.matrixU();  // Lᵀ
}

namespace {

struct Partial {
  Eigen::MatrixXd K0, T3, T4;  // T4: lower triangle only
};

// Features of L_i (columns of PhiL) and H_ij (columns of PhiH) for the elements [begin, end).
void accumulate_chunk(const StvkFem<2>& fem, const Eigen::MatrixXd& U, int begin, int end,
                      int block, const Eigen::Matrix3d& LT, Partial& out, std::atomic<long>& done) {
  const int r = static_cast<int>(U.cols()), P = num_pairs(r);
  out.K0 = Eigen::MatrixXd::Zero(r, r);
  out.T3 = Eigen::MatrixXd::Zero(r, P);
  out.T4 = Eigen::MatrixXd::Zero(P, P);
  Eigen::MatrixXd PhiL(3 * block, r), PhiH(3 * block, P);
  Eigen::Matrix<double, 4, Eigen::Dynamic> G(4, r);
  Eigen::Matrix<double, 3, Eigen::Dynamic> raw(3, std::max(r, P));
  for (int b0 = begin; b0 < end; b0 += block) {
    const int nb = std::min(block, end - b0);
    for (int b = 0; b < nb; ++b) {
      const int e = b0 + b;
      mode_gradients<2>(fem, U, e, G);  // rows: G00, G10, G01, G11
      const double s = std::sqrt(fem.geometry()[e].volume);
      for (int i = 0; i < r; ++i) {
        raw(0, i) = G(0, i);
        raw(1, i) = G(3, i);
        raw(2, i) = 0.5 * (G(2, i) + G(1, i));
      }
      PhiL.middleRows(3 * b, 3) = s * LT * raw.leftCols(r);
      // H_ij = ¼ (G_iᵀ G_j + G_jᵀ G_i): (GᵢᵀGⱼ)_cd = Σ_m G_i[m][c] G_j[m][d].
      for (int j = 0; j < r; ++j) {
        const double j00 = G(0, j), j10 = G(1, j), j01 = G(2, j), j11 = G(3, j);
        for (int i = 0; i <= j; ++i) {
          const double i00 = G(0, i), i10 = G(1, i), i01 = G(2, i), i11 = G(3, i);
          const int p = pair_index(i, j);
          raw(0, p) = 0.5 * (i00 * j00 + i10 * j10);
          raw(1, p) = 0.5 * (i01 * j01 + i11 * j11);
          raw(2, p) = 0.25 * (i00 * j01 + i10 * j11 + j00 * i01 + j10 * i11);
        }
      }
      PhiH.middleRows(3 * b, 3) = s * LT * raw.leftCols(P);
    }
    const auto L = PhiL.topRows(3 * nb);
    const auto H = PhiH.topRows(3 * nb);
    out.K0.selfadjointView<Eigen::Lower>().rankUpdate(L.transpose());
    out.T3.noalias() += L.transpose() * H;
    out.T4.selfadjointView<Eigen::Lower>().rankUpdate(H.transpose());
    done += nb;
  }
}

// Sums three numbers in a canonical order, so that every index permutation of a symmetrized
// coefficient gives the same bits.
double mean_of_three(double a, double b, double c) {
  std::array<double, 3> v{a, b, c};
  std::sort(v.begin(), v.end());
  return ((v[0] + v[1]) + v[2]) / 3.0;
}

}  // namespace

double coefficient_bytes(long r, long num_dofs, long block_elements) {
  const double P = static_cast<double>(r) * (static_cast<double>(r) + 1) / 2, R = r;
  const double partial = P * P + R * P + R * R;
  const double features = 3.0 * static_cast<double>(block_elements) * (R + P);
  return 8.0 * (kChunks * (partial + features) + P * (P + 1) / 2 + P * R +
                static_cast<double>(num_dofs) * R);
}

void check_coefficient_memory(long r, long num_dofs, const std::string& where) {
  const double need = coefficient_bytes(r, num_dofs);
  const auto limit = limit_from_environment(kMaxMemorySetting, kMaxPrecomputeBytes);
  if (need > static_cast<double>(limit)) {
    const double P = static_cast<double>(r) * (r + 1) / 2;
    fail(
        "{}: r = {} needs about {} for the coefficient tables (C4 alone holds {:.1e} numbers), "
        "more than the limit of {}; lower the basis size, or set {} to a number of bytes if "
        "this machine has the memory",
        where, r, human_bytes(need), P * (P + 1) / 2, human_bytes(static_cast<double>(limit)),
        kMaxMemorySetting);
  }
}

Coefficients compute_coefficients(const StvkFem<2>& fem, const Eigen::MatrixXd& U,
                                  const CoefficientOptions& options) {
  const int r = static_cast<int>(U.cols()), P = num_pairs(r);
  const int ne = fem.mesh().num_elements();
  const Eigen::Matrix3d LT = feature_factor(fem.lame());
  const int block = std::max(1, options.block_elements);

  std::vector<Partial> partials(kChunks);
  std::atomic<long> done{0};
  std::atomic<int> next{0};
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::clamp(options.threads > 0 ? options.threads : hw, 1, kChunks);
  std::atomic<int> running{threads};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      for (int c; (c = next++) < kChunks;) {
        const int begin = static_cast<int>(static_cast<long>(ne) * c / kChunks);
        const int end = static_cast<int>(static_cast<long>(ne) * (c + 1) / kChunks);
        accumulate_chunk(fem, U, begin, end, block, LT, partials[c], done);
      }
    } catch (...) {  // bad_alloc on a huge r: rethrown on the calling thread
      std::lock_guard<std::mutex> lock(error_mutex);
      error = std::current_exception();
    }
    --running;
  };
  {
    Progress progress(fmt::format("coefficients (r = {})", r), ne, options.progress);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    while (options.progress && running > 0) {
      progress.update(done);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (auto& t : pool) t.join();
    if (error) std::rethrow_exception(error);
    progress.update(done);
  }
  Partial& sum = partials[0];
  for (int c = 1; c < kChunks; ++c) {
    sum.K0 += partials[c].K0;
    sum.T3 += partials[c].T3;
    sum.T4 += partials[c].T4;
    partials[c] = Partial{};
  }

  Coefficients out;
  out.K0 = 2.0 * sum.K0;
  out.K0.triangularView<Eigen::StrictlyUpper>() = out.K0.transpose();
  const Eigen::MatrixXd T3 = 2.0 * sum.T3;  // row: the L slot; column: the H pair
  const Eigen::MatrixXd& T4 = sum.T4;
  auto t4 = [&](int a, int b) { return a >= b ? T4(a, b) : T4(b, a); };

  // C3_ijk = (T3_i(jk) + T3_j(ki) + T3_k(ij)) / 3.
  out.C3.resize(P, r);
  for (int j = 0; j < r; ++j)
    for (int i = 0; i <= j; ++i)
      for (int k = 0; k < r; ++k)
        out.C3(pair_index(i, j), k) = mean_of_three(
            T3(i, pair_index(j, k)), T3(j, pair_index(k, i)), T3(k, pair_index(i, j)));
  // C4_ijkl = (T4_(ij)(kl) + T4_(ik)(jl) + T4_(il)(jk)) / 3, packed over pairs s ≤ p.
  out.C4.resize(packed_size(P));
  std::vector<std::array<int, 2>> pairs(P);
  for (int j = 0; j < r; ++j)
    for (int i = 0; i <= j; ++i) pairs[pair_index(i, j)] = {i, j};
  for (int p = 0; p < P; ++p) {
    const auto [i, j] = pairs[p];
    for (int s = 0; s <= p; ++s) {
      const auto [k, l] = pairs[s];
      out.C4[packed_index(p, s)] = mean_of_three(t4(p, s), t4(pair_index(i, k), pair_index(j, l)),
                                                 t4(pair_index(i, l), pair_index(j, k)));
    }
  }
  return out;
}

}  // namespace stvkc
