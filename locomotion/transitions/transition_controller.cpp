#include "locomotion/transitions/transition_controller.hpp"

#include <algorithm>
#include <cmath>

#include "core/check.hpp"
#include "core/errors.hpp"
#include "locomotion/quadruped/quadruped_params.hpp"

namespace mloco::locomotion::transitions {
namespace {

const char* kLimbName[kLimbs] = {"left_arm", "right_arm", "left_leg", "right_leg"};

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

double segmentDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

/// Andrew's monotone chain: the hull counter-clockwise, without collinear points.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0.0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

std::string effectorName(robots::EndEffectorKind kind, robots::Side side) {
  const char* what = kind == robots::EndEffectorKind::Knuckle ? "knuckle"
                     : kind == robots::EndEffectorKind::Sole  ? "sole"
                                                              : "hook";
  return std::string("the ") + robots::sideName(side) + " " + what;
}

}  // namespace

Eigen::VectorXd solvePosture(const quadruped::QuadrupedKinematics& kin, Eigen::VectorXd q, double pitch,
                             const Eigen::Vector3d& base, const Contacts& contacts) {
  const Eigen::Matrix3d R_T =
      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix().transpose();
  for (int l = 0; l < kLimbs; ++l) kin.solve(l, R_T * (contacts[l] - base), pitch, q);
  return q;
}

namespace {
Eigen::Isometry3d pitched(double pitch, const Eigen::Vector3d& base) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = base;
  return X;
}
}  // namespace

Contacts contactsOf(const quadruped::QuadrupedKinematics& kin, const Eigen::VectorXd& q, double pitch) {
  const robots::RobotModel& model = kin.model();
  const auto poses = model.linkPoses(pitched(pitch, Eigen::Vector3d::Zero()), q);
  Contacts c;
  for (int l = 0; l < kLimbs; ++l) {
    if (quadruped::isFore(l)) {
      // The knuckle pad as the kinematics places it: the forearm's length below the elbow.
      const quadruped::LimbGeometry& g = kin.limb(l);
      const int forearm = model.joints()[model.movableJoints()[g.q[3]]].child_link;
      const Eigen::Isometry3d& X = poses[forearm];
      c[l] = X.translation() - g.lower * X.linear().col(2);
      continue;
    }
    const robots::EndEffector* e =
        model.semantics().find(robots::EndEffectorKind::Sole, quadruped::limbSide(l));
    MLOCO_DEMAND(e, "a limb without its sole");
    c[l] = poses[e->link].translation();
  }
  return c;
}

Eigen::Vector3d comOf(const robots::RobotModel& model, const Eigen::VectorXd& q, double pitch,
                      const Eigen::Vector3d& base) {
  return model.centreOfMass(model.linkPoses(pitched(pitch, base), q));
}

std::vector<Keyframe> footSteps(const quadruped::QuadrupedKinematics& kin, const Eigen::VectorXd& q,
                                double pitch, const Eigen::Vector3d& base, Contacts& contacts,
                                const Contacts& to, const std::vector<int>& order, double time,
                                double height) {
  std::vector<Keyframe> frames;
  Eigen::VectorXd last = q;
  for (int l : order) {
    const std::string name = std::string("step_") + kLimbName[l];
    Keyframe up;
    up.name = name + "_up";
    up.duration = 0.5 * time;
    contacts[l] = 0.5 * (contacts[l] + to[l]);
    contacts[l].z() = std::max(contacts[l].z(), to[l].z()) + height;
    up.q = solvePosture(kin, last, pitch, base, contacts);
    Keyframe down;
    down.name = name + "_down";
    down.duration = 0.5 * time;
    contacts[l] = to[l];
    down.q = solvePosture(kin, up.q, pitch, base, contacts);
    last = down.q;
    frames.push_back(std::move(up));
    frames.push_back(std::move(down));
  }
  return frames;
}

