#include "locomotion/transitions/hang_to_ground.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/errors.hpp"
#include "locomotion/transitions/biped_to_quadruped.hpp"

namespace mloco::locomotion::transitions {
namespace {

using robots::JointRole;
using robots::Side;
constexpr Side kSides[2] = {Side::Left, Side::Right};

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Distance of `p` from the convex hull of `pts` (0 inside).
double hullDistance(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  if (pts.empty()) return 1e9;
  std::sort(pts.begin(), pts.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> hull;
  for (int pass = 0; pass < 2; ++pass) {  // Andrew's monotone chain, lower then upper
    const std::size_t base = hull.size();
    for (const auto& q : pts) {
      while (hull.size() >= base + 2 && cross2(hull.back() - hull[hull.size() - 2], q - hull.back()) <= 0.0)
        hull.pop_back();
      hull.push_back(q);
    }
    hull.pop_back();
    std::reverse(pts.begin(), pts.end());
  }
  if (hull.empty()) hull.push_back(pts.front());
  bool inside = hull.size() >= 3;
  double best = 1e9;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    if (cross2(b - a, p - a) < 0.0) inside = false;
    const Eigen::Vector2d ab = b - a;
    const double u = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + u * ab - p).norm());
  }
  return inside ? 0.0 : best;
}

double tilt(const RobotState& s) {
  return std::acos(std::clamp(s.X_WBase.linear()(2, 2), -1.0, 1.0));
}

}  // namespace

bool staticallyStable(const RobotState& s, bool knuckles, double margin, double speed, double rate) {
  std::vector<Eigen::Vector2d> support;
  int soles = 0, pads = 0;
  for (const auto& e : s.end_effectors) {
    if (!e.contact.in_contact) continue;
    if (e.effector->kind == robots::EndEffectorKind::Sole)
      ++soles;
    else if (e.effector->kind == robots::EndEffectorKind::Knuckle)
      ++pads;
    else
      continue;
    support.push_back(e.contact.cop.head<2>());
  }
  if (soles < 2 || (knuckles && pads < 2)) return false;
  return hullDistance(support, s.com.head<2>()) <= margin && s.com_velocity.norm() < speed &&
         s.w_WBase.norm() < rate;
}

HangToGround::HangToGround(bool quadruped, HangToGroundParams params)
    : ModeController(quadruped ? "hang_to_quadruped" : "hang_to_biped"),
      quadruped_(quadruped),
      params_(params) {}

void HangToGround::onConfigure(const ModeContext& context) {
  model_ = context.model;
  groups_ = limbGroups(*model_, name());
  const auto& sem = model_->semantics();
  for (Side side : kSides)
    if (!sem.find(robots::EndEffectorKind::Sole, side))
      throw core::InputError(sem.source(), "end_effectors", name() + " needs a sole on each side");
  // Both land into the stand; the quadruped then places its knuckles as biped_to_quadruped does.
  if (!sem.posture("stand"))
    throw core::InputError(sem.source(), "postures", name() + " needs the posture 'stand'");
  end_posture_ = sem.apply("stand", Eigen::VectorXd::Zero(model_->dof()));
  if (quadruped_) {
    knuckles_ = std::make_unique<BipedToQuadruped>();
    knuckles_->configure(context);
  }
  body_ = std::make_unique<StandingBody>(*model_, context.world->gravity);
  world_ = context.world;
  const auto links = model_->linkPoses(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model_->dof()));
  for (int k = 0; k < 2; ++k) {
    const robots::EndEffector* hook = sem.find(robots::EndEffectorKind::Hook, kSides[k]);
    if (!hook) throw core::InputError(sem.source(), "end_effectors", name() + " needs a hook on each side");
    const int pitch = sem.requireQ(kSides[k], JointRole::ShoulderPitch, name());
    const int shoulder = model_->joints()[model_->movableJoints()[pitch]].child_link;
    arm_length_[k] = (links[hook->link].translation() - links[shoulder].translation()).norm();
    fold_[k] = foldedElbow(kSides[k], hook->link, shoulder);
  }
}

