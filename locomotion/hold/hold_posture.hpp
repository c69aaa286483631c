#pragma once
// Mode "hold": keeps a posture with the PD layer (the robot hanging from a branch, or standing).
// It ramps smoothly from the posture it is handed to the one it holds, so a switch causes no jump;
// it can open every hook at a given time (a release test). It never finishes by itself.
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "locomotion/mode_controller.hpp"

namespace mloco::core {
class YamlNode;
}

namespace mloco::locomotion::hold {

struct HoldParams {
  double ramp_time = 0.0;  ///< [s], > 0

  /// The embedded locomotion/hold/hold_params.yaml.
  static HoldParams defaults();
  /// `base` with the keys of `node` (the `hold:` map) applied; unknown keys are refused.
  static HoldParams read(const core::YamlNode& node, HoldParams base);
};

class HoldPosture : public ModeController {
 public:
  /// Holds `posture` [rad] (size dof; empty: the measured posture at activation, e.g. to lie still
  /// after a fall). The hooks of `holding` must hold a branch to take over.
  /// With `release_at` [s] finite every hook opens at the first tick at or after it.
  HoldPosture(Eigen::VectorXd posture, std::vector<robots::Side> holding = {},
              double release_at = std::numeric_limits<double>::infinity(),
              HoldParams params = HoldParams::defaults());

 protected:
  void onConfigure(const ModeContext& context) override;
  Precondition onCanActivate(const RobotState& state) const override;
  void onActivate(const RobotState& state, const Handover& handover) override;
  ModeResult onUpdate(const ControlInput& input, ControlOutput& out) override;

 private:
  Eigen::VectorXd posture_;
  bool measured_ = false;  ///< posture_ is taken from the state at activation
  std::vector<robots::Side> holding_;
  double release_at_;
  bool released_ = false;
  HoldParams params_;
  Handover from_;
};

}  // namespace mloco::locomotion::hold
