#include "core/newton_raphson_learner.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "core/baseline_optimisers.hpp"
#include "core/errors.hpp"

namespace mloco::core {
namespace {

Eigen::Matrix3d wellConditioned() {
  Eigen::Matrix3d w;
  w << 2.0, 0.5, -0.3, 0.4, 1.5, 0.2, -0.1, 0.3, 1.2;
  return w;
}

// Smooth nonlinear map with a known root r* = (1.2, 0.8, 1.1).
Eigen::Vector3d nonlinear(const Eigen::VectorXd& r) {
  return {r[0] * r[0] + r[1] + 0.5 * r[2], r[0] + r[1] * r[1] * r[1] - r[2], r[0] * r[1] + r[2] * r[2]};
}
Eigen::Matrix3d nonlinearJacobian(const Eigen::VectorXd& r) {
  Eigen::Matrix3d j;
  j << 2 * r[0], 1.0, 0.5, 1.0, 3 * r[1] * r[1], -1.0, r[1], r[0], 2 * r[2];
  return j;
}
const Eigen::Vector3d kRoot(1.2, 0.8, 1.1);

LearnerOptions options(GradientModel model, double tolerance) {
  LearnerOptions o;
  o.model = model;
  o.tolerance = tolerance;
  o.max_step = 0.0;
  return o;
}

TrialFunction linearTrial(const Eigen::MatrixXd& w, const Eigen::VectorXd& c) {
  return [w, c](const Eigen::VectorXd& r, const TrialContext&) -> Eigen::VectorXd { return w * r + c; };
}

TEST(NewtonRaphsonLearnerTest, PaperModelSolvesAnExactlyLinearMapInOneStep) {
  const Eigen::Matrix3d w = wellConditioned();
  const Eigen::Vector3d r_star(1.3, 0.7, 0.9);
  const auto result =
      NewtonRaphsonLearner(options(GradientModel::Paper, 1e-10))
          .learn(Eigen::Vector3d::Ones(), w * r_star, linearTrial(w, Eigen::Vector3d::Zero()));
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_EQ(result.steps, 1);
  EXPECT_EQ(result.trials, 3 + 1);  // base + n-1 perturbations, then the check
  EXPECT_TRUE(result.r.isApprox(r_star, 1e-10));
  EXPECT_TRUE(result.history[0].gradient.isApprox(w, 1e-10));  // eq. (9) recovers W
  EXPECT_EQ(result.history[0].trials.size(), 3u);
  EXPECT_EQ(result.history[0].trials[1].context.kind, TrialKind::Perturbation);
  EXPECT_EQ(result.history[0].trials[1].context.perturbed, 0);
  EXPECT_DOUBLE_EQ(result.history[0].trials[1].r[0], 1.05);  // eq. (14), alpha = 0.05
}

TEST(NewtonRaphsonLearnerTest, AffineModelSolvesAnAffineMapInOneStep) {
  const Eigen::Matrix3d a = wellConditioned();
  const Eigen::Vector3d c(0.5, -1.0, 2.0), r_star(0.6, 1.4, 1.1);
  const auto trial = linearTrial(a, c);
  const auto affine = NewtonRaphsonLearner(options(GradientModel::Affine, 1e-9))
                          .learn(Eigen::Vector3d::Ones(), a * r_star + c, trial);
  ASSERT_TRUE(affine.converged()) << affine.message;
  EXPECT_EQ(affine.steps, 1);
  EXPECT_EQ(affine.trials, 4 + 1);
  EXPECT_TRUE(affine.r.isApprox(r_star, 1e-9));
  EXPECT_TRUE(affine.history[0].gradient.isApprox(a, 1e-9));
  // The paper's model p = W r has no offset: on an affine map it converges only linearly.
  const Eigen::Vector3d small_c = 0.2 * c;
  auto o = options(GradientModel::Paper, 1e-8);
  o.max_steps = 30;
  const auto paper =
      NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), a * r_star + small_c, linearTrial(a, small_c));
  ASSERT_TRUE(paper.converged()) << paper.message;
  EXPECT_GT(paper.steps, 3);
}