double HangToGround::foldedElbow(Side side, int hook, int shoulder) const {
  // The elbow flexion that brings the grip point within half the arm's length of the shoulder.
  const int elbow = model_->semantics().requireQ(side, JointRole::Elbow, name());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model_->dof());
  double best = 0.0;
  for (double a = 0.0; a <= M_PI; a += 0.02) {
    q[elbow] = a;
    const auto links = model_->linkPoses(Eigen::Isometry3d::Identity(), q);
    best = a;
    if ((links[hook].translation() - links[shoulder].translation()).norm() <=
        0.5 * arm_length_[robots::sideIndex(side)])
      break;
  }
  return best;
}

Precondition HangToGround::onCanActivate(const RobotState& state) const {
  if (!state.hook(Side::Left).holding() && !state.hook(Side::Right).holding())
    return Precondition::no("no hook holds a branch");
  return Precondition::yes();
}

Eigen::VectorXd HangToGround::legsFlexed(Eigen::VectorXd q, double flex) const {
  const auto& sem = model_->semantics();
  for (Side side : kSides) {
    q[sem.q(side, JointRole::HipRoll)] = 0.0;
    q[sem.q(side, JointRole::HipPitch)] = -flex;
    q[sem.q(side, JointRole::Knee)] = 2.0 * flex;
    q[sem.q(side, JointRole::AnklePitch)] = -flex;
    q[sem.q(side, JointRole::AnkleRoll)] = 0.0;
  }
  return q;
}

void HangToGround::openOtherHooks(const RobotState& s, ControlOutput& out) const {
  for (int k = 0; k < 2; ++k)
    if (s.hooks[k].present && s.hooks[k].holding() && !held_[k]) out.gripper(kSides[k], GripperCommand::Open);
}

Eigen::Vector3d HangToGround::landingDirection(const RobotState& s) const {
  const world::BranchSpec& b = world_->branches[branch_];
  Eigen::Vector3d n = b.direction.cross(Eigen::Vector3d::UnitZ());
  n.z() = 0.0;
  n.normalize();
  const double side = has_landing_ ? (landing_target_ - b.center.head<2>()).dot(n.head<2>())
                                   : n.dot(s.X_WBase.linear().col(0));
  return side < 0.0 ? Eigen::Vector3d(-n) : n;
}

bool HangToGround::swingTurnsBack(const RobotState& s) const {
  // The one-hand hang as a pendulum about the holding hook: the reach starts where the swing
  // turns behind the hook (the COM `e` behind it, its rate `v` along the landing direction
  // just turned forward), so the body swings forward onto feet planted ahead of it and the
  // ground brakes the swing; or at once when the swing's amplitude sqrt(e^2 + v^2 L / g) is
  // below `still_amplitude`.
  const int k = held_[0] ? 0 : 1;
  const Eigen::Vector3d grip = s.hooks[k].grip_point_W;
  const double e = (s.com - grip).dot(landing_), v = s.com_velocity.dot(landing_);
  const double depth = std::max(grip.z() - s.com.z(), 0.1);
  if (std::sqrt(e * e + v * v * depth / world_->gravity) < params_.still_amplitude) return true;
  return e < 0.0 && v >= 0.0 && v < params_.turn_speed;
}

void HangToGround::faceLanding(const RobotState& s) {
  // The holding arm points up along the trunk's z axis, about which its shoulder yaw turns: with
  // the hand held by the hook, turning the yaw by d turns the trunk by -d about the arm.
  if (params_.face_landing <= 0.0) return;
  Eigen::Vector3d fwd = s.X_WBase.linear().col(0);
  fwd.z() = 0.0;
  if (fwd.norm() < 1e-6) return;
  fwd.normalize();
  const double turn = std::atan2(fwd.cross(landing_).z(), fwd.dot(landing_));
  for (int k = 0; k < 2; ++k) {
    if (!held_[k]) continue;
    const int yaw = model_->semantics().q(kSides[k], JointRole::ShoulderYaw);
    target_[yaw] = s.q[yaw] - params_.face_landing * turn;
  }
}

bool HangToGround::braced(const RobotState& s) const {
  if (!phases_->phaseFinished()) return false;
  if (phases_->elapsed(s.t) >= params_.brace_time) return true;
  // The hook has lost the branch (it slips out through its mouth when the touchdown pushes the
  // hand up): nothing holds the body, and waiting for a still stand on the one planted sole only
  // keeps it on one leg until brace_time.
  bool holding = false;
  for (int k = 0; k < 2; ++k) holding = holding || (held_[k] && s.hooks[k].held_branch == branch_);
  if (!holding) return true;
  return staticallyStable(s, false, params_.support_margin, params_.brace_speed, params_.brace_rate);
}

