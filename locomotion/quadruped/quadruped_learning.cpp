#include "locomotion/quadruped/quadruped_learning.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace mloco::locomotion::quadruped {

learning::LearningOptions GaitLearningSetup::defaultOptions() {
  learning::LearningOptions o;
  o.method = learning::LearningMethod::Newton;
  o.model = core::GradientModel::Affine;
  o.max_steps = 8;
  o.max_step = 0.5;
  o.alpha = 0.1;
  o.lower = 0.1;
  o.upper = 3.0;
  o.tolerance = 1e-3;
  return o;
}

Eigen::VectorXd gaitCoefficients(const GaitLearningSetup& setup, const Eigen::VectorXd& r) {
  if (r.size() != static_cast<int>(setup.learned.size()))
    throw core::InputError("", "coefficients", "one start value per learned coefficient");
  Eigen::VectorXd c = Eigen::VectorXd::Ones(kCoefficients);
  for (std::size_t i = 0; i < setup.learned.size(); ++i) c[setup.learned[i]] = r[static_cast<int>(i)];
  return c;
}

double speedMadeGood(const std::vector<walking::WalkSample>& samples, double heading, double settle) {
  const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
  const walking::WalkSample* first = nullptr;
  for (const auto& s : samples)
    if (s.t >= settle) {
      first = &s;
      break;
    }
  if (!first || samples.back().t - first->t <= 0.0) return 0.0;
  return (samples.back().com - first->com).head<2>().dot(dir) / (samples.back().t - first->t);
}

GaitLearningResult learnGait(const GaitLearningSetup& setup, const Eigen::VectorXd& r0,
                             const core::TrialProgress& progress) {
  walking::WalkSetup walk = setup.walk;
  walk.goal.has_target = false;
  walk.goal.heading = walk.start_yaw;
  walk.goal.distance = 0.0;
  walk.duration = setup.trial_time;
  walk.record = false;
  double last_speed = 0.0;
  const learning::Trial trial = [&](const Eigen::VectorXd& r) {
    walking::WalkSetup w = walk;
    const Eigen::VectorXd c = gaitCoefficients(setup, r);
    w.factory = [c](const ModeGoal& goal) {
      return std::make_unique<QuadrupedController>(goal, QuadrupedParams::defaults(), c);
    };
    std::vector<walking::WalkSample> samples;
    const walking::WalkResult res = walking::runWalk(w, &samples);
    learning::TrialOutcome out;
    out.p = Eigen::VectorXd::Constant(1, speedMadeGood(samples, walk.start_yaw, setup.settle_time));
    out.failed = res.diverged;
    out.success = !res.fell && !res.diverged && out.p[0] >= setup.target_speed;
    last_speed = out.p[0];
    return out;
  };
  GaitLearningResult result;
  result.search = learning::learnFromTrials(r0, Eigen::VectorXd::Constant(1, setup.target_speed),
                                            Eigen::VectorXd::Constant(1, 0.05), setup.options, trial,
                                            progress, setup.walk.seed);
  // The success when there was one, else the last counted trial.
  const learning::TrialRow* best = result.search.rows.empty() ? nullptr : &result.search.rows.back();
  for (const auto& row : result.search.rows)
    if (row.success) best = &row;
  const Eigen::VectorXd r = best ? best->r : r0;
  result.coefficients = gaitCoefficients(setup, r);
  result.speed = best && best->p.size() > 0 ? best->p[0] : last_speed;
  result.learned = r;
  return result;
}

}  // namespace mloco::locomotion::quadruped
