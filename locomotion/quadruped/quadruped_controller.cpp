#include "locomotion/quadruped/quadruped_controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "world/ramp_geometry.hpp"

namespace mloco::locomotion::quadruped {
namespace {

const char* kPhase[2] = {"pair_a", "pair_b"};
/// Per phase: the swinging pair and the standing pair (limb indices).
constexpr std::array<std::array<int, 2>, 2> kSwing{{{LeftFore, RightHind}, {RightFore, LeftHind}}};
const char* kLift[2] = {"a_lift", "b_lift"};
const char* kStride[2] = {"a_stride", "b_stride"};
const char* kStance[2] = {"a_stance", "b_stance"};

int strideActuator(int limb) {
  return 2 * limb;
}
int liftActuator(int limb) {
  return 2 * limb + 1;
}

double wrap(double a) {
  return std::remainder(a, 2.0 * M_PI);
}

double approach(double value, double target, double step) {
  return value + std::clamp(target - value, -step, step);
}

}  // namespace

QuadrupedController::QuadrupedController(const ModeGoal& goal, QuadrupedParams params,
                                         Eigen::VectorXd coefficients)
    : ModeController("quadruped"), goal_(goal), params_(params), coefficients_(std::move(coefficients)) {
  designed_gait_ = params_.gait;
  speed_ = goal.speed > 0.0 ? goal.speed : params_.gait.speed;
  if (!(speed_ <= params_.gait.max_speed)) {
    char why[80];
    std::snprintf(why, sizeof why, "the quadruped walks at most %.2f m/s (gait.max_speed)",
                  params_.gait.max_speed);
    throw core::InputError("", "speed", why);
  }
  if (coefficients_.size() != kCoefficients || !coefficients_.allFinite())
    throw core::InputError("", "coefficients", "the quadruped gait has 3 finite coefficients");
}

Stance QuadrupedController::defaultStance(const robots::RobotModel& model) {
  return QuadrupedKinematics(model).stance(QuadrupedParams::defaults().stance);
}

void QuadrupedController::onConfigure(const ModeContext& context) {
  kin_ = std::make_unique<QuadrupedKinematics>(*context.model);
  fall_ = std::make_unique<walking::FallDetector>(*context.model);
  rough_.clear();
  if (context.world)
    for (const auto& r : context.world->rough) rough_.push_back(r.area);
  walls_.clear();
  if (context.world) walls_ = context.world->walls;
  ground_ = world::GroundSpec{};
  patches_.clear();
  ramps_.clear();
  if (context.world) {
    ground_ = context.world->ground;
    patches_ = context.world->patches;
    for (const auto& r : context.world->ramps) ramps_.emplace_back(r, world::rampBase(*context.world, r));
  }
  setUpGait(!rough_.empty() || !ramps_.empty() || !patches_.empty(), !rough_.empty());
}

void QuadrupedController::setUpGait(bool uneven, bool rough) {
  uneven_ = uneven;
  rough_gait_ = rough;
  // The walking stance: the rest stance with the elbows flexed as the gait wants them; with uneven
  // ground on the way as the terrain wants them.
  StanceParams walking = params_.stance;
  walking.elbow_flex = uneven ? params_.terrain.uneven_elbow_flex : params_.gait.elbow_flex;
  stance_ = kin_->stance(walking);
  sweep_radius_ = 0.0;
  for (const auto& c : stance_.contact)
    sweep_radius_ = std::max(sweep_radius_, (c - stance_.com).head<2>().norm());
  half_width_ = 0.0;
  for (const auto& c : stance_.contact)
    half_width_ = std::max(half_width_, std::abs(c.y() - stance_.com.y()));
  sweep_radius_ += params_.steering.turn_clearance;
  half_width_ += params_.steering.turn_clearance;
  walk_gain_ = uneven ? params_.terrain.uneven_gain_scale : params_.balance.gain_scale;
  planTiming();
  buildGait();
}

std::vector<Eigen::Vector2d> QuadrupedController::way(const RobotState& state) const {
  const Eigen::Vector2d com = state.com.head<2>();
  if (goal_.has_target) {
    std::vector<Eigen::Vector2d> w{com};
    w.insert(w.end(), goal_.via.begin(), goal_.via.end());
    w.push_back(goal_.target);
    return w;
  }
  if (goal_.distance > 0.0)
    return {com, com + goal_.distance * Eigen::Vector2d(std::cos(goal_.heading), std::sin(goal_.heading))};
  return {};
}

namespace {
/// Distance between segments ab and cd in the plane.
double segmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); };
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a), d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;  // they cross
  auto toSegment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s, const Eigen::Vector2d& e) {
    const Eigen::Vector2d se = e - s;
    const double u = std::clamp((p - s).dot(se) / std::max(se.squaredNorm(), 1e-12), 0.0, 1.0);
    return (s + u * se - p).norm();
  };
  return std::min({toSegment(a, c, d), toSegment(b, c, d), toSegment(c, a, b), toSegment(d, a, b)});
}

