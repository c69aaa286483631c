#include "locomotion/brachiation/brachiation_controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.hpp"
#include "core/cubic_spline.hpp"
#include "core/errors.hpp"
#include "locomotion/brachiation/leg_clearance.hpp"
#include "locomotion/common/finger_preload.hpp"
#include "locomotion/common/marker_cog.hpp"

namespace mloco::locomotion::brachiation {
namespace {

using robots::JointRole;
using robots::Side;

constexpr double kPi = 3.14159265358979323846;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A behaviour controller that only evaluates its spline primitives (eq. 1-3).
class SplineBehaviour : public core::BehaviourController {
 public:
  using core::BehaviourController::BehaviourController;
};

/// Knots at fractions of `duration` (first fraction 0, last 1).
core::CubicSpline knots(double duration, const std::vector<double>& fractions,
                        const std::vector<double>& values, const std::string& source) {
  std::vector<double> t;
  for (double f : fractions) t.push_back(f * duration);
  return core::CubicSpline::clamped(t, values, 0.0, 0.0, source);
}

std::string suffix(int gap) {
  return gap == 0 ? "" : "#" + std::to_string(gap + 1);
}

/// +1 for the left side, -1 for the right one: yaw and roll mirror between the sides.
double sign(Side side) {
  return side == Side::Left ? 1.0 : -1.0;
}

/// How far off the hook's middle, across it, the branch may be for the reach to come down onto it.
double entryWidth(const world::HookGeometry& hook, double r) {
  // Off the middle by up to the free width (half the opening less the radius) the branch passes
  // the mouth untouched. Farther off it meets a wall's top edge; that contact's normal leans
  // towards the middle by asin(d / r) (d: the edge's distance across from the branch's axis), and
  // the branch slides off the edge into the hook while that lean exceeds the friction angle,
  // d > r sin(atan mu). Within that offset the approach comes down onto the branch.
  const double half = 0.5 * (hook.ahead - hook.behind);
  const double mu = world::kBranchFriction;
  return std::max(half - r, half - r * mu / std::sqrt(1.0 + mu * mu));
}

}  // namespace

std::vector<Gap> gapsAlong(const std::vector<int>& branches, robots::Side first_free) {
  std::vector<Gap> gaps;
  robots::Side free = first_free;
  for (std::size_t k = 0; k + 1 < branches.size(); ++k) {
    gaps.push_back({branches[k], branches[k + 1], robots::otherSide(free), free});
    free = robots::otherSide(free);
  }
  return gaps;
}

std::vector<std::string> coefficientNames(const BrachiationParams& params) {
  std::vector<std::string> names;
  for (const auto& c : params.coefficients) names.push_back(c.name);
  return names;
}

/// What one update knows and has commanded so far: grippers it opened this tick count as open.
struct BrachiationController::Tick {
  const ControlInput& in;
  ControlOutput& out;
  bool ready_tick = false;
  std::array<bool, 2> opened{false, false};

