#include "locomotion/transitions/hang_transitions_params.hpp"

#include <string>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "embedded_hang_transitions_params.hpp"

namespace mloco::locomotion::transitions {
namespace {

void readGroundToHang(const core::YamlNode& n, GroundToHangParams& p) {
  n.allowKeys({"rise_time",        "forward_time", "raise_time",   "hook_time",         "servo_gain",
               "servo_rate",       "lower_time",   "tuck_time",    "settle_time",       "entry_ahead",
               "entry_above",      "hook_ahead",   "sink_crouch",  "tuck_crouch",       "shoulder_gain",
               "shoulder_damping", "gimbal_zone",  "gimbal_gain",  "ankle_feedforward", "still_rate",
               "still_time",       "timeout",      "ankle_damping", "unload_share",     "unload_time",
               "unsink_time",      "stand_share",  "clear_ahead",  "level_tolerance", "below_axis", "finger_preload"});
  p.rise_time = n.positive("rise_time", p.rise_time);
  p.forward_time = n.positive("forward_time", p.forward_time);
  p.raise_time = n.positive("raise_time", p.raise_time);
  p.hook_time = n.positive("hook_time", p.hook_time);
  p.servo_gain = n.nonNegative("servo_gain", p.servo_gain);
  p.servo_rate = n.positive("servo_rate", p.servo_rate);
  p.lower_time = n.positive("lower_time", p.lower_time);
  p.tuck_time = n.positive("tuck_time", p.tuck_time);
  p.settle_time = n.positive("settle_time", p.settle_time);
  p.entry_ahead = n.positive("entry_ahead", p.entry_ahead);
  p.entry_above = n.positive("entry_above", p.entry_above);
  p.hook_ahead = n.number("hook_ahead", p.hook_ahead);
  p.sink_crouch = n.positive("sink_crouch", p.sink_crouch);
  if (p.sink_crouch > 1.2)
    throw core::InputError(n.source(), n.path() + ".sink_crouch", "must be at most 1.2 rad");
  p.tuck_crouch = n.positive("tuck_crouch", p.tuck_crouch);
  if (p.tuck_crouch > 1.2)
    throw core::InputError(n.source(), n.path() + ".tuck_crouch", "must be at most 1.2 rad");
  p.shoulder_gain = n.positive("shoulder_gain", p.shoulder_gain);
  p.shoulder_damping = n.nonNegative("shoulder_damping", p.shoulder_damping);
  if (p.shoulder_gain > 1.0)
    throw core::InputError(n.source(), n.path() + ".shoulder_gain", "must be in (0, 1]");
  p.gimbal_zone = n.nonNegative("gimbal_zone", p.gimbal_zone);
  p.gimbal_gain = n.positive("gimbal_gain", p.gimbal_gain);
  p.ankle_feedforward = n.nonNegative("ankle_feedforward", p.ankle_feedforward);
  if (p.ankle_feedforward > 1.0)
    throw core::InputError(n.source(), n.path() + ".ankle_feedforward", "must be in [0, 1]");
  p.ankle_damping = n.nonNegative("ankle_damping", p.ankle_damping);
  if (p.gimbal_gain > 1.0) throw core::InputError(n.source(), n.path() + ".gimbal_gain", "must be in (0, 1]");
  p.still_rate = n.positive("still_rate", p.still_rate);
  p.still_time = n.positive("still_time", p.still_time);
  p.timeout = n.positive("timeout", p.timeout);
  p.unload_share = n.positive("unload_share", p.unload_share);
  p.unload_time = n.positive("unload_time", p.unload_time);
  p.unsink_time = n.positive("unsink_time", p.unsink_time);
  p.stand_share = n.positive("stand_share", p.stand_share);
  p.clear_ahead = n.positive("clear_ahead", p.clear_ahead);
  p.level_tolerance = n.positive("level_tolerance", p.level_tolerance);
  p.below_axis = n.positive("below_axis", p.below_axis);
  p.finger_preload = n.nonNegative("finger_preload", p.finger_preload);
  if (p.finger_preload > 1.0)
    throw core::InputError(n.source(), n.path() + ".finger_preload", "a share of the finger's effort, at most 1");
  if (p.clear_ahead > p.entry_ahead)
    throw core::InputError(n.source(), n.path() + ".clear_ahead", "must be at most entry_ahead");
  if (p.unload_share >= p.stand_share || p.stand_share > 1.0)
    throw core::InputError(n.source(), n.path() + ".stand_share",
                           "must be in (unload_share, 1]: standing carries more than unloaded");
  const double phases =
      p.forward_time + p.raise_time + p.hook_time + p.lower_time + p.tuck_time + p.settle_time;
  if (!(p.timeout > phases))
    throw core::InputError(n.source(), n.path() + ".timeout", "must exceed the sum of the phase times");
}

void readHangToGround(const core::YamlNode& n, HangToGroundParams& p) {
  n.allowKeys({"reach_time",  "land_flex",      "absorb_flex",       "absorb_time",   "forward_time",
               "down_time",   "lift_flex",      "lift_time",         "clear_ahead",   "clear_above",
               "lift_above",  "clear_time",     "servo_gain",        "servo_rate",    "com_gain",
               "com_damping", "trunk_gain",     "trunk_damping",     "balance_ramp",  "hip_com_gain",
               "steady_time", "place_after",    "ankle_feedforward", "ankle_damping", "gimbal_zone",
               "gimbal_gain", "still_speed",    "still_rate",        "still_time",    "support_margin",
               "timeout",     "brace_min_time", "brace_time",        "brace_speed",   "brace_rate",
               "wait_time",   "turn_speed",     "still_amplitude",   "brace_leg_gain", "brace_leg_ramp",
               "side_com_gain", "side_com_damping", "side_trunk_gain", "side_trunk_damping", "face_landing"});
  p.reach_time = n.positive("reach_time", p.reach_time);
  p.land_flex = n.nonNegative("land_flex", p.land_flex);
  p.absorb_flex = n.nonNegative("absorb_flex", p.absorb_flex);
  p.absorb_time = n.positive("absorb_time", p.absorb_time);
  p.forward_time = n.positive("forward_time", p.forward_time);
  p.down_time = n.positive("down_time", p.down_time);
  p.lift_flex = n.nonNegative("lift_flex", p.lift_flex);
  p.lift_time = n.positive("lift_time", p.lift_time);
  p.clear_ahead = n.positive("clear_ahead", p.clear_ahead);
  p.clear_time = n.positive("clear_time", p.clear_time);
  p.clear_above = n.positive("clear_above", p.clear_above);
  p.lift_above = n.positive("lift_above", p.lift_above);
  p.servo_gain = n.nonNegative("servo_gain", p.servo_gain);
  p.servo_rate = n.positive("servo_rate", p.servo_rate);
  p.com_gain = n.nonNegative("com_gain", p.com_gain);
  p.com_damping = n.nonNegative("com_damping", p.com_damping);
  p.trunk_gain = n.nonNegative("trunk_gain", p.trunk_gain);
  p.trunk_damping = n.nonNegative("trunk_damping", p.trunk_damping);
  p.balance_ramp = n.positive("balance_ramp", p.balance_ramp);
  p.hip_com_gain = n.nonNegative("hip_com_gain", p.hip_com_gain);
  p.steady_time = n.positive("steady_time", p.steady_time);
  p.place_after = n.positive("place_after", p.place_after);
  p.ankle_feedforward = n.nonNegative("ankle_feedforward", p.ankle_feedforward);
  p.ankle_damping = n.nonNegative("ankle_damping", p.ankle_damping);
  p.gimbal_zone = n.nonNegative("gimbal_zone", p.gimbal_zone);
  p.gimbal_gain = n.positive("gimbal_gain", p.gimbal_gain);
  if (p.ankle_feedforward > 1.0 || p.gimbal_gain > 1.0)
    throw core::InputError(n.source(),
                           n.path() + (p.gimbal_gain > 1.0 ? ".gimbal_gain" : ".ankle_feedforward"),
                           "must be at most 1");
  p.still_speed = n.positive("still_speed", p.still_speed);
  p.still_rate = n.positive("still_rate", p.still_rate);
  p.still_time = n.positive("still_time", p.still_time);
  p.support_margin = n.nonNegative("support_margin", p.support_margin);
  p.timeout = n.positive("timeout", p.timeout);
  p.brace_min_time = n.positive("brace_min_time", p.brace_min_time);
  p.brace_time = n.positive("brace_time", p.brace_time);
  p.brace_speed = n.positive("brace_speed", p.brace_speed);
  p.brace_rate = n.positive("brace_rate", p.brace_rate);
  p.turn_speed = n.positive("turn_speed", p.turn_speed);
  p.still_amplitude = n.positive("still_amplitude", p.still_amplitude);
  p.wait_time = n.positive("wait_time", p.wait_time);
  p.brace_leg_gain = n.positive("brace_leg_gain", p.brace_leg_gain);
  p.brace_leg_ramp = n.positive("brace_leg_ramp", p.brace_leg_ramp);
  p.side_com_gain = n.nonNegative("side_com_gain", p.side_com_gain);
  p.side_com_damping = n.nonNegative("side_com_damping", p.side_com_damping);
  p.side_trunk_gain = n.nonNegative("side_trunk_gain", p.side_trunk_gain);
  p.side_trunk_damping = n.nonNegative("side_trunk_damping", p.side_trunk_damping);
  p.face_landing = n.nonNegative("face_landing", p.face_landing);
  if (p.face_landing > 1.0)
    throw core::InputError(n.source(), n.path() + ".face_landing", "is a share of the turn, at most 1");
  if (p.brace_leg_gain > 1.0)
    throw core::InputError(n.source(), n.path() + ".brace_leg_gain", "is a share of the legs' gains, at most 1");
  if (p.brace_time < p.brace_min_time)
    throw core::InputError(n.source(), n.path() + ".brace_time", "must be at least brace_min_time");
  if (p.land_flex > 1.0 || p.absorb_flex > 1.0 || p.lift_flex > 1.0)
    throw core::InputError(n.source(), n.path() + ".absorb_flex", "leg flexes must be at most 1 rad");
}

}  // namespace

HangTransitionsParams HangTransitionsParams::defaults() {
  const auto root = core::YamlNode::parse(
      std::string(embedded::hang_transitions_params, embedded::hang_transitions_params_size),
      "<hang_transitions_params.yaml>");
  return read(root, HangTransitionsParams{});
}

HangTransitionsParams HangTransitionsParams::read(const core::YamlNode& node, HangTransitionsParams base) {
  node.allowKeys({"ground_to_hang", "hang_to_ground"});
  if (auto g = node.find("ground_to_hang")) readGroundToHang(*g, base.ground_to_hang);
  if (auto h = node.find("hang_to_ground")) readHangToGround(*h, base.hang_to_ground);
  return base;
}

}  // namespace mloco::locomotion::transitions