double rectDistance(const world::Rect& r, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  if (r.contains(a) || r.contains(b)) return 0.0;
  const Eigen::Vector2d c[4] = {r.min, {r.max.x(), r.min.y()}, r.max, {r.min.x(), r.max.y()}};
  double d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) d = std::min(d, segmentDistance(a, b, c[k], c[(k + 1) % 4]));
  return d;
}
}  // namespace

bool QuadrupedController::unevenNear(const std::vector<Eigen::Vector2d>& way, bool rough_only) const {
  // Uneven ground counts when a knuckle or sole could land on it: within the stance's reach (its
  // farthest contact from the root, horizontally) and the allowance for straying off the line.
  double reach = 0.0;
  for (const Eigen::Vector3d& c : stance_.contact) reach = std::max(reach, c.head<2>().norm());
  const double m = reach + params_.terrain.path_margin;
  for (std::size_t k = 0; k + 1 < way.size(); ++k) {
    const Eigen::Vector2d &a = way[k], &b = way[k + 1];
    for (const auto& r : rough_)
      if (rectDistance(r, a, b) <= m) return true;
    if (rough_only) continue;
    for (const auto& p : patches_)
      if (rectDistance(p.area, a, b) <= m) return true;
    for (const auto& r : ramps_)
      if (segmentDistance(a, b, r.first.from.head<2>(), r.first.to.head<2>()) <= m + 0.5 * r.first.width) return true;
  }
  return false;
}

void QuadrupedController::planTiming() {
  // Plan for the highest step the episode may take (rough ground by the map) at the full speed.
  GaitParams& g = params_.gait;
  g = designed_gait_;
  double step = g.step_height * coefficients_[0];
  if (rough_gait_) step = std::max(step, params_.terrain.rough_step_height * coefficients_[0]);
  const double wanted = goal_.speed > 0.0 ? goal_.speed : g.speed;
  timing_ = planGaitTiming(*kin_, stance_, g, step, wanted);
  g.period = timing_.period;
  g.duty = timing_.duty;
  speed_ = std::min(wanted, timing_.speed);
}

void QuadrupedController::buildGait() {
  const GaitParams& g = params_.gait;
  const double d = 0.5 * g.period, t_stance = g.duty * g.period, t_swing = g.period - t_stance;
  const double slope = -2.0 / t_stance;
  const double s_other = 1.0 + slope * (d - t_swing);  // the standing pair's stride at a phase start
  Eigen::VectorXd initial = Eigen::VectorXd::Zero(2 * kLimbs);
  for (int l : kSwing[0]) initial[strideActuator(l)] = -1.0;
  for (int l : kSwing[1]) initial[strideActuator(l)] = s_other;
  gait_ = std::make_unique<core::HierarchicalController>(initial);
  const auto stride = core::CubicSpline::clamped({0.0, 0.5 * t_swing, t_swing, d}, {-1.0, 0.0, 1.0, s_other},
                                                 slope, slope, "quadruped stride");
  const auto lift =
      core::CubicSpline::clamped({0.0, 0.5 * d, d}, {0.0, g.step_height, 0.0}, 0.0, 0.0, "quadruped lift");
  const auto stance = core::CubicSpline::natural({0.0, d}, {s_other, -1.0}, "quadruped stance");
  const double tau = coefficients_[2];
  for (int p = 0; p < 2; ++p) {
    core::BehaviourCoordinator& c = gait_->addCoordinator(kPhase[p], d);
    auto lift_b = std::make_unique<core::BehaviourController>(kLift[p]);
    auto stride_b = std::make_unique<core::BehaviourController>(kStride[p]);
    auto stance_b = std::make_unique<core::BehaviourController>(kStance[1 - p]);
    for (int l : kSwing[p]) {
      lift_b->addPrimitive(liftActuator(l), lift);
      stride_b->addPrimitive(strideActuator(l), stride);
    }
    for (int l : kSwing[1 - p]) stance_b->addPrimitive(strideActuator(l), stance);
    c.drive(std::move(lift_b));
    c.drive(std::move(stride_b));
    c.drive(std::move(stance_b));
    c.setActivation(kLift[p], coefficients_[0]);
    c.setActivation(kStride[p], coefficients_[1]);
    const double shift = (tau - 1.0) * t_swing;
    c.setTiming(kLift[p], core::TimingShift::absolute(shift, t_swing - d + shift));
  }
}