  const RobotState& state() const { return *in.state; }
  bool holds(Side side) const { return state().hook(side).holding() && !opened[robots::sideIndex(side)]; }
  int held(Side side) const { return holds(side) ? state().hook(side).held_branch : -1; }
  void open(Side side) {
    out.gripper(side, GripperCommand::Open);
    opened[robots::sideIndex(side)] = true;
  }
};

BrachiationController::BrachiationController(Style style, std::vector<Gap> gaps,
                                             std::vector<Eigen::VectorXd> coefficients,
                                             const BrachiationParams& params)
    : ModeController("brachiation"),
      style_(style),
      gaps_(std::move(gaps)),
      coefficients_(std::move(coefficients)),
      params_(params) {
  MLOCO_DEMAND(!gaps_.empty(), "a brachiation controller needs at least one gap");
  coefficients_.resize(gaps_.size(), Eigen::VectorXd::Ones(kCoefficientCount));
  for (const auto& r : coefficients_)
    MLOCO_DEMAND(r.size() == kCoefficientCount && r.allFinite(),
                 "six finite coefficients per gap are needed");
}

void BrachiationController::onConfigure(const ModeContext& context) {
  semantics_ = &context.model->semantics();
  model_ = context.model;
  velocity_limit_.resize(model_->dof());
  for (int k = 0; k < model_->dof(); ++k)
    velocity_limit_[k] = model_->joints()[model_->movableJoints()[k]].velocity;
  for (Side side : {Side::Left, Side::Right}) {
    const robots::EndEffector* e = semantics_->find(robots::EndEffectorKind::Hook, side);
    hook_link_[robots::sideIndex(side)] = e ? e->link : -1;
    hooks_[robots::sideIndex(side)] = semantics_->hookGeometry(*model_, side);
  }
  world_ = context.world;
  const int branches = static_cast<int>(world_->branches.size());
  for (const auto& g : gaps_)
    MLOCO_DEMAND(g.support != g.free && g.from_branch >= 0 && g.from_branch < branches && g.to_branch >= 0 &&
                     g.to_branch < branches,
                 "a gap needs two sides and two branches of the world");
  for (Side side : {Side::Left, Side::Right}) {
    for (JointRole role : {JointRole::ShoulderYaw, JointRole::ShoulderPitch, JointRole::ShoulderRoll,
                           JointRole::Elbow, JointRole::HipPitch, JointRole::Knee})
      semantics_->requireQ(side, role, "brachiation");
    const robots::EndEffector* hook = semantics_->find(robots::EndEffectorKind::Hook, side);
    if (!hook)
      throw core::InputError(semantics_->source(),
                             std::string("end_effectors (") + robots::sideName(side) + " hook)",
                             "brachiation needs a hook on each arm");
    hand_marker_[robots::sideIndex(side)] = semantics_->requireMarker("hand", side, "brachiation");
  }
  if (semantics_->cogGroups().empty())
    throw core::InputError(semantics_->source(), "tracker.cog", "brachiation needs the tracker's COG model");
}

Precondition BrachiationController::onCanActivate(const RobotState& state) const {
  const Gap& g = gaps_[start_pending_ ? pending_gap_ : 0];
  if (state.hook(g.support).held_branch != g.from_branch)
    return Precondition::no(std::string("the ") + robots::sideName(g.support) + " hook does not hold " +
                            world_->branches[g.from_branch].name);
  if (start_pending_ && ready_.knee_floors.size() >= gaps_.size()) {
    knee_floor_ = ready_.knee_floors;  // as the run through the ready point had them
    return Precondition::yes();
  }
  std::string why;
  knee_floor_ = kneeFloors(state, &why);
  if (!why.empty()) return Precondition::no(why);
  return Precondition::yes();
}

/// The grip point on `branch` nearest to `grip` in the ground plane, at the same height above its axis.
Eigen::Vector3d BrachiationController::gripOn(int branch, const Eigen::Vector3d& grip, int held) const {
  const world::BranchSpec& to = world_->branches[branch];
  const world::BranchSpec& from = world_->branches[held];
  Eigen::Vector3d d = to.direction.normalized();
  const double s = std::clamp((grip - to.center).dot(d), -0.5 * to.length, 0.5 * to.length);
  return to.center + s * d + Eigen::Vector3d(0, 0, grip.z() - from.center.z());
}

std::vector<double> BrachiationController::kneeFloors(const RobotState& state, std::string* why) const {
  const SwingParams& sp = params_.swing;
  const Gap& g0 = gaps_[start_pending_ ? pending_gap_ : 0];
  const Eigen::Vector3d grip = state.hook(g0.support).grip_point_W;
  const int grip_link = hook_link_[robots::sideIndex(g0.support)];
  const int knees[2] = {q(Side::Left, JointRole::Knee), q(Side::Right, JointRole::Knee)};
  const int hips[2] = {q(Side::Left, JointRole::HipPitch), q(Side::Right, JointRole::HipPitch)};
  const robots::Joint& hip = model_->joints()[model_->movableJoints()[hips[0]]];
  const double lo = std::max(hip.lower, sp.tucked_hip_center - sp.tucked_hip_amplitude);
  const double hi = std::min(hip.upper, sp.tucked_hip_center + sp.tucked_hip_amplitude);
  // Hanging from both arms straight overhead (hang_left, hang_right), the rest as it is now.
  Eigen::VectorXd hanging = state.q;
  for (Side side : {Side::Left, Side::Right})
    for (JointRole role : {JointRole::ShoulderYaw, JointRole::ShoulderRoll, JointRole::Elbow})
      hanging[q(side, role)] = 0.0;
  hanging = semantics_->apply("hang_right", semantics_->apply("hang_left", hanging));
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  const double heading = std::atan2(R(1, 0), R(0, 0));
  std::vector<double> floors;
  const std::size_t first = start_pending_ ? pending_gap_ : 0;
  for (std::size_t k = 0; k < gaps_.size(); ++k) {
    const Gap& g = gaps_[k];
    double floor = 0.0;
    if (k < first) {  // done before this start
      floors.push_back(floor);
      continue;
    }
    for (int b : {g.from_branch, g.to_branch}) {
      const SwingClearance where{gripOn(b, grip, g0.from_branch), heading,
                                 world_->branches[b].direction.normalized(), sp.clearance_swing,
                                 sp.clearance_margin};
      const double f = kneeFloor(*world_, *model_, grip_link, hanging, knees, hips, 0.5 * (lo + hi),
                                 0.5 * (hi - lo), where);
      if (std::isnan(f)) {
        if (why)
          *why = "the branch " + world_->branches[b].name +
                 " is too low to swing below: even with the knees bent the body would touch the ground";
        return {};
      }
      floor = std::max(floor, f);
    }
    floors.push_back(floor);
  }
  // One floor along the whole ladder: the knees stay as bent as its lowest clearance needs. A
  // floor that fell after a catch straightened the knees during the next swing, on one hand: in
  // worlds/bank.yaml (gap floors 1.91, 1.38, 1.76, 1.91 rad) the robot then fell off bar1.
  double top = 0.0;
  for (std::size_t k = first; k < floors.size(); ++k) top = std::max(top, floors[k]);
  for (std::size_t k = first; k < floors.size(); ++k) floors[k] = top;
  return floors;
}

void BrachiationController::onActivate(const RobotState& state, const Handover& handover) {
  q0_ = start_pending_ ? ready_.q_des : handover.q_des;
  hc_ = std::make_unique<core::HierarchicalController>(q0_);
  phase_ = Phase::Swing;
  gap_ = start_pending_ ? pending_gap_ : 0;
  gaps_done_ = gap_;
  ready_gap_ = -1;
  cycles_ = 0;
  frames_seen_ = state.tracker->frames().size();
  theta_.clear();
  last_extreme_ = -1e9;
  events_ = {};
  events_.release.assign(gaps_.size(), kNaN);
  events_.catch_time.assign(gaps_.size(), kNaN);
  events_.confirmed.assign(gaps_.size(), kNaN);
  servo_offset_ = Eigen::VectorXd::Zero(q0_.size());
  servo_rate_ = Eigen::VectorXd::Zero(q0_.size());
  fade_start_ = -1.0;
  MLOCO_DEMAND(knee_floor_.size() >= gaps_.size(), "activated without its precondition");  // set there
  floor_now_ = std::max(knee_floor_[gap_],
                        std::min(q0_[q(Side::Left, JointRole::Knee)], q0_[q(Side::Right, JointRole::Knee)]));
  if (start_pending_ && ready_.knee_floors.size() >= gaps_.size()) floor_now_ = ready_.floor_now;
  swing_from_ = state.t;
  swing_cycle_ = 0;
  swing_name_.clear();
  returning_ = false;
  if (start_pending_) {
    ready_gap_ = gap_;
    beginLocomotion(pending_start_);
  } else {
    swing_from_ += buildApproach();
    if (swing_from_ > state.t) hc_->startCoordinator("approach", state.t);
    startSwingCycle(swing_from_, 0.0, false);
  }
}

double BrachiationController::swingHip(int gap, double phase) const {
  // Below a low branch (a knee floor) the hips pump about a flexed centre by their own amplitude.
  const SwingParams& sp = params_.swing;
  const bool tucked = knee_floor_[gap] > 0.0;
  const double center = tucked ? sp.tucked_hip_center : 0.0;
  const double amplitude = tucked ? sp.tucked_hip_amplitude : sp.hip_amplitude;
  return center - amplitude * std::sin(phase + sp.hip_phase) -
         sp.hip_lift * 0.5 * (1.0 - std::cos(2.0 * phase));
}

double BrachiationController::buildApproach() {
  // The swing's first posture: its leg primitives at t = 0, the rest as handed over.
  Eigen::VectorXd target = q0_;
  const SwingParams& sp = params_.swing;
  const double hip0 = swingHip(0, 0.0), knee0 = knee_floor_[0];
  double T = 0.0;
  for (Side side : {Side::Left, Side::Right}) {
    for (const auto& [role, value] : {std::pair<JointRole, double>{JointRole::HipPitch, hip0},
                                      {JointRole::Knee, knee0},
                                      {JointRole::ShoulderYaw, 0.0}}) {
      const int j = q(side, role);
      target[j] = value;
      // A clamped cubic from a to b over T peaks at 1.5 |b - a| / T.
      T = std::max(T, 1.5 * std::abs(value - q0_[j]) / (sp.approach_rate * velocity_limit_[j]));
    }
  }
  if (T < 1e-3) return 0.0;
  auto& c = hc_->addCoordinator("approach", T);
  auto legs = std::make_unique<SplineBehaviour>("approach");
  for (int j = 0; j < target.size(); ++j)
    if (target[j] != q0_[j]) legs->addPrimitive(j, knots(T, {0, 1}, {q0_[j], target[j]}, "approach"));
  c.drive(std::move(legs));
  return T;
}

void BrachiationController::startLocomotionAt(double t, const ReadyPoint& at, int gap) {
  MLOCO_DEMAND(gap >= 0 && gap < static_cast<int>(gaps_.size()), "no such gap");
  MLOCO_DEMAND(lifecycle() != ModeLifecycle::Active, "startLocomotionAt while active");
  start_pending_ = true;
  pending_gap_ = gap;
  pending_start_ = t;
  ready_ = at;
}

void BrachiationController::setCoefficients(int gap, const Eigen::VectorXd& r) {
  MLOCO_DEMAND(gap >= 0 && gap < static_cast<int>(gaps_.size()) && r.size() == kCoefficientCount,
               "gap or coefficient count out of range");
  coefficients_[gap] = r;
}

core::CubicSpline BrachiationController::swingCurve(int gap, JointRole role) const {
  const SwingParams& sp = params_.swing;
  if (role == JointRole::ShoulderYaw)  // body rotation 1: the body faces the direction of travel
    return core::CubicSpline::natural({0.0, sp.period}, {0.0, 0.0}, "body rotation 1");
  const int n = sp.knots;
  std::vector<double> f, y;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    const double ph = 2.0 * kPi * s;
    f.push_back(s);
    y.push_back(role == JointRole::HipPitch ? swingHip(gap, ph)
                                            : sp.knee_amplitude * 0.5 * (1.0 - std::cos(2.0 * ph)));
  }
  return knots(sp.period, f, y, role == JointRole::HipPitch ? "leg swing hip" : "leg swing knee");
}

