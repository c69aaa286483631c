#include "locomotion/brachiation/brachiation_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/check.hpp"
#include "core/errors.hpp"

namespace mloco::locomotion::brachiation {
namespace {

int specIndex(const world::WorldSpec& w, const std::string& name) {
  for (std::size_t i = 0; i < w.branches.size(); ++i)
    if (w.branches[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

std::vector<Gap> planGaps(const world::WorldSpec& w, const robots::RobotModel& model, int branches) {
  const std::string src = w.source.empty() ? w.name : w.source;
  if (branches < 2) throw core::InputError(src, "--branches", "at least 2 branches are needed");
  std::string first = w.start && w.start->mode == world::StartSpec::Mode::Hang ? w.start->branch : "";
  if (first.empty() && !w.branches.empty()) first = w.branches.front().name;
  const int i0 = specIndex(w, first);
  if (i0 < 0) throw core::InputError(src, "start.branch", "the world has no branch to hang from");
  if (i0 + branches > static_cast<int>(w.branches.size()))
    throw core::InputError(src, "branches",
                           "only " + std::to_string(w.branches.size() - i0) +
                               " branches from the start branch, " + std::to_string(branches) + " requested");
  const auto& sem = model.semantics();
  for (robots::Side side : {robots::Side::Left, robots::Side::Right})
    if (sem.armLength(model, side) <= 0.0)
      throw core::InputError(
          sem.source().empty() ? model.source() : sem.source(),
          std::string("end_effectors (") + robots::sideName(side) + " hook)",
          "brachiation needs a hook and a shoulder_yaw joint on each arm (the robot's semantics "
          "file names them; see robots/gorilla2/README.md)");
  const double span = sem.armLength(model, robots::Side::Left) + sem.armLength(model, robots::Side::Right);
  const double graspable = std::min(sem.graspableRadius(model, robots::Side::Left),
                                    sem.graspableRadius(model, robots::Side::Right));
  for (int k = 0; k < branches; ++k) {
    const auto& b = w.branches[i0 + k];
    if (b.radius > graspable)
      throw core::Error(core::ExitCode::Unreachable,
                        src + ": branch " + b.name + " has radius " + std::to_string(b.radius) +
                            " m; the hook encloses at most " + std::to_string(graspable) + " m");
  }
  std::vector<Gap> gaps;
  for (int k = 0; k + 1 < branches; ++k) {
    const auto& a = w.branches[i0 + k];
    const auto& b = w.branches[i0 + k + 1];
    const Eigen::Vector3d d = b.center - a.center;
    const double horizontal = std::hypot(d.x(), d.y());
    if (horizontal > span)
      throw core::Error(core::ExitCode::Unreachable,
                        src + ": branch " + b.name + " is " + std::to_string(horizontal) + " m from " +
                            a.name + ", beyond the arm span (" + std::to_string(span) + " m)");
    if (std::abs(d.z()) > 0.3)
      throw core::Error(core::ExitCode::Unreachable, src + ": branch " + b.name + " is " +
                                                         std::to_string(d.z()) + " m above " + a.name +
                                                         ", outside +-0.3 m");
    Gap g;
    g.from_branch = i0 + k;
    g.to_branch = i0 + k + 1;
    g.free = k % 2 == 0 ? robots::Side::Left : robots::Side::Right;
    g.support = robots::otherSide(g.free);
    gaps.push_back(g);
  }
  return gaps;
}

BrachiationRun::BrachiationRun(RunSetup setup) : setup_(std::move(setup)) {
  gaps_ = setup_.resume ? setup_.resume->gaps : planGaps(setup_.world, *setup_.model, setup_.branches);
  MLOCO_DEMAND(!gaps_.empty(), "a brachiation run needs a gap");
  world::StartSpec start;
  start.mode = world::StartSpec::Mode::Hang;
  start.branch = setup_.world.branches[gaps_.front().from_branch].name;
  start.hands = {world::Hand::Left, world::Hand::Right};
  start_ = robots::resolveStart(*setup_.model, setup_.world, start);
  robots::SimulationOptions opt;
  opt.seed = setup_.seed;
  const bool as_episode = setup_.resume && setup_.resume->built_at;
  if (as_episode) opt = setup_.resume->options;
  sim_ = std::make_unique<robots::RobotSimulation>(setup_.world, *setup_.model,
                                                   as_episode ? *setup_.resume->built_at : start_, opt);
  if (setup_.resume) sim_->restore(setup_.resume->snapshot);
}

PerformanceGeometry BrachiationRun::geometry(int gap) const {
  const auto& a = setup_.world.branches[gaps_[gap].from_branch];
  const auto& b = setup_.world.branches[gaps_[gap].to_branch];
  PerformanceGeometry g;
  g.branch_point = b.center;
  g.branch_direction = b.direction.normalized();
  g.half_length = 0.5 * b.length;
  Eigen::Vector3d travel = b.center - a.center;
  travel.z() = 0.0;
  g.travel = travel.normalized();
  g.free_side = gaps_[gap].free;
  return g;
}

std::unique_ptr<BrachiationController> BrachiationRun::controller(
    int end, const std::vector<Eigen::VectorXd>& r) const {
  auto c = std::make_unique<BrachiationController>(
      setup_.style, std::vector<Gap>(gaps_.begin(), gaps_.begin() + end), r, setup_.params);
  ModeContext context;
  context.model = setup_.model.get();
  context.world = &setup_.world;
  context.dt = sim_->timestep();
  c->configure(context);
  return c;
}

double BrachiationRun::limit(double start, int gaps) const {
  const auto& p = setup_.params;
  return start +
         gaps * (p.longestWindow() + p.grasp.give_up_after + p.swing.period * (p.swing.max_cycles + 1)) + 1.0;
}

void BrachiationRun::prepare(const std::function<void(ControlLoop&)>& attach) {
  // Every gap's controller: the knee floors it computes at activation, for the whole run, are the
  // ones the run through here has (the supervisor's, and every trial's from the snapshots).
  const int all = static_cast<int>(gaps_.size());
  auto c = controller(all, std::vector<Eigen::VectorXd>(all, Eigen::VectorXd::Ones(kCoefficientCount)));
  ControlLoop loop(*sim_);
  if (attach) attach(loop);
  if (setup_.resume)
    loop.switchTo(
        *c, Handover{sim_->time(), setup_.resume->q_des, Eigen::VectorXd::Zero(setup_.resume->q_des.size())});
  else
    loop.switchTo(*c);
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult&) {
    if (c->readyGap() != 0) return TickAction::Continue;
    starts_.assign(gaps_.size(), GapStart{});
    starts_[0] = {sim_->snapshot(), c->readyPoint(), sim_->time() + sim_->timestep()};
    amplitudes_ = c->swingAmplitudes();
    return TickAction::Stop;
  };
  const SwingParams& sp = setup_.params.swing;
  const LoopResult end = loop.run(sim_->time() + sp.period * (sp.max_cycles + 2) + approachBudget(), hooks);
  if (end.end == LoopEnd::Stopped) return;
  if (end.end == LoopEnd::Diverged)
    throw core::Error(core::ExitCode::Diverged, "preliminary swing: " + end.message);
  if (end.end == LoopEnd::ModeFailed) {
    std::string amps;
    for (double a : c->swingAmplitudes()) amps += " " + std::to_string(a).substr(0, 5);
    throw core::Error(core::ExitCode::Failure,
                      "preliminary swing: " + end.message + " (back-extreme amplitudes [rad]:" + amps + ")");
  }
  throw core::Error(core::ExitCode::Failure, "preliminary swing: no back extreme reached the amplitude");
}

double BrachiationRun::approachBudget() const {
  // The approach from a resumed posture to the swing's (BrachiationController::buildApproach)
  // moves each joint at most pi at approach_rate of its velocity limit.
  if (!setup_.resume) return 0.0;
  double slowest = std::numeric_limits<double>::infinity();
  for (int k : setup_.model->movableJoints()) {
    const double v = setup_.model->joints()[k].velocity;
    if (v > 0.0) slowest = std::min(slowest, v);
  }
  return std::isfinite(slowest) ? 1.5 * M_PI / (setup_.params.swing.approach_rate * slowest) : 0.0;
}

bool BrachiationRun::prepared(int gap) const {
  return gap >= 0 && gap < static_cast<int>(starts_.size()) && starts_[gap].time >= 0.0;
}

void BrachiationRun::prepareGap(int gap, const std::vector<Eigen::VectorXd>& earlier) {
  MLOCO_DEMAND(prepared(0), "prepareGap before prepare()");
  MLOCO_DEMAND(gap > 0 && gap < static_cast<int>(gaps_.size()) && static_cast<int>(earlier.size()) >= gap,
               "no such gap, or coefficients missing for earlier gaps");
  std::vector<Eigen::VectorXd> r(earlier.begin(), earlier.begin() + gap);
  r.push_back(r.back());
  const GapStart& s0 = starts_[0];
  sim_->restore(s0.snapshot);
  sim_->setObserver({});
  auto c = controller(gap + 1, r);
  c->startLocomotionAt(s0.time, s0.ready);
  ControlLoop loop(*sim_);
  loop.switchTo(*c);
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult&) {
    if (c->readyGap() != gap) return TickAction::Continue;
    starts_[gap] = {sim_->snapshot(), c->readyPoint(), sim_->time() + sim_->timestep()};
    return TickAction::Stop;
  };
  const LoopResult end = loop.run(limit(s0.time, gap), hooks);
  const std::string before = "before gap " + std::to_string(gap + 1) + ": ";
  if (end.end == LoopEnd::Stopped) return;
  if (end.end == LoopEnd::ModeFailed) throw core::Error(core::ExitCode::Failure, before + end.message);
  if (end.end == LoopEnd::Diverged) throw core::Error(core::ExitCode::Diverged, before + end.message);
  throw core::Error(core::ExitCode::Failure,
                    "the secondary swing of gap " + std::to_string(gap + 1) + " never became ready");
}

TrialResult BrachiationRun::trial(const std::vector<Eigen::VectorXd>& coefficients, int gaps,
                                  const std::function<void(ControlLoop&)>& attach,
                                  std::vector<HandSample>* hand, int first_gap) {
  MLOCO_DEMAND(prepared(first_gap), "trial of a gap that was not prepared");
  const GapStart& start = starts_[first_gap];
  const int all = static_cast<int>(gaps_.size());
  gaps = std::max(1, std::min(gaps, all - first_gap));
  const int end = first_gap + gaps;
  std::vector<Eigen::VectorXd> r(first_gap, Eigen::VectorXd::Ones(kCoefficientCount));
  if (coefficients.empty()) r.push_back(Eigen::VectorXd::Ones(kCoefficientCount));
  for (const auto& c : coefficients) r.push_back(c);
  while (static_cast<int>(r.size()) < end) r.push_back(r.back());
  r.resize(end);
  sim_->restore(start.snapshot);
  sim_->setObserver({});
  auto c = controller(end, r);
  c->startLocomotionAt(start.time, start.ready, first_gap);
  ControlLoop loop(*sim_);
  if (attach) attach(loop);
  loop.switchTo(*c);
  TrialResult res;
  double done_at = -1.0;
  const double settle = setup_.params.settle;
  const int hand_marker = setup_.model->semantics().requireMarker("hand", gaps_[first_gap].free, "a trial");
  std::size_t hand_frames = 0;
  Eigen::VectorXd limits(setup_.model->dof());
  for (int k = 0; k < setup_.model->dof(); ++k)
    limits[k] = setup_.model->joints()[setup_.model->movableJoints()[k]].effort;
  double effort = 0.0;
  Eigen::VectorXd qd(setup_.model->dof());
  std::array<int, 2> held_before{-2, -2};  // a grasp held at the start is not formed here
  for (int side = 0; side < 2; ++side) {
    const int g = sim_->robot().gripper(side == 0 ? robots::Side::Left : robots::Side::Right);
    held_before[side] = g < 0 ? -1 : sim_->world().heldBranch(g);
  }
  const robots::Side free_side = gaps_[first_gap].free;
  const robots::EndEffector* free_hook =
      setup_.model->semantics().find(robots::EndEffectorKind::Hook, free_side);
  const world::HookGeometry hook_geometry = setup_.model->semantics().hookGeometry(*setup_.model, free_side);
  const world::BranchSpec& target = setup_.world.branches[gaps_[first_gap].to_branch];
  double closest = std::numeric_limits<double>::infinity();
  const auto watchApproach = [&] {
    const int g = sim_->robot().gripper(free_side);
    if (!free_hook || !hook_geometry.valid || g < 0 || sim_->world().heldBranch(g) >= 0 ||
        c->gapsDone() > first_gap)
      return;
    const Eigen::Vector3d p = sim_->world().gripPoint(g);
    const Eigen::Vector3d a = target.direction.normalized();
    const Eigen::Vector3d on_axis = target.center + a * a.dot(p - target.center);
    const double d = (on_axis - p).norm();
    if (d >= closest) return;
    closest = d;
    const Eigen::Matrix3d R_WG = sim_->robot().linkPose(free_hook->link).rotation() * hook_geometry.R_BG;
    res.closest_in_grip = R_WG.transpose() * (on_axis - p);
    res.closest_axis_cos = std::abs((R_WG.transpose() * a).y());
  };
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult& m) {
    const double t = sim_->time();
    if (m.failed()) return TickAction::Continue;  // the loop ends with the mode's failure
    if (m.status == ModeStatus::Succeeded && done_at < 0.0) done_at = t;
    return done_at >= 0.0 && t - done_at >= settle ? TickAction::Stop : TickAction::Continue;
  };
  hooks.after_step = [&](const world::StepResult& step) {
    watchApproach();
    effort = std::max(effort, sim_->lastTorques().cwiseAbs().cwiseQuotient(limits).maxCoeff());
    sim_->robot().velocities(qd);
    for (int k = 0; k < qd.size(); ++k) {
      const robots::Joint& j = setup_.model->joints()[setup_.model->movableJoints()[k]];
      if (std::abs(qd[k]) / j.velocity > res.max_speed_ratio) {
        res.max_speed_ratio = std::abs(qd[k]) / j.velocity;
        res.max_speed_joint = j.name;
      }
    }
    for (int side = 0; side < 2; ++side) {
      const int g = sim_->robot().gripper(side == 0 ? robots::Side::Left : robots::Side::Right);
      const int held = g < 0 ? -1 : sim_->world().heldBranch(g);
      if (held >= 0 && held != held_before[side])
        res.grasps_in_grip.push_back(sim_->world().grasp(g)->branch_in_grip);
      held_before[side] = held;
    }
    const world::SelfContact& self = sim_->world().lastSelfContact();
    if (self.depth > res.max_self_penetration) {
      res.max_self_penetration = self.depth;
      res.max_self_penetration_pair =
          sim_->world().bodyName(self.body_a) + "/" + sim_->world().bodyName(self.body_b);
    }
    if (step.diverged || !hand) return;
    const auto& frames = sim_->mocap().frames();
    for (; hand_frames < frames.size(); ++hand_frames)
      hand->push_back({frames[hand_frames].time, frames[hand_frames].positions[hand_marker]});
  };
  const LoopResult ended = loop.run(limit(start.time, gaps), hooks);
  res.max_desired_rate_ratio = loop.maxDesiredRateRatio();
  if (loop.maxDesiredRateJoint() >= 0)
    res.max_desired_rate_joint =
        setup_.model->joints()[setup_.model->movableJoints()[loop.maxDesiredRateJoint()]].name;
  if (ended.end == LoopEnd::ModeFailed) res.message = ended.message;
  if (ended.end == LoopEnd::Diverged) {
    res.diverged = true;
    res.message = "diverged: " + ended.message;
  }
  sim_->setObserver({});
  const auto& ev = c->events();
  if (static_cast<int>(ev.release.size()) < end)  // it never took over: no trial to learn from
    throw core::Error(core::ExitCode::Failure,
                      ended.message.empty() ? "the brachiation controller did not take over" : ended.message);
  res.gaps_done = c->gapsDone() - first_gap;
  res.caught = c->gapsDone() == end;
  const Gap& last = c->gaps()[end - 1];
  res.held_at_end =
      res.caught && sim_->world().heldBranch(sim_->robot().gripper(last.free)) == last.to_branch;
  for (int g = first_gap; g < end; ++g) {
    res.locomotion_times.push_back(ev.catch_time[g] - ev.release[g]);
    res.catch_to_catch.push_back(ev.catch_time[g] - (g == first_gap ? ev.release[g] : ev.catch_time[g - 1]));
  }
  res.locomotion_time = res.locomotion_times.front();
  res.max_effort_ratio = effort;
  if (res.message.empty() && !res.caught) res.message = "did not catch every branch in time";
  // The indices use the frames of this locomotion only: from its start (the snapshot; earlier
  // frames are the swing, or earlier gaps with the hand near branches it left) up to the
  // confirmation of its catch (or the end of the trial).
  const auto& frames = sim_->mocap().frames();
  std::vector<world::MocapFrame> first;
  const double end0 = std::isnan(ev.confirmed[first_gap]) ? std::numeric_limits<double>::infinity()
                                                          : ev.confirmed[first_gap] + 0.05;
  for (const auto& f : frames)
    if (f.time >= start.time - 1e-9 && f.time <= end0) first.push_back(f);
  if (first.empty()) first = frames;
  if (first.empty()) {  // ended before the tracker's first frame: nothing to measure
    res.unusable = true;
    res.performance.p = Eigen::VectorXd::Constant(kIndexCount, std::numeric_limits<double>::quiet_NaN());
    if (res.message.empty()) res.message = "the trial ended before the tracker's first frame";
    return res;
  }
  res.performance =
      measurePerformance(setup_.model->semantics(), first, geometry(first_gap), ev.catch_time[first_gap]);
  return res;
}

}  // namespace mloco::locomotion::brachiation