TEST(NewtonRaphsonLearnerTest, RotatedExplorationFitsTheAffineMapAndMovesEveryCoefficient) {
  const Eigen::Matrix3d a = wellConditioned();
  const Eigen::Vector3d c(0.5, -1.0, 2.0), r_star(0.6, 1.4, 1.1);
  auto o = options(GradientModel::Affine, 1e-9);
  o.exploration = Exploration::Rotated;
  o.alpha = 0.2;
  const auto result =
      NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), a * r_star + c, linearTrial(a, c));
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_EQ(result.steps, 1);
  EXPECT_TRUE(result.r.isApprox(r_star, 1e-9));
  EXPECT_TRUE(result.history[0].gradient.isApprox(a, 1e-9));  // the least-squares fit is exact
  const auto& trials = result.history[0].trials;
  ASSERT_EQ(trials.size(), 4u);
  Eigen::Matrix3d offsets;
  for (int k = 0; k < 3; ++k) {
    offsets.col(k) = trials[k + 1].r - Eigen::Vector3d::Ones();
    EXPECT_NEAR(offsets.col(k).norm(), 0.2, 1e-12);        // radius alpha
    EXPECT_GT(offsets.col(k).cwiseAbs().minCoeff(), 0.0);  // every coefficient moves
  }
  EXPECT_TRUE((offsets.transpose() * offsets).isApprox(0.04 * Eigen::Matrix3d::Identity(), 1e-9));
  // Seeded: the same seed explores the same points, another seed other points.
  const auto again =
      NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), a * r_star + c, linearTrial(a, c));
  EXPECT_EQ(again.history[0].trials[1].r, trials[1].r);
  o.exploration_seed = 2;
  const auto other =
      NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), a * r_star + c, linearTrial(a, c));
  EXPECT_NE(other.history[0].trials[1].r, trials[1].r);
  // The paper's model explores one coefficient at a time.
  o.model = GradientModel::Paper;
  EXPECT_THROW(NewtonRaphsonLearner{o}, Error);
}

TEST(NewtonRaphsonLearnerTest, RotatedExplorationStaysInsideTheBounds) {
  auto o = options(GradientModel::Affine, 1e-9);
  o.exploration = Exploration::Rotated;
  o.alpha = 0.3;
  o.lower = Eigen::Vector3d::Constant(0.7);
  o.upper = Eigen::Vector3d::Constant(1.3);
  const Eigen::Matrix3d a = wellConditioned();
  const auto result =
      NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Constant(1.25), a * Eigen::Vector3d(1.2, 1.1, 1.0),
                                    linearTrial(a, Eigen::Vector3d::Zero()));
  ASSERT_TRUE(result.converged()) << result.message;
  for (const auto& step : result.history)
    for (const auto& t : step.trials) {
      EXPECT_GE(t.r.minCoeff(), 0.7 - 1e-12);
      EXPECT_LE(t.r.maxCoeff(), 1.3 + 1e-12);
    }
}

/// Exact-Jacobian Newton from r0: the errors |p* - p| before each step, until below tol.
std::vector<double> exactNewtonErrors(Eigen::VectorXd r, const Eigen::Vector3d& target, double tol) {
  std::vector<double> errors;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d e = target - nonlinear(r);
    errors.push_back(e.norm());
    if (e.norm() < tol) break;
    r += nonlinearJacobian(r).lu().solve(e);
  }
  return errors;
}

TrialFunction nonlinearTrial() {
  return [](const Eigen::VectorXd& r, const TrialContext&) -> Eigen::VectorXd { return nonlinear(r); };
}