core::CubicSpline BrachiationController::blendInto(int j, const core::CubicSpline& curve, double from,
                                                   double T) const {
  // From the desired position q and velocity v in force into the designed curve c (from time
  // `from` on): y(t) = c(t) + (q - c(0) + (v - c'(0)) t) w(t / B), w(s) = 1 - 3 s^2 + 2 s^3 up to
  // s = 1. The offset's rate peaks at 1.5 |q - c(0)| / B, so B keeps it within approach_rate of
  // the joint's velocity limit, and at least one knot interval of the cycle.
  const SwingParams& sp = params_.swing;
  const double q = hc_->desiredPositions()[j], v = hc_->desiredVelocities()[j];
  const double d0 = q - curve.value(from), dv = v - curve.derivative(from);
  const double B =
      std::max(sp.period / sp.knots, 1.5 * std::abs(d0) / (sp.approach_rate * velocity_limit_[j]));
  const auto offset = [&](double t, double* rate) {
    const double s = std::min(1.0, t / B);
    const double w = 1.0 - s * s * (3.0 - 2.0 * s), dw = t < B ? -6.0 * s * (1.0 - s) / B : 0.0;
    *rate = dv * w + (d0 + dv * t) * dw;
    return (d0 + dv * t) * w;
  };
  const int m = std::max(2, static_cast<int>(std::ceil(T / sp.period * 4.0 * sp.knots)));
  std::vector<double> t, y;
  double rate = 0.0;
  for (int i = 0; i <= m; ++i) {
    t.push_back(T * i / m);
    y.push_back(curve.value(from + t.back()) + offset(t.back(), &rate));
  }
  return core::CubicSpline::clamped(t, y, v, curve.derivative(from + T) + rate, "swing entry");
}

