#include "locomotion/biped/biped_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/check.hpp"
#include "core/cubic_spline.hpp"
#include "core/errors.hpp"
#include "locomotion/biped/dcm.hpp"
#include "locomotion/walking/fall_detector.hpp"

namespace mloco::locomotion::biped {
namespace {

using robots::JointRole;
using robots::Side;

// Actuators of the hierarchical controller: task coordinates, not joints.
constexpr int kPosture = 0;           ///< blend from the handed-over to the walking posture
constexpr int kProgress[2] = {1, 3};  ///< swing progress along the step, 0..1, per side
constexpr int kLift[2] = {2, 4};      ///< swing sole height above the ground [m], per side
constexpr int kActuators = 5;
const char* const kSwing[2] = {"swing_left", "swing_right"};
const char* const kLeg[2] = {"left_leg", "right_leg"};

constexpr double kAdjustFilter = 0.03;  ///< [s] time constant of the step adjustment
constexpr double kOffsetFilter = 0.05;  ///< [s] of the measured COM-root offset
constexpr double kRateFilter = 0.02;    ///< [s] of the desired joint rates
constexpr double kWeightFilter = 0.5;   ///< [s] of the weight measured by the soles
constexpr double kJumpFilter = 0.05;    ///< [s] over which a replanned reference DCM blends in
constexpr double kLand = 0.9;           ///< of the swing phase at which the sole arrives
constexpr double kPress = 0.004;        ///< [m] it then presses below the ground
constexpr double kShareFilter = 0.03;   ///< [s] of the load hand-over between the soles
constexpr double kFootMargin = 0.7;     ///< of the foot's half length and width the CoP may use
constexpr double kGroundFilter = 0.2;   ///< [s] of the pelvis's ground height (the soles' mean)
constexpr double kMaxGrade = 0.2;       ///< largest ground grade estimated from two footholds
constexpr double kGradeBase = 0.04;     ///< [m] least fore-aft foothold spacing to estimate it from
constexpr double kSoleDeadband = 0.03;  ///< grade from a sole's pitch below which it counts as level

Side sideOf(int index) {
  return index == 0 ? Side::Left : Side::Right;
}

/// A smooth 0 -> 1 over [0, T] with zero end slopes.
core::CubicSpline rise(double T, const std::string& source) {
  return core::CubicSpline::clamped({0.0, 0.5 * T, T}, {0.0, 0.5, 1.0}, 0.0, 0.0, source);
}

Eigen::Vector2d clampNorm(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector2d(v * (limit / n)) : v;
}

double yawOf(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.rotation();
  return std::atan2(R(1, 0), R(0, 0));
}

/// The fast stroke's travel after `tau` of a stroke of `travel`: constant acceleration up to `rate`
/// (the reaction stays below the soles' friction torque), then a stop within `brake` (the arms'
/// momentum goes into the body); `travel` once it is over.
double fastStroke(double tau, double travel, double rate, double brake) {
  const double braking = 0.5 * rate * brake, speeding = std::max(travel - braking, 1e-3);
  const double ta = 2.0 * speeding / rate;
  if (tau < ta) return 0.5 * rate * tau * tau / ta;
  if (tau < ta + brake) {
    const double u = tau - ta;
    return std::min(travel, speeding + rate * u - 0.5 * rate * u * u / brake);
  }
  return travel;
}

}  // namespace

BipedController::BipedController(WalkGoal goal, BipedParams params)
    : ModeController("biped"), goal_(goal), params_(params) {}

void BipedController::checkParams() const {
  const auto bad = [](const char* field, const std::string& why) {
    throw core::InputError("<biped params>", std::string("biped.") + field, why);
  };
  if (!(params_.ramp_time > 0.0)) bad("ramp_time", "must be positive");
  if (!(params_.step_time > 0.0)) bad("step_time", "must be positive");
  if (!(params_.leg_extension > 0.5 && params_.leg_extension <= 0.99))
    bad("leg_extension", "must be in (0.5, 0.99]");
  if (!(params_.lift_height > 0.0 && params_.lift_height < 0.5 * geo_.legLength()))
    bad("lift_height", "must be positive and below half the leg length");
  if (!(params_.max_step_length > 0.0 && params_.max_step_length < geo_.legLength()))
    bad("max_step_length", "must be positive and shorter than the leg");
  if (!(params_.freeze_fraction > 0.0 && params_.freeze_fraction <= 1.0))
    bad("freeze_fraction", "must be in (0, 1]");
  if (!(params_.speed > 0.0)) bad("speed", "must be positive");
  if (!(goal_.speed >= 0.0) || !std::isfinite(goal_.speed))
    throw core::InputError("", "speed", "must be finite and >= 0");
  const double fastest = params_.max_step_length / params_.step_time;
  if (goal_.speed > fastest) {
    char why[96];
    std::snprintf(why, sizeof why, "the biped walks at most %.2f m/s (max_step_length / step_time)", fastest);
    throw core::InputError("", "speed", why);
  }
}

void BipedController::onConfigure(const ModeContext& context) {
  model_ = context.model;
  dt_ = context.dt;
  geo_ = BipedGeometry::fromModel(*model_);
  checkParams();
  const LegGeometry& l = geo_.legs[0];
  const double reach = params_.leg_extension * geo_.legLength();
  pelvis_height_ = -l.sole.z() + reach - l.hip.z();
  // The COM of the walking posture: each ankle straight below its hip.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model_->dof());
  for (const auto& leg : geo_.legs) writeLeg(leg.joints, solveLeg(leg, {0.0, 0.0, -reach}), q);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = pelvis_height_;
  z_c_ = model_->centreOfMass(model_->linkPoses(X, q)).z();
  omega_ = std::sqrt(context.world->gravity / z_c_);
  decay_ = std::exp(-omega_ * params_.step_time);
  width_ = geo_.legs[0].hip.y() - geo_.legs[1].hip.y();
  min_width_ = std::max(geo_.legs[0].foot_width, geo_.legs[1].foot_width) + params_.foot_gap;
  if (!(width_ > 0.0)) throw core::InputError("", "biped", "the left hip is not left of the right hip");
  if (params_.step_width > 0.0) {
    if (params_.step_width < min_width_ - 1e-9 || params_.step_width > 2.0 * width_)
      throw core::InputError("<biped params>", "biped.step_width",
                             "must be 0 or between the foot width + foot_gap (" + std::to_string(min_width_) +
                                 " m) and twice the hip spacing");
    width_ = params_.step_width;
  }
  buildBehaviours();
}

void BipedController::buildBehaviours() {
  hc_ = std::make_unique<core::HierarchicalController>(Eigen::VectorXd::Zero(kActuators));
  const double ramp = params_.ramp_time, T = params_.step_time;
  auto posture = std::make_unique<core::BehaviourController>("posture");
  posture->addPrimitive(kPosture, rise(ramp, "biped posture"));
  hc_->addCoordinator("stand_up", ramp).drive(std::move(posture));
  for (int side = 0; side < 2; ++side) {
    auto leg = std::make_unique<core::BehaviourController>(kLeg[side]);
    // The sole arrives at kLand of the phase and then presses lightly into the ground, so it is
    // loaded when the next phase hands it the body.
    const std::vector<double> knots{0.0, 0.5 * kLand * T, kLand * T, T};
    leg->addPrimitive(kProgress[side], core::CubicSpline::clamped(knots, {0.0, 0.5, 1.0, 1.0}, 0.0, 0.0,
                                                                  "biped swing progress"));
    leg->addPrimitive(kLift[side], core::CubicSpline::clamped(knots, {0.0, params_.lift_height, 0.0, -kPress},
                                                              0.0, 0.0, "biped swing lift"));
    hc_->addCoordinator(kSwing[side], T).drive(std::move(leg));
  }
}

Precondition BipedController::onCanActivate(const RobotState& state) const {
  // Standing: trunk near upright, no hook holding, both soles the lowest points of the legs.
  if (walking::FallDetector::tilt(state) > params_.fall_tilt)
    return Precondition::no("the trunk is not upright");
  for (Side side : {Side::Left, Side::Right}) {
    if (state.hook(side).holding())
      return Precondition::no(std::string("the ") + robots::sideName(side) + " hook holds a branch");
    const EndEffectorState* sole = state.endEffector(robots::EndEffectorKind::Sole, side);
    if (!sole) return Precondition::no("the robot has no soles");
    if (sole->X_WE.translation().z() > state.com.z() - 0.8 * z_c_)
      return Precondition::no(std::string("the ") + robots::sideName(side) + " sole is not under the body");
  }
  return Precondition::yes();
}

void BipedController::onActivate(const RobotState& s, const Handover& handover) {
  from_ = handover;
  for (int side = 0; side < 2; ++side) {
    const auto& X = s.endEffector(robots::EndEffectorKind::Sole, sideOf(side))->X_WE;
    feet_[side] = X.translation().head<2>();
    foot_z_[side] = X.translation().z();
  }
  ground_ = 0.5 * (foot_z_[0] + foot_z_[1]);
  grade_ = 0.0;
  swing_z_ = ground_;
  foot_pitch_ = {0.0, 0.0};
  swing_pitch_ = 0.0;
  start_height_ = s.X_WBase.translation().z();
  com_start_ = s.com.head<2>();
  x_ref_ = x_cmd_ = xi_ref_ = com_start_;
  com_offset_ = (s.com - s.X_WBase.translation()).head<2>();
  cop_des_ = com_start_;
  xi_jump_.setZero();
  replanned_ = false;
  weight_ = 0.0;
  for (const auto& e : s.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole) weight_ += e.contact.normal_force;
  share_ = 0.5;
  landed_at_ = {-1.0, -1.0};
  yaw_ = yawOf(s.X_WBase);
  has_end_ = goal_.has_target || goal_.distance > 0.0;
  next_via_ = 0;
  goal_point_ = goal_.has_target
                    ? goal_.target
                    : Eigen::Vector2d(com_start_ + goal_.distance * Eigen::Vector2d(std::cos(goal_.heading),
                                                                                    std::sin(goal_.heading)));
  phase_ = Phase::StandUp;
  phase_start_ = s.t;
  stance_ = -1;
  step_.setZero();
  stopping_ = false;
  turn_done_ = false;
  arm_raise_ = arm_yaw_off_ = 0.0;
  stroke_rate_ = stroke_gain_ = 0.0;
  stats_ = WalkStats{};
  ik_start_.resize(0);
  q_prev_ = from_.q_des;
  qd_filt_ = Eigen::VectorXd::Zero(from_.q_des.size());
  hc_->startCoordinator("stand_up", s.t);
}

ModeResult BipedController::fallCheck(const RobotState& s) {
  const double tilt = walking::FallDetector::tilt(s);
  stats_.max_tilt = std::max(stats_.max_tilt, tilt);
  if (tilt > params_.fall_tilt)
    return ModeResult::failed(FailureReason::Fell,
                              "the trunk tilted " + std::to_string(tilt) + " rad from upright");
  if (s.com.z() - ground_ < params_.fall_height * z_c_)
    return ModeResult::failed(
        FailureReason::Fell,
        "the COM dropped to " + std::to_string(s.com.z() - ground_) + " m above the ground");
  return ModeResult::running();
}

Eigen::Vector2d BipedController::toBody(const Eigen::Vector2d& v) const {
  return Eigen::Rotation2Dd(-yaw_) * v;
}

Eigen::Vector2d BipedController::toWorld(const Eigen::Vector2d& v) const {
  return Eigen::Rotation2Dd(yaw_) * v;
}

Eigen::Vector2d BipedController::desiredStep(const RobotState& s) const {
  const double T = params_.step_time;
  const double speed = goal_.speed > 0.0 ? goal_.speed : params_.speed;
  Eigen::Vector2d world{std::cos(goal_.heading), std::sin(goal_.heading)};
  double length = speed * T;
  if (has_end_ && next_via_ < goal_.via.size()) {  // on the way to a via point: no slowing down
    world = (goal_.via[next_via_] - s.com.head<2>()).normalized();
  } else if (has_end_) {
    const Eigen::Vector2d to_goal = goal_point_ - s.com.head<2>();
    if (stopping_ || to_goal.norm() < params_.goal_tolerance) return Eigen::Vector2d::Zero();
    world = to_goal.normalized();
    // Slowing down over the last steps: half the way left, plus half the tolerance so that the
    // last steps stay longer than the body's lag behind its plan (steps land short of their
    // targets), which stalled the walk a few centimetres short of the goal.
    length = std::min(length, 0.5 * (to_goal.norm() + params_.goal_tolerance));
  }
  Eigen::Vector2d b = toBody(world * length);
  const double scale = std::min({1.0, params_.max_step_length / std::max(std::abs(b.x()), 1e-9),
                                 params_.max_side_step / std::max(std::abs(b.y()), 1e-9)});
  return b * scale;
}

Eigen::Vector2d BipedController::foothold(int side, const Eigen::Vector2d& stance,
                                          const Eigen::Vector2d& step) const {
  const double sign = side == 0 ? 1.0 : -1.0;
  double y = sign * width_ + step.y();
  y = sign * std::clamp(sign * y, min_width_, width_ + 2.0 * params_.max_side_step);
  return stance + toWorld({step.x(), y});
}

void BipedController::planStep(const RobotState& s) {
  const Eigen::Vector2d want = desiredStep(s);
  if (has_end_ && (goal_point_ - s.com.head<2>()).norm() < params_.goal_tolerance) stopping_ = true;
  step_ += clampNorm(want - step_, params_.max_step_change);
  if (step_.norm() < 1e-3) step_.setZero();
}

void BipedController::beginPhase(double t, const RobotState& s) {
  yaw_ = yawOf(s.X_WBase);
  const bool was_swing = phase_ == Phase::Walk && stance_ >= 0;
  if (was_swing) {
    feet_[1 - stance_] = swing_target_;
    landed_at_[1 - stance_] = t;
    foot_pitch_[1 - stance_] = swing_pitch_;
    touchDown(1 - stance_, s);
  }
  const bool standing_up = phase_ == Phase::StandUp;
  const bool closed = was_swing && step_.isZero();
  while (next_via_ < goal_.via.size() && (goal_.via[next_via_] - s.com.head<2>()).norm() < goal_.via_radius)
    ++next_via_;
  planStep(s);
  // Already at the goal when it stands up (a leg of a few centimetres): no step at all. (A turn at
  // the goal still steps first: the turn's strokes were measured from the walking stance.)
  const bool there = standing_up && has_end_ && stopping_ && !std::isfinite(goal_.final_heading);
  phase_start_ = t;
  if ((closed || there) && step_.isZero()) {
    settle();
  } else {
    startSupport(t);
    planFootholds();
  }
  xi_end_ = endOfPhaseDcm(plan_, decay_);
  replanned_ = true;
}

void BipedController::touchDown(int side, const RobotState& s) {
  // The ground is where the sole stopped (sensed, not mapped). Its grade along the heading comes
  // from two footholds' heights over their planned fore-aft spacing and, weighted by `sole_grade`,
  // from the pitch the loaded sole settled to (toe up = uphill), with a small deadband.
  const Eigen::Isometry3d& X = s.endEffector(robots::EndEffectorKind::Sole, sideOf(side))->X_WE;
  foot_z_[side] = X.translation().z();
  double from_feet = grade_;
  const double dx = toBody(feet_[side] - feet_[1 - side]).x();
  if (std::abs(dx) >= kGradeBase)
    from_feet = std::clamp((foot_z_[side] - foot_z_[1 - side]) / dx, -kMaxGrade, kMaxGrade);
  const Eigen::Matrix3d rel =
      Eigen::AngleAxisd(-yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X.rotation();
  double from_sole = std::clamp(std::tan(-std::atan2(-rel(2, 0), rel(2, 2))), -kMaxGrade, kMaxGrade);
  if (std::abs(from_sole) < kSoleDeadband) from_sole = 0.0;
  // Uphill only: there the soles land short of their footholds and the heights under-read the
  // grade; downhill the heights alone walked down (the sole's pitch ran away at the foot).
  const double w = from_sole > 0.0 ? params_.sole_grade : 0.0;
  grade_ = w * from_sole + (1.0 - w) * from_feet;
}

void BipedController::settle() {
  // Feet side by side and nowhere to go: come to rest over their middle.
  phase_ = Phase::Settle;
  stance_ = -1;
  plan_ = {0.5 * (feet_[0] + feet_[1])};
}

double BipedController::headingError(const RobotState& s) const {
  return std::remainder(goal_.final_heading - yawOf(s.X_WBase), 2.0 * M_PI);
}

bool BipedController::turnNeeded(const RobotState& s) const {
  return std::isfinite(goal_.final_heading) && !turn_done_ &&
         std::abs(headingError(s)) > params_.heading_tolerance;
}

void BipedController::startTurnStage(TurnStage stage, double t) {
  turn_stage_ = stage;
  stage_start_ = t;
  if (stage == TurnStage::Fast) ++stats_.turn_strokes;
}

void BipedController::nextStroke(double t, const RobotState& s) {
  // At the end of a stroke: done, a fast stroke the way the heading asks, or first the slow way back.
  // A turn that overshot ends too: strokes both ways, without the slow return between them, rock
  // the body (it fell in trials) instead of settling the heading.
  const double err = headingError(s);
  const bool overshot = stats_.turn_strokes > 0 && err * stroke_dir_ < 0.0;
  if (std::abs(err) <= params_.heading_tolerance || overshot) {
    startTurnStage(TurnStage::Lower, t);
    return;
  }
  const double dir = err > 0.0 ? 1.0 : -1.0;
  if (arm_end_ != -dir) {
    startTurnStage(TurnStage::Return, t);
    return;
  }
  // The turn a stroke makes grows with its rate squared (the arms' kinetic energy against the soles'
  // friction); from the last stroke's turn, the next one's rate aims at the heading left.
  const double v_max = params_.turn_arm_rate;
  if (stats_.turn_strokes > 0) {
    const double gained = dir * std::remainder(yawOf(s.X_WBase) - stroke_yaw_, 2.0 * M_PI);
    stroke_gain_ = std::max(gained, 0.02) / (stroke_rate_ * stroke_rate_);
  }
  stroke_rate_ =
      stroke_gain_ > 0.0 ? std::clamp(std::sqrt(std::abs(err) / stroke_gain_), 0.4 * v_max, v_max) : v_max;
  stroke_dir_ = dir;
  stroke_yaw_ = yawOf(s.X_WBase);
  startTurnStage(TurnStage::Fast, t);
}

void BipedController::turn(double t, const RobotState& s) {
  // The soles slide while the body turns: their middle is re-sensed (the legs never pull the body
  // back to where it stood) and they are held step_width apart across the measured heading.
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();
  for (int side = 0; side < 2; ++side)
    mid += 0.5 * s.endEffector(robots::EndEffectorKind::Sole, sideOf(side))->X_WE.translation().head<2>();
  for (int side = 0; side < 2; ++side) feet_[side] = mid + toWorld({0.0, (side == 0 ? 0.5 : -0.5) * width_});
  plan_ = {mid};
  const auto smooth = [](double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
  };
  const double A = params_.turn_stroke, tau = t - stage_start_;
  switch (turn_stage_) {
    case TurnStage::Raise:
      arm_raise_ = smooth(tau / params_.ramp_time);
      arm_yaw_off_ = arm_raise_ * arm_end_ * A;
      if (tau >= params_.ramp_time) nextStroke(t, s);
      break;
    case TurnStage::Fast: {
      const double x = fastStroke(tau, 2.0 * A, stroke_rate_, params_.turn_brake_time);
      arm_yaw_off_ = -stroke_dir_ * A + stroke_dir_ * x;
      if (x >= 2.0 * A) {
        arm_end_ = stroke_dir_;
        startTurnStage(TurnStage::Hold, t);
      }
      break;
    }
    case TurnStage::Hold:
      if (tau >= params_.turn_hold_time) nextStroke(t, s);
      break;
    case TurnStage::Return:
      arm_yaw_off_ = arm_end_ * A * std::cos(M_PI * std::min(1.0, tau / params_.turn_return_time));
      if (tau >= params_.turn_return_time) {
        arm_end_ = -arm_end_;
        nextStroke(t, s);
      }
      break;
    case TurnStage::Lower:
      arm_raise_ = 1.0 - smooth(tau / params_.ramp_time);
      arm_yaw_off_ = arm_raise_ * arm_end_ * A;
      if (tau >= params_.ramp_time) {
        turn_done_ = true;
        stats_.turn_ended = t;
        settle();
        phase_start_ = t;
      }
      break;
  }
}

void BipedController::startSupport(double t) {
  if (phase_ == Phase::StandUp) {  // shift onto the first stance foot over one phase
    phase_ = Phase::Walk;
    stance_ = -1;
    last_stance_ = step_.y() < 0.0 ? 0 : 1;  // step first with the foot on the side of travel
    plan_ = {0.5 * (feet_[0] + feet_[1]), feet_[last_stance_]};
    return;
  }
  phase_ = Phase::Walk;
  stance_ = stance_ < 0 ? last_stance_ : 1 - stance_;
  last_stance_ = stance_;
  plan_ = {feet_[stance_]};
  ++stats_.steps;
  if (stats_.walking_since < 0.0) stats_.walking_since = t;
  hc_->startCoordinator(kSwing[1 - stance_], t);
}

void BipedController::planFootholds() {
  // The coming footholds, alternating, with the step vector held; a zero step closes the feet.
  int side = stance_ < 0 ? 1 - last_stance_ : 1 - stance_;
  for (int k = 0; k < 3; ++k) {
    plan_.push_back(foothold(side, plan_.back(), step_));
    if (k == 0 && stance_ >= 0) {
      swing_nominal_ = swing_target_ = plan_.back();
      swing_z_ = foot_z_[stance_] + grade_ * toBody(swing_target_ - feet_[stance_]).x();
      swing_pitch_ = -std::atan(grade_);  // the sole lands parallel to the ground (toe up uphill)
    }
    if (step_.isZero()) {
      plan_.push_back(0.5 * (plan_[plan_.size() - 1] + plan_[plan_.size() - 2]));
      break;
    }
    side = 1 - side;
  }
  adjust_.setZero();
}

Eigen::Vector2d BipedController::measuredCop(const RobotState& s) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double force = 0.0;
  for (const auto& e : s.end_effectors) {
    if (e.effector->kind != robots::EndEffectorKind::Sole || !e.contact.in_contact) continue;
    sum += e.contact.normal_force * e.contact.cop.head<2>();
    force += e.contact.normal_force;
  }
  return force > 0.0 ? Eigen::Vector2d(sum / force) : plan_.front();
}

void BipedController::adjustSwing(double left, const RobotState& s, const Eigen::Vector2d& xi) {
  const Eigen::Vector2d predicted = predictDcm(xi, measuredCop(s), omega_, left);
  Eigen::Vector2d raw = params_.step_gain * (predicted - xi_end_);
  raw = raw.cwiseMax(-params_.max_step_adjust).cwiseMin(params_.max_step_adjust);
  adjust_ += std::min(1.0, dt_ / kAdjustFilter) * (raw - adjust_);
  // Keep the soles apart: the swing foot stays on its side of the stance foot.
  Eigen::Vector2d rel = toBody(swing_nominal_ + adjust_ - feet_[stance_]);
  const double sign = stance_ == 0 ? -1.0 : 1.0;  // the swing foot's side
  rel.y() = sign * std::max(sign * rel.y(), min_width_);
  swing_target_ = feet_[stance_] + toWorld(rel);
}

void BipedController::balance(const ControlInput& in, const RobotState& s) {
  const double T = params_.step_time;
  const double elapsed = in.t - phase_start_;
  const double left = std::max(0.0, T - elapsed);
  const Eigen::Vector2d planned = phase_ == Phase::Settle || phase_ == Phase::Turn
                                      ? plan_.front()
                                      : dcmBefore(plan_.front(), xi_end_, omega_, left);
  // A phase that starts on an adjusted foothold moves the reference DCM; it blends over smoothly.
  if (replanned_) xi_jump_ = xi_ref_ - planned;
  replanned_ = false;
  xi_jump_ *= 1.0 - std::min(1.0, in.dt / kJumpFilter);
  xi_ref_ = planned + xi_jump_;
  x_ref_ += in.dt * omega_ * (xi_ref_ - x_ref_);
  const Eigen::Vector2d xi = s.com.head<2>() + s.com_velocity.head<2>() / omega_;
  const Eigen::Vector2d err = xi - xi_ref_;
  stats_.max_dcm_error = std::max(stats_.max_dcm_error, err.norm());
  const double foot = std::min(geo_.legs[0].foot_length, geo_.legs[0].foot_width);
  // Ankle strategy: the COM command moves against the DCM error.
  x_cmd_ = x_ref_ + clampNorm(-params_.ankle_gain * err, 0.25 * foot);
  // The CoP that returns the DCM to its reference (xi_dot = omega (xi - p)), within the support.
  cop_des_ = plan_.front() + (1.0 + params_.cop_gain / omega_) * err;
  if (phase_ == Phase::Walk && stance_ >= 0 && elapsed < params_.freeze_fraction * T)
    adjustSwing(left, s, xi);
}

Eigen::Vector2d BipedController::clampToFoot(int side, const Eigen::Vector2d& p) const {
  const LegGeometry& leg = geo_.legs[side];
  Eigen::Vector2d rel = toBody(p - feet_[side]);
  const double half_l = 0.5 * leg.foot_length * kFootMargin, half_w = 0.5 * leg.foot_width * kFootMargin;
  rel.x() = std::clamp(rel.x(), leg.foot_centre_x - half_l, leg.foot_centre_x + half_l);
  rel.y() = std::clamp(rel.y(), -half_w, half_w);
  return feet_[side] + toWorld(rel);
}

void BipedController::legTorques(int side, const std::vector<Eigen::Isometry3d>& X,
                                 const Eigen::Vector2d& cop, const Eigen::Vector3d& force,
                                 ControlOutput& out) const {
  // Static torques that carry the ground force at `cop` through the leg to the body.
  const Eigen::Vector3d p(cop.x(), cop.y(), foot_z_[side]);
  const LegJoints& j = geo_.legs[side].joints;
  for (int q : {j.hip_roll, j.hip_pitch, j.knee, j.ankle_pitch, j.ankle_roll}) {
    const robots::Joint& joint = model_->joints()[model_->movableJoints()[q]];
    const Eigen::Isometry3d& L = X[joint.child_link];
    const Eigen::Vector3d axis = L.rotation() * joint.axis;
    out.tau_ff[q] = -axis.dot((p - L.translation()).cross(force));
  }
}

void BipedController::supportTorques(const RobotState& s, ControlOutput& out) {
  // The weight from the soles' load, filtered slowly (no feedback from bounces into the torques).
  double normal = 0.0;
  for (int side = 0; side < 2; ++side)
    normal += s.endEffector(robots::EndEffectorKind::Sole, sideOf(side))->contact.normal_force;
  weight_ += std::min(1.0, dt_ / kWeightFilter) * (normal - weight_);
  const bool single = phase_ == Phase::Walk && stance_ >= 0;
  if (phase_ == Phase::StandUp) cop_des_ = x_cmd_;  // static: the CoP under the COM
  // The plan shares the load: the stance sole alone, or both by where the CoP lies between them,
  // handed from sole to sole smoothly.
  const Eigen::Vector2d mid = 0.5 * (feet_[0] + feet_[1]);
  double left_share = 0.0;
  if (single) {
    left_share = stance_ == 0 ? 1.0 : 0.0;
  } else {
    const Eigen::Vector2d line = feet_[0] - feet_[1];
    left_share = std::clamp((cop_des_ - feet_[1]).dot(line) / line.squaredNorm(), 0.0, 1.0);
  }
  share_ += std::min(1.0, dt_ / kShareFilter) * (left_share - share_);
  const auto X = model_->linkPoses(s.X_WBase, s.q);
  for (int side = 0; side < 2; ++side) {
    const double part = side == 0 ? share_ : 1.0 - share_;
    if (part <= 0.0) continue;
    const Eigen::Vector2d along = toWorld({toBody(cop_des_ - mid).x(), 0.0});
    // The lifting sole (still handing over its load) keeps its CoP at its centre.
    const Eigen::Vector2d centre = feet_[side] + toWorld({geo_.legs[side].foot_centre_x, 0.0});
    const Eigen::Vector2d p = single ? (side == stance_ ? clampToFoot(side, cop_des_) : centre)
                                     : clampToFoot(side, feet_[side] + along);
    Eigen::Vector3d force(0.0, 0.0, part * weight_);
    force.head<2>() = part * weight_ / z_c_ * (x_cmd_ - p);  // the LIPM: from the CoP to the COM
    legTorques(side, X, p, force, out);
    // Hip strategy: the supporting hips right the trunk (reaction on the pelvis).
    const LegJoints& j = geo_.legs[side].joints;
    out.tau_ff[j.hip_pitch] += part * trunkTorque(tilt_.y(), trunk_rate_.y());
    out.tau_ff[j.hip_roll] += part * trunkTorque(tilt_.x(), trunk_rate_.x());
  }
}

double BipedController::trunkTorque(double angle, double rate) const {
  return params_.trunk_stiffness * weight_ * z_c_ * angle + params_.trunk_damping * weight_ * z_c_ * rate;
}

Eigen::Vector3d BipedController::soleTarget(int side) const {
  if (phase_ != Phase::Walk || stance_ < 0 || side == stance_)
    return {feet_[side].x(), feet_[side].y(), foot_z_[side]};
  const Eigen::VectorXd& task = hc_->desiredPositions();
  const double progress = task[kProgress[side]];
  const Eigen::Vector2d xy = feet_[side] + progress * (swing_target_ - feet_[side]);
  return {xy.x(), xy.y(), foot_z_[side] + progress * (swing_z_ - foot_z_[side]) + task[kLift[side]]};
}

double BipedController::solePitch(int side) const {
  if (phase_ != Phase::Walk || stance_ < 0 || side == stance_) return foot_pitch_[side];
  const double progress = hc_->desiredPositions()[kProgress[side]];
  return foot_pitch_[side] + progress * (swing_pitch_ - foot_pitch_[side]);
}

double BipedController::levelling(int side, double t) const {
  // A swinging sole is levelled against the trunk's tilt (so it lands flat); once it bears the
  // body the correction fades out and the stance leg rights the trunk.
  const auto smooth = [](double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
  };
  const double fade = 0.3 * params_.step_time;
  if (phase_ == Phase::Walk && stance_ >= 0 && side != stance_) return smooth((t - phase_start_) / fade);
  return landed_at_[side] < 0.0 ? 0.0 : 1.0 - smooth((t - landed_at_[side]) / fade);
}

void BipedController::legs(double blend, double t, Eigen::VectorXd& q) const {
  const double height = ground_ + pelvis_height_;
  Eigen::Vector3d pelvis;
  pelvis.head<2>() = x_cmd_ - com_offset_;
  pelvis.z() = start_height_ + blend * (height - start_height_);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int side = 0; side < 2; ++side) {
    const LegGeometry& leg = geo_.legs[side];
    const double w = levelling(side, t);
    const Eigen::Matrix3d P = R * (Eigen::AngleAxisd(w * tilt_.y(), Eigen::Vector3d::UnitY()) *
                                   Eigen::AngleAxisd(w * tilt_.x(), Eigen::Vector3d::UnitX()))
                                      .toRotationMatrix();
    const double pitch = solePitch(side);
    const Eigen::Vector3d ankle =
        soleTarget(side) -
        R * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() * leg.sole;
    const Eigen::Vector3d hip = pelvis + P * leg.hip;
    LegAngles a = solveLeg(leg, P.transpose() * (ankle - hip));
    a.ankle_pitch += pitch - w * tilt_.y();
    a.ankle_roll -= w * tilt_.x();
    writeLeg(leg.joints, a, q);
  }
}

