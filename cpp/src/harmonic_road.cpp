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
constexpr int kRows = 8;   // lane groups per tile: a tile is kRows * kLanes = 64 points
constexpr int kTile = kRows * kLanes;

// Per harmonic, the exactly evaluated rotations: e^{i omega (dx l)} for l < kLanes (the lanes of
// the first row), e^{i omega (dx kLanes)} (row to row; with omega, and twice its cosine, the
// coefficient of the three-term recurrence) and e^{i omega (dx kTile)} (tile to tile).
struct Rotations {
  std::vector<double> lane_re, lane_im;  // K x kLanes, harmonic-major
  std::vector<double> row_re, row_im, row_re_omega, row_im_omega, row_twice_cos, tile_re, tile_im;
};

Rotations rotations(const Harmonics& h, double dx) {
  const std::size_t K = h.omega.size();
  Rotations r;
  r.lane_re.resize(K * kLanes);
  r.lane_im.resize(K * kLanes);
  for (auto* v : {&r.row_re, &r.row_im, &r.row_re_omega, &r.row_im_omega, &r.row_twice_cos,
                  &r.tile_re, &r.tile_im})
    v->resize(K);
  for (std::size_t k = 0; k < K; ++k) {
    for (int l = 0; l < kLanes; ++l) {
      const double beta = (dx * l) * h.omega[k];
      r.lane_re[k * kLanes + l] = std::cos(beta);
      r.lane_im[k * kLanes + l] = std::sin(beta);
    }
    const double row = (dx * kLanes) * h.omega[k], tile = (dx * kTile) * h.omega[k];
    r.row_re[k] = std::cos(row);
    r.row_im[k] = std::sin(row);
    r.row_re_omega[k] = h.omega[k] * r.row_re[k];
    r.row_im_omega[k] = h.omega[k] * r.row_im[k];
    r.row_twice_cos[k] = 2.0 * r.row_re[k];
    r.tile_re[k] = std::cos(tile);
    r.tile_im[k] = std::sin(tile);
  }
  return r;
}

// Eight doubles, one per lane (GCC's vector extension: one AVX-512 register, two AVX2 or four
// SSE2 ones, whichever the clone of `tile` is compiled for).
typedef double Lanes __attribute__((vector_size(kLanes * sizeof(double))));

// Harmonics [k, k + G) of one tile, added into the rows' sums. Of the phasor v = c e^{i beta}
// only the two sequences the sums need are carried, s = Im v and w = omega Re v; rows 0 and 1
// come from c by exactly evaluated rotations, the rows after them by the three-term recurrence
// q_{r+1} = 2 cos(omega dx kLanes) q_r - q_{r-1} that both sequences satisfy (two operations a
// row and harmonic where a complex rotation takes four; from exact rows 0 and 1 its round-off
// over the tile's eight rows stays at a few ulp of a_k).
template <std::size_t G>
__attribute__((always_inline)) inline void add_harmonics(std::size_t k, const double* omega, const Rotations& r,
                          const double* c_re, const double* c_im, Lanes* zs, Lanes* dzs) {
  Lanes s0[G], s1[G], w0[G], w1[G];
  for (std::size_t g = 0; g < G; ++g) {
    const double cr = c_re[k + g], ci = c_im[k + g];
    Lanes er, ei;  // the lane rotations of harmonic k + g (unaligned loads)
    std::memcpy(&er, r.lane_re.data() + (k + g) * kLanes, sizeof er);
    std::memcpy(&ei, r.lane_im.data() + (k + g) * kLanes, sizeof ei);
    const Lanes vr = cr * er - ci * ei;
    s0[g] = cr * ei + ci * er;
    w0[g] = omega[k + g] * vr;
    s1[g] = vr * r.row_im[k + g] + s0[g] * r.row_re[k + g];
    w1[g] = vr * r.row_re_omega[k + g] - s0[g] * r.row_im_omega[k + g];
    zs[0] += s0[g];
    dzs[0] += w0[g];
    zs[1] += s1[g];
    dzs[1] += w1[g];
  }
  for (int row = 2; row < kRows; ++row) {
    for (std::size_t g = 0; g < G; ++g) {
      const double twice_cos = r.row_twice_cos[k + g];
      const Lanes s2 = twice_cos * s1[g] - s0[g], w2 = twice_cos * w1[g] - w0[g];
      s0[g] = s1[g];
      w0[g] = w1[g];
      s1[g] = s2;
      w1[g] = w2;
      zs[row] += s2;
      dzs[row] += w2;
    }
  }
}