void BrachiationController::startSwingCycle(double t, double from, bool blend) {
  // Leg swing: hips and knees pump at the pendulum's period, phase-locked to the swing by
  // starting a cycle at each back extreme the tracker sees; body rotation 1 holds the shoulder
  // yaws. Each cycle starts from the desired positions in force (blend), so that a cycle cut
  // short by an extreme, or the secondary swing after a catch, never steps.
  const SwingParams& sp = params_.swing;
  const double T = (1.0 - from) * sp.period, t0 = from * sp.period;
  const std::string tag = swing_cycle_ == 0 ? "" : "." + std::to_string(swing_cycle_ + 1);
  ++swing_cycle_;
  swing_name_ = (gap_ == 0 ? "preliminary_swing" : "secondary_swing") + suffix(gap_) + tag;
  auto& c = hc_->addCoordinator(swing_name_, T);
  auto legs = std::make_unique<SplineBehaviour>("leg_swing" + suffix(gap_) + tag);
  auto rot = std::make_unique<SplineBehaviour>("body_rotation_1" + suffix(gap_) + tag);
  for (Side side : {Side::Left, Side::Right}) {
    for (JointRole role : {JointRole::HipPitch, JointRole::Knee, JointRole::ShoulderYaw}) {
      const int j = q(side, role);
      const core::CubicSpline curve = swingCurve(gap_, role);
      auto& b = role == JointRole::ShoulderYaw ? rot : legs;
      if (blend)
        b->addPrimitive(j, blendInto(j, curve, t0, T));
      else  // the designed cycle (the approach ends at its first posture)
        b->addPrimitive(j, curve);
    }
  }
  c.drive(std::move(legs));
  c.drive(std::move(rot));
  hc_->startCoordinator(swing_name_, t);
}

Eigen::Vector2d BrachiationController::freeArmFold(int gap) const {
  // Straight overhead, the arm that let go brought its open hook onto the branch the other hand
  // holds during the secondary swing: palm and floor hung on it by contact (100-200 N) and the
  // next reach could not pull the hand free (docs/brachiation.md, "The free hand after a catch").
  // Folded, its hook waits straight below that branch in the body frame (on the line from the
  // branch through the shoulders, whatever the swing angle), its enclosure the style's
  // `free_hook_clearance` below the branch's underside.
  const SwingParams& sp = params_.swing;
  const Eigen::Vector2d straight(sp.return_shoulder_pitch, sp.return_elbow);
  const Gap& g = gaps_[gap];
  const int fs = robots::sideIndex(g.free), ss = robots::sideIndex(g.support);
  const double clearance = params_.design(style_).free_hook_clearance;
  if (clearance < 0.0 || hook_link_[fs] < 0 || hook_link_[ss] < 0 || !hooks_[fs].valid) return straight;
  Eigen::VectorXd hanging = Eigen::VectorXd::Zero(model_->dof());
  for (Side side : {Side::Left, Side::Right}) {
    hanging[q(side, JointRole::ShoulderPitch)] = sp.return_shoulder_pitch;
    hanging[q(side, JointRole::ShoulderRoll)] = sp.return_shoulder_roll;
    hanging[q(side, JointRole::Elbow)] = sp.return_elbow;
  }
  const world::HookGeometry& hook = hooks_[fs];
  const std::array<int, 2> joints{q(g.free, JointRole::ShoulderPitch), q(g.free, JointRole::Elbow)};
  const double r = world_->branches[g.from_branch].radius;
  const Eigen::Vector3d support = model_->linkPoses(Eigen::Isometry3d::Identity(), hanging)[hook_link_[ss]].translation();
  // The free grip point in the base frame (x, z) less its goal: below the support's grip by the
  // radius, the clearance and how far the hook's enclosure (floor to mouth) reaches above it.
  const auto residual = [&](const Eigen::Vector2d& a) {
    Eigen::VectorXd qa = hanging;
    qa[joints[0]] = a[0];
    qa[joints[1]] = a[1];
    const Eigen::Isometry3d X_BH = model_->linkPoses(Eigen::Isometry3d::Identity(), qa)[hook_link_[fs]];
    const double up = (X_BH.rotation() * hook.R_BG).col(2).z();  // grip z along base z
    double top = hook.mouth * up;
    if (std::isfinite(hook.floor)) top = std::max(top, hook.floor * up);
    const double drop = r + clearance + top;
    return Eigen::Vector2d(X_BH.translation().x() - support.x(), X_BH.translation().z() - (support.z() - drop));
  };
  const robots::Joint& elbow = model_->joints()[model_->movableJoints()[joints[1]]];
  Eigen::Vector2d a(sp.return_shoulder_pitch + 0.3, std::min(elbow.upper, sp.return_elbow + 0.6));
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d e = residual(a);
    if (e.norm() < 1e-6) break;
    Eigen::Matrix2d J;
    constexpr double h = 1e-5;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d ah = a;
      ah[k] += h;
      J.col(k) = (residual(ah) - e) / h;
    }
    a -= J.fullPivLu().solve(e);
    a[1] = std::clamp(a[1], elbow.lower, elbow.upper);
  }
  return residual(a).norm() < 1e-3 ? a : straight;
}

double BrachiationController::restingAt(int gap, Side side, JointRole role, double start) const {
  // A later gap's free arm starts folded below the branch (freeArmFold); where it comes back to is
  // the straight hanging posture, the start of the first gap's reach.
  const SwingParams& sp = params_.swing;
  if (gap == 0 || side != gaps_[gap].free || params_.design(style_).free_hook_clearance < 0.0) return start;
  if (ready_.at_catch && ready_gap_ == gap) return start;  // it never folded
  if (role == JointRole::ShoulderPitch) return sp.return_shoulder_pitch;
  if (role == JointRole::Elbow) return sp.return_elbow;
  return start;
}

void BrachiationController::buildArmReturn(int gap) {
  // Both arms go back to the hanging posture during the secondary swing, so that the next
  // locomotion starts from the posture the preliminary swing gives (mirrored) instead of from
  // the end of the previous reach and lift.
  const SwingParams& sp = params_.swing;
  auto& c = hc_->addCoordinator("arm_return" + suffix(gap), sp.arm_return_time);
  const Eigen::VectorXd& now = hc_->desiredPositions();
  auto arms = std::make_unique<SplineBehaviour>("arm_return" + suffix(gap));
  const double T = sp.arm_return_time;
  const Eigen::Vector2d fold = freeArmFold(gap);
  for (Side side : {Side::Left, Side::Right}) {
    const bool free = side == gaps_[gap].free;
    for (const auto& [role, target] :
         {std::pair<JointRole, double>{JointRole::ShoulderPitch, free ? fold[0] : sp.return_shoulder_pitch},
          {JointRole::ShoulderRoll, sp.return_shoulder_roll},
          {JointRole::Elbow, free ? fold[1] : sp.return_elbow}}) {
      const int j = q(side, role);
      arms->addPrimitive(j, knots(T, {0, 1}, {now[j], target}, "arm return"));
    }
  }
  c.drive(std::move(arms));
}

