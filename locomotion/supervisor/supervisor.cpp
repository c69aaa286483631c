#include "locomotion/supervisor/supervisor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include "core/errors.hpp"
#include "locomotion/brachiation/brachiation_learning.hpp"
#include "locomotion/common/joint_rate_meter.hpp"
#include "locomotion/control_loop.hpp"
#include "locomotion/supervisor/route_follower.hpp"
#include "locomotion/walking/fall_detector.hpp"
#include "planner/route_planner.hpp"
#include "robots/episode_recording.hpp"
#include "robots/robot_simulation.hpp"
#include "world/environment_map.hpp"

namespace mloco::locomotion::supervisor {
namespace {

bool isGround(const std::string& mode) {
  return mode == "biped" || mode == "quadruped";
}

/// How the reports name a brachiation style.
const char* styleLabel(brachiation::Style style) {
  return style == brachiation::Style::Overhand ? "over-hand" : "side-hand";
}

/// Everything one traverse episode holds: the world, the plan, the simulation and the loop.
class Traverse {
 public:
  explicit Traverse(const TraverseSetup& setup)
      : setup_(setup),
        world_(variedWorld(setup)),
        map_(world::EnvironmentMap::fromWorld(setup.plan_world ? *setup.plan_world : world_, setup.resolution)),
        planner_(std::make_unique<planner::RoutePlanner>(map_, setup.modes)),
        registry_(setup.registry ? setup.registry : std::make_shared<ModeRegistry>(ModeRegistry::builtIn())),
        falls_(*setup.model),
        style_(setup.brachiation_style == "overhand" ? brachiation::Style::Overhand
                                                      : brachiation::Style::Sidehand) {}

  TraverseResult run();

 private:
  static world::WorldSpec variedWorld(const TraverseSetup& s) {
    world::WorldSpec w = s.world;
    w.ground.friction *= s.friction_scale;
    return w;
  }
  /// Plans from `from`; false (with the result's message) when there is no route.
  bool plan(const Eigen::Vector2d& from);
  /// [m] how far from where the robot stands a replan may start when no mode can stand there.
  static constexpr double kStandSearch = 0.6;
  void start(const planner::Route& route);
  /// Runs one leg to its end; true when it succeeded.
  bool runLeg(const Leg& leg);
  /// The leg's controller: from the registry, or for a branch leg the brachiation controller with
  /// the coefficients learned by rehearsing the leg from a snapshot of now. Null (with the
  /// report's message) when it cannot be made.
  std::unique_ptr<ModeController> makeController(const Leg& leg, LegReport& rep);
  std::unique_ptr<ModeController> rehearseBranchLeg(const ModeGoal& goal, LegReport& rep);
  /// One style's rehearsal from `resume` (events, trials counted): the coefficients per gap when
  /// every gap was learned. Appends what it learned to `summary`.
  std::optional<std::vector<Eigen::VectorXd>> rehearse(brachiation::Style style,
                                                       const brachiation::ResumeState& resume,
                                                       std::string& summary);
  /// The hand that reaches first on `goal`'s first gap: the goal's from a two-hand hang, else the
  /// one not on the first branch.
  robots::Side firstFree(const ModeGoal& goal) const;
  /// After a failed leg: get up (after a fall) or settle (after a blocked leg) and replan when that
  /// can help; true when the traverse goes on.
  bool recover(const LegReport& failed);
  /// `failed` is a change from a branch to a ground mode that timed out with no hook holding.
  bool offTheBranchUnsettled(const LegReport& failed) const;
  /// Slows the ground modes around the COM in the plans that follow (a blocked leg or a fall).
  void penalise();
  /// Plans again from the COM (with every penalty so far); true when there is a route.
  bool replan(const std::string& why);
  /// After a branch leg's missed grasp in the episode: `leg` again from the branch a hook still
  /// holds (rehearsed from a snapshot of that hang), within the retry budget; true when it is set.
  bool retryBranchLeg(Leg& leg);
  /// After a change onto a branch whose hooks did not both close, the robot still on its feet:
  /// back into the stance with the hooks open, then the same change again (true), within the
  /// retry budget.
  bool retryGetOn(const Leg& leg);
  void event(const std::string& what, const std::string& text);
  /// TraverseSetup::at_change for `leg`, from now: true to stop.
  bool changeHook(const Leg& leg) const;
  double now() const { return sim_ ? sim_->time() : 0.0; }
  Eigen::Vector2d com() const { return loop_->state().com.head<2>(); }
  double heading() const {
    const Eigen::Vector3d x = loop_->state().X_WBase.rotation().col(0);
    return std::atan2(x.y(), x.x());
  }
  /// The setup's push, while it lasts.
  void applyPush(double t);

