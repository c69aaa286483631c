#pragma once
// Reference optimisers on the learner's trial interface, to compare how many trials the
// Newton-Raphson coordinator learning saves: finite-difference gradient descent and a
// (mu/mu, lambda) evolution strategy with self-adapted step size.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/newton_raphson_learner.hpp"

namespace mloco::core {

struct BaselineOptions {
  double tolerance = 1.0;        ///< converged when |e_i / scale_i| has norm below this
  Eigen::VectorXd error_scales;  ///< per performance index; empty = all 1
  int max_trials = 1000;         ///< trial budget
  int jobs = 1;                  ///< worker threads for independent trials
  // Finite-difference descent on f(r) = 0.5 |scaled error|^2.
  double alpha = 0.05;        ///< forward-difference step
  double initial_rate = 1.0;  ///< first step length factor; halved on failure, doubled on success
  // Evolution strategy.
  int mu = 3;
  int lambda = 12;
  double sigma = 0.1;  ///< initial mutation strength
  std::uint64_t seed = 1;
};

struct BaselineResult {
  bool converged = false;
  int trials = 0;
  Eigen::VectorXd r;               ///< best coefficients found
  double error_norm = 0.0;         ///< their scaled error norm
  std::vector<double> best_error;  ///< best scaled error norm after each trial
  std::string message;
};

/// Gradient descent with forward-difference gradients (n trials each) and a backtracking step.
/// Failed trials count as infinitely bad. Throws InputError for invalid options.
BaselineResult finiteDifferenceDescent(const Eigen::VectorXd& r0, const Eigen::VectorXd& target,
                                       const TrialFunction& trial, const BaselineOptions& options);

/// (mu/mu, lambda)-ES: lambda offspring per generation around the mean, each with its own
/// log-normally mutated step size; the mean and step size are the averages of the mu best.
/// Deterministic for a given seed, whatever jobs is.
BaselineResult evolutionStrategy(const Eigen::VectorXd& r0, const Eigen::VectorXd& target,
                                 const TrialFunction& trial, const BaselineOptions& options);

}  // namespace mloco::core
