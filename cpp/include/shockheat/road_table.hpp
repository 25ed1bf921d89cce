// The input table u = [zr, zr_dot, c_1 .. c_m] on a uniform grid (cpp/README.md, "Input table"):
// cubic Hermite interpolation of zr with the tabulated slopes zr_dot, and its exact time
// derivative as u[1], so that u[1] = d u[0] / dt everywhere; then the command columns c_k (the
// measured command signals an effect declares, e.g. a valve current), linearly interpolated: a
// command signal has no tabulated derivative.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace shockheat {

class RoadTable {
 public:
  RoadTable() = default;
  // Throws RequestError (ValueError) on fewer than 2 nodes, unequal lengths, dt <= 0 or
  // non-finite values; the names in messages are the request keys.
  // `commands`: the command columns, each with as many nodes as zr (none: a model whose only
  // inputs are zr, zr_dot; RequestError names "road_inputs[k]" on a wrong length or a non-finite
  // value).
  RoadTable(double t0, double dt, std::vector<double> zr, std::vector<double> zr_dot,
            std::vector<std::vector<double>> commands = {});

  double t0() const { return t0_; }
  double dt() const { return dt_; }
  double t_end() const { return t_end_; }
  std::size_t size() const { return zr_.size(); }
  // Command columns carried beside zr, zr_dot (u[2] .. u[1 + n_commands()]).
  std::size_t n_commands() const { return commands_.size(); }

  // Throws std::domain_error naming t and the range when t is outside [t0, t_end] (beyond a
  // rounding tolerance of 1e-9 dt).
  void require_covers(double t) const;

  // u[0] = zr(t), u[1] = zr_dot(t), u[2 + k] = c_k(t) (linear). The caller guarantees range
  // (require_covers): inside the integrators the interval index is clamped, never read out of
  // bounds. Entries of u beyond 1 + n_commands() are left as they are (the model's defaults).
  void eval(double t, double* u) const {
    double s = (t - t0_) * inv_dt_;
    double fi = std::floor(s);
    std::size_t i;
    if (!(fi >= 0.0)) {  // also catches NaN
      i = 0;
    } else if (fi >= static_cast<double>(last_)) {
      i = last_ - 1;
    } else {
      i = static_cast<std::size_t>(fi);
    }
    s -= static_cast<double>(i);
    const double y0 = zr_[i], y1 = zr_[i + 1];
    const double m0 = zr_dot_[i] * dt_, m1 = zr_dot_[i + 1] * dt_;
    const double s2 = s * s, s3 = s2 * s;
    u[0] = (2.0 * s3 - 3.0 * s2 + 1.0) * y0 + (s3 - 2.0 * s2 + s) * m0 +
           (-2.0 * s3 + 3.0 * s2) * y1 + (s3 - s2) * m1;
    u[1] = ((6.0 * s2 - 6.0 * s) * (y0 - y1) + (3.0 * s2 - 4.0 * s + 1.0) * m0 +
            (3.0 * s2 - 2.0 * s) * m1) *
           inv_dt_;
    for (std::size_t k = 0; k < commands_.size(); ++k) {
      const double c0 = commands_[k][i], c1 = commands_[k][i + 1];
      u[2 + k] = c0 + s * (c1 - c0);
    }
  }

  // eval() with the range check first.
  void eval_checked(double t, double* u) const {
    require_covers(t);
    eval(t, u);
  }

 private:
  double t0_ = 0.0, dt_ = 1.0, inv_dt_ = 1.0, t_end_ = 0.0;
  std::size_t last_ = 0;  // index of the last node
  std::vector<double> zr_, zr_dot_;
  std::vector<std::vector<double>> commands_;
};

}  // namespace shockheat