TEST(NewtonRaphsonLearnerTest, AffineModelMatchesNewtonOnANonlinearMap) {
  const double tol = 1e-10;
  const Eigen::Vector3d target = nonlinear(kRoot);
  const auto exact = exactNewtonErrors(Eigen::Vector3d::Ones(), target, tol);
  const int newton_steps = static_cast<int>(exact.size()) - 1;
  ASSERT_GE(newton_steps, 3);

  auto o = options(GradientModel::Affine, tol);
  o.alpha = 1e-7;  // forward differences close to the exact Jacobian
  const auto result = NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), target, nonlinearTrial());
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_LE(result.steps, newton_steps + 1);
  EXPECT_GE(result.steps, newton_steps - 1);
  EXPECT_TRUE(result.r.isApprox(kRoot, 1e-8));
  // Quadratic convergence: once close, the error squares each step.
  int checked = 0;
  for (std::size_t k = 0; k + 1 < result.history.size(); ++k) {
    const double ek = result.history[k].error_norm, ek1 = result.history[k + 1].error_norm;
    if (ek < 0.1 && ek1 > 1e-12) {
      EXPECT_LT(ek1, 5.0 * ek * ek) << "step " << k;
      ++checked;
    }
  }
  EXPECT_GE(checked, 1);

  // With the paper's alpha = 0.05 the difference quotients err by O(alpha): the error still falls
  // by more than 10x per step near the root (linear rate ~ alpha).
  const auto coarse = NewtonRaphsonLearner(options(GradientModel::Affine, tol))
                          .learn(Eigen::Vector3d::Ones(), target, nonlinearTrial());
  ASSERT_TRUE(coarse.converged()) << coarse.message;
  for (std::size_t k = 0; k + 1 < coarse.history.size(); ++k) {
    if (coarse.history[k].error_norm < 0.2) {
      EXPECT_LT(coarse.history[k + 1].error_norm, 0.1 * coarse.history[k].error_norm) << k;
    }
  }
}

TEST(NewtonRaphsonLearnerTest, PaperModelIsAChordMethodThroughTheOrigin) {
  // Mildly nonlinear map p = W r + 0.05 r.^2: the paper model converges, linearly.
  const Eigen::Matrix3d w = wellConditioned();
  const TrialFunction mild = [w](const Eigen::VectorXd& r, const TrialContext&) -> Eigen::VectorXd {
    return w * r + 0.05 * r.cwiseProduct(r);
  };
  const Eigen::VectorXd target = w * kRoot + 0.05 * kRoot.cwiseProduct(kRoot);
  const auto result =
      NewtonRaphsonLearner(options(GradientModel::Paper, 1e-8)).learn(Eigen::Vector3d::Ones(), target, mild);
  ASSERT_TRUE(result.converged()) << result.message;
  EXPECT_TRUE(result.r.isApprox(kRoot, 1e-6));
  EXPECT_EQ(result.trials, result.steps * 3 + 1);  // n trials per step, as in the paper
  // On the strongly nonlinear map its last column (a secant through r = 0) is too wrong: it
  // oscillates where the affine model converges.
  auto o = options(GradientModel::Paper, 1e-8);
  o.max_steps = 20;
  const auto paper =
      NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), nonlinear(kRoot), nonlinearTrial());
  EXPECT_EQ(paper.status, LearningStatus::MaxSteps);
  EXPECT_TRUE(paper.r.allFinite());
}

TEST(NewtonRaphsonLearnerTest, BroydenNeedsFewerTrialsThanReExploring) {
  const double tol = 1e-8;
  const Eigen::Vector3d target = nonlinear(kRoot);
  {
    auto o = options(GradientModel::Affine, tol);
    const auto full = NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), target, nonlinearTrial());
    o.broyden = true;
    const auto broyden = NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), target, nonlinearTrial());
    ASSERT_TRUE(full.converged()) << full.message;
    ASSERT_TRUE(broyden.converged()) << broyden.message;
    EXPECT_LT(broyden.trials, full.trials);
    EXPECT_TRUE(broyden.r.isApprox(kRoot, 1e-6));
    int updates = 0;
    for (const auto& s : broyden.history) updates += s.broyden_update;
    EXPECT_GE(updates, 1);
    EXPECT_EQ(broyden.history[1].trials.front().context.kind, TrialKind::Broyden);
  }
}

