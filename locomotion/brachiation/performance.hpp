#pragma once
// The paper's six performance indices (eq. 12), computed only from the 60 Hz tracker frames.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "robots/robot_semantics.hpp"
#include "world/motion_capture.hpp"

namespace mloco::locomotion::brachiation {

/// Index order of the performance vector p.
enum PerformanceIndex { kDHand = 0, kXHand, kGCog, kThetaBody, kThetaShld, kXNeck, kIndexCount };
std::vector<std::string> performanceNames();

/// What the indices are measured against.
struct PerformanceGeometry {
  Eigen::Vector3d branch_point;      ///< a point on the target branch axis [m] in W
  Eigen::Vector3d branch_direction;  ///< unit axis of the target branch in W
  Eigen::Vector3d travel;            ///< unit direction of travel (horizontal) in W
  /// Half the target branch's length [m] (branch_point is its centre): beyond an end the hand is
  /// off the branch and the excess counts in d_hand, as the grasp reflex measures it.
  double half_length = std::numeric_limits<double>::infinity();
  robots::Side free_side = robots::Side::Left;
};

struct Performance {
  Eigen::VectorXd p;        ///< (d_hand, x_hand, g_cog, theta_body, theta_shld, x_neck)
  int grasp_frame = -1;     ///< tracker frame of the grasp moment (a miss: the frame ending its interval)
  double grasp_time = 0.0;  ///< [s]
};

/// The indices over frames [first, end): the grasp moment is the first frame at or after
/// `catch_time` [s] (NaN: not caught), otherwise the frame where the free hand came closest to the
/// target branch (segment, not infinite axis). d_hand: the hand's offset from the branch in the
/// y-z plane (vertical, plus the excess beyond a branch end), signed by the vertical offset;
/// x_hand: its offset along the travel. docs/brachiation.md has all six definitions.
/// Frames hold the markers of `semantics` (hand, shoulder, neck and pelvis roles are used; the COG
/// is locomotion::markerCog).
Performance measurePerformance(const robots::RobotSemantics& semantics,
                               const std::vector<world::MocapFrame>& frames,
                               const PerformanceGeometry& geometry, double catch_time);

}  // namespace mloco::locomotion::brachiation
