#include "locomotion/hold/hold_posture.hpp"

#include <algorithm>

#include "core/check.hpp"
#include "core/yaml_node.hpp"
#include "embedded_hold_params.hpp"

namespace mloco::locomotion::hold {

HoldParams HoldParams::defaults() {
  const auto root = core::YamlNode::parse(std::string(embedded::hold_params, embedded::hold_params_size),
                                          "<hold_params.yaml>");
  root.allowKeys({"hold"});
  return read(root.at("hold"), HoldParams{});
}

HoldParams HoldParams::read(const core::YamlNode& node, HoldParams base) {
  node.allowKeys({"ramp_time"});
  base.ramp_time = node.positive("ramp_time", base.ramp_time);
  return base;
}

HoldPosture::HoldPosture(Eigen::VectorXd posture, std::vector<robots::Side> holding, double release_at,
                         HoldParams params)
    : ModeController("hold"),
      posture_(std::move(posture)),
      measured_(posture_.size() == 0),
      holding_(std::move(holding)),
      release_at_(release_at),
      params_(params) {}

void HoldPosture::onConfigure(const ModeContext& context) {
  MLOCO_DEMAND(measured_ || posture_.size() == context.model->dof(), "hold posture of the wrong size");
  if (!(params_.ramp_time > 0.0))
    throw core::InputError("<hold params>", "hold.ramp_time", "must be positive");
}

Precondition HoldPosture::onCanActivate(const RobotState& state) const {
  for (robots::Side side : holding_)
    if (!state.hook(side).holding())
      return Precondition::no(std::string("the ") + robots::sideName(side) + " hook holds no branch");
  return Precondition::yes();
}

void HoldPosture::onActivate(const RobotState& state, const Handover& handover) {
  from_ = handover;
  if (measured_) posture_ = state.q;
  released_ = false;
}

ModeResult HoldPosture::onUpdate(const ControlInput& in, ControlOutput& out) {
  // A quintic blend with zero rate and acceleration at both ends.
  const double T = params_.ramp_time;
  const double s = std::clamp((in.t - from_.t) / T, 0.0, 1.0);
  const double h = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
  const double dh = s < 1.0 ? 30.0 * s * s * (1.0 - s) * (1.0 - s) / T : 0.0;
  for (int k = 0; k < posture_.size(); ++k) {
    const double d = posture_[k] - from_.q_des[k];
    out.q_des[k] = from_.q_des[k] + h * d;
    out.qd_des[k] = dh * d;
  }
  if (!released_ && in.t >= release_at_) {
    for (robots::Side side : {robots::Side::Left, robots::Side::Right})
      if (in.state->hook(side).present) out.gripper(side, GripperCommand::Open);
    released_ = true;
  }
  return ModeResult::running();
}

}  // namespace mloco::locomotion::hold