TEST(NewtonRaphsonLearnerTest, IllConditionedGradientIsDampedNotNaN) {
  for (double eps : {1e-9, 0.0}) {  // nearly singular, then exactly singular
    Eigen::Matrix2d w;
    w << 1.0, 1.0, 1.0, 1.0 + eps;
    auto o = options(GradientModel::Affine, 1e-6);
    o.max_steps = 3;
    const auto result = NewtonRaphsonLearner(o).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(3.0, 2.0),
                                                      linearTrial(w, Eigen::Vector2d::Zero()));
    ASSERT_FALSE(result.history.empty());
    const auto& first = result.history[0];
    EXPECT_TRUE(first.damped) << eps;
    EXPECT_GT(first.condition, o.max_condition);
    ASSERT_FALSE(first.messages.empty());
    EXPECT_NE(first.messages[0].find("ill-conditioned"), std::string::npos) << first.messages[0];
    EXPECT_TRUE(result.r.allFinite());
    for (const auto& s : result.history) EXPECT_TRUE(s.r.allFinite() && s.p.allFinite());
    // The damped step still reduces the error along the direction the map can move.
    EXPECT_LT(result.history.back().error_norm, first.error_norm);
  }
}

TEST(NewtonRaphsonLearnerTest, ZeroSensitivityStopsWithAMessage) {
  auto o = options(GradientModel::Affine, 1e-6);
  const auto result =
      NewtonRaphsonLearner(o).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(1.0, 1.0),
                                    linearTrial(Eigen::Matrix2d::Zero(), Eigen::Vector2d::Zero()));
  EXPECT_EQ(result.status, LearningStatus::NoSensitivity);
  EXPECT_NE(result.message.find("does not respond"), std::string::npos);
}

TEST(NewtonRaphsonLearnerTest, TrustRegionAndBoundsLimitTheStep) {
  const Eigen::Matrix2d w = Eigen::Matrix2d::Identity();
  auto o = options(GradientModel::Affine, 1e-9);
  o.max_step = 0.25;
  const auto clipped = NewtonRaphsonLearner(o).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(2.0, 1.5),
                                                     linearTrial(w, Eigen::Vector2d::Zero()));
  ASSERT_TRUE(clipped.converged());
  EXPECT_TRUE(clipped.history[0].clipped);
  EXPECT_NEAR(clipped.history[0].delta_r[0], 0.25, 1e-9);
  EXPECT_NEAR(clipped.history[0].delta_r[1], 0.125, 1e-9);  // direction kept
  EXPECT_EQ(clipped.steps, 4);

  o.max_step = 0.0;
  o.lower = Eigen::Vector2d(0.0, 0.0);
  o.upper = Eigen::Vector2d(1.5, 1.5);
  const auto bounded = NewtonRaphsonLearner(o).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(2.0, 1.2),
                                                     linearTrial(w, Eigen::Vector2d::Zero()));
  EXPECT_EQ(bounded.status, LearningStatus::Stalled);
  EXPECT_TRUE(bounded.history[0].bounded);
  EXPECT_DOUBLE_EQ(bounded.r[0], 1.5);
  EXPECT_NEAR(bounded.r[1], 1.2, 1e-9);
}

TEST(NewtonRaphsonLearnerTest, PerturbationNearTheUpperBoundGoesDown) {
  auto o = options(GradientModel::Affine, 1e-9);
  o.upper = Eigen::Vector2d(1.02, 5.0);
  const auto result =
      NewtonRaphsonLearner(o).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(0.5, 1.0),
                                    linearTrial(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero()));
  ASSERT_TRUE(result.converged());
  EXPECT_DOUBLE_EQ(result.history[0].trials[1].r[0], 0.95);
}

