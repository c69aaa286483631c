#include "locomotion/brachiation/performance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.hpp"
#include "locomotion/common/marker_cog.hpp"

namespace mloco::locomotion::brachiation {

std::vector<std::string> performanceNames() {
  return {"d_hand", "x_hand", "g_cog", "theta_body", "theta_shld", "x_neck"};
}

Performance measurePerformance(const robots::RobotSemantics& semantics,
                               const std::vector<world::MocapFrame>& frames, const PerformanceGeometry& g,
                               double catch_time) {
  MLOCO_DEMAND(!frames.empty(), "no tracker frames to evaluate");
  const char* who = "the brachiation indices";
  const int hand = semantics.requireMarker("hand", g.free_side, who);
  const int neck = semantics.requireMarker("neck", who), pelvis = semantics.requireMarker("pelvis", who);
  const int ls = semantics.requireMarker("shoulder", robots::Side::Left, who);
  const int rs = semantics.requireMarker("shoulder", robots::Side::Right, who);
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // Offset from the closest point of the branch segment (the reflex's capture test).
  const auto perp = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = x - g.branch_point;
    const double s = std::clamp(d.dot(g.branch_direction), -g.half_length, g.half_length);
    return Eigen::Vector3d(d - s * g.branch_direction);
  };

  // The indices at one instant of frame f (g_cog aside).
  const auto indices = [&](const world::MocapFrame& f) {
    Eigen::VectorXd p = Eigen::VectorXd::Zero(kIndexCount);
    const Eigen::Vector3d h = perp(f.positions[hand]);
    p[kDHand] = h.dot(up);  // vertical part; the excess beyond an end is added at the end
    p[kXHand] = h.dot(g.travel);
    const Eigen::Vector3d body = f.positions[neck] - f.positions[pelvis];
    p[kThetaBody] = std::atan2(body.dot(g.travel), body.dot(up));
    const Eigen::Vector3d sh = f.positions[ls] - f.positions[rs];
    p[kThetaShld] = std::atan2(-sh.dot(g.travel), sh.dot(g.branch_direction));
    p[kXNeck] = (f.positions[neck] - g.branch_point).dot(g.travel);
    return p;
  };

  Performance out;
  double beyond = 0.0;  // the hand's excess beyond a branch end at the grasp moment [m]
  if (!std::isnan(catch_time)) {
    // Caught: the first frame at or after the catch.
    out.grasp_frame = static_cast<int>(frames.size()) - 1;
    for (std::size_t k = 0; k < frames.size(); ++k)
      if (frames[k].time >= catch_time) {
        out.grasp_frame = static_cast<int>(k);
        break;
      }
    out.grasp_time = frames[out.grasp_frame].time;
    out.p = indices(frames[out.grasp_frame]);
    beyond = std::abs(perp(frames[out.grasp_frame].positions[hand]).dot(g.branch_direction));
  } else {
    // A miss: a soft closest approach. The path is sampled between frames (linear, kSub per
    // frame) and every index is averaged with weights exp(-(d - d_min) / kSoft) of the hand's
    // distance d from the branch, so the indices move continuously with the coefficients even
    // when two passes near the branch trade places as the closest.
    constexpr int kSub = 8;
    constexpr double kSoft = 0.01;  // [m]
    std::vector<world::MocapFrame> samples;
    std::vector<double> dist;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      for (int j = (k == 0 ? kSub : 1); j <= kSub; ++j) {
        const auto& f1 = frames[k];
        const auto& f0 = frames[k == 0 ? 0 : k - 1];
        const double s = static_cast<double>(j) / kSub;
        world::MocapFrame f = f1;
        f.time = f0.time + s * (f1.time - f0.time);
        for (std::size_t m = 0; m < f.positions.size(); ++m)
          f.positions[m] = f0.positions[m] + s * (f1.positions[m] - f0.positions[m]);
        dist.push_back(perp(f.positions[hand]).norm());
        samples.push_back(std::move(f));
      }
    }
    const double d_min = *std::min_element(dist.begin(), dist.end());
    out.p = Eigen::VectorXd::Zero(kIndexCount);
    double total = 0.0, time = 0.0, best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const double w = std::exp(-(dist[i] - d_min) / kSoft);
      if (w < 1e-6) continue;
      out.p += w * indices(samples[i]);
      beyond += w * std::abs(perp(samples[i].positions[hand]).dot(g.branch_direction));
      time += w * samples[i].time;
      total += w;
      if (dist[i] < best) {
        best = dist[i];
        out.grasp_frame = static_cast<int>((i + kSub - 1) / kSub);
      }
    }
    out.p /= total;
    beyond /= total;
    out.grasp_time = time / total;
  }
  // g_cog: the COG's closest approach up to the grasp moment (later frames are after the miss).
  double g_cog = std::numeric_limits<double>::infinity();
  for (const auto& f : frames)
    if (f.time <= out.grasp_time + 1e-9) g_cog = std::min(g_cog, perp(markerCog(semantics, f)).norm());
  if (!std::isfinite(g_cog)) g_cog = perp(markerCog(semantics, frames.front())).norm();
  out.p[kGCog] = g_cog;
  // d_hand in the y-z plane: the vertical offset and the excess beyond an end, signed by the
  // vertical (averaged apart, so that passes above and below do not cancel the excess).
  out.p[kDHand] = std::copysign(std::hypot(out.p[kDHand], beyond), out.p[kDHand]);
  return out;
}

}  // namespace mloco::locomotion::brachiation