Precondition QuadrupedController::onCanActivate(const RobotState& state) const {
  if (auto fall = fall_->checkTilt(state)) return Precondition::no(fall->cause);
  return Precondition::yes();
}

void QuadrupedController::onActivate(const RobotState& state, const Handover& handover) {
  from_ = handover;
  // A walk with an end: set up for the ground on its way, not the whole map's.
  const std::vector<Eigen::Vector2d> w = way(state);
  if (!w.empty() && (uneven_ != unevenNear(w, false) || rough_gait_ != unevenNear(w, true)))
    setUpGait(unevenNear(w, false), unevenNear(w, true));
  gait_start_ = state.t + params_.gait.ramp_time;
  phase_start_ = gait_start_;
  phase_ = 0;
  gait_->startCoordinator(kPhase[0], gait_start_);
  v_ = w_ = 0.0;
  has_prev_ = false;
  filter_started_ = false;
  origin_ = state.com.head<2>();
  arrived_ = done_ = false;
  next_via_ = 0;
  sense_ = goal_.distance < 0.0 || goalJustBehind(state) ? -1.0 : 1.0;
  q_gait_ = stance_.q;
  on_rough_ = roughAhead(state);
  attitude_gain_ = on_rough_ ? params_.terrain.rough_attitude_gain : params_.balance.attitude_gain;
}

void QuadrupedController::schedule(double t) {
  const double d = 0.5 * params_.gait.period;
  while (t >= phase_start_ + d) {
    phase_start_ += d;
    phase_ ^= 1;
    // The step height changes only between steps: through the lift's activation coefficient.
    const double lift = on_rough_ ? params_.terrain.rough_step_height / params_.gait.step_height : 1.0;
    gait_->coordinator(kPhase[phase_]).setActivation(kLift[phase_], coefficients_[0] * lift);
    gait_->startCoordinator(kPhase[phase_], phase_start_);
  }
}

bool QuadrupedController::roughAhead(const RobotState& state) const {
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  const Eigen::Vector2d heading = Eigen::Vector2d(R(0, 0), R(1, 0)).normalized();
  const Eigen::Vector2d here = state.com.head<2>(), ahead = here + params_.terrain.look_ahead * heading;
  for (const auto& r : rough_)
    if (r.contains(here) || r.contains(ahead)) return true;
  return false;
}

double QuadrupedController::wallDistance(const Eigen::Vector2d& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& wall : walls_) {
    const Eigen::Vector2d ab = wall.to - wall.from;
    const double s = std::clamp((p - wall.from).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    d = std::min(d, (wall.from + s * ab - p).norm() - 0.5 * wall.thickness);
  }
  return d;
}

bool QuadrupedController::walkOutOfSweep(const Eigen::Vector2d& com, const Eigen::Vector2d& heading) const {
  if (!(wallDistance(com) < sweep_radius_)) return false;
  // Walk on only if the body's way ahead, out to the swept circle, is clear of walls.
  const int n = static_cast<int>(std::ceil(sweep_radius_ / 0.05));
  for (int k = 1; k <= n; ++k)
    if (wallDistance(com + heading * (k * sweep_radius_ / n)) < half_width_) return false;
  return true;
}

bool QuadrupedController::goalJustBehind(const RobotState& state) const {
  const SteeringParams& p = params_.steering;
  // Only where the heading at the goal is free: with a final heading the turn is made anyway.
  if (!goal_.has_target || !goal_.via.empty() || std::isfinite(goal_.final_heading)) return false;
  const Eigen::Vector2d e = goal_.target - state.com.head<2>();
  const double d = e.norm();
  if (!(d >= p.goal_tolerance && d <= p.backward_reach)) return false;
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  const double error = wrap(std::atan2(e.y(), e.x()) - std::atan2(R(1, 0), R(0, 0)));
  return std::abs(error) > M_PI - p.walk_heading_error;
}

