#include "locomotion/transitions/get_up.hpp"

#include <cmath>

#include "locomotion/walking/fall_detector.hpp"

namespace mloco::locomotion::transitions {

using quadruped::isFore;

namespace {

/// The body's turn about its long axis from lying on its front [rad], from the trunk's attitude:
/// 0 face down, +pi/2 on the left side (left side down), -pi/2 on the right, +-pi on the back.
double lyingAngle(const RobotState& state) {
  const Eigen::Matrix3d& R = state.X_WBase.linear();
  return std::atan2(-R(2, 1), -R(2, 0));
}

/// Whether the body still stands on its limbs: both soles and a knuckle on the ground and the
/// trunk's long axis at most `max_tilt` from vertical (lying, it is about pi/2). A walking "fall"
/// where a link touched a wall leaves it so, leaning there with the other knuckle lifted.
bool standing(const RobotState& state, double max_tilt) {
  using robots::EndEffectorKind;
  using robots::Side;
  if (walking::FallDetector::tilt(state) > max_tilt) return false;
  const auto down = [&state](EndEffectorKind kind, Side side) {
    const EndEffectorState* e = state.endEffector(kind, side);
    return e && e->contact.in_contact;
  };
  return down(EndEffectorKind::Sole, Side::Left) && down(EndEffectorKind::Sole, Side::Right) &&
         (down(EndEffectorKind::Knuckle, Side::Left) || down(EndEffectorKind::Knuckle, Side::Right));
}

}  // namespace

GetUp::GetUp(TransitionsParams params) : TransitionController("get_up", params) {}

Precondition GetUp::onCanActivate(const RobotState& state) const {
  for (robots::Side side : {robots::Side::Left, robots::Side::Right})
    if (state.hook(side).holding())
      return Precondition::no(std::string("the ") + robots::sideName(side) + " hook holds a branch");
  return Precondition::yes();
}

std::vector<Keyframe> GetUp::roll(const Eigen::VectorXd& q0) const {
  // Onto the right side and over onto the front. The trunk's shoulders stand out beyond its sides,
  // so the roll cannot be a tip of the trunk alone: the left leg plants its sole and pushes the
  // left hip up and across while the left arm presses down behind the shoulder (plant, push);
  // once on the side the left limbs swing to the front, the arm forward and the leg straight
  // (over), and the left elbow folds so that the arm does not prop the chest (release). The right
  // arm lies overhead out of the way and the right leg points its toes, so that neither props the
  // body on its side.
  const GetUpParams& p = params().get_up;
  const auto& kin = kinematics();
  const auto joint = [&](int q) -> const robots::Joint& {
    return model().joints()[model().movableJoints()[q]];
  };
  const auto& la = kin.limb(quadruped::LeftFore).q;
  const auto& ra = kin.limb(quadruped::RightFore).q;
  const auto& ll = kin.limb(quadruped::LeftHind).q;
  const auto& rl = kin.limb(quadruped::RightHind).q;
  const auto frame = [&](const char* name, double duration, const Eigen::VectorXd& q) {
    Keyframe k;
    k.name = name;
    k.duration = duration;
    k.q = q;
    k.gain_scale = p.gain_scale;
    return k;
  };
  std::vector<Keyframe> frames;
  Eigen::VectorXd q = q0;
  q[ll[1]] = -p.plant_hip;  // the left sole flat on the ground beside the right knee
  q[ll[2]] = p.plant_knee;
  q[ll[3]] = joint(ll[3]).upper;
  q[ra[1]] = -p.overhead;
  q[rl[1]] = p.far_hip;
  q[rl[3]] = joint(rl[3]).upper;                            // the right toes pointed
  q[la[4]] = kin.limb(quadruped::LeftFore).gripper_closed;  // the fingers folded, off the ground's way
  q[ra[4]] = kin.limb(quadruped::RightFore).gripper_closed;
  frames.push_back(frame("roll_plant", p.roll_time, q));
  q[ll[1]] = p.push_hip;  // the left leg pushes the hip up and across
  q[ll[2]] = p.push_knee;
  q[ll[0]] = joint(ll[0]).lower;
  q[la[1]] = joint(la[1]).upper - 0.05;  // the left arm presses down behind
  frames.push_back(frame("roll_push", p.roll_time, q));
  q[la[1]] = -0.5 * M_PI;  // on the side: the left arm forward, the left leg straight
  q[la[3]] = p.over_elbow;
  q[ll[0]] = q[ll[1]] = q[ll[2]] = 0.0;
  q[ll[3]] = joint(ll[3]).upper;
  frames.push_back(frame("roll_over", p.over_time, q));
  q[la[3]] = p.release_elbow;  // the left elbow folds, the arm turns out: it does not prop the chest
  q[la[0]] = p.release_yaw;
  frames.push_back(frame("roll_release", p.release_time, q));
  return frames;
}

std::vector<Keyframe> GetUp::fromFront(const Eigen::VectorXd& q0) const {
  const GetUpParams& p = params().get_up;
  const auto& kin = kinematics();
  const quadruped::Stance& st = stance();
  std::vector<Keyframe> frames;
  // push: the trunk up to push_pitch, the legs lying straight behind, the knuckles ahead.
  const double pitch = p.push_pitch;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d base(0.0, 0.0, p.hip_height);
  Contacts c = st.contact;
  Eigen::VectorXd q = q0;
  for (int l = 0; l < kLimbs; ++l) {
    const Eigen::Vector3d root = base + R * kin.limb(l).root;
    if (isFore(l)) {
      c[l] = Eigen::Vector3d(root.x() + p.hand_ahead, st.contact[l].y(), -p.reach_below);
      continue;
    }
    const auto& g = kin.limb(l).q;
    q[g[0]] = 0.0;
    q[g[1]] = 0.5 * M_PI - pitch;  // the legs lie along the ground
    q[g[2]] = q[g[3]] = q[g[4]] = 0.0;
  }
  Keyframe push;
  push.name = "push";
  push.duration = p.push_time;
  push.q = q;
  const Eigen::Matrix3d R_T = R.transpose();
  for (int l = 0; l < kLimbs; ++l)
    if (isFore(l)) kin.solve(l, R_T * (c[l] - base), pitch, push.q);
  push.gain_scale = p.gain_scale;
  frames.push_back(push);
  // tuck: the soles flat under the hips (legs at tuck_extension), the trunk at tuck_pitch, the
  // knuckles ahead of the shoulders; in the ground frame.
  Keyframe tuck;
  tuck.name = "tuck";
  tuck.duration = p.tuck_time;
  const double tp = p.tuck_pitch;
  const Eigen::Matrix3d Rt = Eigen::AngleAxisd(tp, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const quadruped::LimbGeometry& leg = kin.limb(quadruped::LeftHind);
  const double drop = p.tuck_extension * (leg.upper + leg.lower) - leg.foot_offset.z();
  const Eigen::Vector3d tuck_base(0.0, 0.0, drop - (Rt * leg.root).z());
  Contacts t;
  for (int l = 0; l < kLimbs; ++l) {
    const Eigen::Vector3d root = tuck_base + Rt * kin.limb(l).root;
    t[l] = isFore(l) ? Eigen::Vector3d(root.x() + p.hand_ahead, st.contact[l].y(), -p.reach_below)
                     : Eigen::Vector3d(root.x(), st.contact[l].y(), 0.0);
  }
  tuck.q = solvePosture(kin, push.q, tp, tuck_base, t);
  tuck.gain_scale = p.gain_scale;
  for (int l = 0; l < kLimbs; ++l)
    if (isFore(l)) tuck.window[l] = {0.5, 1.0};
  frames.push_back(tuck);
  Keyframe end;
  end.name = "stance";
  end.duration = p.stance_time;
  end.q = st.q;
  frames.push_back(end);
  return frames;
}

Eigen::VectorXd GetUp::mirrored(const Eigen::VectorXd& q) const {
  // Left and right limbs swap; the roll and yaw joints turn the other way (the URDF mirrors their
  // limits), the pitch joints and the elbows keep their sign.
  const auto& kin = kinematics();
  Eigen::VectorXd m = q;
  const std::array<std::array<int, 2>, 2> pairs{
      {{quadruped::LeftFore, quadruped::RightFore}, {quadruped::LeftHind, quadruped::RightHind}}};
  for (const auto& pair : pairs) {
    const bool arm = isFore(pair[0]);
    for (int i = 0; i < 5; ++i) {
      const bool flips = arm ? (i == 0 || i == 2) : (i == 0 || i == 4);
      const double sign = flips ? -1.0 : 1.0;
      const int a = kin.limb(pair[0]).q[i], b = kin.limb(pair[1]).q[i];
      m[a] = sign * q[b];
      m[b] = sign * q[a];
    }
  }
  return m;
}

std::vector<Keyframe> GetUp::rollFrom(double angle, const Eigen::VectorXd& q0) const {
  // The roll is built for turning onto the right side; onto the left it is its mirror image.
  const GetUpParams& p = params().get_up;
  // The roll's postures start from the semantics' `stand` (the limbs along the body) whatever
  // posture the body fell in: a limb left bent from a fall props the body against the roll. The
  // first phase ramps there from the handed-over posture.
  const auto& sem = model().semantics();
  const Eigen::VectorXd lying =
      sem.posture("stand") ? sem.apply("stand", Eigen::VectorXd::Zero(q0.size())) : q0;
  const bool left = angle > 0.0;
  std::vector<Keyframe> frames = roll(left ? mirrored(lying) : lying);
  if (std::abs(angle) < p.back_angle) {
    // Already on a side (or half-way to the front): the plant and push are not needed.
    frames.erase(frames.begin(), frames.begin() + 2);
    frames.front().name = "side_over";
    frames.front().duration = p.side_time;
    if (std::abs(angle) < p.half_angle) {
      // Half-way between the side and the front the upper arm held forward would reach into the
      // ground and prop the body: it stays along the body (and folds in the release), so the
      // body falls onto its front.
      const auto& ua = kinematics().limb(quadruped::LeftFore).q;
      for (Keyframe& k : frames) k.q[ua[1]] = 0.0;
      frames.front().q[ua[3]] = 0.0;
    }
  }
  if (!left) return frames;
  for (Keyframe& k : frames) {
    k.q = mirrored(k.q);
    std::swap(k.window[quadruped::LeftFore], k.window[quadruped::RightFore]);
    std::swap(k.window[quadruped::LeftHind], k.window[quadruped::RightHind]);
  }
  return frames;
}

std::vector<Keyframe> GetUp::plan(const RobotState& state, const Eigen::VectorXd& q0) {
  if (standing(state, params().get_up.standing_tilt)) {
    // A "fall" that left the body on its soles and a knuckle (a link touched a wall): pushing up
    // from lying would throw it over; it only re-forms the knuckle stance.
    Keyframe end;
    end.name = "stance";
    end.duration = params().get_up.stance_time;
    end.q = stance().q;
    end.gain_scale = params().get_up.gain_scale;
    return {end};
  }
  // Which way the body lies, from the trunk's attitude only (after a fall nothing else tells).
  const double angle = lyingAngle(state);
  std::vector<Keyframe> frames;
  const bool front_down = std::abs(angle) <= params().get_up.front_angle;
  if (!front_down) frames = rollFrom(angle, q0);
  auto front = fromFront(front_down ? q0 : frames.back().q);
  if (!front_down) {
    const double face_down = -std::cos(params().get_up.face_down_angle);
    front.front().start_when = [face_down](const RobotState& s) {
      return s.X_WBase.linear()(2, 0) < face_down;
    };
  }
  frames.insert(frames.end(), front.begin(), front.end());
  return frames;
}

EndCondition GetUp::endCondition() const {
  return {{robots::EndEffectorKind::Knuckle, robots::EndEffectorKind::Sole}, {}};
}

std::optional<std::string> GetUp::fallen(const RobotState&) const {
  return std::nullopt;
}

}  // namespace mloco::locomotion::transitions
