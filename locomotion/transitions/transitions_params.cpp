#include "locomotion/transitions/transitions_params.hpp"

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "embedded_transitions_params.hpp"

namespace mloco::locomotion::transitions {
namespace {

void requireIn(const core::YamlNode& node, const char* key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw core::InputError(node.source(), node.path() + "." + key,
                           "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

SettleParams readSettle(const core::YamlNode& n, SettleParams p) {
  n.allowKeys({"time", "max_com_speed", "max_joint_rate", "support_margin", "timeout"});
  p.time = n.positive("time", p.time);
  p.max_com_speed = n.positive("max_com_speed", p.max_com_speed);
  p.max_joint_rate = n.positive("max_joint_rate", p.max_joint_rate);
  p.support_margin = n.nonNegative("support_margin", p.support_margin);
  p.timeout = n.positive("timeout", p.timeout);
  return p;
}

BipedToQuadrupedParams readB2Q(const core::YamlNode& n, BipedToQuadrupedParams p) {
  n.allowKeys({"lean_time", "arm_lead", "reach_below", "step_time", "step_height", "max_tilt"});
  p.lean_time = n.positive("lean_time", p.lean_time);
  p.arm_lead = n.nonNegative("arm_lead", p.arm_lead);
  requireIn(n, "arm_lead", p.arm_lead, 0.0, 0.9);
  p.reach_below = n.nonNegative("reach_below", p.reach_below);
  requireIn(n, "reach_below", p.reach_below, 0.0, 0.1);
  p.step_time = n.positive("step_time", p.step_time);
  p.step_height = n.nonNegative("step_height", p.step_height);
  requireIn(n, "step_height", p.step_height, 0.0, 0.1);
  p.max_tilt = n.positive("max_tilt", p.max_tilt);
  return p;
}

QuadrupedToBipedParams readQ2B(const core::YamlNode& n, QuadrupedToBipedParams p) {
  n.allowKeys({"step_shift", "step_time", "step_height", "shift_time", "crouch_extension", "rise_time",
               "ankle_gain_scale", "balance_gain", "balance_damping", "max_tilt"});
  p.balance_gain = n.nonNegative("balance_gain", p.balance_gain);
  p.balance_damping = n.nonNegative("balance_damping", p.balance_damping);
  p.ankle_gain_scale = n.positive("ankle_gain_scale", p.ankle_gain_scale);
  requireIn(n, "ankle_gain_scale", p.ankle_gain_scale, 0.1, 2.0);
  p.step_shift = n.nonNegative("step_shift", p.step_shift);
  requireIn(n, "step_shift", p.step_shift, 0.0, 0.15);
  p.step_time = n.positive("step_time", p.step_time);
  p.step_height = n.nonNegative("step_height", p.step_height);
  requireIn(n, "step_height", p.step_height, 0.0, 0.1);
  p.shift_time = n.positive("shift_time", p.shift_time);
  p.crouch_extension = n.positive("crouch_extension", p.crouch_extension);
  requireIn(n, "crouch_extension", p.crouch_extension, 0.3, 0.99);
  p.rise_time = n.positive("rise_time", p.rise_time);
  p.max_tilt = n.positive("max_tilt", p.max_tilt);
  return p;
}

GetUpParams readGetUp(const core::YamlNode& n, GetUpParams p) {
  n.allowKeys({"push_time",   "push_pitch",      "hip_height",     "hand_ahead",   "reach_below",
               "tuck_time",   "tuck_pitch",      "tuck_extension", "stance_time",  "roll_time",
               "overhead",    "plant_hip",       "plant_knee",     "push_hip",     "push_knee",
               "far_hip",     "over_time",       "over_elbow",     "release_time", "release_elbow",
               "release_yaw", "gain_scale",      "front_angle",    "back_angle",   "side_time",
               "half_angle",  "face_down_angle", "standing_tilt",  "attempts"});
  p.attempts = static_cast<int>(n.integer("attempts", p.attempts));
  requireIn(n, "attempts", p.attempts, 1, 5);
  p.standing_tilt = n.positive("standing_tilt", p.standing_tilt);
  requireIn(n, "standing_tilt", p.standing_tilt, 0.2, 1.5);
  p.face_down_angle = n.positive("face_down_angle", p.face_down_angle);
  requireIn(n, "face_down_angle", p.face_down_angle, 0.2, 1.5);
  p.half_angle = n.positive("half_angle", p.half_angle);
  p.front_angle = n.positive("front_angle", p.front_angle);
  requireIn(n, "front_angle", p.front_angle, 0.2, 1.5);
  p.back_angle = n.positive("back_angle", p.back_angle);
  requireIn(n, "back_angle", p.back_angle, p.front_angle + 0.2, 3.0);
  requireIn(n, "half_angle", p.half_angle, p.front_angle, p.back_angle);
  p.side_time = n.positive("side_time", p.side_time);
  p.overhead = n.positive("overhead", p.overhead);
  requireIn(n, "overhead", p.overhead, 0.5, 3.3);
  p.plant_hip = n.number("plant_hip", p.plant_hip);
  requireIn(n, "plant_hip", p.plant_hip, 0.0, 1.9);
  p.plant_knee = n.number("plant_knee", p.plant_knee);
  requireIn(n, "plant_knee", p.plant_knee, 0.0, 2.3);
  p.push_hip = n.number("push_hip", p.push_hip);
  requireIn(n, "push_hip", p.push_hip, -1.9, 0.9);
  p.push_knee = n.number("push_knee", p.push_knee);
  requireIn(n, "push_knee", p.push_knee, 0.0, 2.3);
  p.far_hip = n.number("far_hip", p.far_hip);
  requireIn(n, "far_hip", p.far_hip, -1.9, 0.9);
  p.over_time = n.positive("over_time", p.over_time);
  p.over_elbow = n.number("over_elbow", p.over_elbow);
  requireIn(n, "over_elbow", p.over_elbow, 0.0, 2.5);
  p.release_time = n.positive("release_time", p.release_time);
  p.release_elbow = n.number("release_elbow", p.release_elbow);
  requireIn(n, "release_elbow", p.release_elbow, 0.0, 2.5);
  p.release_yaw = n.number("release_yaw", p.release_yaw);
  requireIn(n, "release_yaw", p.release_yaw, -1.5, 1.5);
  p.push_time = n.positive("push_time", p.push_time);
  p.push_pitch = n.positive("push_pitch", p.push_pitch);
  requireIn(n, "push_pitch", p.push_pitch, 0.2, 1.5);
  p.hip_height = n.positive("hip_height", p.hip_height);
  p.hand_ahead = n.number("hand_ahead", p.hand_ahead);
  p.reach_below = n.nonNegative("reach_below", p.reach_below);
  p.tuck_time = n.positive("tuck_time", p.tuck_time);
  p.tuck_pitch = n.positive("tuck_pitch", p.tuck_pitch);
  requireIn(n, "tuck_pitch", p.tuck_pitch, 0.3, 2.5);
  p.tuck_extension = n.positive("tuck_extension", p.tuck_extension);
  requireIn(n, "tuck_extension", p.tuck_extension, 0.3, 0.99);
  p.stance_time = n.positive("stance_time", p.stance_time);
  p.roll_time = n.positive("roll_time", p.roll_time);
  p.gain_scale = n.positive("gain_scale", p.gain_scale);
  requireIn(n, "gain_scale", p.gain_scale, 0.1, 2.0);
  return p;
}

}  // namespace

TransitionsParams TransitionsParams::defaults() {
  const auto root =
      core::YamlNode::parse(std::string(embedded::transitions_params, embedded::transitions_params_size),
                            "<transitions_params.yaml>");
  root.allowKeys({"transitions"});
  return read(root.at("transitions"), TransitionsParams{});
}

TransitionsParams TransitionsParams::read(const core::YamlNode& node, TransitionsParams base) {
  node.allowKeys({"rate_budget", "settle", "biped_to_quadruped", "quadruped_to_biped", "get_up"});
  base.rate_budget = node.positive("rate_budget", base.rate_budget);
  requireIn(node, "rate_budget", base.rate_budget, 0.05, 1.0);
  if (auto n = node.find("settle")) base.settle = readSettle(*n, base.settle);
  if (auto n = node.find("biped_to_quadruped"))
    base.biped_to_quadruped = readB2Q(*n, base.biped_to_quadruped);
  if (auto n = node.find("quadruped_to_biped"))
    base.quadruped_to_biped = readQ2B(*n, base.quadruped_to_biped);
  if (auto n = node.find("get_up")) base.get_up = readGetUp(*n, base.get_up);
  return base;
}

}  // namespace mloco::locomotion::transitions