TEST(NewtonRaphsonLearnerTest, FailedTrialsAreHandled) {
  const Eigen::Vector3d target = nonlinear(kRoot);
  // The +alpha perturbation of coefficient 1 at the start "falls": retried with -alpha.
  const TrialFunction flaky = [](const Eigen::VectorXd& r, const TrialContext& c) -> Eigen::VectorXd {
    if (c.step == 0 && c.perturbed == 1 && r[1] > 1.0) throw TrialFailed("robot fell");
    return nonlinear(r);
  };
  auto o = options(GradientModel::Affine, 1e-8);
  const auto retried = NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), target, flaky);
  ASSERT_TRUE(retried.converged()) << retried.message;
  const auto& t0 = retried.history[0].trials;
  ASSERT_EQ(t0.size(), 5u);
  EXPECT_TRUE(t0[2].failed);
  EXPECT_EQ(t0[2].failure, "robot fell");
  EXPECT_DOUBLE_EQ(t0[4].r[1], 0.95);

  // A base trial that fails after a step: the step is halved.
  const TrialFunction far = [](const Eigen::VectorXd& r, const TrialContext&) -> Eigen::VectorXd {
    if (r[0] > 1.15) throw TrialFailed("out of reach");
    return Eigen::VectorXd(r);
  };
  auto lin = options(GradientModel::Affine, 1e-9);
  const auto halved =
      NewtonRaphsonLearner(lin).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(1.1, 1.0), far);
  ASSERT_TRUE(halved.converged()) << halved.message;
  const auto backtracked =
      NewtonRaphsonLearner(lin).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(1.2, 1.0), far);
  // 1.2 is out of reach: each step is halved until max_backtracks; then the learner goes back to
  // the last point that ran, explores afresh and steps within a smaller region (max_retreats
  // times) before it stops. It keeps learning after the first failures: it gets closer.
  EXPECT_EQ(backtracked.status, LearningStatus::BaseTrialFailed) << backtracked.message;
  EXPECT_NE(backtracked.message.find("out of reach"), std::string::npos);
  EXPECT_LE(backtracked.r[0], 1.15);  // the last coefficients that worked
  EXPECT_GT(backtracked.r[0], 1.14);
  EXPECT_NE(backtracked.history[1].messages.at(0).find("halving"), std::string::npos);
  int retreats = 0;
  for (const auto& h : backtracked.history)
    for (const auto& m : h.messages) retreats += m.find("exploring afresh") != std::string::npos ? 1 : 0;
  EXPECT_EQ(retreats, lin.max_retreats);
  auto no_retreat = lin;
  no_retreat.max_retreats = 0;
  const auto stopped =
      NewtonRaphsonLearner(no_retreat).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(1.2, 1.0), far);
  EXPECT_LT(stopped.trials, backtracked.trials);  // without retreats it ends at the first dead end

  // A first trial that fails retries halfway toward the fallback (coefficients known to run).
  const TrialFunction start_fails = [](const Eigen::VectorXd& r, const TrialContext&) -> Eigen::VectorXd {
    if (r[0] > 1.3) throw TrialFailed("diverged");
    return Eigen::VectorXd(r);
  };
  auto fb = lin;
  fb.fallback = Eigen::Vector2d::Ones();
  const auto recovered =
      NewtonRaphsonLearner(fb).learn(Eigen::Vector2d(1.6, 1.0), Eigen::Vector2d(1.1, 1.0), start_fails);
  ASSERT_TRUE(recovered.converged()) << recovered.message;
  EXPECT_NE(recovered.history[0].messages.at(0).find("fallback"), std::string::npos);
  EXPECT_NEAR(recovered.r[0], 1.1, 1e-6);

  // Failure at the starting point ends learning cleanly.
  const TrialFunction never = [](const Eigen::VectorXd&, const TrialContext&) -> Eigen::VectorXd {
    throw TrialFailed("fell at once");
  };
  const auto failed = NewtonRaphsonLearner(lin).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(1, 1), never);
  EXPECT_EQ(failed.status, LearningStatus::BaseTrialFailed);
  EXPECT_NE(failed.message.find("fell at once"), std::string::npos);
}

