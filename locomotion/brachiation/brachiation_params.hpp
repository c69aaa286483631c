#pragma once
// The tunables of brachiation as data: locomotion/brachiation/brachiation_params.yaml (embedded) is
// the one source of defaults for the library, the CLI and the tests; a `--params` file overrides
// any of its keys. Strictly validated: unknown keys, wrong kinds and out-of-range values are
// InputErrors naming the file and the field.
#include <optional>
#include <string>
#include <vector>

#include "core/behaviour_coordinator.hpp"
#include "core/newton_raphson_learner.hpp"
#include "locomotion/learning/trial_learning.hpp"
#include "robots/robot_semantics.hpp"

namespace mloco::core {
class YamlNode;
}

namespace mloco::locomotion::brachiation {

enum class Style { Overhand, Sidehand };
const char* toString(Style style);

struct SwingParams {
  double period = 0.0;          ///< primitive period of one leg-swing cycle [s]
  double hip_amplitude = 0.0;   ///< hip pitch amplitude at the swing frequency [rad]
  double hip_phase = 0.0;       ///< its phase after the back extreme [rad]
  double hip_lift = 0.0;        ///< extra hip flexion at the bottoms (twice the frequency) [rad]
  double knee_amplitude = 0.0;  ///< knee flexion at the bottoms (twice the frequency) [rad]
  /// Below a low branch (leg_clearance.hpp): the knees keep the least flexion with which the body,
  /// swinging up to `clearance_swing` [rad] either side, stays `clearance_margin` [m] above the
  /// world's support, and the swing pumps the hips about `tucked_hip_center` by
  /// `tucked_hip_amplitude` [rad].
  double clearance_margin = 0.0;
  double clearance_swing = 0.0;  ///< [rad] swing angle either side of hanging still that must clear
  double tucked_hip_center = 0.0, tucked_hip_amplitude = 0.0;
  /// Peak joint rate of the approach from the handed-over posture to the swing's first posture,
  /// as a fraction of each joint's velocity limit.
  double approach_rate = 0.0;
  int knots = 0;                    ///< spline knots per cycle
  double required_amplitude = 0.0;  ///< back-extreme swing angle that starts locomotion [rad]
  double secondary_required = 0.0;  ///< the same for the secondary swing (one hand) [rad]
  int max_cycles = 0;               ///< swing cycles before giving up
  double extreme_spacing = 0.0;     ///< back extremes at least this fraction of a period apart
  double extreme_threshold = 0.0;   ///< and at least this far behind the vertical [rad]
  double arm_return_time = 0.0;     ///< arms back to the hanging posture after a catch [s]
  double return_shoulder_pitch = 0.0, return_shoulder_roll = 0.0, return_elbow = 0.0;  ///< [rad]
};

struct GraspParams {
  double catch_force = 0.0;      ///< |grasp force| that confirms a catch [N]
  double confirm_time = 0.0;     ///< the force must last this long [s]
  double confirm_timeout = 0.0;  ///< an unconfirmed catch fails after this [s]
  double arm_clearance = 0.0;    ///< arm the free gripper once this far from the old branch [m]
  double give_up_after = 0.0;    ///< after the coordinator's window without a catch [s]
  /// The open fingers are pressed against their open stop by this share of their effort limit,
  /// so that the stop (not the finger's motor) carries a finger when the palm strikes a branch.
  double finger_preload = 0.0;
  /// A free finger not open at the start of a locomotion window opens at most at this share of its
  /// velocity limit.
  double finger_open_rate = 0.0;
  /// Whether the free finger opens at all (off: every finger stays as handed over).
  bool open_free_finger = false;
};

/// Which arm a primitive drives: the supporting one, the free one, or both sides.
enum class Limb { Support, Free, Both };
/// Whose side mirrors the values (+1 left, -1 right), if any.
enum class Mirror { None, Support, Free };

struct PrimitiveSpec {
  Limb limb = Limb::Both;
  robots::JointRole joint = robots::JointRole::HipPitch;
  std::vector<double> at;                    ///< knot fractions of the window, 0 ... 1
  std::vector<std::optional<double>> value;  ///< [rad]; nullopt = the coordinator's start value
  Mirror mirror = Mirror::None;
};

struct BehaviourSpec {
  std::string name;
  std::vector<PrimitiveSpec> primitives;
};

/// The hook's closing reach: from `start` (fraction of the locomotion window) the free arm's
/// shoulder pitch and elbow are corrected by inverse kinematics (damped least squares on the
/// model's kinematics at the measured posture) so that the target branch moves into the hook's
/// enclosure (its middle in the grip frame); while the branch is still outside the mouth and off
/// the enclosure's middle across it, the mouth is first held `clearance` beyond the branch. The
/// correction is integrated into the desired positions at most `max_rate` x each joint's velocity
/// limit, so desired trajectories stay continuous; it is held at the catch and faded out while
/// the arms return.
struct ReachServo {
  bool enabled = false;
  double start = 0.0;       ///< window fraction from which it acts
  double gain = 0.0;        ///< [1/s] correction rate per unit joint error
  double max_rate = 0.0;    ///< fraction of the joint velocity limit
  double clearance = 0.0;   ///< [m] beyond the mouth while aligning across it
  double engage = 0.0;      ///< [m] acts only when the branch axis is this close to the grip point
  double max_offset = 0.0;  ///< [rad] largest correction per joint
  double damping = 0.0;     ///< [m] damped least squares: lambda = damping^2
};

/// One style's locomotion coordinator.
struct LocomotionDesign {
  double duration = 0.0;  ///< t_st^{m+1} - t_st^m [s]
  std::vector<BehaviourSpec> behaviours;
  ReachServo reach_servo;
  /// After a catch the arm that let go returns folded (shoulder pitch and elbow), its open hook
  /// straight below the branch the other hand holds, the hook's enclosure this far below the
  /// branch [m] (in the hanging posture's base frame); negative: straight, like the holding arm.
  double free_hook_clearance = -1.0;
  /// A later gap's locomotion starts at the confirmation of the catch before it, without a
  /// secondary swing, when the body then hangs at least this far behind the new branch (swing
  /// angle [rad]); 0: never (the secondary swing pumps until its back extreme reaches
  /// swing.secondary_required).
  double continue_at_catch = 0.0;
};

struct CoefficientSpec {
  std::string name;       ///< "r3 leg stretch"
  std::string behaviour;  ///< base name (a later gap's behaviours carry "#k")
  core::CoefficientRef::Kind kind = core::CoefficientRef::Kind::Activation;
};

using learning::LearningMethod;
using learning::LearningOptions;

struct BrachiationParams {
  SwingParams swing;
  GraspParams grasp;
  LocomotionDesign overhand, sidehand;
  std::vector<CoefficientSpec> coefficients;
  double settle = 0.0;                     ///< trial: hold the last branch this long [s]
  std::vector<double> performance_scales;  ///< per index
  LearningOptions learning;

  const LocomotionDesign& design(Style style) const { return style == Style::Overhand ? overhand : sidehand; }
  /// The longer of the two styles' windows [s].
  double longestWindow() const;

  /// The embedded defaults.
  static const BrachiationParams& defaults();
  /// `base` with the keys of `file` applied (any subset of the defaults' keys).
  static BrachiationParams loadFile(const std::string& path, BrachiationParams base = defaults());
  static BrachiationParams parse(const std::string& yaml, const std::string& source,
                                 BrachiationParams base = defaults());
};

}  // namespace mloco::locomotion::brachiation
