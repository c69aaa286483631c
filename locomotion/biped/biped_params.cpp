#include "locomotion/biped/biped_params.hpp"

#include <cmath>
#include <sstream>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "embedded_biped_params.hpp"

namespace mloco::locomotion::biped {
namespace {

/// Refuses `value` unless lo < value < hi (open) or lo <= value <= hi (closed ends as asked).
void requireRange(const core::YamlNode& node, const char* key, double value, double lo, double hi,
                  bool hi_closed = false) {
  const bool ok = value > lo && (hi_closed ? value <= hi : value < hi);
  if (ok) return;
  std::ostringstream why;
  why << "must be in (" << lo << ", " << hi << (hi_closed ? "]" : ")") << ", got " << value;
  throw core::InputError(node.source(), std::string("biped.") + key, why.str());
}

BipedParams parseOver(const std::string& text, const std::string& source, const BipedParams& base) {
  const auto root = core::YamlNode::parse(text, source);
  root.allowKeys({"biped"});
  return BipedParams::read(root.at("biped"), base);
}

}  // namespace

BipedParams BipedParams::defaults() {
  return parseOver(std::string(embedded::biped_params, embedded::biped_params_size), "<biped_params.yaml>",
                   BipedParams{});
}

BipedParams BipedParams::parse(const std::string& text, const std::string& source) {
  return parseOver(text, source, defaults());
}

BipedParams BipedParams::read(const core::YamlNode& n, BipedParams b) {
  n.allowKeys({"ramp_time",        "leg_extension",   "step_time",        "lift_height",   "speed",
               "max_step_length",  "max_side_step",   "max_step_change",  "foot_gap",      "step_width",
               "ankle_gain",       "cop_gain",        "trunk_stiffness",  "trunk_damping", "step_gain",
               "max_step_adjust",  "freeze_fraction", "arm_swing",        "arm_abduction", "elbow_bend",
               "arm_yaw",          "sole_grade",      "goal_tolerance",   "settle_time",   "fall_tilt",
               "fall_height",      "turn_arm_roll",   "turn_stroke",      "turn_arm_rate", "turn_brake_time",
               "turn_return_time", "turn_hold_time",  "heading_tolerance"});
  b.ramp_time = n.positive("ramp_time", b.ramp_time);
  b.leg_extension = n.positive("leg_extension", b.leg_extension);
  requireRange(n, "leg_extension", b.leg_extension, 0.5, 0.99, true);
  b.step_time = n.positive("step_time", b.step_time);
  b.lift_height = n.positive("lift_height", b.lift_height);
  b.speed = n.positive("speed", b.speed);
  b.max_step_length = n.positive("max_step_length", b.max_step_length);
  b.max_side_step = n.nonNegative("max_side_step", b.max_side_step);
  b.max_step_change = n.positive("max_step_change", b.max_step_change);
  b.foot_gap = n.nonNegative("foot_gap", b.foot_gap);
  b.step_width = n.nonNegative("step_width", b.step_width);
  b.ankle_gain = n.nonNegative("ankle_gain", b.ankle_gain);
  b.cop_gain = n.nonNegative("cop_gain", b.cop_gain);
  b.trunk_stiffness = n.nonNegative("trunk_stiffness", b.trunk_stiffness);
  b.trunk_damping = n.nonNegative("trunk_damping", b.trunk_damping);
  b.step_gain = n.nonNegative("step_gain", b.step_gain);
  b.max_step_adjust = n.nonNegative("max_step_adjust", b.max_step_adjust);
  b.freeze_fraction = n.positive("freeze_fraction", b.freeze_fraction);
  requireRange(n, "freeze_fraction", b.freeze_fraction, 0.0, 1.0, true);
  b.arm_swing = n.nonNegative("arm_swing", b.arm_swing);
  b.arm_abduction = n.nonNegative("arm_abduction", b.arm_abduction);
  b.elbow_bend = n.nonNegative("elbow_bend", b.elbow_bend);
  requireRange(n, "elbow_bend", b.elbow_bend, -1e-12, 2.4, true);
  b.arm_yaw = n.nonNegative("arm_yaw", b.arm_yaw);
  requireRange(n, "arm_yaw", b.arm_yaw, -1e-12, 1.0, true);
  b.sole_grade = n.nonNegative("sole_grade", b.sole_grade);
  requireRange(n, "sole_grade", b.sole_grade, -1e-12, 1.0, true);
  b.goal_tolerance = n.positive("goal_tolerance", b.goal_tolerance);
  b.settle_time = n.positive("settle_time", b.settle_time);
  b.fall_tilt = n.positive("fall_tilt", b.fall_tilt);
  requireRange(n, "fall_tilt", b.fall_tilt, 0.0, M_PI / 2);
  b.fall_height = n.positive("fall_height", b.fall_height);
  requireRange(n, "fall_height", b.fall_height, 0.0, 1.0);
  b.turn_arm_roll = n.nonNegative("turn_arm_roll", b.turn_arm_roll);
  requireRange(n, "turn_arm_roll", b.turn_arm_roll, -1e-12, 2.0, true);
  b.turn_stroke = n.positive("turn_stroke", b.turn_stroke);
  requireRange(n, "turn_stroke", b.turn_stroke, 0.0, 1.2, true);
  b.turn_arm_rate = n.positive("turn_arm_rate", b.turn_arm_rate);
  b.turn_brake_time = n.positive("turn_brake_time", b.turn_brake_time);
  b.turn_return_time = n.positive("turn_return_time", b.turn_return_time);
  b.turn_hold_time = n.nonNegative("turn_hold_time", b.turn_hold_time);
  b.heading_tolerance = n.positive("heading_tolerance", b.heading_tolerance);
  return b;
}

}  // namespace mloco::locomotion::biped
