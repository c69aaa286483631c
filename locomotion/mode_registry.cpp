#include "locomotion/mode_registry.hpp"

#include <limits>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "locomotion/biped/biped_controller.hpp"
#include "locomotion/brachiation/brachiation_controller.hpp"
#include "locomotion/hold/hold_posture.hpp"
#include "locomotion/quadruped/quadruped_controller.hpp"
#include "locomotion/transitions/biped_to_quadruped.hpp"
#include "locomotion/transitions/get_up.hpp"
#include "locomotion/transitions/ground_to_hang.hpp"
#include "locomotion/transitions/hang_to_ground.hpp"
#include "locomotion/transitions/quadruped_to_biped.hpp"

namespace mloco::locomotion {

void ModeRegistry::add(const std::string& name, bool route_mode, Factory factory) {
  MLOCO_DEMAND(!has(name), "mode '" + name + "' registered twice");
  entries_.push_back({name, route_mode, std::move(factory)});
}

void ModeRegistry::replace(const std::string& name, Factory factory) {
  for (auto& e : entries_)
    if (e.name == name) {
      e.factory = std::move(factory);
      return;
    }
  MLOCO_DEMAND(false, "mode '" + name + "' replaced but never registered");
}

bool ModeRegistry::has(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return true;
  return false;
}

std::vector<std::string> ModeRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& e : entries_) out.push_back(e.name);
  return out;
}

std::unique_ptr<ModeController> ModeRegistry::create(const std::string& name, const ModeGoal& goal) const {
  for (const auto& e : entries_)
    if (e.name == name) {
      auto mode = e.factory(goal);
      MLOCO_DEMAND(mode && mode->name() == name, "the factory of mode '" + name + "' made another mode");
      return mode;
    }
  std::string known;
  for (const auto& e : entries_) known += (known.empty() ? "" : ", ") + e.name;
  throw core::InputError("", "mode", "no controller for mode '" + name + "' (known: " + known + ")");
}

std::vector<std::string> ModeRegistry::checkPlannerModes(const planner::ModeSet& modes) const {
  std::vector<std::string> problems;
  for (const auto& m : modes.modes)
    if (!has(m.name)) problems.push_back("the planner's mode '" + m.name + "' has no controller");
  for (const auto& e : entries_)
    if (e.route_mode && modes.index(e.name) < 0)
      problems.push_back("mode '" + e.name + "' is not a mode of the planner's mode set");
  return problems;
}

namespace {

std::unique_ptr<ModeController> makeHold(const ModeGoal& goal) {
  MLOCO_DEMAND(goal.model, "a hold goal without a model");
  if (goal.posture == kMeasuredPosture) return std::make_unique<hold::HoldPosture>(Eigen::VectorXd());
  const Eigen::VectorXd q =
      goal.model->semantics().apply(goal.posture, Eigen::VectorXd::Zero(goal.model->dof()));
  if (goal.open_hooks)
    return std::make_unique<hold::HoldPosture>(q, std::vector<robots::Side>{},
                                               -std::numeric_limits<double>::infinity());
  return std::make_unique<hold::HoldPosture>(q);
}

std::unique_ptr<ModeController> makeBrachiation(const ModeGoal& goal) {
  namespace br = brachiation;
  if (goal.branches.size() < 2)
    throw core::InputError("", "branches", "brachiation needs the held branch and at least one more");
  if (!goal.style.empty() && goal.style != "overhand" && goal.style != "sidehand")
    throw core::InputError("", "style", "expected overhand or sidehand, got '" + goal.style + "'");
  const std::vector<br::Gap> gaps = br::gapsAlong(goal.branches, goal.first_free);
  const br::Style style = goal.style == "sidehand" ? br::Style::Sidehand : br::Style::Overhand;
  return std::make_unique<br::BrachiationController>(style, gaps, std::vector<Eigen::VectorXd>{});
}

std::unique_ptr<ModeController> makeBiped(const ModeGoal& goal) {
  biped::WalkGoal walk;
  walk.has_target = goal.has_target;
  walk.target = goal.target;
  walk.heading = goal.heading;
  walk.distance = goal.distance;
  walk.speed = goal.speed;
  walk.final_heading = goal.final_heading;
  walk.via = goal.via;
  walk.via_radius = goal.via_radius;
  for (const auto& p : goal.via)
    if (!p.allFinite()) throw core::InputError("", "via", "must be finite");
  if (!goal.target.allFinite() || !std::isfinite(goal.heading))
    throw core::InputError("", goal.has_target ? "target" : "heading", "must be finite");
  if (!(goal.distance >= 0.0) || !std::isfinite(goal.distance))
    throw core::InputError("", "distance", "must be finite and >= 0");
  if (!(goal.speed >= 0.0) || !std::isfinite(goal.speed))
    throw core::InputError("", "speed", "must be finite and >= 0");
  return std::make_unique<biped::BipedController>(walk);
}

std::unique_ptr<ModeController> makeGroundToHang(const ModeGoal& goal) {
  if (goal.branches.size() != 1)
    throw core::InputError("", "branches", "ground_to_hang needs exactly one branch: the one to hook");
  std::string posture = goal.posture;
  if (posture == "biped") posture = "stand";
  if (posture == "quadruped") posture = "knuckle_stance";
  if (posture != "stand" && posture != "knuckle_stance")
    throw core::InputError("", "posture",
                           "expected biped or quadruped (the start stance), got '" + goal.posture + "'");
  return std::make_unique<transitions::GroundToHang>(goal.branches[0], posture);
}

/// The change off the branches; the goal's last branch (if any) is the one to come down from.
std::unique_ptr<ModeController> makeHangToGround(bool quadruped, const ModeGoal& g) {
  auto c = std::make_unique<transitions::HangToGround>(quadruped);
  if (!g.branches.empty()) c->setBranch(g.branches.back());
  if (g.has_target) c->setLandingTarget(g.target);
  return c;
}

}  // namespace

ModeRegistry ModeRegistry::builtIn() {
  ModeRegistry r;
  r.add("hold", false, makeHold);
  r.add("brachiation", true, makeBrachiation);
  r.add("quadruped", true,
        [](const ModeGoal& g) { return std::make_unique<quadruped::QuadrupedController>(g); });
  r.add("biped", true, makeBiped);
  // Ground transitions: no route modes (a route's mode changes are run by them).
  r.add("biped_to_quadruped", false,
        [](const ModeGoal&) { return std::make_unique<transitions::BipedToQuadruped>(); });
  r.add("quadruped_to_biped", false,
        [](const ModeGoal&) { return std::make_unique<transitions::QuadrupedToBiped>(); });
  r.add("get_up", false, [](const ModeGoal&) { return std::make_unique<transitions::GetUp>(); });
  // Onto and off the branches: no route modes either.
  r.add("ground_to_hang", false, makeGroundToHang);
  r.add("hang_to_biped", false, [](const ModeGoal& g) { return makeHangToGround(false, g); });
  r.add("hang_to_quadruped", false, [](const ModeGoal& g) { return makeHangToGround(true, g); });
  return r;
}

}  // namespace mloco::locomotion
