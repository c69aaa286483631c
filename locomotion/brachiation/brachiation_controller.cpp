#include "locomotion/brachiation/brachiation_controller.hpp"

#include <cmath>
#include <limits>

#include "core/cubic_spline.hpp"
#include "core/errors.hpp"
#include "locomotion/brachiation/performance.hpp"

namespace mloco::locomotion::brachiation {
namespace {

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

std::string suffix(int gap) { return gap == 0 ? "" : "#" + std::to_string(gap + 1); }

}  // namespace

const char* toString(Style style) { return style == Style::Overhand ? "overhand" : "sidehand"; }

std::vector<std::string> coefficientNames() {
  return {"r3 leg stretch", "r4 body rotation 2", "r5 body lift", "r6 arm reaching",
          "t3 body lift timing", "t4 arm reaching timing"};
}

BrachiationController::BrachiationController(Style style, std::vector<Gap> gaps,
                                             std::vector<Eigen::VectorXd> coefficients,
                                             SwingParams swing, LocomotionParams locomotion)
    : style_(style),
      gaps_(std::move(gaps)),
      coefficients_(std::move(coefficients)),
      swing_(swing),
      loco_(locomotion) {
  if (gaps_.empty()) throw core::InputError("", "gaps", "at least one gap is needed");
  coefficients_.resize(gaps_.size(), Eigen::VectorXd::Ones(kCoefficientCount));
  for (const auto& r : coefficients_)
    if (r.size() != kCoefficientCount || !r.allFinite())
      throw core::InputError("", "coefficients", "six finite values per gap are needed");
}

double BrachiationController::duration() const {
  return style_ == Style::Overhand ? loco_.duration : loco_.sidehand_duration;
}

int BrachiationController::q(const std::string& joint) const { return model_->qIndex(joint); }

bool BrachiationController::configure(const robots::RobotModel& model) {
  model_ = &model;
  for (const auto& g : gaps_) {
    if ((g.support != "l" && g.support != "r") || (g.free != "l" && g.free != "r") ||
        g.support == g.free) {
      error_ = "gap sides must be l and r";
      return false;
    }
  }
  return true;
}

bool BrachiationController::canActivate(const robots::RobotSimulation& sim) const {
  const auto& w = sim.world();
  const Gap& g = gaps_[start_pending_ ? pending_gap_ : 0];
  const int s = sim.robot().gripper(g.support);
  return s >= 0 && w.heldBranch(s) == g.from_branch;
}

void BrachiationController::activate(robots::RobotSimulation& sim) {
  q0_ = start_pending_ ? ready_q_ : sim.robot().positions();
  hc_ = std::make_unique<core::HierarchicalController>(q0_);
  phase_ = Phase::Swing;
  gap_ = start_pending_ ? pending_gap_ : 0;
  gaps_done_ = gap_;
  ready_gap_ = -1;
  cycles_ = 0;
  frames_seen_ = sim.mocap().frames().size();
  theta_.clear();
  last_extreme_ = -1e9;
  events_ = {};
  events_.release.assign(gaps_.size(), kNaN);
  events_.catch_time.assign(gaps_.size(), kNaN);
  events_.confirmed.assign(gaps_.size(), kNaN);
  buildSwing("preliminary_swing", 0, false);
  if (start_pending_) {
    ready_gap_ = gap_;
    beginLocomotion(&sim, pending_start_);
  } else {
    hc_->startCoordinator("preliminary_swing", sim.time());
  }
}

void BrachiationController::startLocomotionAt(double t, const Eigen::VectorXd& q_des, int gap) {
  if (gap < 0 || gap >= static_cast<int>(gaps_.size()))
    throw core::InputError("", "gap", "no such gap");
  start_pending_ = true;
  pending_gap_ = gap;
  pending_start_ = t;
  ready_q_ = q_des;
}

void BrachiationController::setCoefficients(int gap, const Eigen::VectorXd& r) {
  if (gap < 0 || gap >= static_cast<int>(gaps_.size()) || r.size() != kCoefficientCount)
    throw core::InputError("", "coefficients", "gap or size out of range");
  coefficients_[gap] = r;
}

void BrachiationController::buildSwing(const std::string& name, int gap, bool secondary) {
  const double P = swing_.period;
  auto& c = hc_->addCoordinator(name, P);
  // Leg swing: hips and knees pump at the pendulum's period, phase-locked to the swing by
  // restarting the cycle at each back extreme the tracker sees. The secondary swing starts
  // half way through (legs in front, as the previous locomotion left them).
  auto legs = std::make_unique<SplineBehaviour>("leg_swing" + suffix(gap));
  const int n = 12;
  std::vector<double> f, hip, knee;
  for (int i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    f.push_back(s);
    const double ph = 2.0 * kPi * s;
    hip.push_back(-swing_.hip_amplitude * std::sin(ph + swing_.hip_phase) -
                  swing_.hip_lift * 0.5 * (1.0 - std::cos(2.0 * ph)));
    knee.push_back(swing_.knee_amplitude * 0.5 * (1.0 - std::cos(2.0 * ph)));
  }
  for (const char* side : {"l", "r"}) {
    const std::string sd(side);
    legs->addPrimitive(q(sd + "_hip_pitch_joint"),
                       knots(P, f, hip, "leg swing hip"));
    legs->addPrimitive(q(sd + "_knee_joint"), knots(P, f, knee, "leg swing knee"));
  }
  c.drive(std::move(legs));
  // Body rotation 1: both shoulder yaws keep the body facing the direction of travel.
  auto rot = std::make_unique<SplineBehaviour>("body_rotation_1" + suffix(gap));
  for (const char* side : {"l", "r"}) {
    const int j = q(std::string(side) + "_shoulder_yaw_joint");
    rot->addPrimitive(j, core::CubicSpline::natural({0.0, P}, {0.0, 0.0}, "body rotation 1"));
  }
  c.drive(std::move(rot));
  if (secondary) c.setTiming("leg_swing" + suffix(gap), core::TimingShift::absolute(-0.5 * P, -0.5 * P));
}

void BrachiationController::buildArmReturn(int gap) {
  // Both arms go back to the hanging posture (shoulder pitch -pi, elbow and roll 0) during the
  // secondary swing, so that the next locomotion starts from the posture the preliminary swing
  // gives (mirrored) instead of from the end of the previous reach and lift.
  auto& c = hc_->addCoordinator("arm_return" + suffix(gap), swing_.arm_return_time);
  const Eigen::VectorXd& now = hc_->desiredPositions();
  auto arms = std::make_unique<SplineBehaviour>("arm_return" + suffix(gap));
  const double T = swing_.arm_return_time;
  for (const char* side : {"l", "r"}) {
    const std::string sd(side);
    for (const auto& [joint, target] : {std::pair<std::string, double>{"_shoulder_pitch_joint", -kPi},
                                        {"_shoulder_roll_joint", 0.0},
                                        {"_elbow_joint", 0.0}}) {
      const int j = q(sd + joint);
      arms->addPrimitive(j, knots(T, {0, 1}, {now[j], target}, "arm return"));
    }
  }
  c.drive(std::move(arms));
}

void BrachiationController::buildLocomotion(int gap) {
  const Gap& g = gaps_[gap];
  const double T = duration();
  const Eigen::VectorXd& now = hc_->desiredPositions();
  const std::string f = g.free, s = g.support;
  const double sy = s == "l" ? 1.0 : -1.0;  // mirror sign of yaw/roll on the support side
  // Designed by hand in ODE (docs/brachiation.md): the free hand rises above the target branch
  // and hooks onto it from behind as the body reaches the front of its swing.
  const double reach_end = -2.7, reach_mid = -2.3, lift_mid = 1.4, lift_end = 0.9;
  const double roll_mid = -0.3, roll_end = -0.5;
  // Side-hand: the support yaw turns the body so that the free shoulder leads; the free arm's
  // yaw turns the other way so its hand keeps facing the branches (the hook across them).
  // Chosen by a random search over these values in ODE (docs/brachiation.md): the design that
  // caught in every spacing/height/mass variation without learning. The reach peaks at 0.9 of
  // the window and returns overhead, so r6 scales the whole reach at the catch.
  const double turn_mid = 1.36, turn_end = 1.38;
  const double side_reach_mid = -2.63, side_reach_f = 0.36;
  const double side_reach_peak = -2.83, side_peak_f = 0.9;
  const double side_elbow_mid = 0.64, side_elbow_f2 = 0.65, side_elbow_end = 0.18;
  auto& c = hc_->addCoordinator("locomotion" + suffix(gap), T);
  const auto from = [&](const std::string& joint) { return now[q(joint)]; };

  // Leg stretch: legs swing forward and straighten, moving the COG toward the target branch.
  auto legs = std::make_unique<SplineBehaviour>("leg_stretch" + suffix(gap));
  for (const std::string side : {"l", "r"}) {
    legs->addPrimitive(q(side + "_hip_pitch_joint"),
                       knots(T, {0, 0.45, 1}, {from(side + "_hip_pitch_joint"), -1.0, -0.6},
                             "leg stretch hip"));
    legs->addPrimitive(q(side + "_knee_joint"),
                       knots(T, {0, 0.4, 1}, {from(side + "_knee_joint"), 0.1, 0.0},
                             "leg stretch knee"));
  }
  // Body rotation 2: the supporting arm's yaw turns the body about the hanging arm.
  auto rot = std::make_unique<SplineBehaviour>("body_rotation_2" + suffix(gap));
  const int yaw = q(s + "_shoulder_yaw_joint");
  if (style_ == Style::Overhand)
    rot->addPrimitive(yaw, knots(T, {0, 0.5, 1}, {from(s + "_shoulder_yaw_joint"), 0.15 * sy, 0.0},
                                 "body rotation 2"));
  else {  // the free shoulder leads (right support: positive yaw); the free yaw follows it
    for (const std::string& side : {s, f})
      rot->addPrimitive(q(side + "_shoulder_yaw_joint"),
                        knots(T, {0, 0.5, 1},
                              {from(side + "_shoulder_yaw_joint"), turn_mid * -sy, turn_end * -sy},
                              "body rotation 2"));
  }
  // Body lift: the supporting arm pulls up (elbow) near the bottom of the swing.
  auto lift = std::make_unique<SplineBehaviour>("body_lift" + suffix(gap));
  lift->addPrimitive(q(s + "_elbow_joint"),
                     knots(T, {0, 0.45, 1}, {from(s + "_elbow_joint"), lift_mid, lift_end}, "body lift"));
  lift->addPrimitive(q(s + "_shoulder_pitch_joint"),
                     knots(T, {0, 0.5, 1}, {from(s + "_shoulder_pitch_joint"), -3.0, -2.9},
                           "body lift shoulder"));
  // Arm reaching: the free arm swings down, forward and up to the target branch.
  auto reach = std::make_unique<SplineBehaviour>("arm_reaching" + suffix(gap));
  if (style_ == Style::Overhand) {
    reach->addPrimitive(q(f + "_shoulder_pitch_joint"),
                        knots(T, {0, 0.3, 0.65, 1},
                              {from(f + "_shoulder_pitch_joint"), -1.9, reach_mid, reach_end},
                              "arm reaching shoulder"));
    reach->addPrimitive(q(f + "_elbow_joint"),
                        knots(T, {0, 0.3, 0.7, 1}, {from(f + "_elbow_joint"), 0.9, 0.2, 0.0},
                              "arm reaching elbow"));
    // The body rolls under the single supporting hand; the free arm adducts to stay in line.
    const double fy = f == "l" ? 1.0 : -1.0;
    reach->addPrimitive(q(f + "_shoulder_roll_joint"),
                        knots(T, {0, 0.5, 1}, {from(f + "_shoulder_roll_joint"), roll_mid * fy, roll_end * fy},
                              "arm reaching roll"));
  } else {
    // Side-hand: the body's turn already puts the free shoulder ahead; the arm flexes to clear
    // the old branch and tilts forward onto the target (its yaw is part of body rotation 2).
    reach->addPrimitive(q(f + "_shoulder_pitch_joint"),
                        knots(T, {0, side_reach_f, side_peak_f, 1},
                              {from(f + "_shoulder_pitch_joint"), side_reach_mid, side_reach_peak,
                               from(f + "_shoulder_pitch_joint")},
                              "arm reaching shoulder"));
    reach->addPrimitive(q(f + "_elbow_joint"),
                        knots(T, {0, 0.3, side_elbow_f2, 1},
                              {from(f + "_elbow_joint"), side_elbow_mid, 0.2, side_elbow_end},
                              "arm reaching elbow"));
  }
  c.drive(std::move(legs));
  c.drive(std::move(rot));
  c.drive(std::move(lift));
  c.drive(std::move(reach));

  const Eigen::VectorXd& r = coefficients_[gap];
  const std::string sf = suffix(gap);
  core::applyCoefficients(c,
                          {{"leg_stretch" + sf, core::CoefficientRef::Kind::Activation},
                           {"body_rotation_2" + sf, core::CoefficientRef::Kind::Activation},
                           {"body_lift" + sf, core::CoefficientRef::Kind::Activation},
                           {"arm_reaching" + sf, core::CoefficientRef::Kind::Activation},
                           {"body_lift" + sf, core::CoefficientRef::Kind::RelativeTiming},
                           {"arm_reaching" + sf, core::CoefficientRef::Kind::RelativeTiming}},
                          r);
}

void BrachiationController::beginLocomotion(robots::RobotSimulation* /*sim*/, double t) {
  buildLocomotion(gap_);
  const std::string name = "locomotion" + suffix(gap_);
  hc_->startCoordinator(name, t);
  loco_start_ = t;
  if (gap_ == 0) events_.locomotion_start = t;
  armed_ = false;
  force_since_ = -1.0;
  phase_ = Phase::Locomotion;
}

bool BrachiationController::swingExtreme(const robots::RobotSimulation& sim, double* amplitude) {
  const auto& frames = sim.mocap().frames();
  const auto& mc = sim.mocap();
  const int hand = mc.markerIndex(gaps_[gap_].support + "_hand");
  bool found = false;
  for (; frames_seen_ < frames.size(); ++frames_seen_) {
    const auto& f = frames[frames_seen_];
    const Eigen::Vector3d d = markerCog(mc, f) - f.positions[hand];
    theta_.push_back(std::atan2(d.x(), -d.z()));
    const std::size_t k = theta_.size();
    // A back extreme: the swing angle turns from decreasing to increasing, at least 0.6 of a
    // period after the previous one (legs moving relative to the trunk ripple the angle).
    if (k >= 3 && theta_[k - 2] < theta_[k - 3] && theta_[k - 1] >= theta_[k - 2] &&
        theta_[k - 2] < -0.03 && f.time - last_extreme_ > 0.6 * swing_.period) {
      last_extreme_ = f.time;
      *amplitude = -theta_[k - 2];
      found = true;
    }
  }
  return found;
}

ControlOutput BrachiationController::update(robots::RobotSimulation& sim, double t, double dt) {
  ControlOutput out;
  auto& w = sim.world();
  const Gap& g = gaps_[gap_];
  const int free_g = sim.robot().gripper(g.free);
  const int sup_g = sim.robot().gripper(g.support);

  bool ready_tick = false;
  if (phase_ == Phase::Swing) {
    double amp = 0.0;
    const std::string swing = gap_ == 0 ? "preliminary_swing" : "secondary_swing" + suffix(gap_);
    if (swingExtreme(sim, &amp)) {
      amplitudes_.push_back(amp);
      ++cycles_;
      if (amp >= (gap_ == 0 ? swing_.required_amplitude : swing_.secondary_required)) {
        // Locomotion starts at the next tick, so that a snapshot taken now (after this update,
        // before the step) precedes everything locomotion does.
        ready_gap_ = gap_;
        ready_q_ = hc_->desiredPositions();
        ready_tick = true;
        beginLocomotion(&sim, t + dt);
      } else if (cycles_ > swing_.max_cycles) {
        phase_ = Phase::Failed;
        out.message = "the swing did not reach the required amplitude (gap " +
                      std::to_string(gap_ + 1) + ", last back extreme " +
                      std::to_string(amp).substr(0, 5) + " rad)";
      } else {
        // Only the first cycle of a secondary swing is the latter half; later cycles are whole
        // and phase-locked to the back extremes like the preliminary swing.
        if (gap_ > 0)
          hc_->coordinator(swing).setTiming("leg_swing" + suffix(gap_), core::TimingShift{});
        hc_->startCoordinator(swing, t);
      }
    } else if (hc_->coordinatorFinished(swing)) {
      if (gap_ > 0)
        hc_->coordinator(swing).setTiming("leg_swing" + suffix(gap_), core::TimingShift{});
      hc_->startCoordinator(swing, t);  // free-running until the swing shows extremes
    }
  }
  if (phase_ == Phase::Locomotion && t >= loco_start_) {
    // Gap 0 releases the free hand here; on later gaps it let go when the previous catch was
    // confirmed, so the gap's locomotion time runs from its coordinator's start.
    if (std::isnan(events_.release[gap_])) {
      if (w.holding(free_g)) w.openGripper(free_g);
      events_.release[gap_] = t;
    }
    // Arm the reflex only once the hand is clear of the branches it just left (the support
    // branch, and for later gaps the branch the free hand released at the previous catch).
    bool clear = w.distanceToBranch(free_g, g.from_branch) > loco_.arm_clearance;
    if (gap_ > 0)
      clear = clear && w.distanceToBranch(free_g, gaps_[gap_ - 1].from_branch) > loco_.arm_clearance;
    if (!armed_ && !w.holding(free_g) && clear) {
      w.armGripper(free_g);
      armed_ = true;
    }
    if (w.holding(free_g)) {
      if (w.heldBranch(free_g) == g.to_branch) {
        phase_ = Phase::Caught;
        caught_at_ = t;
        events_.catch_time[gap_] = t;
      } else {
        phase_ = Phase::Failed;
        out.message = "the free hand closed on the wrong branch";
      }
    } else if (t > loco_start_ + duration() + loco_.give_up_after) {
      phase_ = Phase::Failed;
      out.message = "the free hand missed the target branch";
    }
  }
  if (phase_ == Phase::Caught) {
    // The arm force sensor must confirm that the new branch carries load before letting go.
    if (w.graspForce(free_g).norm() > loco_.catch_force) {
      if (force_since_ < 0.0) force_since_ = t;
      if (t - force_since_ >= loco_.confirm_time) {
        w.openGripper(sup_g);
        events_.confirmed[gap_] = t;
        ++gaps_done_;
        if (gap_ + 1 < static_cast<int>(gaps_.size())) {
          ++gap_;
          theta_.clear();
          cycles_ = 0;
          last_extreme_ = t;  // the catch itself is no back extreme of the new swing
          const std::string name = "secondary_swing" + suffix(gap_);
          buildSwing(name, gap_, true);
          hc_->startCoordinator(name, t);
          buildArmReturn(gap_);
          hc_->startCoordinator("arm_return" + suffix(gap_), t);
          phase_ = Phase::Swing;
        } else {
          phase_ = Phase::Done;
        }
      }
    } else {
      force_since_ = -1.0;
      if (t - caught_at_ > 0.5) {
        phase_ = Phase::Failed;
        out.message = "the force sensor never confirmed the catch";
      }
    }
  }
  bool any = false;
  for (int k = 0; k < w.gripperCount(); ++k) any = any || w.holding(k);
  if (!any && phase_ != Phase::Failed) {
    phase_ = Phase::Failed;
    out.message = "the robot fell";
  }

  hc_->update(t);
  out.q_des = hc_->desiredPositions();
  out.qd_des = hc_->desiredVelocities();
  if (ready_tick) {
    // The tick a swing becomes ready holds its desired positions: a trial restored from the
    // snapshot taken here starts the same way, so it and a run passing through agree exactly.
    out.q_des = ready_q_;
    out.qd_des.setZero();
  }
  if (phase_ == Phase::Done) {
    out.status = ControlOutput::Status::Done;
    out.message = "caught the last branch";
  } else if (phase_ == Phase::Failed) {
    out.status = ControlOutput::Status::Failed;
  }
  return out;
}

void BrachiationController::deactivate(robots::RobotSimulation&) {}

}  // namespace mloco::locomotion::brachiation
