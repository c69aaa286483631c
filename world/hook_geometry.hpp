#pragma once
// What the world needs to know of a hook to decide a grasp (robots::RobotSemantics::hookGeometry
// computes it from a hand's collision shapes).

#include <Eigen/Core>

namespace mloco::world {

/// Coulomb friction between a branch and anything touching it (the hook's hold, the reach's rim).
constexpr double kBranchFriction = 0.9;

/// A hook's enclosure in its grip frame G (origin at the grip point; x from the palm towards the
/// finger, z from the floor towards the mouth, y along the hook) [m]. A branch is held only when
/// its cross-section lies inside: between palm and finger, above the floor, below the mouth, its
/// axis within 30 deg of y, and (a hook with a moving finger) on the palm's side of the finger's
/// inner face where the finger is now. Walls and floor bear any load; a pull out through the mouth
/// (the branch's force on the hand along +z) beyond the finger's friction hold makes it slip.
struct HookGeometry {
  bool valid = false;
  double behind = 0.0, ahead = 0.0;                    ///< x of the palm's and the finger's faces
  double floor = 0.0;                                  ///< z of the floor (-inf: none)
  double mouth = 0.0;                                  ///< z of the mouth (the lower wall's top)
  Eigen::Matrix3d R_BG = Eigen::Matrix3d::Identity();  ///< G's axes in the hand body's frame
  /// [N] the pinch of the finger at its effort limit on the branch (effort over the finger's lever
  /// from its hinge to the grip point); with the branch's friction it is the most the hook holds
  /// against a pull out through its mouth. 0: no finger, the hook only bears loads into it.
  double finger_pinch = 0.0;
  /// The moving finger's inner face (the wall at `ahead` when the finger is at q = 0): a point on
  /// it and its normal into the hook, in the finger body's frame F (robots::RobotSemantics fills
  /// them in the finger link's frame; whoever adds the hook to a world, in the finger body's). A
  /// finger swung in across the opening leaves the branch no room: it must lie on the face's inner
  /// side, at least its radius from the face's plane. Unset (no moving finger): `ahead` only.
  bool has_finger_face = false;
  Eigen::Vector3d finger_face_F = Eigen::Vector3d::Zero();
  Eigen::Vector3d finger_normal_F = -Eigen::Vector3d::UnitX();
};

}  // namespace mloco::world
