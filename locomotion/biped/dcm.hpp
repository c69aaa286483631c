#pragma once
// The linear inverted pendulum in terms of its divergent component of motion (DCM, the capture
// point) xi = c + c_dot / omega, omega = sqrt(g / z_c): xi_dot = omega (xi - p) with p the centre of
// pressure. With the CoP held at a support point p over a phase of length T, xi(t) = p + (xi(0) - p)
// e^{omega t}, so the DCM at the end of each phase follows from the footholds backwards
// (Englsberger et al., "three-dimensional bipedal walking control based on DCM", 2015).
#include <Eigen/Core>
#include <vector>

namespace mloco::locomotion::biped {

/// The DCM at the end of the first of `supports` (the CoP point of each coming phase, the last one
/// the terminal point where the robot comes to rest), each phase decaying by `b` = e^{-omega T}.
Eigen::Vector2d endOfPhaseDcm(const std::vector<Eigen::Vector2d>& supports, double b);

/// The DCM reference `left` [s] before the end of a phase on support `p` that ends at `xi_end`.
Eigen::Vector2d dcmBefore(const Eigen::Vector2d& p, const Eigen::Vector2d& xi_end, double omega, double left);

/// Where the DCM will be at the phase end if the CoP stays at `cop` from now (`left` [s] to go).
Eigen::Vector2d predictDcm(const Eigen::Vector2d& xi, const Eigen::Vector2d& cop, double omega, double left);

}  // namespace mloco::locomotion::biped
