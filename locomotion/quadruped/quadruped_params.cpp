#include "locomotion/quadruped/quadruped_params.hpp"

#include <string>

#include "core/errors.hpp"
#include "core/yaml_node.hpp"
#include "embedded_quadruped_params.hpp"

namespace mloco::locomotion::quadruped {
namespace {

const char* kSource = "<quadruped_params.yaml>";

void require(bool ok, const std::string& key, const std::string& why) {
  if (!ok) throw core::InputError(kSource, "quadruped." + key, why);
}

StanceParams readStance(const core::YamlNode& n, StanceParams p) {
  n.allowKeys({"leg_extension", "elbow_flex", "hand_out", "arm_forward", "foot_forward", "min_foot_width",
               "max_foot_width"});
  p.leg_extension = n.positive("leg_extension", p.leg_extension);
  p.elbow_flex = n.nonNegative("elbow_flex", p.elbow_flex);
  p.hand_out = n.number("hand_out", p.hand_out);
  p.arm_forward = n.number("arm_forward", p.arm_forward);
  p.foot_forward = n.number("foot_forward", p.foot_forward);
  p.min_foot_width = n.positive("min_foot_width", p.min_foot_width);
  p.max_foot_width = n.positive("max_foot_width", p.max_foot_width);
  require(p.leg_extension < 1.0, "stance.leg_extension", "must be below 1 (a straight leg cannot steer)");
  require(p.min_foot_width <= p.max_foot_width, "stance.min_foot_width", "must not exceed max_foot_width");
  return p;
}

GaitParams readGait(const core::YamlNode& n, GaitParams p) {
  n.allowKeys({"period", "duty", "elbow_flex", "step_height", "fore_lift", "speed", "max_speed", "turn_rate",
               "acceleration", "yaw_acceleration", "ramp_time", "rate_budget", "max_period"});
  p.period = n.positive("period", p.period);
  p.duty = n.positive("duty", p.duty);
  p.elbow_flex = n.positive("elbow_flex", p.elbow_flex);
  p.step_height = n.positive("step_height", p.step_height);
  p.fore_lift = n.positive("fore_lift", p.fore_lift);
  p.speed = n.positive("speed", p.speed);
  p.max_speed = n.positive("max_speed", p.max_speed);
  p.turn_rate = n.positive("turn_rate", p.turn_rate);
  p.acceleration = n.positive("acceleration", p.acceleration);
  p.yaw_acceleration = n.positive("yaw_acceleration", p.yaw_acceleration);
  p.ramp_time = n.positive("ramp_time", p.ramp_time);
  p.rate_budget = n.positive("rate_budget", p.rate_budget);
  p.max_period = n.positive("max_period", p.max_period);
  require(p.rate_budget <= 1.0, "gait.rate_budget", "must not exceed 1 (the motors stop at the limit)");
  require(p.max_period >= p.period, "gait.max_period", "must not be below period");
  require(p.duty > 0.5 && p.duty < 1.0, "gait.duty", "must lie in (0.5, 1): both pairs share the ground");
  require(p.elbow_flex < 1.5, "gait.elbow_flex",
          "must be below 1.5 rad (the arm must still reach the ground)");
  require(p.speed <= p.max_speed, "gait.speed", "must not exceed max_speed");
  return p;
}

BalanceParams readBalance(const core::YamlNode& n, BalanceParams p) {
  n.allowKeys({"attitude_gain", "attitude_filter", "ankle_gain_scale", "gain_scale",
               "shoulder_roll_gain_scale", "turn_gain_scale"});
  p.gain_scale = n.positive("gain_scale", p.gain_scale);
  p.turn_gain_scale = n.positive("turn_gain_scale", p.turn_gain_scale);
  p.shoulder_roll_gain_scale = n.positive("shoulder_roll_gain_scale", p.shoulder_roll_gain_scale);
  p.attitude_gain = n.nonNegative("attitude_gain", p.attitude_gain);
  p.attitude_filter = n.positive("attitude_filter", p.attitude_filter);
  p.ankle_gain_scale = n.positive("ankle_gain_scale", p.ankle_gain_scale);
  return p;
}

SteeringParams readSteering(const core::YamlNode& n, SteeringParams p) {
  n.allowKeys({"heading_gain", "walk_heading_error", "slow_radius", "cross_track_gain", "goal_tolerance",
               "heading_tolerance", "turn_clearance", "clear_speed", "clear_heading_error",
               "backward_reach"});
  p.backward_reach = n.nonNegative("backward_reach", p.backward_reach);
  p.clear_heading_error = n.positive("clear_heading_error", p.clear_heading_error);
  p.turn_clearance = n.nonNegative("turn_clearance", p.turn_clearance);
  p.clear_speed = n.positive("clear_speed", p.clear_speed);
  p.heading_gain = n.positive("heading_gain", p.heading_gain);
  p.walk_heading_error = n.positive("walk_heading_error", p.walk_heading_error);
  p.slow_radius = n.positive("slow_radius", p.slow_radius);
  p.cross_track_gain = n.nonNegative("cross_track_gain", p.cross_track_gain);
  p.goal_tolerance = n.positive("goal_tolerance", p.goal_tolerance);
  p.heading_tolerance = n.positive("heading_tolerance", p.heading_tolerance);
  return p;
}

TerrainParams readTerrain(const core::YamlNode& n, TerrainParams p) {
  n.allowKeys({"rough_step_height", "rough_attitude_gain", "rough_speed", "uneven_gain_scale",
               "uneven_elbow_flex", "look_ahead", "blend_time", "path_margin"});
  p.rough_speed = n.positive("rough_speed", p.rough_speed);
  p.rough_step_height = n.positive("rough_step_height", p.rough_step_height);
  p.rough_attitude_gain = n.nonNegative("rough_attitude_gain", p.rough_attitude_gain);
  p.uneven_gain_scale = n.positive("uneven_gain_scale", p.uneven_gain_scale);
  p.uneven_elbow_flex = n.positive("uneven_elbow_flex", p.uneven_elbow_flex);
  require(p.uneven_elbow_flex < 1.5, "terrain.uneven_elbow_flex",
          "must be below 1.5 rad (the arm must still reach the ground)");
  p.look_ahead = n.nonNegative("look_ahead", p.look_ahead);
  p.blend_time = n.positive("blend_time", p.blend_time);
  p.path_margin = n.nonNegative("path_margin", p.path_margin);
  return p;
}

}  // namespace

QuadrupedParams QuadrupedParams::defaults() {
  const auto root = core::YamlNode::parse(
      std::string(embedded::quadruped_params, embedded::quadruped_params_size), kSource);
  root.allowKeys({"quadruped"});
  return read(root.at("quadruped"), QuadrupedParams{});
}

QuadrupedParams QuadrupedParams::read(const core::YamlNode& node, QuadrupedParams base) {
  node.allowKeys({"stance", "gait", "balance", "steering", "terrain"});
  if (auto n = node.find("stance")) base.stance = readStance(*n, base.stance);
  if (auto n = node.find("gait")) base.gait = readGait(*n, base.gait);
  if (auto n = node.find("balance")) base.balance = readBalance(*n, base.balance);
  if (auto n = node.find("steering")) base.steering = readSteering(*n, base.steering);
  if (auto n = node.find("terrain")) base.terrain = readTerrain(*n, base.terrain);
  return base;
}

}  // namespace mloco::locomotion::quadruped