void HangToGround::softenLegs(const ControlInput& in, ControlOutput& out) const {
  // The one-hand touchdown: the legs' sagittal PD gains go down to brace_leg_gain (in over
  // brace_leg_ramp) for brace_min_time and back up over another brace_min_time.
  if (touched_at_ < 0.0 || params_.brace_leg_gain >= 1.0) return;
  const double in_share = std::clamp((in.t - touched_at_) / params_.brace_leg_ramp, 0.0, 1.0);
  const double back = std::clamp((in.t - touched_at_ - params_.brace_min_time) / params_.brace_min_time, 0.0, 1.0);
  const double scale = 1.0 - (1.0 - params_.brace_leg_gain) * in_share * (1.0 - back);
  const auto& sem = model_->semantics();
  for (Side side : kSides)
    for (JointRole role : {JointRole::HipPitch, JointRole::Knee, JointRole::AnklePitch})
      out.gain_scale[sem.q(side, role)] *= scale;
}

void HangToGround::releaseHooks(const ControlInput& in, ControlOutput& out, bool down) {
  const RobotState& s = *in.state;
  if (phases_->phase() == "brace") t0_ += in.t - phases_->phaseStart();  // the timeout is the landing's
  released_ = true;
  released_at_ = in.t;
  if (standing_since_ < 0.0) standing_since_ = in.t;
  for (int k = 0; k < 2; ++k) hold_ahead_[k] = handAhead(s, k);
  hooked_ = false;
  for (int k = 0; k < 2; ++k) hooked_ = hooked_ || (held_[k] && s.hooks[k].held_branch == branch_);
  for (int k = 0; k < 2; ++k)
    if (s.hook(kSides[k]).present) out.gripper(kSides[k], GripperCommand::Open);
  // Soles already down (a low branch): the legs lift the body and the hands rise off the
  // branch (it leaves each open hook under the finger only once the grip point is ~6.5 cm
  // above its axis), then the arms turn forward over it (`clear`) before they swing down.
  startPhase(down ? "steady" : "release", in.t, s);
}

bool HangToGround::touchdown(const RobotState& s) const {
  for (const auto& e : s.end_effectors)
    if (e.effector->kind == robots::EndEffectorKind::Sole && e.contact.in_contact) return true;
  return false;
}

void HangToGround::onActivate(const RobotState& state, const Handover& handover) {
  phases_ = std::make_unique<PhaseSequence>(*model_, groups_, handover.q_des);
  target_ = handover.q_des;
  t0_ = state.t;
  still_since_ = -1.0;
  released_ = false;
  placing_ = false;
  correction_[0] = correction_[1] = 0.0;
  standing_since_ = -1.0;
  touched_at_ = -1.0;
  let_go_ = false;
  branch_ = -1;
  for (const auto& h : state.hooks)
    if (h.holding() && (wanted_branch_ < 0 || branch_ < 0 || h.held_branch == wanted_branch_))
      branch_ = h.held_branch;
  for (int k = 0; k < 2; ++k) held_[k] = state.hooks[k].holding() && state.hooks[k].held_branch == branch_;
  landing_ = landingDirection(state);
  startPhase(held_[0] && held_[1] ? "reach" : "wait", state.t, state);
}

double HangToGround::handAhead(const RobotState& s, int side) const {
  const world::BranchSpec& b = world_->branches[branch_];
  Eigen::Vector3d n = b.direction.cross(Eigen::Vector3d::UnitZ());
  n.z() = 0.0;
  n.normalize();
  if (n.dot(s.X_WBase.linear().col(0)) < 0.0) n = -n;
  return (s.hooks[side].grip_point_W - b.center).dot(n);
}