bool knucklesDown(const RobotState& state) {
  for (robots::Side side : {robots::Side::Left, robots::Side::Right}) {
    const EndEffectorState* e = state.endEffector(robots::EndEffectorKind::Knuckle, side);
    if (!e || !e->contact.in_contact) return false;
  }
  return true;
}

double distanceOutsideHull(std::vector<Eigen::Vector2d> points, const Eigen::Vector2d& p) {
  if (points.empty()) return INFINITY;
  const std::vector<Eigen::Vector2d> hull = convexHull(std::move(points));
  if (hull.size() == 1) return (hull[0] - p).norm();
  if (hull.size() == 2) return segmentDistance(hull[0], hull[1], p);
  bool inside = true;
  double d = INFINITY;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    if (cross(a, b, p) < 0.0) inside = false;
    d = std::min(d, segmentDistance(a, b, p));
  }
  return inside ? 0.0 : d;
}

Stability checkStability(const RobotState& state, const EndCondition& end, const SettleParams& p) {
  using robots::Side;
  for (auto kind : end.contacts)
    for (Side side : {Side::Left, Side::Right}) {
      const EndEffectorState* e = state.endEffector(kind, side);
      if (!e || !e->contact.in_contact) return {false, effectorName(kind, side) + " is not on the ground"};
    }
  for (auto kind : end.free)
    for (Side side : {Side::Left, Side::Right}) {
      const EndEffectorState* e = state.endEffector(kind, side);
      if (e && e->contact.in_contact) return {false, effectorName(kind, side) + " is still on the ground"};
    }
  std::vector<Eigen::Vector2d> support;
  for (const auto& e : state.end_effectors)
    if (e.contact.in_contact) support.push_back(e.contact.cop.head<2>());
  const double outside = distanceOutsideHull(support, state.com.head<2>());
  if (outside > p.support_margin)
    return {false, "the COM is " + std::to_string(outside) + " m outside the support"};
  if (state.com_velocity.norm() > p.max_com_speed) return {false, "the COM is moving"};
  if (state.qd.size() && state.qd.cwiseAbs().maxCoeff() > p.max_joint_rate)
    return {false, "the joints are moving"};
  return {true, ""};
}

TransitionController::TransitionController(std::string name, TransitionsParams params)
    : ModeController(std::move(name)), params_(params) {}

void TransitionController::onConfigure(const ModeContext& context) {
  model_ = context.model;
  kin_ = std::make_unique<quadruped::QuadrupedKinematics>(*context.model);
  stance_ = kin_->stance(quadruped::QuadrupedParams::defaults().stance);
}

std::string TransitionController::phaseName() const {
  if (next_ == 0) return "";
  if (sequence_end_ >= 0.0) return "settle";
  return frames_[next_ - 1].name;
}

double TransitionController::stretched(const Keyframe& k, const Eigen::VectorXd& from) const {
  double T = k.duration;
  for (int l = 0; l < kLimbs; ++l) {
    const double share = std::max(k.window[l][1] - k.window[l][0], 1e-3);
    for (int j : kin_->limb(l).q) {
      const robots::Joint& joint = model_->joints()[model_->movableJoints()[j]];
      if (joint.velocity <= 0.0) continue;
      // A clamped cubic from rest to rest peaks at 1.5 times its mean rate.
      T = std::max(T, 1.5 * std::abs(k.q[j] - from[j]) / (params_.rate_budget * joint.velocity * share));
    }
  }
  return T;
}

void TransitionController::build(const Eigen::VectorXd& q0, double) {
  hc_ = std::make_unique<core::HierarchicalController>(q0);
  durations_.clear();
  Eigen::VectorXd from = q0;
  for (const Keyframe& k : frames_) {
    MLOCO_DEMAND(k.q.size() == q0.size(), "a transition keyframe of the wrong size");
    const double T = stretched(k, from);
    durations_.push_back(T);
    core::BehaviourCoordinator& c = hc_->addCoordinator(k.name, T);
    for (int l = 0; l < kLimbs; ++l) {
      auto b = std::make_unique<core::BehaviourController>(k.name + "_" + kLimbName[l]);
      for (int j : kin_->limb(l).q)
        b->addPrimitive(j, core::CubicSpline::clamped({0.0, T}, {from[j], k.q[j]}, 0.0, 0.0, k.name));
      const std::string name = b->name();
      c.drive(std::move(b));
      c.setTiming(name, core::TimingShift::absolute(k.window[l][0] * T, (k.window[l][1] - 1.0) * T));
    }
    from = k.q;
  }
}

