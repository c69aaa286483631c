#include "locomotion/common/marker_cog.hpp"

namespace mloco::locomotion {

Eigen::Vector3d markerCog(const robots::RobotSemantics& semantics, const world::MocapFrame& frame) {
  const auto& p = frame.positions;
  Eigen::Vector3d cog = Eigen::Vector3d::Zero();
  bool first = true;
  for (const robots::CogGroup& group : semantics.cogGroups()) {
    // Both sides of a segment are summed before they join the total.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < group.segments.size(); ++i) {
      const Eigen::Vector3d term =
          group.fraction * 0.5 * (p[group.segments[i].from] + p[group.segments[i].to]);
      sum = i == 0 ? term : Eigen::Vector3d(sum + term);
    }
    cog = first ? sum : Eigen::Vector3d(cog + sum);
    first = false;
  }
  return cog;
}

}  // namespace mloco::locomotion