void BrachiationController::buildLocomotion(int gap) {
  const Gap& g = gaps_[gap];
  const LocomotionDesign& design = params_.design(style_);
  const double T = design.duration;
  const Eigen::VectorXd& now = hc_->desiredPositions();
  const std::string sf = suffix(gap);
  auto& c = hc_->addCoordinator("locomotion" + sf, T);
  for (const BehaviourSpec& spec : design.behaviours) {
    auto behaviour = std::make_unique<SplineBehaviour>(spec.name + sf);
    for (const PrimitiveSpec& p : spec.primitives) {
      const Side one = p.limb == Limb::Support ? g.support : g.free;
      const std::array<Side, 2> both{Side::Left, Side::Right};
      const std::size_t count = p.limb == Limb::Both ? 2 : 1;
      const double m = p.mirror == Mirror::Support ? sign(g.support)
                       : p.mirror == Mirror::Free  ? sign(g.free)
                                                   : 1.0;
      for (std::size_t k = 0; k < count; ++k) {
        const Side side = p.limb == Limb::Both ? both[k] : one;
        const int j = q(side, p.joint);
        std::vector<double> values;
        for (const auto& v : p.value)
          values.push_back(!v ? (values.empty() ? now[j] : restingAt(gap, side, p.joint, now[j]))
                           : *v == 0.0 ? *v
                                       : *v * m);
        const core::CubicSpline y = knots(T, p.at, values, spec.name);
        const double tau = coefficient(gap, spec.name, core::CoefficientRef::Kind::RelativeTiming);
        const double r = coefficient(gap, spec.name, core::CoefficientRef::Kind::Activation);
        const bool early = tau < 1.0 && tau > 0.0 && std::abs(r) > 1e-6;
        behaviour->addPrimitive(j, early ? retimedFrom(j, y, (1.0 - tau) * T, r) : y);
      }
    }
    c.drive(std::move(behaviour));
  }
  addOpenHook(gap, c);
  std::vector<core::CoefficientRef> refs;
  for (const CoefficientSpec& cs : params_.coefficients) refs.push_back({cs.behaviour + sf, cs.kind});
  core::applyCoefficients(c, refs, coefficients_[gap]);
}

void BrachiationController::addOpenHook(int gap, core::BehaviourCoordinator& c) {
  // The free hook reaches with its finger open: the enclosure the grasp tests and the reach servo
  // aims at is the hook's at q = 0. A handover can leave the finger closed (ground_to_hang closes
  // both on the branch): it opens from the start of the window, along a clamped cubic whose peak
  // rate is grasp.finger_open_rate of its velocity limit (a clamped cubic over T peaks at
  // 1.5 |b - a| / T).
  const int j = semantics_->q(gaps_[gap].free, JointRole::Gripper);
  if (j < 0 || !params_.grasp.open_free_finger) return;
  const double open = model_->joints()[model_->movableJoints()[j]].lower;
  const double from = hc_->desiredPositions()[j], T = duration();
  if (from <= open) return;
  const double Tb = std::min(T, 1.5 * (from - open) / (params_.grasp.finger_open_rate * velocity_limit_[j]));
  auto hook = std::make_unique<SplineBehaviour>("open_hook" + suffix(gap));
  hook->addPrimitive(j, Tb >= T ? knots(T, {0, 1}, {from, open}, "open hook")
                                : knots(T, {0, Tb / T, 1}, {from, open, open}, "open hook"));
  c.drive(std::move(hook));
}

double BrachiationController::coefficient(int gap, const std::string& behaviour,
                                          core::CoefficientRef::Kind kind) const {
  for (std::size_t i = 0; i < params_.coefficients.size(); ++i)
    if (params_.coefficients[i].behaviour == behaviour && params_.coefficients[i].kind == kind)
      return coefficients_[gap][static_cast<int>(i)];
  return 1.0;
}

core::CubicSpline BrachiationController::retimedFrom(int j, const core::CubicSpline& y, double s0,
                                                     double r) const {
  // With tau < 1 the window opens s0 before the coordinator starts, so at its start eq. (1)-(3)
  // would give O(s0) = b(s0) + r (y(s0) - b(s0)) (b: the base line), not the desired position in
  // force y(0). From s0 on the primitive gets delta(s) = A w((s - s0) / B) with r A = y(0) - O(s0):
  // the output starts there and blends into the retimed motion within B, the offset's rate within
  // approach_rate of the velocity limit (the motion keeps its own velocity: no position step, and
  // no catching up a motion started at rest). Before s0 (never output) a cubic bridge from
  // delta(0) = 0 keeps y's start value and with it the base line.
  const double T = y.endTime(), y0 = y.value(0.0), y1 = y.value(T);
  const double b0 = y0 + (y1 - y0) * s0 / T;
  const double A = (y0 - (b0 + r * (y.value(s0) - b0))) / r;
  // The offset's rate peaks at 1.5 |r A| / B: within approach_rate of the velocity limit, and
  // within what the retimed motion's own fastest rate leaves of the limit.
  double fastest = 0.0;
  for (int i = 0; i <= 48; ++i) {
    const double s = s0 + (T - s0) * i / 48;
    fastest = std::max(fastest, std::abs((y1 - y0) / T + r * (y.derivative(s) - (y1 - y0) / T)));
  }
  const double limit = velocity_limit_[j];
  const double share = std::min(params_.swing.approach_rate * limit, std::max(0.1 * limit, limit - fastest));
  const double B = std::min(T - s0, std::max(0.1 * T, 1.5 * std::abs(r * A) / share));
  const auto smooth = [](double u) { return u * u * (3.0 - 2.0 * u); };
  const auto delta = [&](double s) {
    return s < s0 ? A * smooth(s / s0) : A * (1.0 - smooth(std::min(1.0, (s - s0) / B)));
  };
  std::vector<double> t, v;
  const int m = 48;
  for (int i = 0; i <= m; ++i) t.push_back(T * i / m);
  auto at = std::lower_bound(t.begin(), t.end(), s0);  // a knot exactly at the coordinator's start
  if (at != t.end() && *at - s0 < 0.25 * T / m)
    *at = s0;
  else if (at != t.begin() && s0 - *(at - 1) < 0.25 * T / m)
    *(at - 1) = s0;
  else
    t.insert(at, s0);
  for (double s : t) v.push_back(y.value(s) + delta(s));
  return core::CubicSpline::clamped(t, v, 0.0, 0.0, "retimed start");
}

