#include "locomotion/brachiation/performance.hpp"

#include <cmath>
#include <limits>

#include "core/errors.hpp"

namespace mloco::locomotion::brachiation {

std::vector<std::string> performanceNames() {
  return {"d_hand", "x_hand", "g_cog", "theta_body", "theta_shld", "x_neck"};
}

namespace {

int marker(const world::MotionCapture& mocap, const std::string& name) {
  const int i = mocap.markerIndex(name);
  if (i < 0) throw core::InputError("", "marker " + name, "the tracker has no such marker");
  return i;
}

}  // namespace

Eigen::Vector3d markerCog(const world::MotionCapture& mocap, const world::MocapFrame& f) {
  const auto& p = f.positions;
  const auto at = [&](const char* n) -> const Eigen::Vector3d& { return p[marker(mocap, n)]; };
  Eigen::Vector3d cog = 0.40 * 0.5 * (at("neck") + at("pelvis"));
  cog += 0.085 * 0.5 * (at("l_shoulder") + at("l_elbow")) + 0.085 * 0.5 * (at("r_shoulder") + at("r_elbow"));
  cog += 0.06 * 0.5 * (at("l_elbow") + at("l_hand")) + 0.06 * 0.5 * (at("r_elbow") + at("r_hand"));
  cog += 0.155 * 0.5 * (at("pelvis") + at("l_ankle")) + 0.155 * 0.5 * (at("pelvis") + at("r_ankle"));
  return cog;
}

Performance measurePerformance(const world::MotionCapture& mocap,
                               const std::vector<world::MocapFrame>& frames,
                               const PerformanceGeometry& g, double catch_time) {
  if (frames.empty()) throw core::InputError("", "tracker frames", "no frames to evaluate");
  const int hand = marker(mocap, g.free_side + "_hand");
  const int neck = marker(mocap, "neck"), pelvis = marker(mocap, "pelvis");
  const int ls = marker(mocap, "l_shoulder"), rs = marker(mocap, "r_shoulder");
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const auto perp = [&](const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = x - g.branch_point;
    return Eigen::Vector3d(d - d.dot(g.branch_direction) * g.branch_direction);
  };

  Performance out;
  out.p = Eigen::VectorXd::Zero(kIndexCount);
  double best = std::numeric_limits<double>::infinity();
  double g_cog = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& f = frames[k];
    g_cog = std::min(g_cog, perp(markerCog(mocap, f)).norm());
    if (!std::isnan(catch_time)) {
      if (out.grasp_frame < 0 && f.time >= catch_time) out.grasp_frame = static_cast<int>(k);
    } else {
      const double d = perp(f.positions[hand]).norm();
      if (d < best) {
        best = d;
        out.grasp_frame = static_cast<int>(k);
      }
    }
  }
  if (out.grasp_frame < 0) out.grasp_frame = static_cast<int>(frames.size()) - 1;
  const auto& f = frames[out.grasp_frame];
  out.grasp_time = f.time;
  const Eigen::Vector3d h = perp(f.positions[hand]);
  out.p[kDHand] = h.dot(up);
  out.p[kXHand] = h.dot(g.travel);
  out.p[kGCog] = g_cog;
  const Eigen::Vector3d body = f.positions[neck] - f.positions[pelvis];
  out.p[kThetaBody] = std::atan2(body.dot(g.travel), body.dot(up));
  const Eigen::Vector3d sh = f.positions[ls] - f.positions[rs];
  out.p[kThetaShld] = std::atan2(-sh.dot(g.travel), sh.dot(g.branch_direction));
  out.p[kXNeck] = (f.positions[neck] - g.branch_point).dot(g.travel);
  return out;
}

}  // namespace mloco::locomotion::brachiation