void BipedController::arms(double blend, Eigen::VectorXd& q) const {
  const robots::RobotSemantics& sem = model_->semantics();
  const Eigen::Vector3d l = soleTarget(0), r = soleTarget(1);
  const double reach = toBody((l - r).head<2>()).x();
  const double swing = params_.arm_swing * std::clamp(reach / params_.max_step_length, -1.0, 1.0);
  for (int side = 0; side < 2; ++side) {
    const Side sd = sideOf(side);
    const double sign = side == 0 ? 1.0 : -1.0;
    const int pitch = sem.q(sd, JointRole::ShoulderPitch), roll = sem.q(sd, JointRole::ShoulderRoll);
    const int elbow = sem.q(sd, JointRole::Elbow), yaw = sem.q(sd, JointRole::ShoulderYaw);
    // Turning: both arms raised out sideways and straight, yawed together (arm_raise_ 0 when walking).
    // Out sideways the arm's roll axis stays horizontal, away from the yaw axis (raised forward the
    // two axes come near parallel and spin against each other).
    if (yaw >= 0) q[yaw] = from_.q_des[yaw] - blend * sign * params_.arm_yaw + arm_yaw_off_;
    if (pitch >= 0) q[pitch] = from_.q_des[pitch] + (1.0 - arm_raise_) * blend * sign * swing;
    if (roll >= 0)
      q[roll] =
          from_.q_des[roll] + blend * sign * (params_.arm_abduction + arm_raise_ * params_.turn_arm_roll);
    if (elbow >= 0)
      q[elbow] = from_.q_des[elbow] + (1.0 - arm_raise_) * blend * (params_.elbow_bend - from_.q_des[elbow]);
  }
}

