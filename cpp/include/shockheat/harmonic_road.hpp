// Sums of sines on a uniform grid: the road table of a harmonic road (random-phase harmonic
// synthesis), z(x) = sum_k a_k sin(omega_k x + phi_k) and dz/dx = sum_k a_k omega_k
// cos(omega_k x + phi_k), evaluated at x_j = x0 + j dx without a sine per point and harmonic.
#pragma once

#include <cstddef>
#include <vector>

namespace shockheat {

// The K harmonics of a road: angular spatial frequencies omega_k [rad/m], amplitudes a_k [m],
// phases phi_k [rad].
struct Harmonics {
  std::vector<double> omega, amplitude, phase;
};

// z_j [m] and dz/dx_j [-] at x_j = x0 + j dx, j < n, in blocks of `block` points whose starts
// are given: anchors[a] [m] is the position of point a * block (the caller's rounding of it is
// kept, so the phases at the anchors are omega_k * anchors[a] + phi_k to the last bit). Each
// anchor's sines and cosines are evaluated directly (within about 1 ulp, eight at once); inside
// a block the phasors are rotated from tile to tile of 64 points by exactly evaluated steps (at
// most block / 64 rotations), and inside a tile its rows of 8 points follow the three-term
// recurrence of the sine from two exactly rotated rows, so the round-off stays at a few 1e-16 of
// sum_k |a_k| and does not accumulate along the road. Throws RequestError on inconsistent sizes
// or non-finite inputs. `threads` > 1 splits the blocks between threads (0: one per core); the
// result does not depend on it.
void sample_harmonics(const Harmonics& h, const std::vector<double>& anchors, std::size_t block,
                      double dx, std::size_t n, double* z, double* dzdx, unsigned threads = 1);

}  // namespace shockheat