void BrachiationController::beginLocomotion(double t) {
  // The swing halts now: the joints locomotion does not drive hold the desired positions in
  // force, as a trial restored from the snapshot taken here holds them.
  if (!swing_name_.empty()) hc_->stopCoordinator(swing_name_, t);
  if (returning_) hc_->stopCoordinator("arm_return" + suffix(gap_), t);
  returning_ = false;
  buildLocomotion(gap_);
  hc_->startCoordinator("locomotion" + suffix(gap_), t);
  loco_start_ = t;
  if (gap_ == 0) events_.locomotion_start = t;
  armed_ = false;
  force_since_ = -1.0;
  phase_ = Phase::Locomotion;
}

bool BrachiationController::swingExtreme(const RobotState& state, double* amplitude) {
  const auto& frames = state.tracker->frames();
  const int hand = hand_marker_[robots::sideIndex(gaps_[gap_].support)];
  const SwingParams& sp = params_.swing;
  bool found = false;
  for (; frames_seen_ < frames.size(); ++frames_seen_) {
    const auto& f = frames[frames_seen_];
    const Eigen::Vector3d d = markerCog(*semantics_, f) - f.positions[hand];
    theta_.push_back(std::atan2(d.x(), -d.z()));
    const std::size_t k = theta_.size();
    // A back extreme: the swing angle turns from decreasing to increasing, at least a fraction of
    // a period after the previous one (legs moving relative to the trunk ripple the angle).
    if (k >= 3 && theta_[k - 2] < theta_[k - 3] && theta_[k - 1] >= theta_[k - 2] &&
        theta_[k - 2] < -sp.extreme_threshold && f.time - last_extreme_ > sp.extreme_spacing * sp.period) {
      last_extreme_ = f.time;
      *amplitude = -theta_[k - 2];
      found = true;
    }
  }
  return found;
}

ModeResult BrachiationController::updateSwing(Tick& tick) {
  const double t = tick.in.t;
  const SwingParams& sp = params_.swing;
  double amp = 0.0;
  if (t < swing_from_) {  // approaching the swing's first posture: extremes do not count yet
    swingExtreme(tick.state(), &amp);
    last_extreme_ = -1e9;
    return ModeResult::running();
  }
  // Only the first cycle of a secondary swing is the latter half; later cycles are whole and
  // phase-locked to the back extremes like the preliminary swing. The preliminary swing's
  // restarts keep the designed cycle (a step of about 0.01 rad at a back extreme, 1.2-1.4x the
  // velocity limit for one tick): blending them changed the swing snapshot of every world, and
  // with it learning that had been measured (docs/brachiation.md).
  const auto restartSwing = [&] { startSwingCycle(t, 0.0, gap_ > 0); };
  if (swingExtreme(tick.state(), &amp)) {
    amplitudes_.push_back(amp);
    ++cycles_;
    if (amp >= (gap_ == 0 ? sp.required_amplitude : sp.secondary_required)) {
      // Locomotion starts at the next tick, so that a snapshot taken now (after this update,
      // before the step) precedes everything locomotion does.
      ready_gap_ = gap_;
      ready_.q_des = hc_->desiredPositions();
      ready_.at_catch = false;
      ready_.knee_floors = knee_floor_;
      ready_.floor_now = floor_now_;
      tick.ready_tick = true;
      beginLocomotion(t + tick.in.dt);
    } else if (cycles_ > sp.max_cycles) {
      phase_ = Phase::Failed;
      return ModeResult::failed(FailureReason::Timeout,
                                "the swing did not reach the required amplitude (gap " +
                                    std::to_string(gap_ + 1) + ", last back extreme " +
                                    std::to_string(amp).substr(0, 5) + " rad)");
    } else {
      restartSwing();
    }
  } else if (hc_->coordinatorFinished(swing_name_)) {
    restartSwing();  // free-running until the swing shows extremes
  }
  return ModeResult::running();
}

ModeResult BrachiationController::updateLocomotion(Tick& tick) {
  const double t = tick.in.t;
  const Gap& g = gaps_[gap_];
  const GraspParams& gp = params_.grasp;
  // Gap 0 releases the free hand here; on later gaps it let go when the previous catch was
  // confirmed, so the gap's locomotion time runs from its coordinator's start.
  if (std::isnan(events_.release[gap_])) {
    if (tick.holds(g.free)) tick.open(g.free);
    events_.release[gap_] = t;
  }
  // Arm the reflex only once the hand is clear of the branches it just left (the support
  // branch, and for later gaps the branch the free hand released at the previous catch).
  const Eigen::Vector3d& grip = tick.state().hook(g.free).grip_point_W;
  bool clear = world::branchSurfaceDistance(world_->branches[g.from_branch], grip) > gp.arm_clearance;
  if (gap_ > 0)
    clear = clear && world::branchSurfaceDistance(world_->branches[gaps_[gap_ - 1].from_branch], grip) >
                         gp.arm_clearance;
  if (!armed_ && !tick.holds(g.free) && clear) {
    tick.out.gripper(g.free, GripperCommand::Arm);
    armed_ = true;
  }
  if (tick.holds(g.free)) {
    if (tick.held(g.free) != g.to_branch) {
      phase_ = Phase::Failed;
      return ModeResult::failed(FailureReason::MissedGrasp,
                                "the free hand closed on the wrong branch (" +
                                    world_->branches[tick.held(g.free)].name + " instead of " +
                                    world_->branches[g.to_branch].name + ")");
    }
    phase_ = Phase::Caught;
    caught_at_ = t;
    events_.catch_time[gap_] = t;
  } else if (t > loco_start_ + duration() + gp.give_up_after) {
    phase_ = Phase::Failed;
    return ModeResult::failed(FailureReason::MissedGrasp, "the free hand missed the target branch");
  }
  return ModeResult::running();
}

