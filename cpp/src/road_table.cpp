#include "shockheat/road_table.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

#include "shockheat/errors.hpp"

namespace shockheat {

RoadTable::RoadTable(double t0, double dt, std::vector<double> zr, std::vector<double> zr_dot,
                     std::vector<std::vector<double>> commands)
    : t0_(t0), dt_(dt), zr_(std::move(zr)), zr_dot_(std::move(zr_dot)), commands_(std::move(commands)) {
  if (!std::isfinite(t0)) throw RequestError("road_t0 must be finite");
  if (!(dt > 0.0) || !std::isfinite(dt)) throw RequestError("road_dt must be finite and > 0");
  if (zr_.size() < 2) throw RequestError("road_zr needs at least 2 nodes");
  if (zr_dot_.size() != zr_.size())
    throw RequestError("road_zr_dot has " + std::to_string(zr_dot_.size()) +
                       " values but road_zr has " + std::to_string(zr_.size()));
  for (std::size_t i = 0; i < zr_.size(); ++i) {
    if (!std::isfinite(zr_[i]))
      throw RequestError("road_zr[" + std::to_string(i) + "] is not finite");
    if (!std::isfinite(zr_dot_[i]))
      throw RequestError("road_zr_dot[" + std::to_string(i) + "] is not finite");
  }
  for (std::size_t k = 0; k < commands_.size(); ++k) {
    const std::string key = "road_inputs[" + std::to_string(k) + "]";
    if (commands_[k].size() != zr_.size())
      throw RequestError(key + " has " + std::to_string(commands_[k].size()) +
                         " values but road_zr has " + std::to_string(zr_.size()) +
                         " (one per road-table node)");
    for (std::size_t i = 0; i < zr_.size(); ++i)
      if (!std::isfinite(commands_[k][i]))
        throw RequestError(key + "[" + std::to_string(i) + "] is not finite");
  }
  inv_dt_ = 1.0 / dt_;
  last_ = zr_.size() - 1;
  t_end_ = t0_ + static_cast<double>(last_) * dt_;
}

void RoadTable::require_covers(double t) const {
  const double tol = 1e-9 * dt_;
  if (!(t >= t0_ - tol && t <= t_end_ + tol)) {
    std::ostringstream msg;
    msg.precision(10);
    msg << "road table evaluated at t = " << t << " s, outside its range [" << t0_ << ", "
        << t_end_ << "] s";
    throw std::domain_error(msg.str());
  }
}

}  // namespace shockheat