void expectSameHistory(const LearningResult& a, const LearningResult& b) {
  ASSERT_EQ(a.status, b.status);
  ASSERT_EQ(a.trials, b.trials);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t s = 0; s < a.history.size(); ++s) {
    const auto &x = a.history[s], &y = b.history[s];
    EXPECT_TRUE(x.r == y.r && x.p == y.p && x.e == y.e && x.delta_r == y.delta_r) << s;
    EXPECT_TRUE(x.gradient == y.gradient) << s;
    EXPECT_EQ(x.error_norm, y.error_norm);
    EXPECT_EQ(x.messages, y.messages);
    ASSERT_EQ(x.trials.size(), y.trials.size());
    for (std::size_t t = 0; t < x.trials.size(); ++t) {
      EXPECT_EQ(x.trials[t].context.trial, y.trials[t].context.trial);
      EXPECT_TRUE(x.trials[t].r == y.trials[t].r && x.trials[t].p == y.trials[t].p);
      EXPECT_EQ(x.trials[t].failed, y.trials[t].failed);
    }
  }
}

TEST(NewtonRaphsonLearnerTest, ParallelTrialsGiveTheSerialHistory) {
  // Deterministic in (r, trial index), with a failure and thread interleaving.
  const TrialFunction trial = [](const Eigen::VectorXd& r, const TrialContext& c) -> Eigen::VectorXd {
    std::this_thread::yield();
    if (c.trial == 2) throw TrialFailed("seeded fall");
    Eigen::VectorXd p = nonlinear(r);
    p[0] += 1e-6 * std::sin(13.0 * c.trial);
    return p;
  };
  for (bool broyden : {false, true}) {
    auto o = options(GradientModel::Affine, 1e-4);
    o.broyden = broyden;
    std::atomic<int> reports{0};
    const TrialProgress count = [&](const TrialRecord&) { ++reports; };
    const auto serial = NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), nonlinear(kRoot), trial);
    o.jobs = 2;
    const auto parallel =
        NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), nonlinear(kRoot), trial, count);
    ASSERT_TRUE(serial.converged()) << serial.message;
    expectSameHistory(serial, parallel);
    EXPECT_EQ(reports.load(), parallel.trials);
  }
}

TEST(NewtonRaphsonLearnerTest, ScalesWeighIndicesOfDifferentUnits) {
  // Index 0 in metres (tolerance 1 cm), index 1 in radians (tolerance 0.1 rad).
  auto o = options(GradientModel::Affine, 1.0);
  o.error_scales = Eigen::Vector2d(0.01, 0.1);
  const auto result =
      NewtonRaphsonLearner(o).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d(1.005, 1.05),
                                    linearTrial(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero()));
  EXPECT_TRUE(result.converged());
  EXPECT_EQ(result.steps, 0);  // 0.5 cm and 0.05 rad: norm of (0.5, 0.5) < 1
  EXPECT_NEAR(result.error_norm, std::sqrt(0.5), 1e-9);
}

TEST(NewtonRaphsonLearnerTest, RejectsBadInput) {
  LearnerOptions o;
  o.alpha = 0.0;
  EXPECT_THROW(NewtonRaphsonLearner{o}, Error);
  o = LearnerOptions();
  o.jobs = 0;
  EXPECT_THROW(NewtonRaphsonLearner{o}, Error);
  o = LearnerOptions();
  o.error_scales = Eigen::Vector3d(1, 1, 1);
  const auto trial = linearTrial(Eigen::Matrix2d::Identity(), Eigen::Vector2d::Zero());
  EXPECT_THROW(NewtonRaphsonLearner(o).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d::Ones(), trial), Error);
  const TrialFunction wrong = [](const Eigen::VectorXd&, const TrialContext&) -> Eigen::VectorXd {
    return Eigen::VectorXd::Zero(5);
  };
  try {
    NewtonRaphsonLearner(LearnerOptions()).learn(Eigen::Vector2d::Ones(), Eigen::Vector2d::Ones(), wrong);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::Internal);
    EXPECT_NE(std::string(e.what()).find("5 indices"), std::string::npos) << e.what();
  }
}