void BrachiationController::beginNextGap(double t) {
  ++gap_;
  theta_.clear();
  cycles_ = 0;
  last_extreme_ = t;  // the catch itself is no back extreme of the new swing
  swing_cycle_ = 0;
  startSwingCycle(t, 0.5, true);  // the latter half: the legs are in front, as locomotion left them
  buildArmReturn(gap_);
  hc_->startCoordinator("arm_return" + suffix(gap_), t);
  returning_ = true;
  fade_from_ = servo_offset_;  // the reach correction fades out while the arms return
  fade_start_ = t;
  phase_ = Phase::Swing;
}

double BrachiationController::swingAngleAbout(const RobotState& state, Side hand) const {
  const auto& frames = state.tracker->frames();
  if (frames.empty()) return 0.0;
  const auto& f = frames.back();
  const Eigen::Vector3d d = markerCog(*semantics_, f) - f.positions[hand_marker_[robots::sideIndex(hand)]];
  return std::atan2(d.x(), -d.z());
}

void BrachiationController::continueAtCatch(Tick& tick) {
  // As a trial restored at this point starts (onActivate): the behaviours restart from the
  // desired positions in force, the reach correction folded into them.
  const double t = tick.in.t;
  ++gap_;
  theta_.clear();
  cycles_ = 0;
  last_extreme_ = t;
  swing_cycle_ = 0;
  swing_name_.clear();
  returning_ = false;
  ready_gap_ = gap_;
  ready_.q_des = hc_->desiredPositions() + servo_offset_;
  ready_.knee_floors = knee_floor_;
  ready_.floor_now = floor_now_;
  ready_.at_catch = true;
  tick.ready_tick = true;
  hc_ = std::make_unique<core::HierarchicalController>(ready_.q_des);
  servo_offset_.setZero();
  servo_rate_.setZero();
  fade_start_ = -1.0;
  beginLocomotion(t + tick.in.dt);
}

ModeResult BrachiationController::updateCaught(Tick& tick) {
  const double t = tick.in.t;
  const Gap& g = gaps_[gap_];
  const GraspParams& gp = params_.grasp;
  // The arm force sensor must confirm that the new branch carries load before letting go.
  if (tick.state().hook(g.free).grasp_force.norm() > gp.catch_force) {
    if (force_since_ < 0.0) force_since_ = t;
    if (t - force_since_ >= gp.confirm_time) {
      tick.open(g.support);
      events_.confirmed[gap_] = t;
      ++gaps_done_;
      const double behind = -swingAngleAbout(tick.state(), g.free);
      const double go_on = params_.design(style_).continue_at_catch;
      if (gap_ + 1 < static_cast<int>(gaps_.size()) && go_on > 0.0 && behind >= go_on)
        continueAtCatch(tick);
      else if (gap_ + 1 < static_cast<int>(gaps_.size()))
        beginNextGap(t);
      else
        phase_ = Phase::Done;
    }
  } else {
    force_since_ = -1.0;
    if (t - caught_at_ > gp.confirm_timeout) {
      phase_ = Phase::Failed;
      return ModeResult::failed(FailureReason::MissedGrasp, "the force sensor never confirmed the catch");
    }
  }
  return ModeResult::running();
}

Eigen::Vector2d BrachiationController::servoStep(const RobotState& state, const ReachServo& rs) const {
  const Gap& g = gaps_[gap_];
  const int side = robots::sideIndex(g.free);
  const world::HookGeometry& hook = hooks_[side];
  const world::BranchSpec& branch = world_->branches[g.to_branch];
  const Eigen::Vector3d axis = branch.direction.normalized();
  const Eigen::Isometry3d X_WH = model_->linkPoses(state.X_WBase, state.q)[hook_link_[side]];
  const Eigen::Vector3d p = X_WH.translation();
  const Eigen::Vector3d on_axis = branch.center + axis * axis.dot(p - branch.center);
  if ((on_axis - p).norm() > rs.engage) return Eigen::Vector2d::Zero();
  // The branch in the grip frame, and where it should be: the middle of the enclosure. While it
  // is off the middle across the hook, the mouth first stays clear beyond it.
  const Eigen::Matrix3d R_WG = X_WH.rotation() * hook.R_BG;
  const Eigen::Vector3d c = R_WG.transpose() * (on_axis - p);
  const double r = branch.radius;
  const double x_mid = 0.5 * (hook.behind + hook.ahead);
  double z_goal = std::isfinite(hook.floor) ? 0.5 * (hook.floor + hook.mouth) : hook.mouth - 2.0 * r;
  if (std::abs(c.x() - x_mid) > entryWidth(hook, r)) z_goal = hook.mouth + r + rs.clearance;
  Eigen::Vector3d e = R_WG * Eigen::Vector3d(c.x() - x_mid, 0.0, c.z() - z_goal);
  e -= axis * axis.dot(e);  // along the branch the hook may sit anywhere
  return reachStep(state, hook_link_[side], {q(g.free, JointRole::ShoulderPitch), q(g.free, JointRole::Elbow)},
                   p + e, axis, rs.damping);
}