  const TraverseSetup& setup_;
  world::WorldSpec world_;
  world::EnvironmentMap map_;
  std::unique_ptr<planner::RoutePlanner> planner_;  ///< rebuilt when a penalty is added
  std::vector<planner::SpeedPenalty> penalties_;
  std::shared_ptr<const ModeRegistry> registry_;
  walking::FallDetector falls_;
  robots::StartPose built_at_;            ///< the simulation's construction (rehearsals build alike)
  robots::SimulationOptions sim_options_;
  std::unique_ptr<robots::RobotSimulation> sim_;
  std::unique_ptr<ControlLoop> loop_;
  std::vector<std::unique_ptr<ModeController>> controllers_;  ///< kept alive: the loop points at them
  std::vector<Leg> legs_;
  std::string mode_;  ///< the planner mode the robot is in
  TraverseResult r_;
  double next_trace_ = 0.0, next_progress_ = 0.0;
  int grasp_retries_ = 0;
  bool spoiled_ = false;
  brachiation::Style style_;  ///< of the last branch leg (first: the setup's)
  /// Why the last leg's controller failed in the episode (None: it did not, or never ran).
  FailureReason last_failure_ = FailureReason::None;
  std::optional<Eigen::Vector3d> push_dir_;  ///< fixed when the push starts
  JointRateMeter rates_;                      ///< every step of the episode
};

void Traverse::applyPush(double t) {
  const auto& p = setup_.push;
  if (!p || !p->activeAt(t)) return;
  if (!push_dir_) {
    const Eigen::Vector3d x = loop_->state().X_WBase.rotation().col(0);
    const double a = std::atan2(x.y(), x.x()) + setup_.push_angle;
    push_dir_ = Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    char text[96];
    std::snprintf(text, sizeof text, "a push of %.1f N s on the trunk", p->impulse());
    event("push", text);
  }
  walking::pushTrunk(*sim_, p->force * *push_dir_);
}

bool Traverse::changeHook(const Leg& leg) const {
  ChangeStart c;
  c.world = world_;
  c.snapshot = sim_->snapshot();
  c.built_at = built_at_;
  c.options = sim_options_;
  c.handover.t = now();
  c.handover.q_des = loop_->output().q_des;
  c.handover.qd_des = loop_->output().qd_des;
  c.controller = leg.controller;
  c.goal = leg.goal;
  return setup_.at_change(c);
}

void Traverse::event(const std::string& what, const std::string& text) {
  r_.events.push_back({now(), what, text});
  if (r_.recorder) {
    const world::EventKind kind = what == "fall" ? world::EventKind::Fall : world::EventKind::Note;
    r_.recorder->addEvent(now(), kind, kind == world::EventKind::Fall ? text : what + ": " + text);
  }
}

bool Traverse::plan(const Eigen::Vector2d& from) {
  planner::PlanRequest request;
  request.from = from;
  request.to = setup_.to;
  request.time_budget = setup_.plan_budget;
  request.seed = setup_.seed;
  planner::PlanResult p;
  std::optional<Eigen::Vector2d> moved;  // a replan's start moved off where the robot stands
  try {
    p = planner_->plan(request);
  } catch (const core::InputError& e) {
    if (r_.plans.empty()) throw;  // the user's start: a bad input
    // A replan from where the robot ended up: on dry ground (e.g. after a fall beside a wall) from
    // the nearest point a mode can stand on; else (e.g. in the water) a reason, not an error.
    if ((moved = planner_->nearestStandable(from, kStandSearch)) && *moved != from) {
      request.from = *moved;
      p = planner_->plan(request);
    } else {
      char at[64];
      std::snprintf(at, sizeof at, "cannot replan from (%.2f, %.2f): ", from.x(), from.y());
      r_.message = at + std::string(e.what());
      return false;
    }
  }
  if (p.status != planner::PlanResult::Status::Found) {
    char why[160];
    std::snprintf(why, sizeof why, "%s from (%.2f, %.2f): closest reachable point %.2f m from the goal",
                  planner::statusName(p.status), from.x(), from.y(), p.closest_distance);
    r_.message = why;
    r_.unreachable = p.status == planner::PlanResult::Status::Unreachable && r_.plans.empty();
    return false;
  }
  r_.plans.push_back(p.route);
  legs_ = legsOf(p.route, world_);
  if (moved) {
    // Walk to the route's start first: it is the first leg's first via point.
    if (!legs_.empty() && legs_.front().kind == Leg::Kind::Segment && legs_.front().goal.has_target)
      legs_.front().goal.via.insert(legs_.front().goal.via.begin(), *moved);
    char text[128];
    std::snprintf(text, sizeof text, "no mode can stand at (%.2f, %.2f); planned from (%.2f, %.2f), %.2f m away",
                  from.x(), from.y(), moved->x(), moved->y(), (*moved - from).norm());
    event("note", text);
  }
  return true;
}

void Traverse::start(const planner::Route& route) {
  const planner::RouteSegment& first = route.segments.front();
  if (!isGround(first.mode))
    throw core::Error(core::ExitCode::Unreachable, "the route starts in mode '" + first.mode +
                                                       "': a traverse starts standing on the ground");
  mode_ = first.mode;
  world::StartSpec spec = world::StartSpec::stand(setup_.from, first.waypoints.front().z());
  spec.posture = stancePosture(mode_) == "stand" ? "" : stancePosture(mode_);
  built_at_ = robots::resolveStart(*setup_.model, world_, spec);
  sim_options_.seed = setup_.seed;
  sim_options_.mocap_noise = setup_.tracker_noise;
  sim_ = std::make_unique<robots::RobotSimulation>(world_, *setup_.model, built_at_, sim_options_);
  loop_ = std::make_unique<ControlLoop>(*sim_);
  rates_.qd = Eigen::VectorXd::Zero(setup_.model->dof());  // the meter reads into it every step
  if (setup_.record) {
    r_.recorder = std::make_shared<world::Recorder>(robots::recordingHeader(*sim_));
    loop_->record(*r_.recorder);
  }
}

/// A leg that changes from the robot's mode to the route's first mode, when they differ.
void prependChange(const std::string& mode, std::vector<Leg>& legs, const Eigen::Vector2d& where) {
  if (legs.empty() || legs.front().from_mode == mode) return;
  Leg leg;
  leg.kind = Leg::Kind::Transition;
  leg.controller = transitionController(mode, legs.front().from_mode);
  leg.from_mode = mode;
  leg.to_mode = legs.front().from_mode;
  leg.goal.posture = mode;
  char label[96];
  std::snprintf(label, sizeof label, "%s -> %s at (%.2f, %.2f)", mode.c_str(), leg.to_mode.c_str(), where.x(),
                where.y());
  leg.label = label;
  legs.insert(legs.begin(), leg);
}

std::string timeLimitReached(double limit) {
  return "the time limit of " + std::to_string(limit) + " s was reached";
}

LegReport reportOf(const Leg& leg, int plan) {
  LegReport rep;
  rep.kind = leg.kind == Leg::Kind::Segment ? "segment" : leg.hold_for > 0.0 ? "settle" : "transition";
  rep.controller = leg.controller;
  rep.from = leg.from_mode;
  rep.to = leg.to_mode;
  rep.label = leg.label;
  rep.planned_time = leg.planned_time;
  rep.plan = plan;
  return rep;
}

bool Traverse::runLeg(const Leg& leg) {
  LegReport rep = reportOf(leg, static_cast<int>(r_.plans.size()) - 1);
  last_failure_ = FailureReason::None;
  const double t0 = now();
  if (t0 >= setup_.time_limit) {  // no leg starts (nor is rehearsed) after the time limit
    rep.message = timeLimitReached(setup_.time_limit);
    r_.legs.push_back(rep);
    return false;
  }
  std::unique_ptr<ModeController> made = makeController(leg, rep);
  if (!made) {
    r_.legs.push_back(rep);
    return false;
  }
  ModeContext context;
  context.model = setup_.model.get();
  context.world = &world_;
  context.dt = world_.timestep;
  made->configure(context);
  if (setup_.at_change && leg.kind == Leg::Kind::Transition && changeHook(leg)) {
    rep.message = "stopped by the test hook";
    r_.legs.push_back(rep);
    return false;
  }
  ModeController& mode = *made;
  controllers_.push_back(std::move(made));
  loop_->switchTo(mode);
  const bool watch_falls = leg.kind == Leg::Kind::Segment && isGround(leg.to_mode);
  std::vector<Eigen::Vector2d> line{com()};
  line.insert(line.end(), leg.goal.via.begin(), leg.goal.via.end());
  if (leg.goal.has_target) line.push_back(leg.goal.target);
  StallWatch stall(setup_.blocked, line);
  JointRateMeter leg_rates;
  leg_rates.qd = Eigen::VectorXd::Zero(setup_.model->dof());
  std::string fall;
  bool blocked = false;
  TickHooks hooks;
  hooks.before_step = [&](const ModeResult& result) {
    const double t = loop_->state().t;
    if (t >= next_trace_) {
      r_.trace.push_back(com());
      next_trace_ = t + 0.1;
    }
    if (setup_.progress && t >= next_progress_) {
      setup_.progress(leg.label, leg.controller, (setup_.to - com()).norm(), t);
      next_progress_ = t + 0.2;
    }
    applyPush(t);
    if (!fall.empty() || blocked) return TickAction::Stop;
    if (leg.hold_for > 0.0 && t >= t0 + leg.hold_for) return TickAction::Stop;
    return result.status == ModeStatus::Succeeded ? TickAction::Stop : TickAction::Continue;
  };
  hooks.after_step = [&](const world::StepResult&) {
    rates_.update(*sim_);
    leg_rates.update(*sim_);
    if (watch_falls && fall.empty())
      if (auto f = falls_.check(loop_->state(), sim_->world().contacts())) fall = f->cause;
    if (watch_falls && !blocked) blocked = stall.blocked(loop_->state().t, com(), heading());
  };
  const LoopResult end = loop_->run(setup_.time_limit, hooks);
  const ModeResult& result = mode.result();
  if (result.failed()) last_failure_ = result.reason;
  rep.executed_time = now() - t0;
  rep.max_speed_ratio = leg_rates.max_ratio;
  if (leg_rates.max_joint >= 0)
    rep.max_speed_joint = setup_.model->joints()[setup_.model->movableJoints()[leg_rates.max_joint]].name;
  const bool held = leg.hold_for > 0.0 && !result.failed() && now() >= t0 + leg.hold_for - 1e-9;
  rep.succeeded = fall.empty() && !blocked && (result.status == ModeStatus::Succeeded || held);
  if (fall.empty() && result.failed() && result.reason == FailureReason::Fell) fall = result.message;
  if (end.end == LoopEnd::Diverged) {
    r_.diverged = true;
    rep.message = "the simulation diverged: " + end.message;
  } else if (!fall.empty()) {
    ++r_.falls;
    rep.message = "fell: " + fall;
    event("fall", leg.label + ": " + fall);
    if (watch_falls) penalise();
  } else if (blocked) {
    ++r_.blocked;
    char text[96];
    std::snprintf(text, sizeof text, "no progress along the leg for %.0f s", setup_.blocked.stall_time);
    rep.message = std::string("blocked: ") + text;
    event("blocked", leg.label + ": " + text);
    penalise();
  } else if (result.failed()) {
    if (result.reason == FailureReason::MissedGrasp) ++r_.missed_grasps;
    rep.message = std::string(toString(result.reason)) + ": " + result.message;
    if (result.reason == FailureReason::MissedGrasp) event("missed_grasp", leg.label + ": " + result.message);
  } else if (end.end == LoopEnd::ModeFailed) {  // the loop's own: the mode could not take over
    last_failure_ = FailureReason::PreconditionLost;
    rep.message = end.message;
  } else if (!rep.succeeded) {
    rep.message = timeLimitReached(setup_.time_limit);
  } else {
    rep.message = result.message;  // the controller's own account of how it went
  }
  r_.legs.push_back(rep);
  if (rep.succeeded) mode_ = leg.to_mode;
  return rep.succeeded;
}

std::unique_ptr<ModeController> Traverse::makeController(const Leg& leg, LegReport& rep) {
  ModeGoal goal = leg.goal;
  goal.model = setup_.model.get();
  goal.world = &world_;
  try {
    if (leg.controller == "brachiation") return rehearseBranchLeg(goal, rep);
    return registry_->create(leg.controller, goal);
  } catch (const core::InputError& e) {
    rep.message = std::string("cannot run '") + leg.controller + "': " + e.what();
  }
  return nullptr;
}

robots::Side Traverse::firstFree(const ModeGoal& goal) const {
  // Either hand may reach first from a two-hand hang; after a catch, the one that did not catch.
  robots::Side free = goal.first_free;
  const int held[2] = {loop_->state().hook(robots::Side::Left).held_branch,
                       loop_->state().hook(robots::Side::Right).held_branch};
  if (held[robots::sideIndex(robots::otherSide(free))] != goal.branches.front())
    free = robots::otherSide(free);
  return free;
}

bool Traverse::retryBranchLeg(Leg& leg) {
  if (leg.controller != "brachiation" || grasp_retries_ >= setup_.max_grasp_retries) return false;
  if (r_.diverged || now() >= setup_.time_limit) return false;
  // Only a miss in the episode: a rehearsal that did not learn never ran the controller, and the
  // same rehearsal from the same hang would not learn more.
  if (last_failure_ != FailureReason::MissedGrasp) return false;
  // The branch still held, along the leg's branches (the last one it reached).
  const auto& br = leg.goal.branches;
  int from = -1;
  for (const auto& h : loop_->state().hooks)
    for (std::size_t k = 0; k < br.size(); ++k)
      if (h.held_branch == br[k]) from = std::max(from, static_cast<int>(k));
  if (from < 0 || from + 1 >= static_cast<int>(br.size())) return false;
  ++grasp_retries_;
  leg.goal.branches.assign(br.begin() + from, br.end());
  const std::string name = world_.branches[leg.goal.branches.front()].name;
  leg.label =
      "brachiation along " + std::to_string(leg.goal.branches.size()) + " branches (retry from " + name + ")";
  event("retry", "after the missed grasp: rehearsed again from the hang on " + name);
  return true;
}

bool Traverse::retryGetOn(const Leg& leg) {
  if (leg.controller != "ground_to_hang" || last_failure_ != FailureReason::MissedGrasp) return false;
  if (grasp_retries_ >= setup_.max_grasp_retries || r_.diverged || now() >= setup_.time_limit) return false;
  // On its feet, or hanging from the one hook that closed. A step's contact forces are spiky
  // (166 - 5600 N summed over the sole's points for a 196 N robot standing still), so a share of
  // the weight at the failing step says little: standing is both soles on the ground, the hands
  // touching nothing (not resting on the branch) and no hook holding.
  bool standing = true;
  for (const auto& e : loop_->state().end_effectors) {
    if (e.effector->kind == robots::EndEffectorKind::Sole) standing = standing && e.contact.in_contact;
    if (e.effector->kind == robots::EndEffectorKind::Knuckle) standing = standing && !e.contact.in_contact;
  }
  int held = -1;
  for (const auto& h : loop_->state().hooks)
    if (h.holding()) held = h.held_branch;
  standing = standing && held < 0;
  if (!standing && held < 0) return false;
  ++grasp_retries_;
  event("retry", "the change onto the branch again, after its hooks did not both close");
  if (standing) {
    Leg back = settleLeg(leg.from_mode, leg.index);
    back.goal.open_hooks = true;
    back.label = "back into the " + leg.from_mode + " stance, hooks open";
    return runLeg(back);
  }
  Leg down = transitionLeg("brachiation", leg.from_mode, leg.index);
  down.goal.branches = {held};
  down.label = "down from " + world_.branches[held].name + " (one hook held)";
  return runLeg(down);
}

std::unique_ptr<ModeController> Traverse::rehearseBranchLeg(const ModeGoal& goal, LegReport& rep) {
  namespace br = brachiation;
  br::ResumeState resume;
  resume.snapshot = sim_->snapshot();
  resume.q_des = loop_->output().q_des;
  resume.gaps = br::gapsAlong(goal.branches, firstFree(goal));
  resume.built_at = built_at_;
  resume.options = sim_options_;
  // The style the last branch leg ran in first (a retry goes on as it went), then the other one.
  std::vector<br::Style> styles{style_};
  if (setup_.other_style) styles.push_back(style_ == br::Style::Overhand ? br::Style::Sidehand : br::Style::Overhand);
  std::string last;
  for (br::Style style : styles) {
    std::optional<std::vector<Eigen::VectorXd>> learned = rehearse(style, resume, last);
    if (!learned) continue;
    style_ = style;
    rep.label += std::string(", ") + styleLabel(style);
    if (setup_.spoil_first_leg && !spoiled_) {
      spoiled_ = true;
      setup_.spoil_first_leg(*learned);
      event("note", "test hook: the learned coefficients spoilt");
    }
    return std::make_unique<br::BrachiationController>(style, resume.gaps, *learned);
  }
  rep.message = "missed_grasp: rehearsal did not learn every gap (" + last + ")";
  ++r_.missed_grasps;
  return nullptr;
}

std::optional<std::vector<Eigen::VectorXd>> Traverse::rehearse(brachiation::Style style,
                                                                const brachiation::ResumeState& resume,
                                                                std::string& summary) {
  namespace br = brachiation;
  br::RunSetup rs;
  rs.world = world_;
  rs.model = setup_.model;
  rs.style = style;
  rs.seed = setup_.seed;
  rs.resume = resume;
  const std::string name = styleLabel(style);
  event("rehearse", "learning the branch leg's " + std::to_string(resume.gaps.size()) + " gaps " + name +
                        " from a snapshot of now");
  br::ContinuousOutcome out;
  try {
    br::BrachiationRun run(rs);
    run.prepare();
    br::LearningOptions options = rs.params.learning;
    options.jobs = 1;  // the traverse is one process; trials stay in it
    out = br::learnContinuous(run, options, Eigen::VectorXd::Ones(br::kCoefficientCount));
  } catch (const core::Error& e) {
    out.message = e.what();
  }
  r_.learning_trials += out.trials();
  char text[200];
  std::snprintf(text, sizeof text, "%s: %d of %d gaps learned in %d trials%s%s", name.c_str(),
                static_cast<int>(std::count_if(out.gaps.begin(), out.gaps.end(),
                                               [](const br::LearningOutcome& g) { return g.learned; })),
                out.total_gaps, out.trials(), out.message.empty() ? "" : ": ",
                out.message.substr(0, 80).c_str());
  summary = summary.empty() ? text : summary + "; " + text;
  event("learned", text);
  for (std::size_t g = 0; g < out.gaps.size(); ++g)
    event("learned", "gap " + std::to_string(g + 1) + ": " + std::to_string(out.gaps[g].trials) +
                         " trials, " +
                         (out.gaps[g].learned ? "caught" : "not caught: " + out.gaps[g].final_trial.message));
  if (!out.learned()) return std::nullopt;
  return out.coefficients;
}

void Traverse::penalise() {
  // What stopped one ground mode (a wall the map does not show, ground it slips on) is likely to
  // stop the others: each is slowed there, over a disc grown by its own half width. The disc lies
  // ahead of the robot, on what it was walking into, so that the replan's way round avoids it.
  const double h = heading();
  const Eigen::Vector2d at = com() + setup_.blocked.radius * Eigen::Vector2d(std::cos(h), std::sin(h));
  for (const planner::ModeModel& m : setup_.modes.modes) {
    if (m.kind != planner::ModeModel::Kind::Ground) continue;
    planner::SpeedPenalty p;
    p.mode = m.name;
    p.center = at;
    p.radius = setup_.blocked.radius + m.footprint.halfWidth() + m.margin;
    p.factor = setup_.blocked.factor;
    penalties_.push_back(p);
  }
  char text[128];
  std::snprintf(text, sizeof text, "the ground modes %.0fx slower within %.2f m + their half width of (%.2f, %.2f), ahead",
                setup_.blocked.factor, setup_.blocked.radius, at.x(), at.y());
  event("penalised", text);
}

bool Traverse::offTheBranchUnsettled(const LegReport& failed) const {
  if (failed.kind != "transition" || failed.from != "brachiation" || !isGround(failed.to)) return false;
  if (failed.message.rfind("timeout", 0) != 0) return false;
  for (const auto& h : loop_->state().hooks)
    if (h.holding()) return false;
  return true;
}

bool Traverse::recover(const LegReport& failed) {
  if (r_.diverged || now() >= setup_.time_limit) return false;
  if (offTheBranchUnsettled(failed) && r_.replans < setup_.max_replans) {
    // The way down let go and the robot is on the ground, but it did not come to rest within the
    // change's time: the ground mode takes over if its precondition holds (the loop checks it).
    mode_ = failed.to;
    return replan("the way down did not settle; the " + failed.to + " takes over from there");
  }
  const bool fell = failed.message.rfind("fell", 0) == 0;
  const bool blocked = failed.message.rfind("blocked", 0) == 0;
  if (!blocked && (!fell || !registry_->has("get_up"))) return false;
  if (r_.replans >= setup_.max_replans) {
    r_.message = std::string(fell ? "fell" : "blocked") + " again after " + std::to_string(r_.replans) + " replans";
    return false;
  }
  if (blocked) {
    // Still standing: come to rest in the stance, then replan around where it stuck.
    if (!runLeg(settleLeg(mode_, 0))) return false;
    return replan("from where the blocked leg stopped");
  }
  // Lie still first: the get-up starts from the body at rest, not from the fall still moving.
  Leg rest;
  rest.kind = Leg::Kind::Transition;
  rest.controller = "hold";
  rest.goal.posture = kMeasuredPosture;
  rest.hold_for = kLieStillTime;
  rest.from_mode = rest.to_mode = "lying";
  rest.label = "lie still";
  if (!runLeg(rest)) return false;
  Leg up;
  up.kind = Leg::Kind::Transition;
  up.controller = "get_up";
  up.from_mode = "lying";
  up.to_mode = "quadruped";
  up.label = "get up";
  event("get_up", "after the fall");
  if (!runLeg(up)) return false;
  return replan("from where the robot stands up");
}

bool Traverse::replan(const std::string& why) {
  ++r_.replans;
  event("replan", why);
  if (!penalties_.empty()) planner_ = std::make_unique<planner::RoutePlanner>(map_, setup_.modes, world::StopFn{}, penalties_);
  if (!plan(com())) return false;
  prependChange(mode_, legs_, com());
  return true;
}

TraverseResult Traverse::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  r_.final_position = setup_.from;
  if (plan(setup_.from)) {
    // The plan's time with the settle before each change from a ground mode (the legs' sum).
    r_.planned_time = 0.0;
    for (const Leg& leg : legs_) r_.planned_time += leg.planned_time;
    start(r_.plans.front());
    std::size_t i = 0;
    while (i < legs_.size()) {
      if (runLeg(legs_[i])) {
        ++i;
        continue;
      }
      if (retryBranchLeg(legs_[i]) || retryGetOn(legs_[i])) continue;
      const LegReport failed = r_.legs.back();
      if (!recover(failed)) {
        if (r_.message.empty()) r_.message = failed.label + ": " + failed.message;
        break;
      }
      i = 0;
    }
    r_.final_position = com();
    r_.executed_time = now();
    r_.max_torque_ratio = sim_->maxEffortRatio();
    r_.max_speed_ratio = rates_.max_ratio;
    if (rates_.max_joint >= 0)
      r_.max_speed_joint = setup_.model->joints()[setup_.model->movableJoints()[rates_.max_joint]].name;
    r_.over_speed_share = rates_.overShare();
    const double miss = (r_.final_position - setup_.to).norm();
    r_.reached =
        i == legs_.size() && !r_.legs.empty() && r_.legs.back().succeeded && miss <= setup_.goal_tolerance;
    if (!r_.reached && r_.message.empty()) {
      char why[128];
      std::snprintf(why, sizeof why, "ended %.2f m from the goal", miss);
      r_.message = why;
    }
  }
  r_.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r_;
}

}  // namespace

TraverseResult traverse(const TraverseSetup& setup) {
  if (!setup.model) throw core::Error(core::ExitCode::Internal, "traverse without a robot model");
  Traverse t(setup);
  return t.run();
}

}  // namespace mloco::locomotion::supervisor