ModeResult BipedController::onUpdate(const ControlInput& in, ControlOutput& out) {
  const RobotState& s = *in.state;
  const ModeResult fall = fallCheck(s);
  if (fall.failed()) return fall;
  yaw_ = yawOf(s.X_WBase);
  {
    const Eigen::Matrix3d rel =
        Eigen::AngleAxisd(-yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix() * s.X_WBase.rotation();
    tilt_ = {std::atan2(rel(2, 1), rel(2, 2)), std::atan2(-rel(2, 0), rel(2, 2))};
  }
  {
    const Eigen::Vector3d w =
        Eigen::AngleAxisd(-yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix() * s.w_WBase;
    trunk_rate_ = {w.x(), w.y()};
  }
  const double a = std::min(1.0, in.dt / kOffsetFilter);
  com_offset_ += a * ((s.com - s.X_WBase.translation()).head<2>() - com_offset_);
  ground_ += std::min(1.0, in.dt / kGroundFilter) * (0.5 * (foot_z_[0] + foot_z_[1]) - ground_);
  // Phase changes first, so the coordinator a new phase starts drives this tick already.
  if (phase_ == Phase::StandUp && hc_->coordinatorFinished("stand_up")) beginPhase(in.t, s);
  if (phase_ == Phase::Walk && in.t - phase_start_ >= params_.step_time) beginPhase(in.t, s);
  hc_->update(in.t);
  double blend = 1.0;
  if (phase_ == Phase::StandUp) {
    blend = std::clamp(hc_->desiredPositions()[kPosture], 0.0, 1.0);
    x_ref_ = x_cmd_ = com_start_ + blend * (0.5 * (feet_[0] + feet_[1]) - com_start_);
  } else {
    if (phase_ == Phase::Settle && in.t - phase_start_ >= params_.settle_time && turnNeeded(s)) {
      phase_ = Phase::Turn;
      stats_.turn_started = in.t;
      arm_end_ = headingError(s) > 0.0 ? -1.0 : 1.0;
      startTurnStage(TurnStage::Raise, in.t);
    }
    if (phase_ == Phase::Turn) turn(in.t, s);
    balance(in, s);
    if (phase_ == Phase::Settle && in.t - phase_start_ >= params_.settle_time)
      return ModeResult::succeeded("stood at the goal after " + std::to_string(stats_.steps) + " steps");
  }
  Eigen::VectorXd q = from_.q_des;
  legs(blend, in.t, q);
  arms(blend, q);
  if (ik_start_.size() == 0) ik_start_ = q - from_.q_des;  // the first solution: blend from the handover
  out.q_des = q - (1.0 - blend) * ik_start_;
  qd_filt_ += std::min(1.0, in.dt / kRateFilter) * ((out.q_des - q_prev_) / in.dt - qd_filt_);
  q_prev_ = out.q_des;
  out.qd_des = qd_filt_;
  supportTorques(s, out);
  return ModeResult::running();
}

}  // namespace mloco::locomotion::biped
