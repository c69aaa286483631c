#include "world/support_height.hpp"

#include <algorithm>
#include <cmath>

#include "world/ramp_geometry.hpp"

namespace mloco::world {
namespace {

void raise(std::optional<double>& h, double z) {
  h = h ? std::max(*h, z) : z;
}

}  // namespace

std::optional<double> supportHeight(const WorldSpec& world, const Eigen::Vector2d& p) {
  std::optional<double> h;
  if (world.ground.enabled) {
    double ground = world.ground.height;
    for (const WaterSpec& water : world.water)
      if (water.area.contains(p)) ground = std::min(ground, world.ground.height - water.depth);
    raise(h, ground);
    for (const RoughSpec& rough : world.rough)
      if (rough.area.contains(p)) raise(h, world.ground.height + rough.amplitude);
  }
  for (const PatchSpec& patch : world.patches)
    if (patch.area.contains(p)) raise(h, patch.top);
  for (const RampSpec& ramp : world.ramps)
    if (auto surface = rampSurfaceAt(ramp, rampBase(world, ramp), p)) raise(h, surface->height);
  return h;
}

std::optional<double> highestSupportNear(const WorldSpec& world, const Eigen::Vector2d& p, double radius,
                                         double step) {
  std::optional<double> h;
  const int n = std::max(0, static_cast<int>(std::ceil(radius / step)));
  for (int i = -n; i <= n; ++i)
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector2d d(i * step, j * step);
      if (d.norm() > radius + 1e-12) continue;
      if (auto z = supportHeight(world, p + d)) raise(h, *z);
    }
  return h;
}

}  // namespace mloco::world