TEST(BaselineOptimisersTest, ConvergeButNeedMoreTrialsThanNewtonRaphson) {
  const double tol = 1e-3;
  const Eigen::Vector3d target = nonlinear(kRoot);
  BaselineOptions b;
  b.tolerance = tol;
  b.max_trials = 3000;
  const auto descent = finiteDifferenceDescent(Eigen::Vector3d::Ones(), target, nonlinearTrial(), b);
  const auto es = evolutionStrategy(Eigen::Vector3d::Ones(), target, nonlinearTrial(), b);
  ASSERT_TRUE(descent.converged) << descent.message;
  ASSERT_TRUE(es.converged) << es.message;
  EXPECT_TRUE(descent.r.isApprox(kRoot, 1e-2));
  EXPECT_TRUE(es.r.isApprox(kRoot, 1e-2));
  EXPECT_EQ(static_cast<int>(es.best_error.size()), es.trials);
  EXPECT_TRUE(std::is_sorted(es.best_error.rbegin(), es.best_error.rend()));

  auto o = options(GradientModel::Affine, tol);
  o.broyden = true;
  const auto newton = NewtonRaphsonLearner(o).learn(Eigen::Vector3d::Ones(), target, nonlinearTrial());
  ASSERT_TRUE(newton.converged());
  EXPECT_LT(3 * newton.trials, descent.trials);
  EXPECT_LT(10 * newton.trials, es.trials);

  // The evolution strategy's offspring are drawn before evaluation: jobs do not change it.
  b.jobs = 2;
  const auto es2 = evolutionStrategy(Eigen::Vector3d::Ones(), target, nonlinearTrial(), b);
  EXPECT_EQ(es2.trials, es.trials);
  EXPECT_TRUE(es2.r == es.r);
  b.max_trials = 10;
  EXPECT_FALSE(evolutionStrategy(Eigen::Vector3d::Ones(), target, nonlinearTrial(), b).converged);
}

// Newton's method on atan(r) = 0 from r = 1.5 overshoots further every step (a classic).
// Rejecting steps that raise the error and halving them makes it converge.
TEST(NewtonRaphsonLearnerTest, BacktrackingRejectsStepsThatRaiseTheError) {
  const TrialFunction atan1 = [](const Eigen::VectorXd& r, const TrialContext&) -> Eigen::VectorXd {
    return Eigen::VectorXd::Constant(1, std::atan(r[0]));
  };
  LearnerOptions o = options(GradientModel::Affine, 1e-6);
  o.alpha = 1e-4;
  o.max_steps = 12;
  const auto plain =
      NewtonRaphsonLearner(o).learn(Eigen::VectorXd::Constant(1, 1.5), Eigen::VectorXd::Zero(1), atan1);
  EXPECT_NE(plain.status, LearningStatus::Converged);  // diverged until atan is flat
  EXPECT_GT(std::abs(plain.r[0]), 10.0);
  for (bool broyden : {false, true}) {
    o.backtrack_on_increase = true;
    o.broyden = broyden;
    const auto safe =
        NewtonRaphsonLearner(o).learn(Eigen::VectorXd::Constant(1, 1.5), Eigen::VectorXd::Zero(1), atan1);
    EXPECT_EQ(safe.status, LearningStatus::Converged) << safe.message;
    EXPECT_NEAR(safe.r[0], 0.0, 1e-5);
    // Every accepted step lowered the error.
    for (std::size_t k = 1; k < safe.history.size(); ++k)
      EXPECT_LT(safe.history[k].error_norm, safe.history[k - 1].error_norm);
    EXPECT_NE(safe.history.front().messages.back().find("step rejected"), std::string::npos);
  }
}

