#include "locomotion/walking/fall_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/yaml_node.hpp"
#include "embedded_walking_params.hpp"

namespace mloco::locomotion::walking {

FallLimits FallLimits::defaults() {
  const auto root = core::YamlNode::parse(
      std::string(embedded::walking_params, embedded::walking_params_size), "<walking_params.yaml>");
  root.allowKeys({"walking"});
  const auto walking = root.at("walking");
  walking.allowKeys({"fall"});
  return read(walking.at("fall"), FallLimits{});
}

FallLimits FallLimits::read(const core::YamlNode& node, FallLimits base) {
  node.allowKeys({"max_tilt", "min_contact_force"});
  base.max_tilt = node.positive("max_tilt", base.max_tilt);
  base.min_contact_force = node.nonNegative("min_contact_force", base.min_contact_force);
  return base;
}

FallDetector::FallDetector(const robots::RobotModel& model, FallLimits limits)
    : model_(model), limits_(limits), allowed_(model.links().size(), false) {
  for (const auto& e : model.semantics().endEffectors())
    for (int l : e.contact_links) allowed_[l] = true;
}

double FallDetector::tilt(const RobotState& state) {
  const double up = state.X_WBase.linear()(2, 2);
  return std::acos(std::clamp(up, -1.0, 1.0));
}

std::optional<Fall> FallDetector::checkTilt(const RobotState& state) const {
  const double a = tilt(state);
  if (a <= limits_.max_tilt) return std::nullopt;
  char text[80];
  std::snprintf(text, sizeof text, "the trunk tilted %.2f rad from vertical (limit %.2f)", a,
                limits_.max_tilt);
  return Fall{state.t, text};
}

std::optional<Fall> FallDetector::check(const RobotState& state,
                                        const std::vector<world::ContactPoint>& contacts) const {
  if (auto f = checkTilt(state)) return f;
  for (const auto& p : contacts) {
    if (p.branch || p.link < 0 || p.link >= static_cast<int>(allowed_.size()) || allowed_[p.link]) continue;
    if (p.force.dot(p.normal) < limits_.min_contact_force) continue;
    return Fall{state.t, "link " + model_.links()[p.link].name + " touched the ground"};
  }
  return std::nullopt;
}

}  // namespace mloco::locomotion::walking
