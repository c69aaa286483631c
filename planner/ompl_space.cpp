#include "planner/ompl_space.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/DiscreteStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include <algorithm>

namespace mloco::planner {

namespace ob = ompl::base;

namespace {

class StateValidity : public ob::StateValidityChecker {
 public:
  StateValidity(const ob::SpaceInformationPtr& si, const ValidityChecker& checker)
      : ob::StateValidityChecker(si), checker_(checker) {}
  bool isValid(const ob::State* state) const override { return checker_.isValid(fromOmpl(state)); }

 private:
  const ValidityChecker& checker_;
};

class MotionValidity : public ob::MotionValidator {
 public:
  MotionValidity(const ob::SpaceInformationPtr& si, const ValidityChecker& checker)
      : ob::MotionValidator(si), checker_(checker) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = checker_.motionValid(fromOmpl(s1), fromOmpl(s2));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  // Reports s1 as the last valid state of a rejected motion: a conservative answer.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const ValidityChecker& checker_;
};

}  // namespace

ob::SpaceInformationPtr makeSpaceInformation(const ValidityChecker& checker) {
  auto se2 = std::make_shared<ob::SE2StateSpace>();
  const world::Rect b = checker.map().bounds();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, b.min.x());
  bounds.setLow(1, b.min.y());
  bounds.setHigh(0, b.max.x());
  bounds.setHigh(1, b.max.y());
  se2->setBounds(bounds);
  // OMPL needs a non-empty range; an index without a mode is never valid.
  auto modes =
      std::make_shared<ob::DiscreteStateSpace>(0, std::max(1, int(checker.modes().modes.size()) - 1));
  auto space = std::make_shared<ob::CompoundStateSpace>();
  space->addSubspace(se2, 1.0);
  space->addSubspace(modes, 1.0);
  space->lock();
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<StateValidity>(si, checker));
  si->setMotionValidator(std::make_shared<MotionValidity>(si, checker));
  si->setup();
  return si;
}

TravelTimeObjective::TravelTimeObjective(const ob::SpaceInformationPtr& si, const ValidityChecker& checker)
    : ob::OptimizationObjective(si), checker_(checker) {
  description_ = "travel time plus transition time [s]";
}

ob::Cost TravelTimeObjective::motionCost(const ob::State* s1, const ob::State* s2) const {
  return ob::Cost(checker_.motionCost(fromOmpl(s1), fromOmpl(s2)));
}

PlanState fromOmpl(const ob::State* state) {
  const auto* c = state->as<ob::CompoundState>();
  const auto* se2 = c->as<ob::SE2StateSpace::StateType>(0);
  const auto* mode = c->as<ob::DiscreteStateSpace::StateType>(1);
  return PlanState{se2->getX(), se2->getY(), se2->getYaw(), mode->value};
}

void toOmpl(const PlanState& s, ob::State* state) {
  auto* c = state->as<ob::CompoundState>();
  auto* se2 = c->as<ob::SE2StateSpace::StateType>(0);
  se2->setXY(s.x, s.y);
  // OMPL's SO(2) holds [-pi, pi): heading pi (due west) is stored as -pi.
  double yaw = std::clamp(std::remainder(s.yaw, 2.0 * M_PI), -M_PI, M_PI);
  if (yaw >= M_PI) yaw = -M_PI;
  se2->setYaw(yaw);
  c->as<ob::DiscreteStateSpace::StateType>(1)->value = s.mode;
}

ompl::geometric::PathGeometric toOmplPath(const ob::SpaceInformationPtr& si,
                                          const std::vector<PlanState>& states) {
  ompl::geometric::PathGeometric path(si);
  ob::State* s = si->allocState();
  for (const auto& p : states) {
    toOmpl(p, s);
    path.append(s);
  }
  si->freeState(s);
  return path;
}

std::vector<PlanState> fromOmplPath(const ompl::geometric::PathGeometric& path) {
  std::vector<PlanState> out;
  for (std::size_t i = 0; i < path.getStateCount(); ++i) out.push_back(fromOmpl(path.getState(i)));
  return out;
}

}  // namespace mloco::planner
