#include "world/ramp_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace mloco::world {

double rampRun(const RampSpec& ramp) {
  return (ramp.to.head<2>() - ramp.from.head<2>()).norm();
}

double rampGrade(const RampSpec& ramp) {
  return std::atan2(std::abs(ramp.to.z() - ramp.from.z()), rampRun(ramp));
}

RampFrame rampFrame(const RampSpec& ramp) {
  RampFrame f;
  const bool rising = ramp.to.z() >= ramp.from.z();
  f.low = rising ? ramp.from : ramp.to;
  f.high = rising ? ramp.to : ramp.from;
  const Eigen::Vector2d d = f.high.head<2>() - f.low.head<2>();
  f.run = d.norm();
  if (f.run > 0.0) f.along = d / f.run;
  f.across = Eigen::Vector2d(-f.along.y(), f.along.x());
  f.rise = f.high.z() - f.low.z();
  f.grade = std::atan2(f.rise, f.run);
  return f;
}

double rampBase(const WorldSpec& world, const RampSpec& ramp) {
  const double low = std::min(ramp.from.z(), ramp.to.z());
  return world.ground.enabled ? std::min(world.ground.height, low) : low;
}

RampSlab rampSlab(const RampSpec& ramp, double base) {
  const RampFrame f = rampFrame(ramp);
  const double c = std::cos(f.grade);
  const double s = std::sin(f.grade);
  // Thick enough that under the higher edge the slab reaches the footing below `base`.
  const double thickness = (f.high.z() - base + kRampFooting) / c;
  const Eigen::Vector3d normal(-s * f.along.x(), -s * f.along.y(), c);
  RampSlab slab;
  slab.center = 0.5 * (f.low + f.high) - 0.5 * thickness * normal;
  slab.size = {std::hypot(f.run, f.rise), ramp.width, thickness};
  slab.yaw = std::atan2(f.along.y(), f.along.x());
  slab.pitch = -f.grade;
  return slab;
}

std::optional<RampSurface> rampSurfaceAt(const RampSpec& ramp, double base, const Eigen::Vector2d& p) {
  const RampFrame f = rampFrame(ramp);
  const Eigen::Vector2d d = p - f.low.head<2>();
  const double along = d.dot(f.along);
  if (!(std::abs(d.dot(f.across)) <= 0.5 * ramp.width) || along < 0.0) return std::nullopt;
  if (along <= f.run) return RampSurface{f.low.z() + along * std::tan(f.grade), f.grade};
  // The end face under the higher edge, square to the incline: it drops 1 / tan(grade) per metre out.
  const double bottom = base - kRampFooting;
  const double reach = (f.high.z() - bottom) * std::tan(f.grade);
  if (!(f.grade > 0.0) || along > f.run + reach) return std::nullopt;
  const double height = f.high.z() - (along - f.run) / std::tan(f.grade);
  return RampSurface{std::max(height, bottom), 0.5 * M_PI - f.grade};
}

std::array<Eigen::Vector3d, 4> rampCorners(const RampSpec& ramp) {
  const RampFrame f = rampFrame(ramp);
  const Eigen::Vector3d side(0.5 * ramp.width * f.across.x(), 0.5 * ramp.width * f.across.y(), 0.0);
  return {f.low - side, f.high - side, f.high + side, f.low + side};
}

}  // namespace mloco::world
