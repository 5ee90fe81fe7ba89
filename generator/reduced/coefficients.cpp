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

template <int Dim>
Eigen::Matrix<double, kFeatures<Dim>, kFeatures<Dim>> feature_factor(const Lame& l) {
  constexpr int NF = kFeatures<Dim>;
  Eigen::Matrix<double, NF, NF> W = Eigen::Matrix<double, NF, NF>::Zero();
  W.template topLeftCorner<Dim, Dim>().setConstant(0.5 * l.lambda);
  W.template topLeftCorner<Dim, Dim>().diagonal().array() += l.mu;
  W.template bottomRightCorner<NF - Dim, NF - Dim>().diagonal().setConstant(2.0 * l.mu);
  Eigen::LLT<Eigen::Matrix<double, NF, NF>> llt(W);
  if (llt.info() != Eigen::Success)
    fail("the material metric is not positive definite (μ = {}, λ = {}); check the Poisson ratio",
         l.mu, l.lambda);
  return llt.matrixU();  // Lᵀ
}

template Eigen::Matrix3d feature_factor<2>(const Lame&);
template Eigen::Matrix<double, 6, 6> feature_factor<3>(const Lame&);

namespace {

struct Partial {
  Eigen::MatrixXd K0, T3, T4;  // T4: lower triangle only
};

// The off-diagonal entries (c, d), c < d, in feature order: 2D (0, 1); 3D (1, 2), (0, 2), (0, 1).
template <int Dim>
constexpr std::array<std::array<int, 2>, kFeatures<Dim> - Dim> shear_entries() {
  if constexpr (Dim == 2) {
    return {{{0, 1}}};
  } else {
    return {{{1, 2}, {0, 2}, {0, 1}}};
  }
}

// Features of L_i (columns of PhiL) and H_ij (columns of PhiH) for the elements [begin, end).
template <int Dim>
void accumulate_chunk(const StvkFem<Dim>& fem, const Eigen::MatrixXd& U, int begin, int end,
                      int block,
                      const std::vector<Eigen::Matrix<double, kFeatures<Dim>, kFeatures<Dim>>>& LTs,
                      Partial& out, std::atomic<long>& done) {
  constexpr int NF = kFeatures<Dim>;
  constexpr auto kShear = shear_entries<Dim>();
  const int r = static_cast<int>(U.cols()), P = num_pairs(r);
  out.K0 = Eigen::MatrixXd::Zero(r, r);
  out.T3 = Eigen::MatrixXd::Zero(r, P);
  out.T4 = Eigen::MatrixXd::Zero(P, P);
  Eigen::MatrixXd PhiL(NF * block, r), PhiH(NF * block, P);
  Eigen::Matrix<double, Dim * Dim, Eigen::Dynamic> G(Dim * Dim, r);
  Eigen::Matrix<double, NF, Eigen::Dynamic> raw(NF, std::max(r, P));
  // G(c + Dim d, i) = G_i[c][d] (mode_gradients' column-major blocks).
  const auto at = [](int c, int d) { return c + Dim * d; };
  for (int b0 = begin; b0 < end; b0 += block) {
    const int nb = std::min(block, end - b0);
    for (int b = 0; b < nb; ++b) {
      const int e = b0 + b;
      mode_gradients<Dim>(fem, U, e, G);
      const double s = std::sqrt(fem.geometry()[e].volume);
      const auto& LT = LTs[fem.material_index(e)];
      for (int i = 0; i < r; ++i) {
        for (int c = 0; c < Dim; ++c) raw(c, i) = G(at(c, c), i);
        for (int k = 0; k < NF - Dim; ++k) {
          const auto [c, d] = kShear[k];
          raw(Dim + k, i) = 0.5 * (G(at(c, d), i) + G(at(d, c), i));
        }
      }
      PhiL.middleRows(NF * b, NF) = s * LT * raw.leftCols(r);
      // H_ij = ¼ (G_iᵀ G_j + G_jᵀ G_i): (GᵢᵀGⱼ)_cd = Σ_m G_i[m][c] G_j[m][d]. Each sum starts from
      // its first product (not from zero) and runs over m in order.
      for (int j = 0; j < r; ++j) {
        const auto gj = G.col(j);
        for (int i = 0; i <= j; ++i) {
          const auto gi = G.col(i);
          const int p = pair_index(i, j);
          for (int c = 0; c < Dim; ++c) {
            double sum = gi[at(0, c)] * gj[at(0, c)];
            for (int m = 1; m < Dim; ++m) sum += gi[at(m, c)] * gj[at(m, c)];
            raw(c, p) = 0.5 * sum;
          }
          for (int k = 0; k < NF - Dim; ++k) {
            const auto [c, d] = kShear[k];
            double sum = gi[at(0, c)] * gj[at(0, d)];
            for (int m = 1; m < Dim; ++m) sum += gi[at(m, c)] * gj[at(m, d)];
            for (int m = 0; m < Dim; ++m) sum += gj[at(m, c)] * gi[at(m, d)];
            raw(Dim + k, p) = 0.25 * sum;
          }
        }
      }
      PhiH.middleRows(NF * b, NF) = s * LT * raw.leftCols(P);
    }
    const auto L = PhiL.topRows(NF * nb);
    const auto H = PhiH.topRows(NF * nb);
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

void check_coefficient_memory(long r, long num_dofs, const std::string& where,
                              double factor_bytes) {
  // K0's factor stays alive while the tables are built (the Problem holds it).
  const double need = coefficient_bytes(r, num_dofs) + factor_bytes;
  const auto limit = limit_from_environment(kMaxMemorySetting, kMaxPrecomputeBytes);
  if (need > static_cast<double>(limit)) {
    const double P = static_cast<double>(r) * (r + 1) / 2;
    fail(
        "{}: r = {} needs about {} for the coefficient tables (C4 alone holds {:.1e} numbers) "
        "and K0's factor ({}), more than the limit of {}; lower the basis size, or set {} to a "
        "number of bytes if this machine has the memory",
        where, r, human_bytes(need), P * (P + 1) / 2, human_bytes(factor_bytes),
        human_bytes(static_cast<double>(limit)), kMaxMemorySetting);
  }
}

template <int Dim>
Coefficients compute_coefficients(const StvkFem<Dim>& fem, const Eigen::MatrixXd& U,
                                  const CoefficientOptions& options) {
  const int r = static_cast<int>(U.cols()), P = num_pairs(r);
  const int ne = fem.mesh().num_elements();
  std::vector<Eigen::Matrix<double, kFeatures<Dim>, kFeatures<Dim>>> LTs;
  for (int m = 0; m < fem.num_materials(); ++m) LTs.push_back(feature_factor<Dim>(fem.lame_of(m)));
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
        accumulate_chunk<Dim>(fem, U, begin, end, block, LTs, partials[c], done);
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

template Coefficients compute_coefficients<2>(const StvkFem<2>&, const Eigen::MatrixXd&,
                                              const CoefficientOptions&);
template Coefficients compute_coefficients<3>(const StvkFem<3>&, const Eigen::MatrixXd&,
                                              const CoefficientOptions&);

Coefficients compute_coefficients(const Fem& fem, const Eigen::MatrixXd& U,
                                  const CoefficientOptions& options) {
  return visit_fem(fem, [&](const auto& f) { return compute_coefficients(f, U, options); });
}

}  // namespace stvkc
