#pragma once
// The planning problem in OMPL terms: the state space SE(2) x {modes} (position, heading, mode), and
// adapters that hand validity, motion validity and the travel-time objective to the ValidityChecker.
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/geometric/PathGeometric.h>

#include <vector>

#include "planner/validity_checker.hpp"

namespace mloco::planner {

/// Space information over SE(2) x discrete mode, bounded by the map, with validity and motions from
/// `checker` (which must outlive it).
ompl::base::SpaceInformationPtr makeSpaceInformation(const ValidityChecker& checker);

/// Objective = travel time + transition time (ValidityChecker::motionCost).
class TravelTimeObjective : public ompl::base::OptimizationObjective {
 public:
  TravelTimeObjective(const ompl::base::SpaceInformationPtr& si, const ValidityChecker& checker);
  ompl::base::Cost stateCost(const ompl::base::State*) const override { return identityCost(); }
  ompl::base::Cost motionCost(const ompl::base::State* s1, const ompl::base::State* s2) const override;

 private:
  const ValidityChecker& checker_;
};

PlanState fromOmpl(const ompl::base::State* state);
void toOmpl(const PlanState& s, ompl::base::State* state);
/// Copies `states` into a new OMPL path over `si`.
ompl::geometric::PathGeometric toOmplPath(const ompl::base::SpaceInformationPtr& si,
                                          const std::vector<PlanState>& states);
std::vector<PlanState> fromOmplPath(const ompl::geometric::PathGeometric& path);

}  // namespace mloco::planner