// Step 0 on atan from 1.5 overshoots to -1.69 (the error rises). With return_to_best the learner
// goes back to 1.5, explores there again and steps within half the rejected step; without it, it
// explores at -1.69 and diverges (BacktrackingRejectsStepsThatRaiseTheError).
TEST(NewtonRaphsonLearnerTest, ReturnToBestExploresAgainWhereTheWorseStepLeft) {
  const TrialFunction atan1 = [](const Eigen::VectorXd& r, const TrialContext&) -> Eigen::VectorXd {
    return Eigen::VectorXd::Constant(1, std::atan(r[0]));
  };
  LearnerOptions o = options(GradientModel::Affine, 1e-6);
  o.alpha = 1e-4;
  o.max_steps = 12;
  o.broyden = true;
  const auto plain =
      NewtonRaphsonLearner(o).learn(Eigen::VectorXd::Constant(1, 1.5), Eigen::VectorXd::Zero(1), atan1);
  EXPECT_NE(plain.status, LearningStatus::Converged);
  o.return_to_best = true;
  const auto back =
      NewtonRaphsonLearner(o).learn(Eigen::VectorXd::Constant(1, 1.5), Eigen::VectorXd::Zero(1), atan1);
  ASSERT_EQ(back.status, LearningStatus::Converged) << back.message;
  EXPECT_NEAR(back.r[0], 0.0, 1e-5);
  ASSERT_GE(back.history.size(), 3u);
  const auto& returned = back.history[1];
  EXPECT_DOUBLE_EQ(returned.r[0], 1.5);           // the point step 0 left
  EXPECT_LT(returned.trials.front().r[0], -1.0);  // the rejected trial
  EXPECT_EQ(returned.trials[1].context.kind, TrialKind::Perturbation);
  EXPECT_NEAR(returned.trials[1].r[0], 1.5 + o.alpha, 1e-12);  // explored at 1.5 again
  EXPECT_LE(std::abs(returned.delta_r[0]), 0.5 * std::abs(back.history[0].delta_r[0]) + 1e-12);
  for (std::size_t k = 1; k < back.history.size(); ++k)
    EXPECT_LE(back.history[k].error_norm, back.history[k - 1].error_norm);
}

// A flat direction (singular value 0.01) sets the direction of a scaled-down Gauss-Newton step
// (1, 100) -> (0.0025, 0.25); damping it into the trust region moves the index that responds.
TEST(NewtonRaphsonLearnerTest, TrustDampingFitsTheStepIntoTheRegionByDamping) {
  Eigen::Matrix2d w;
  w << 1.0, 0.0, 0.0, 0.01;
  auto o = options(GradientModel::Affine, 1e-9);
  o.max_step = 0.25;
  o.max_steps = 1;
  const Eigen::Vector2d target(1.0, 1.01);  // e = (1, 1) at r = (0, 1)
  const auto trial = linearTrial(w, Eigen::Vector2d::Zero());
  const Eigen::Vector2d r0(0.0, 1.0);
  const auto scaled = NewtonRaphsonLearner(o).learn(r0, target, trial);
  o.trust_damping = true;
  const auto damped = NewtonRaphsonLearner(o).learn(r0, target, trial);
  ASSERT_EQ(damped.history.size(), 2u);
  const auto& first = damped.history[0];
  EXPECT_TRUE(first.damped);
  EXPECT_NEAR(first.delta_r.cwiseAbs().maxCoeff(), 0.25, 1e-6);
  EXPECT_NEAR(first.delta_r[0], 0.25, 1e-6);  // lambda = 3: (1 / (1 + 3), 0.01 / 3.0001)
  EXPECT_NEAR(first.delta_r[1], 0.01 / 3.0001, 1e-5);
  EXPECT_NEAR(scaled.history[0].delta_r[1], 0.25, 1e-9);
  EXPECT_LT(damped.history[1].error_norm, scaled.history[1].error_norm);
}

}  // namespace
}  // namespace mloco::core
