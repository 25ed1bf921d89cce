#include "shockheat/harmonic_road.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "shockheat/errors.hpp"

namespace shockheat {

namespace {

constexpr int kLanes = 8;  // consecutive points evaluated together (one AVX-512 register)
constexpr int kRows = 4;   // lane groups per tile: a tile is kRows * kLanes = 32 points
constexpr int kTile = kRows * kLanes;

// Per harmonic, the exactly evaluated rotations: e^{i omega (dx l)} for l < kLanes (the lanes of
// a row), e^{i omega (dx kLanes)} (row to row) and e^{i omega (dx kTile)} (tile to tile).
struct Rotations {
  std::vector<double> lane_re, lane_im;  // K x kLanes, harmonic-major
  std::vector<double> row_re, row_im, tile_re, tile_im;
};

Rotations rotations(const Harmonics& h, double dx) {
  const std::size_t K = h.omega.size();
  Rotations r;
  r.lane_re.resize(K * kLanes);
  r.lane_im.resize(K * kLanes);
  r.row_re.resize(K);
  r.row_im.resize(K);
  r.tile_re.resize(K);
  r.tile_im.resize(K);
  for (std::size_t k = 0; k < K; ++k) {
    for (int l = 0; l < kLanes; ++l) {
      const double beta = (dx * l) * h.omega[k];
      r.lane_re[k * kLanes + l] = std::cos(beta);
      r.lane_im[k * kLanes + l] = std::sin(beta);
    }
    const double row = (dx * kLanes) * h.omega[k], tile = (dx * kTile) * h.omega[k];
    r.row_re[k] = std::cos(row);
    r.row_im[k] = std::sin(row);
    r.tile_re[k] = std::cos(tile);
    r.tile_im[k] = std::sin(tile);
  }
  return r;
}

// Eight doubles, one per lane (GCC's vector extension: one AVX-512 register, two AVX2 or four
// SSE2 ones, whichever the clone of `tile` is compiled for).
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));

// One tile of 32 points starting at the phasors c_k = a_k e^{i theta_k} (theta_k the phase of
// harmonic k at the tile's first point): z = sum_k Im(c_k e^{i beta}), dz/dx = sum_k omega_k
// Re(c_k e^{i beta}). On return c_k has advanced by one tile. Compiled for the widest vector
// unit the processor has.
__attribute__((target_clones("avx512f", "arch=haswell", "default")))
void tile(std::size_t K, const double* omega, const Rotations& r, double* c_re, double* c_im,
          double* z, double* dz) {
  Lanes zs[kRows] = {}, dzs[kRows] = {};
  const double* lre = r.lane_re.data();
  const double* lim = r.lane_im.data();
  // Four harmonics at a time: their rotations are independent chains the processor overlaps.
  constexpr std::size_t kGroup = 4;
  std::size_t k = 0;
  for (; k + kGroup <= K; k += kGroup) {
    Lanes vr[kGroup], vi[kGroup];
    for (std::size_t g = 0; g < kGroup; ++g) {
      const double cr = c_re[k + g], ci = c_im[k + g];
      Lanes er, ei;  // the lane rotations of harmonic k + g (unaligned loads)
      std::memcpy(&er, lre + (k + g) * kLanes, sizeof er);
      std::memcpy(&ei, lim + (k + g) * kLanes, sizeof ei);
      vr[g] = cr * er - ci * ei;
      vi[g] = cr * ei + ci * er;
    }
    for (int row = 0; row < kRows; ++row) {
      for (std::size_t g = 0; g < kGroup; ++g) {
        zs[row] += vi[g];
        dzs[row] += omega[k + g] * vr[g];
        const double rr = r.row_re[k + g], ri = r.row_im[k + g];
        const Lanes nr = vr[g] * rr - vi[g] * ri;
        vi[g] = vr[g] * ri + vi[g] * rr;
        vr[g] = nr;
      }
    }
  }
  for (; k < K; ++k) {
    const double cr = c_re[k], ci = c_im[k], w = omega[k];
    const double rr = r.row_re[k], ri = r.row_im[k];
    Lanes er, ei;
    std::memcpy(&er, lre + k * kLanes, sizeof er);
    std::memcpy(&ei, lim + k * kLanes, sizeof ei);
    Lanes vr = cr * er - ci * ei, vi = cr * ei + ci * er;
    for (int row = 0; row < kRows; ++row) {
      zs[row] += vi;
      dzs[row] += w * vr;
      const Lanes nr = vr * rr - vi * ri;
      vi = vr * ri + vi * rr;
      vr = nr;
    }
  }
  for (std::size_t k = 0; k < K; ++k) {
    const double cr = c_re[k], ci = c_im[k];
    c_re[k] = cr * r.tile_re[k] - ci * r.tile_im[k];
    c_im[k] = cr * r.tile_im[k] + ci * r.tile_re[k];
  }
  for (int row = 0; row < kRows; ++row) {
    std::memcpy(z + row * kLanes, &zs[row], sizeof(Lanes));
    std::memcpy(dz + row * kLanes, &dzs[row], sizeof(Lanes));
  }
}