double HangToGround::liftCrouch(const RobotState& s) const {
  // Height of the hips over the soles for crouch c (the model, the soles level).
  const int sole = model_->semantics().find(robots::EndEffectorKind::Sole, Side::Left)->link;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model_->dof());
  auto height = [&](double c) {
    return -model_->linkPoses(Eigen::Isometry3d::Identity(), legsFlexed(zero, c))[sole].translation().z();
  };
  double grip = 0.0;
  int n = 0;
  for (int k = 0; k < 2; ++k)
    if (held_[k]) grip += s.hooks[k].grip_point_W.z(), ++n;
  grip /= std::max(n, 1);
  const double c_now = 0.5 * s.q[model_->semantics().q(Side::Left, JointRole::Knee)] +
                       0.5 * s.q[model_->semantics().q(Side::Right, JointRole::Knee)];
  const double want = height(0.5 * c_now) + world_->branches[branch_].center.z() + params_.lift_above - grip;
  double best = params_.lift_flex;
  for (double c = params_.lift_flex; c <= 1.0; c += 0.005)
    if (std::abs(height(c) - want) < std::abs(height(best) - want)) best = c;
  return best;
}

bool HangToGround::handsAbove(const RobotState& s) const {
  const double z = world_->branches[branch_].center.z() + params_.clear_above;
  for (int k = 0; k < 2; ++k)
    if (held_[k] && s.hooks[k].grip_point_W.z() <= z) return false;
  return true;
}

void HangToGround::servoHands(const ControlInput& in, ControlOutput& out) {
  // Lift and clear: each hand's place across the branch servoed on its measured grip point (an
  // integral correction of the shoulder pitch, rate limited; kept afterwards, the later phases'
  // targets allow for it): first where it let go, then forward over the branch.
  const std::string& phase = phases_->phase();
  const bool lifting = phase == "lift" || phase == "steady", clearing = phase == "clear";
  const auto& sem = model_->semantics();
  for (int k = 0; k < 2; ++k) {
    double rate = 0.0;
    if ((lifting || clearing) && held_[k]) {
      double want = hold_ahead_[k];
      if (clearing) {
        const double u = std::clamp(phases_->elapsed(in.t) / params_.clear_time, 0.0, 1.0);
        want = clear_from_[k] + (params_.clear_ahead - clear_from_[k]) * u * u * (3.0 - 2.0 * u);
      }
      const double e = handAhead(*in.state, k) - want;
      rate = std::clamp(-params_.servo_gain * e / arm_length_[k], -params_.servo_rate, params_.servo_rate);
    }
    correction_[k] += rate * in.dt;
    const int q = sem.q(kSides[k], JointRole::ShoulderPitch);
    out.q_des[q] += correction_[k];
    out.qd_des[q] += rate;
  }
}