void QuadrupedController::steer(const RobotState& state, double& v, double& w) {
  const SteeringParams& p = params_.steering;
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  // Backward the robot travels towards its back: every bearing is taken from the back's heading.
  const double back = sense_ < 0.0 ? M_PI : 0.0;
  const double yaw = std::atan2(R(1, 0), R(0, 0)), travel = yaw + back;
  const Eigen::Vector2d pos = state.com.head<2>();
  double error = 0.0, remaining = std::numeric_limits<double>::infinity();
  if (goal_.has_target) {
    while (next_via_ < goal_.via.size() && (goal_.via[next_via_] - pos).norm() < goal_.via_radius)
      ++next_via_;
    const bool last = next_via_ >= goal_.via.size();  // past every via point: slow down and stop
    const Eigen::Vector2d e = (last ? goal_.target : goal_.via[next_via_]) - pos;
    if (last) remaining = e.norm();
    if (last && remaining < p.goal_tolerance) arrived_ = true;
    error = wrap(std::atan2(e.y(), e.x()) - travel);
  } else {
    // The line to follow, in the direction of travel (`heading` + pi backward); the cross-track
    // offset measured to the left of that direction.
    const double line = goal_.heading + back;
    const Eigen::Vector2d dir(std::cos(line), std::sin(line));
    const Eigen::Vector2d rel = pos - origin_;
    const double cross = rel.dot(Eigen::Vector2d(-dir.y(), dir.x()));
    if (goal_.distance != 0.0) {
      remaining = std::abs(goal_.distance) - rel.dot(dir);
      if (remaining <= 0.0) arrived_ = true;
    }
    error = wrap(line - std::atan(p.cross_track_gain * cross) - travel);
  }
  v = w = 0.0;
  if (!arrived_) {
    if (std::abs(error) >= p.clear_heading_error &&
        walkOutOfSweep(pos, Eigen::Vector2d(std::cos(travel), std::sin(travel)))) {
      v = sense_ * p.clear_speed;  // just through a gate: out of the wall's way before the turn
      return;
    }
    if (std::abs(error) < p.walk_heading_error)
      v = sense_ * speed_ * std::cos(error) * std::clamp(remaining / p.slow_radius, 0.3, 1.0);
    w = std::clamp(p.heading_gain * error, -params_.gait.turn_rate, params_.gait.turn_rate);
    return;
  }
  bool turned = true;
  if (std::isfinite(goal_.final_heading)) {
    const double e = wrap(goal_.final_heading - yaw);
    turned = std::abs(e) < p.heading_tolerance;
    if (!turned) w = std::clamp(p.heading_gain * e, -params_.gait.turn_rate, params_.gait.turn_rate);
  }
  if (turned && std::abs(v_) < 1e-3 && std::abs(w_) < 1e-3) done_ = true;
}

std::optional<double> QuadrupedController::groundHeight(const Eigen::Vector2d& p) const {
  std::optional<double> h;
  auto raise = [&h](double z) { h = h ? std::max(*h, z) : z; };
  if (ground_.enabled) raise(ground_.height);
  for (const auto& patch : patches_)
    if (patch.area.contains(p)) raise(patch.top);
  for (const auto& [ramp, base] : ramps_)
    if (auto surface = world::rampSurfaceAt(ramp, base, p)) raise(surface->height);
  return h;
}

std::array<double, kLimbs> QuadrupedController::groundOffsets(const RobotState& state) const {
  std::array<double, kLimbs> dz{};
  if (ramps_.empty() && patches_.empty()) return dz;
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Rotation2Dd turn(yaw);
  const Eigen::Vector2d base = state.X_WBase.translation().head<2>();
  std::array<double, kLimbs> h{};
  double mean = 0.0;
  for (int l = 0; l < kLimbs; ++l) {
    const Eigen::Vector2d p = base + turn * stance_.contact[l].head<2>();
    h[l] = groundHeight(p).value_or(ground_.height);
    mean += h[l] / kLimbs;
  }
  for (int l = 0; l < kLimbs; ++l) dz[l] = h[l] - mean;
  return dz;
}

double QuadrupedController::solePitch(const RobotState& state, int l, const Eigen::Vector3d& target) const {
  const double half = kin_->limb(l).footprint.x();
  if (!(half > 0.0) || (ramps_.empty() && patches_.empty())) return 0.0;
  // The grade along the heading under the sole where it is headed, over the sole's length (so it
  // changes smoothly where the ground's grade changes).
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  const Eigen::Rotation2Dd turn(std::atan2(R(1, 0), R(0, 0)));
  const Eigen::Vector2d at = state.X_WBase.translation().head<2>() + turn * target.head<2>();
  const Eigen::Vector2d u = turn * Eigen::Vector2d(half, 0.0);
  const double front = groundHeight(at + u).value_or(ground_.height);
  const double back = groundHeight(at - u).value_or(ground_.height);
  return std::atan((front - back) / (2.0 * half));
}