void TransitionController::begin(const RobotState& state, const Eigen::VectorXd& q0) {
  frames_ = plan(state, q0);
  MLOCO_DEMAND(!frames_.empty(), "a transition without phases");
  build(q0, state.t);
  next_ = 0;
  phase_end_ = state.t;
  sequence_end_ = -1.0;
  stable_since_ = -1.0;
  last_why_.clear();
}

void TransitionController::onActivate(const RobotState& state, const Handover& handover) {
  attempt_ = 1;
  gain_ = ankle_gain_ = 1.0;
  begin(state, handover.q_des);
}

ModeResult TransitionController::attemptFailed(const RobotState& state, const std::string& why) {
  if (attempt_ >= attempts()) {
    const std::string tries = attempt_ > 1 ? " (attempt " + std::to_string(attempt_) + ")" : "";
    return ModeResult::failed(FailureReason::Timeout, why + tries);
  }
  ++attempt_;
  const Eigen::VectorXd q = hc_->desiredPositions();  // a copy: begin() replaces hc_
  begin(state, q);
  return ModeResult::running();
}

void TransitionController::schedule(const RobotState& state) {
  while (next_ < static_cast<int>(frames_.size()) && state.t >= phase_end_) {
    const Keyframe& k = frames_[next_];
    if (k.start_when && !k.start_when(state)) return;
    const double start = k.start_when ? state.t : phase_end_;
    hc_->startCoordinator(k.name, start);
    phase_end_ = start + durations_[next_];
    gain_ = k.gain_scale;
    ankle_gain_ = k.ankle_gain_scale;
    ++next_;
  }
  if (next_ == static_cast<int>(frames_.size()) && sequence_end_ < 0.0 && state.t >= phase_end_)
    sequence_end_ = phase_end_;
}

ModeResult TransitionController::onUpdate(const ControlInput& in, ControlOutput& out) {
  const RobotState& state = *in.state;
  if (auto why = fallen(state)) return ModeResult::failed(FailureReason::Fell, *why);
  schedule(state);
  hc_->update(in.t);
  out.q_des = hc_->desiredPositions();
  out.qd_des = hc_->desiredVelocities();
  out.gain_scale.setConstant(gain_);
  for (int l = quadruped::LeftHind; l <= quadruped::RightHind; ++l)
    for (int k : {3, 4}) out.gain_scale[kin_->limb(l).q[k]] *= ankle_gain_;
  balance(state, out);
  const double waiting = sequence_end_ < 0.0 ? in.t - phase_end_ : 0.0;
  if (waiting > params_.settle.timeout)
    return attemptFailed(state, "phase '" + frames_[next_].name + "' waited " + std::to_string(waiting) +
                                    " s for its start condition");
  if (sequence_end_ < 0.0) return ModeResult::running();
  const Stability s = checkStability(state, endCondition(), params_.settle);
  if (!s.ok) {
    stable_since_ = -1.0;
    last_why_ = s.why;
  } else if (stable_since_ < 0.0) {
    stable_since_ = in.t;
  }
  if (stable_since_ >= 0.0 && in.t - stable_since_ >= params_.settle.time)
    return ModeResult::succeeded(std::string("the end posture is statically stable") +
                                 (attempt_ > 1 ? " (attempt " + std::to_string(attempt_) + ")" : ""));
  if (in.t - sequence_end_ > params_.settle.timeout)
    return attemptFailed(state, "the end posture did not settle: " + last_why_);
  return ModeResult::running();
}

}  // namespace mloco::locomotion::transitions