Eigen::Vector2d BrachiationController::reachStep(const RobotState& state, int hook_link, std::array<int, 2> joints,
                                                 const Eigen::Vector3d& goal, const Eigen::Vector3d& axis,
                                                 double damping) const {
  // The shoulder's joints meet in one point s, so the grip point's distance from s depends on the
  // elbow alone: the elbow comes from the reach |goal - s| (bisection over its range on the
  // model's forward kinematics), the shoulder pitch then turns the arm towards the goal (damped,
  // across the branch). A Jacobian of both joints at once is singular with the arm straight: it
  // cannot shorten the reach there, and the hook hung over the branch out of reach of its mouth.
  const robots::Joint& pitch = model_->joints()[model_->movableJoints()[joints[0]]];
  const robots::Joint& elbow = model_->joints()[model_->movableJoints()[joints[1]]];
  const Eigen::Vector3d s = model_->linkPoses(state.X_WBase, state.q)[pitch.child_link].translation();
  const auto grip = [&](double qe, double dp) {
    Eigen::VectorXd qh = state.q;
    qh[joints[1]] = qe;
    qh[joints[0]] += dp;
    return Eigen::Vector3d(model_->linkPoses(state.X_WBase, qh)[hook_link].translation());
  };
  const double reach = (goal - s).norm();
  double lo = elbow.lower, hi = elbow.upper;  // the reach shortens as the elbow flexes
  const bool shortens = (grip(hi, 0.0) - s).norm() < (grip(lo, 0.0) - s).norm();
  for (int k = 0; k < 30; ++k) {
    const double mid = 0.5 * (lo + hi);
    (((grip(mid, 0.0) - s).norm() > reach) == shortens ? lo : hi) = mid;
  }
  const double qe = 0.5 * (lo + hi);
  const Eigen::Vector3d p1 = grip(qe, 0.0);
  constexpr double h = 1e-4;
  Eigen::Vector3d v = (grip(qe, h) - p1) / h;
  v -= axis * axis.dot(v);
  Eigen::Vector3d d = goal - p1;
  d -= axis * axis.dot(d);
  return {v.dot(d) / (v.squaredNorm() + damping * damping), qe - state.q[joints[1]]};
}

void BrachiationController::updateServo(const Tick& tick) {
  servo_rate_.setZero();
  const double t = tick.in.t;
  const ReachServo& rs = params_.design(style_).reach_servo;
  const Gap& g = gaps_[gap_];
  const bool active = rs.enabled && phase_ == Phase::Locomotion && t >= loco_start_ + rs.start * duration() &&
                      !tick.holds(g.free) && hook_link_[robots::sideIndex(g.free)] >= 0 &&
                      hooks_[robots::sideIndex(g.free)].valid;
  if (active) {
    fade_start_ = -1.0;
    const Eigen::Vector2d dq = servoStep(tick.state(), rs);
    const std::array<int, 2> joints{q(g.free, JointRole::ShoulderPitch), q(g.free, JointRole::Elbow)};
    for (int k = 0; k < 2; ++k) {
      const int j = joints[k];
      const double cap = rs.max_rate * velocity_limit_[j];
      double rate = std::clamp(rs.gain * dq[k], -cap, cap);
      const double next = std::clamp(servo_offset_[j] + rate * tick.in.dt, -rs.max_offset, rs.max_offset);
      rate = (next - servo_offset_[j]) / tick.in.dt;
      servo_offset_[j] = next;
      servo_rate_[j] = rate;
    }
    return;
  }
  if (fade_start_ < 0.0) return;
  const double T = params_.swing.arm_return_time;
  const double s = std::min(1.0, (t - fade_start_) / T);
  servo_offset_ = fade_from_ * (1.0 - s);
  if (s < 1.0) servo_rate_ = -fade_from_ / T;
}

void BrachiationController::applyKneeFloor(double dt, ControlOutput& out) {
  // The floor follows the gap's at a limited rate, so that the desired knees never step.
  const double target = knee_floor_[std::min<std::size_t>(gap_, knee_floor_.size() - 1)];
  const int kl = q(Side::Left, JointRole::Knee);
  const double cap = params_.swing.approach_rate * velocity_limit_[kl] * dt;
  const double rate = std::clamp(target - floor_now_, -cap, cap) / dt;
  floor_now_ += rate * dt;
  for (Side side : {Side::Left, Side::Right}) {
    const int k = q(side, JointRole::Knee);
    if (out.q_des[k] >= floor_now_) continue;
    out.q_des[k] = floor_now_;
    out.qd_des[k] = rate;
  }
}

ModeResult BrachiationController::onUpdate(const ControlInput& in, ControlOutput& out) {
  Tick tick{in, out, false, {false, false}};
  ModeResult result = ModeResult::running();
  if (phase_ == Phase::Swing) result = updateSwing(tick);
  if (phase_ == Phase::Locomotion && in.t >= loco_start_) result = updateLocomotion(tick);
  if (phase_ == Phase::Caught) result = updateCaught(tick);
  if (phase_ != Phase::Failed && !tick.holds(Side::Left) && !tick.holds(Side::Right)) {
    phase_ = Phase::Failed;
    result = ModeResult::failed(FailureReason::Fell, "the robot fell");
  }
  hc_->update(in.t);
  updateServo(tick);
  out.q_des = hc_->desiredPositions() + servo_offset_;
  out.qd_des = hc_->desiredVelocities() + servo_rate_;
  if (tick.ready_tick) {
    // The tick a swing becomes ready holds its desired positions: a trial restored from the
    // snapshot taken here starts the same way, so it and a run passing through agree exactly
    // (the knee floor applies to both).
    out.q_des = ready_.q_des;
    out.qd_des.setZero();
  }
  applyKneeFloor(in.dt, out);
  locomotion::pressFingersOpen(*model_, params_.grasp.finger_preload, out);
  if (phase_ == Phase::Done) return ModeResult::succeeded("caught the last branch");
  return result;
}

}  // namespace mloco::locomotion::brachiation