void HangToGround::startPhase(const std::string& name, double t, const RobotState& s) {
  const auto& p = params_;
  const auto& sem = model_->semantics();
  double duration = 0.05;
  if (name == "wait") {
    // One hand holds, the body still swings: the other hook's fingers open and the free arm
    // folds and turns down to horizontal in front (its hand passes under the branch, not into
    // it); then the posture is held until the swing turns back towards the landing side.
    for (int k = 0; k < 2; ++k) {
      if (held_[k]) continue;
      target_[sem.q(kSides[k], JointRole::Gripper)] = 0.0;
      target_[sem.q(kSides[k], JointRole::ShoulderYaw)] = 0.0;
      target_[sem.q(kSides[k], JointRole::ShoulderPitch)] = -M_PI / 2;
      target_[sem.q(kSides[k], JointRole::ShoulderRoll)] = 0.0;
      target_[sem.q(kSides[k], JointRole::Elbow)] = fold_[k];
    }
    faceLanding(s);
    duration = p.forward_time;
  } else if (name == "reach") {
    // The legs hang plumb below the hips whatever the trunk's pitch in the hang, the soles level,
    // so the feet come down under the COM (which hangs below the branch).
    target_ = legsFlexed(target_, p.land_flex);
    const Eigen::Vector3d z = s.X_WBase.linear().col(2), x = s.X_WBase.linear().col(0);
    const double pitch = std::atan2(z.x() * x.x() + z.y() * x.y(), z.z());
    for (Side side : kSides) {
      target_[sem.q(side, JointRole::HipPitch)] -= pitch;
      target_[sem.q(side, JointRole::AnklePitch)] += 0.0;
    }
    for (int k = 0; k < 2; ++k)  // a hook on another branch lets go: its fingers open
      if (!held_[k] && s.hooks[k].holding()) target_[sem.q(kSides[k], JointRole::Gripper)] = 0.0;
    if (!(held_[0] && held_[1])) {
      // A one-hand hang swings (sideways for a side-hand one): the legs plumb in roll too (hip
      // roll about the trunk's forward axis, +roll moves the feet to the trunk's left).
      const Eigen::Vector3d y = s.X_WBase.linear().col(1);
      const double roll = std::atan2(z.x() * y.x() + z.y() * y.y(), z.z());
      for (Side side : kSides) target_[sem.q(side, JointRole::HipRoll)] += roll;
    }
    duration = p.reach_time;
  } else if (name == "brace") {
    // Touchdown while one hand holds (the hang a brachiation's last catch leaves, still
    // swinging): the hand keeps holding (it cannot tip forward), the legs stop where they are and
    // the ground damps the swing; the balance (below) brings the COM over the soles.
    for (const auto& g : groups_)
      if (g.name == "left_leg" || g.name == "right_leg")
        for (int k : g.joints) target_[k] = s.q[k];
    duration = p.brace_min_time;
  } else if (name == "steady") {
    // Released on touchdown below a low branch: the legs stop pushing (the ground's push ahead
    // of the COM would pitch the body back) and the balance centres the COM over the feet: the
    // legs' targets become where they are (the reach may not have ended at the touchdown).
    for (const auto& g : groups_)
      if (g.name == "left_leg" || g.name == "right_leg")
        for (int k : g.joints) target_[k] = s.q[k];
    duration = p.steady_time;
  } else if (name == "lift") {
    // Released standing below a low branch: the legs extend until the grip points are
    // `lift_above` over the branch axis, inside the hook's passage (under the finger tip, above
    // the forearm's end, whose corner would catch the branch from below if the hand rose
    // further); the hand servo keeps each hand from drifting back into it (servoHands).
    target_ = legsFlexed(target_, liftCrouch(s));
    for (Side side : kSides) target_[sem.q(side, JointRole::Elbow)] = 0.0;
    duration = p.lift_time;
  } else if (name == "clear") {
    // Once both grip points are `clear_above` over the branch axis the servo takes each hand
    // forward to `clear_ahead` ahead of it, so that the swing down in front passes clear of it.
    for (int k = 0; k < 2; ++k) clear_from_[k] = std::max(handAhead(s, k), hold_ahead_[k]);
    duration = p.clear_time;
  } else if (name == "absorb") {
    target_ = legsFlexed(target_, p.absorb_flex);
    duration = p.absorb_time;
  } else if (name == "forward") {
    // Arms down through the front (the only way past the shoulders' limits), in two halves: to
    // horizontal with the robot leaning back over its feet, then down into the end posture.
    for (Side side : kSides) {
      target_[sem.q(side, JointRole::ShoulderYaw)] = 0.0;
      target_[sem.q(side, JointRole::ShoulderPitch)] = -M_PI / 2;
      target_[sem.q(side, JointRole::ShoulderRoll)] = 0.0;
      target_[sem.q(side, JointRole::Elbow)] = 0.0;
    }
    target_ = body_->leanedBack(legsFlexed(target_, p.absorb_flex));
    for (int k = 0; k < 2; ++k) target_[sem.q(kSides[k], JointRole::ShoulderPitch)] -= correction_[k];
    duration = p.forward_time;
  } else if (name == "recover") {
    for (const auto& g : groups_)
      for (int k : g.joints) target_[k] = end_posture_[k];
    for (int k = 0; k < 2; ++k) target_[sem.q(kSides[k], JointRole::ShoulderPitch)] -= correction_[k];
    duration = p.down_time;
  }
  if (name == "release" || name == "absorb")
    for (Side side : kSides) target_[sem.q(side, JointRole::Gripper)] = 0.0;  // fingers open
  phases_->start(name, t, duration, target_);
}

ModeResult HangToGround::placeKnuckles(const ControlInput& in, ControlOutput& out) {
  const RobotState& s = *in.state;
  if (!placing_) {
    if (!knuckles_->canActivate(s).ok) return ModeResult::running();
    Handover h;
    h.t = in.t;
    h.q_des = last_q_des_;
    h.qd_des = Eigen::VectorXd::Zero(last_q_des_.size());
    knuckles_->activate(s, h);
    placing_ = true;
  }
  const ModeResult& r = knuckles_->update(in, out);
  if (r.status == ModeStatus::Succeeded)
    return ModeResult::succeeded("landed, then into the knuckle stance: " + r.message);
  if (r.failed()) return ModeResult::failed(r.reason, "placing the knuckles: " + r.message);
  return ModeResult::running();
}