void QuadrupedController::limbTargets(const RobotState& state, double dt, Eigen::VectorXd& q) {
  const BalanceParams& b = params_.balance;
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double a = filter_started_ ? dt / (b.attitude_filter + dt) : 1.0;
  filter_started_ = true;
  roll_ += a * (roll - roll_);
  pitch_ += a * (pitch - pitch_);
  const double t_stance = params_.gait.duty * params_.gait.period;
  const Eigen::Matrix3d R_des_T =
      Eigen::AngleAxisd(stance_.pitch, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
  const Eigen::VectorXd& act = gait_->desiredPositions();
  const std::array<double, kLimbs> ground = groundOffsets(state);
  for (int l = 0; l < kLimbs; ++l) {
    const Eigen::Vector3d& p0 = stance_.contact[l];
    const Eigen::Vector2d half_stride = 0.5 * t_stance * Eigen::Vector2d(v_ - w_ * p0.y(), w_ * p0.x());
    Eigen::Vector3d target = p0;
    target.head<2>() += act[strideActuator(l)] * half_stride;
    target.z() += act[liftActuator(l)] * (isFore(l) ? params_.gait.fore_lift : 1.0);
    const double level =
        attitude_gain_ * (roll_ * p0.y() - (pitch_ - stance_.pitch) * (p0.x() - stance_.com.x()));
    target.z() += std::clamp(level, -0.05, 0.05) + ground[l];
    kin_->solve(l, R_des_T * target, stance_.pitch + solePitch(state, l, target), q);
  }
}

void QuadrupedController::gains(ControlOutput& out) const {
  const BalanceParams& b = params_.balance;
  // Turning on the spot sweeps the feet sideways against each other: softer there, blended to
  // the walking gains by the share of the walking speed commanded.
  const double walking = speed_ > 0.0 ? std::clamp(std::abs(v_) / (0.5 * speed_), 0.0, 1.0) : 0.0;
  out.gain_scale.setConstant(b.turn_gain_scale + walking * (walk_gain_ - b.turn_gain_scale));
  for (int l = LeftHind; l <= RightHind; ++l)
    for (int k : {3, 4}) out.gain_scale[kin_->limb(l).q[k]] *= b.ankle_gain_scale;
  for (int l = LeftFore; l <= RightFore; ++l)
    out.gain_scale[kin_->limb(l).q[2]] *= b.shoulder_roll_gain_scale;
}

ModeResult QuadrupedController::onUpdate(const ControlInput& in, ControlOutput& out) {
  const RobotState& state = *in.state;
  if (auto fall = fall_->checkTilt(state)) return ModeResult::failed(FailureReason::Fell, fall->cause);
  double v = 0.0, w = 0.0;
  if (in.t >= gait_start_) steer(state, v, w);
  if (on_rough_) v = std::min(v, params_.terrain.rough_speed);
  v_ = approach(v_, v, params_.gait.acceleration * in.dt);
  w_ = approach(w_, w, params_.gait.yaw_acceleration * in.dt);
  on_rough_ = roughAhead(state);
  const double gain = on_rough_ ? params_.terrain.rough_attitude_gain : params_.balance.attitude_gain;
  attitude_gain_ = approach(attitude_gain_, gain, in.dt / params_.terrain.blend_time);
  schedule(in.t);
  gait_->update(in.t);
  limbTargets(state, in.dt, q_gait_);
  // Blend from the handed-over posture into the gait (quintic, zero rate at both ends).
  const double s = std::clamp((in.t - from_.t) / params_.gait.ramp_time, 0.0, 1.0);
  const double h = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
  out.q_des = from_.q_des + h * (q_gait_ - from_.q_des);
  out.qd_des = has_prev_ && in.dt > 0.0 ? Eigen::VectorXd((out.q_des - q_prev_) / in.dt)
                                        : Eigen::VectorXd::Zero(out.q_des.size());
  q_prev_ = out.q_des;
  has_prev_ = true;
  gains(out);
  if (done_) return ModeResult::succeeded("reached the goal");
  return ModeResult::running();
}

}  // namespace mloco::locomotion::quadruped