// Blocks [first, last) of the table.
void sample_blocks(const Harmonics& h, const Rotations& r, const std::vector<double>& anchors,
                   std::size_t block, std::size_t n, std::size_t first, std::size_t last,
                   double* z, double* dzdx) {
  const std::size_t K = h.omega.size();
  std::vector<double> c_re(K), c_im(K);
  double tz[kTile], tdz[kTile];
  for (std::size_t a = first; a < last; ++a) {
    for (std::size_t k = 0; k < K; ++k) {
      const double theta = anchors[a] * h.omega[k] + h.phase[k];
      c_re[k] = h.amplitude[k] * std::cos(theta);
      c_im[k] = h.amplitude[k] * std::sin(theta);
    }
    const std::size_t begin = a * block, end = std::min(n, begin + block);
    for (std::size_t j = begin; j < end; j += kTile) {
      tile(K, h.omega.data(), r, c_re.data(), c_im.data(), tz, tdz);
      const std::size_t m = std::min<std::size_t>(kTile, end - j);
      std::copy(tz, tz + m, z + j);
      std::copy(tdz, tdz + m, dzdx + j);
    }
  }
}

void require_finite(const std::vector<double>& v, const char* key) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) throw RequestError(std::string(key) + "[" + std::to_string(i) + "] is not finite");
}

}  // namespace

void sample_harmonics(const Harmonics& h, const std::vector<double>& anchors, std::size_t block,
                      double dx, std::size_t n, double* z, double* dzdx, unsigned threads) {
  const std::size_t K = h.omega.size();
  if (h.amplitude.size() != K || h.phase.size() != K)
    throw RequestError("omega, amplitude and phase must have one value per harmonic");
  if (!(dx > 0.0) || !std::isfinite(dx)) throw RequestError("dx must be finite and > 0");
  if (block < 1) throw RequestError("block must be >= 1");
  const std::size_t blocks = (n + block - 1) / block;
  if (anchors.size() != blocks)
    throw RequestError("anchors has " + std::to_string(anchors.size()) + " values; " +
                       std::to_string(n) + " points in blocks of " + std::to_string(block) +
                       " need " + std::to_string(blocks));
  require_finite(h.omega, "omega");
  require_finite(h.amplitude, "amplitude");
  require_finite(h.phase, "phase");
  require_finite(anchors, "anchors");
  const Rotations r = rotations(h, dx);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(threads, blocks)));
  if (threads == 1) {
    sample_blocks(h, r, anchors, block, n, 0, blocks, z, dzdx);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (unsigned t = 0; t < threads; ++t) {
    const std::size_t first = blocks * t / threads, last = blocks * (t + 1) / threads;
    pool.emplace_back(sample_blocks, std::cref(h), std::cref(r), std::cref(anchors), block, n,
                      first, last, z, dzdx);
  }
  for (auto& thread : pool) thread.join();
}

}  // namespace shockheat