ModeResult HangToGround::onUpdate(const ControlInput& in, ControlOutput& out) {
  const ModeResult r = land(in, out);
  if (!placing_) last_q_des_ = out.q_des;
  return r;
}

ModeResult HangToGround::land(const ControlInput& in, ControlOutput& out) {
  const RobotState& s = *in.state;
  if (placing_) return placeKnuckles(in, out);
  const std::string phase = phases_->phase();
  const bool down = touchdown(s);
  if (!let_go_) {
    openOtherHooks(s, out);
    let_go_ = true;
  }
  const bool one_hand = !(held_[0] && held_[1]);
  if (phase == "wait" && phases_->phaseFinished() &&
      (swingTurnsBack(s) || phases_->elapsed(in.t) > params_.wait_time)) {
    t0_ = in.t;  // the timeout is the landing's
    startPhase("reach", in.t, s);
  } else if (!released_ && phase == "reach" && down && one_hand) {
    startPhase("brace", in.t, s);
    standing_since_ = in.t;
    touched_at_ = in.t;
  } else if (phase == "brace" && braced(s)) {
    releaseHooks(in, out, true);
  } else if (!released_ && phase == "reach" && (down || phases_->phaseFinished())) {
    releaseHooks(in, out, down);
  } else if (phase == "steady" && phases_->phaseFinished()) {
    startPhase(hooked_ ? "lift" : "forward", in.t, s);  // a hand off the branch needs no lift
  } else if (phase == "lift" && phases_->phaseFinished() && handsAbove(s)) {
    startPhase("clear", in.t, s);
  } else if (phase == "lift" && phases_->elapsed(in.t) > params_.lift_time + params_.steady_time) {
    startPhase("lift", in.t, s);  // fell short of the passage: again, from the measured grip height
  } else if (phase == "clear" && phases_->phaseFinished()) {
    startPhase("forward", in.t, s);
  } else if (phase == "release" && down) {
    startPhase("absorb", in.t, s);
  } else if (phase == "absorb" && phases_->phaseFinished()) {
    startPhase("forward", in.t, s);
  } else if (phase == "forward" && phases_->phaseFinished()) {
    startPhase("recover", in.t, s);
  }
  phases_->update(in.t, out.q_des, out.qd_des);
  servoHands(in, out);
  body_->easeShoulderGimbal(s, params_.gimbal_zone, params_.gimbal_gain, out);
  softenLegs(in, out);
  if (standing_since_ >= 0.0) {  // released, or braced on the soles while one hand holds
    body_->holdAnkles(s, params_.ankle_feedforward, params_.ankle_damping, out);
    const StandingBody::Balance b{params_.com_gain, params_.com_damping, params_.trunk_gain,
                                  params_.trunk_damping, params_.hip_com_gain};
    const double share = std::clamp((in.t - standing_since_) / params_.balance_ramp, 0.0, 1.0);
    body_->balance(s, b, share, out);
    if (one_hand) {
      const StandingBody::SideBalance side{params_.side_com_gain, params_.side_com_damping,
                                           params_.side_trunk_gain, params_.side_trunk_damping};
      body_->balanceSideways(s, side, share, out);
    }
  }

  if (phases_->phase() == "recover" && phases_->phaseFinished() &&
      staticallyStable(s, false, params_.support_margin, params_.still_speed, params_.still_rate)) {
    if (still_since_ < 0.0) still_since_ = in.t;
    if (quadruped_ && in.t - still_since_ >= params_.place_after) {
      last_q_des_ = out.q_des;
      return placeKnuckles(in, out);
    }
    if (!quadruped_ && in.t - still_since_ >= params_.still_time)
      return ModeResult::succeeded("statically stable in the stand");
  } else {
    still_since_ = -1.0;
  }
  if (standing_since_ >= 0.0 && tilt(s) > 1.1)
    return ModeResult::failed(FailureReason::Fell, "the trunk tipped over");
  if (phases_->phase() != "wait" && in.t - t0_ > params_.timeout && !placing_)
    return ModeResult::failed(FailureReason::Timeout,
                              "not stable after " + std::to_string(params_.timeout) + " s");
  return ModeResult::running();
}

}  // namespace mloco::locomotion::transitions