// One tile of 64 points starting at the phasors c_k = a_k e^{i theta_k} (theta_k the phase of
// harmonic k at the tile's first point): z = sum_k Im(c_k e^{i beta}), dz/dx = sum_k omega_k
// Re(c_k e^{i beta}). On return c_k has advanced by one tile. Compiled for the widest vector
// unit the processor has.
__attribute__((target_clones("avx512f", "arch=haswell", "default")))
void tile(std::size_t K, const double* omega, const Rotations& r, double* c_re, double* c_im,
          double* z, double* dz) {
  Lanes zs[kRows] = {}, dzs[kRows] = {};
  // Two harmonics at a time: their recurrences are independent chains the processor overlaps.
  constexpr std::size_t kGroup = 2;
  std::size_t k = 0;
  for (; k + kGroup <= K; k += kGroup) add_harmonics<kGroup>(k, omega, r, c_re, c_im, zs, dzs);
  for (; k < K; ++k) add_harmonics<1>(k, omega, r, c_re, c_im, zs, dzs);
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

typedef long long LaneInts __attribute__((vector_size(kLanes * sizeof(long long))));

// sin and cos of eight phases [rad] (|theta| <= kReducedExactly), each within about 1 ulp of the
// exact value: the reduction by pi/2 in three parts of Cephes' sin.c and cos.c (S. L. Moshier; exact
// for these magnitudes) and its minimax polynomials on [-pi/4, pi/4] (peak relative error
// 2.1e-16). Its own code rather than the C library's scalar calls, so that the eight lanes are
// evaluated at once; the quadrant is found without an integer conversion (which AVX-512F lacks
// for doubles): adding 2^52 rounds x 2/pi to an integer k and leaves k in the low bits.
// Largest |theta| [rad] whose reduction by pi/2 is exact: k pi/2 with k < 2^28 (the parts of
// pi/2 have 23 and 21 significant bits, times k exact). Beyond it (12 000 km down a road at the
// highest frequency of the ISO 8608 band, 2.83 cycles/m) the C library's sin and cos take over.
constexpr double kReducedExactly = 2.1e8;

__attribute__((always_inline)) inline void sincos_lanes(Lanes theta, Lanes& sine, Lanes& cosine) {
  constexpr double kShift = 4503599627370496.0;  // 2^52
  const Lanes x = theta < 0.0 ? -theta : theta;
  Lanes shifted = x * 0.63661977236758134308 + kShift;  // 2^52 + k, k = round(x / (pi/2))
  asm("" : "+m"(shifted));  // rounded to the integer here, not folded with the subtraction
  const LaneInts quadrant = reinterpret_cast<const LaneInts&>(shifted) & 3;
  const Lanes y = 2.0 * (shifted - kShift);  // k pi/2 = y pi/4
  const Lanes z = ((x - y * 7.85398125648498535156e-1) - y * 3.77489470793079817668e-8) -
                  y * 2.69515142907905952645e-15;  // |z| <= pi/4
  const Lanes zz = z * z;
  Lanes ps = Lanes{} + 1.58962301576546568060e-10;
  for (double coefficient : {-2.50507477628578072866e-8, 2.75573136213857245213e-6,
                             -1.98412698295895385996e-4, 8.33333333332211858878e-3,
                             -1.66666666666666307295e-1})
    ps = ps * zz + coefficient;
  Lanes pc = Lanes{} - 1.13585365213876817300e-11;
  for (double coefficient : {2.08757008419747316778e-9, -2.75573141792967388112e-7,
                             2.48015872888517045348e-5, -1.38888888888730564116e-3,
                             4.16666666666665929218e-2})
    pc = pc * zz + coefficient;
  const Lanes s = z + z * zz * ps;                 // sin z
  const Lanes c = 1.0 - 0.5 * zz + zz * zz * pc;  // cos z
  const LaneInts odd = (quadrant & 1) != 0;       // x = k pi/2 + z
  Lanes sx = odd ? c : s, cx = odd ? s : c;
  sx = (quadrant & 2) != 0 ? -sx : sx;
  cx = ((quadrant + 1) & 2) != 0 ? -cx : cx;
  sine = theta < 0.0 ? -sx : sx;  // sin is odd, cos even
  cosine = cx;
}

// The phases omega_k x + phi_k [rad] of eight harmonics at x [m], rounded as the caller's NumPy
// expression rounds them: a product, then a sum, never one fused multiply-add (GCC fuses them in
// C++ on processors that have it; the empty asm hides the product from it). A fused phase
// differs by up to an ulp of omega_k x, 7e-11 rad an hour down the road, and the road by 1e-11
// of sum_k |a_k|.
__attribute__((always_inline)) inline Lanes phases(double x, Lanes omega, Lanes phase) {
  Lanes product = x * omega;
  asm("" : "+m"(product));  // rounded here: not fused with the sum
  return product + phase;
}

// sin and cos of eight phases [rad]: sincos_lanes where its reduction is exact, else the C
// library's.
__attribute__((always_inline)) inline void lane_sincos(Lanes theta, Lanes& sine, Lanes& cosine) {
  bool reduced_exactly = true;
  for (int l = 0; l < kLanes; ++l) reduced_exactly = reduced_exactly && std::abs(theta[l]) <= kReducedExactly;
  if (reduced_exactly) {
    sincos_lanes(theta, sine, cosine);
    return;
  }
  for (int l = 0; l < kLanes; ++l) {
    sine[l] = std::sin(theta[l]);
    cosine[l] = std::cos(theta[l]);
  }
}

// The phasors c_k = a_k e^{i theta_k} of the K harmonics at the anchor x [m].
__attribute__((target_clones("avx512f", "arch=haswell", "default")))
void anchor_phasors(std::size_t K, double x, const double* omega, const double* phase,
                    const double* amplitude, double* c_re, double* c_im) {
  std::size_t k = 0;
  for (; k + kLanes <= K; k += kLanes) {
    Lanes w, p, a, s, c;
    std::memcpy(&w, omega + k, sizeof w);
    std::memcpy(&p, phase + k, sizeof p);
    std::memcpy(&a, amplitude + k, sizeof a);
    lane_sincos(phases(x, w, p), s, c);
    const Lanes re = a * c, im = a * s;
    std::memcpy(c_re + k, &re, sizeof re);
    std::memcpy(c_im + k, &im, sizeof im);
  }
  if (k < K) {  // the last K mod 8 harmonics, padded
    Lanes w = {}, p = {}, a = {}, s, c;
    for (std::size_t l = 0; k + l < K; ++l) {
      w[l] = omega[k + l];
      p[l] = phase[k + l];
      a[l] = amplitude[k + l];
    }
    lane_sincos(phases(x, w, p), s, c);
    for (std::size_t l = 0; k + l < K; ++l) {
      c_re[k + l] = a[l] * c[l];
      c_im[k + l] = a[l] * s[l];
    }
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
    anchor_phasors(K, anchors[a], h.omega.data(), h.phase.data(), h.amplitude.data(), c_re.data(), c_im.data());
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
