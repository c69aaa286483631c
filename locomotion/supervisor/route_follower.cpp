#include "locomotion/supervisor/route_follower.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/errors.hpp"
#include "locomotion/transitions/transition_run.hpp"

namespace mloco::locomotion::supervisor {
namespace {

bool isGround(const std::string& mode) {
  return mode == "biped" || mode == "quadruped";
}

std::string point(const Eigen::Vector2d& p) {
  char s[64];
  std::snprintf(s, sizeof s, "(%.2f, %.2f)", p.x(), p.y());
  return s;
}

/// Distance in the ground plane from `p` to the branch's axis (a segment of its length).
double distanceToBranch(const world::BranchSpec& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d c = b.center.head<2>();
  Eigen::Vector2d d = b.direction.head<2>();
  const double half = 0.5 * b.length * d.norm();
  if (d.norm() < 1e-9) return (p - c).norm();  // a vertical branch: its foot
  d.normalize();
  const double s = std::clamp((p - c).dot(d), -half, half);
  return (p - (c + s * d)).norm();
}

void addGroundLeg(const planner::RouteSegment& seg, int index, std::vector<Leg>& legs) {
  if (seg.waypoints.size() < 2) return;
  Leg leg;
  leg.kind = Leg::Kind::Segment;
  leg.index = index;
  leg.controller = seg.mode;
  leg.from_mode = leg.to_mode = seg.mode;
  leg.goal.has_target = true;
  leg.goal.target = seg.waypoints.back().head<2>();
  for (std::size_t k = 1; k + 1 < seg.waypoints.size(); ++k)
    leg.goal.via.push_back(seg.waypoints[k].head<2>());
  leg.planned_time = seg.time;
  leg.label = seg.mode + " to " + point(leg.goal.target);
  if (!leg.goal.via.empty()) leg.label += " via " + std::to_string(leg.goal.via.size());
  legs.push_back(leg);
}

/// The branches the segment's grasp points lie on, in order, each once.
std::vector<int> branchesOf(const planner::RouteSegment& seg, const world::WorldSpec& world, int index) {
  std::vector<int> out;
  for (const Eigen::Vector3d& w : seg.waypoints) {
    const int b = nearestBranch(world, w.head<2>());
    if (b < 0)
      throw core::Error(core::ExitCode::Unreachable, "segment " + std::to_string(index + 1) +
                                                         ": the grasp point " + point(w.head<2>()) +
                                                         " lies on no branch of the world");
    if (out.empty() || out.back() != b) out.push_back(b);
  }
  return out;
}

void addBranchLeg(const planner::RouteSegment& seg, const world::WorldSpec& world, int index,
                  std::vector<Leg>& legs) {
  Leg leg;
  leg.kind = Leg::Kind::Segment;
  leg.index = index;
  leg.controller = seg.mode;
  leg.from_mode = leg.to_mode = seg.mode;
  leg.goal.branches = branchesOf(seg, world, index);
  leg.planned_time = seg.time;
  leg.label = seg.mode + " along " + std::to_string(leg.goal.branches.size()) + " branches";
  if (leg.goal.branches.size() >= 2) legs.push_back(leg);
}

/// The direction [rad] of a segment's first stretch; NaN when it has none.
double firstHeading(const planner::RouteSegment& seg) {
  for (std::size_t k = 1; k < seg.waypoints.size(); ++k) {
    const Eigen::Vector2d d = (seg.waypoints[k] - seg.waypoints.front()).head<2>();
    if (d.norm() > 1e-6) return std::atan2(d.y(), d.x());
  }
  return std::nan("");
}

/// A ground leg that ends in a change to the biped ends facing the biped's first stretch: the
/// biped has no hip yaw and walks in the heading it is handed (docs/supervisor.md, "Narrow gates").
/// `index` is the ground segment's; its leg is the last one so far, or it has none (too short).
void faceNextBipedSegment(int index, const planner::RouteSegment& next, std::vector<Leg>& legs) {
  if (legs.empty() || legs.back().kind != Leg::Kind::Segment || legs.back().index != index) return;
  legs.back().goal.final_heading = firstHeading(next);
}

}  // namespace

double lengthToGo(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p) {
  if (line.size() < 2) return line.empty() ? 0.0 : (line.front() - p).norm();
  double best = std::numeric_limits<double>::infinity(), to_go = 0.0, after = 0.0;
  for (std::size_t k = line.size() - 1; k-- > 0;) {
    const Eigen::Vector2d a = line[k], d = line[k + 1] - a;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (a + u * d - p).norm();
    if (dist < best) {
      best = dist;
      to_go = after + (1.0 - u) * std::sqrt(len2);
    }
    after += std::sqrt(len2);
  }
  return to_go;
}

bool StallWatch::blocked(double t, const Eigen::Vector2d& com, double yaw) {
  const double to_go = lengthToGo(line_, com);
  const double turned = std::abs(std::remainder(yaw - yaw0_, 2.0 * M_PI));
  if (t0_ < 0.0 || to_go < best_ - limits_.progress || turned > limits_.turn) {
    t0_ = t;
    best_ = to_go;
    yaw0_ = yaw;
  }
  return t - t0_ > limits_.stall_time;
}

Leg settleLeg(const std::string& mode, int index) {
  Leg leg;
  leg.kind = Leg::Kind::Transition;
  leg.index = index;
  leg.controller = "hold";
  leg.from_mode = leg.to_mode = mode;
  leg.goal.posture = stancePosture(mode);
  leg.hold_for = kSettleTime;
  leg.label = "settle into the " + mode + " stance";
  return leg;
}

Leg transitionLeg(const std::string& from, const std::string& to, int index) {
  Leg leg;
  leg.kind = Leg::Kind::Transition;
  leg.index = index;
  leg.controller = transitionController(from, to);
  if (leg.controller.empty())
    throw core::Error(core::ExitCode::Unreachable, "transition " + from + " -> " + to + " has no controller");
  leg.from_mode = from;
  leg.to_mode = to;
  leg.goal.posture = from;
  return leg;
}

std::string transitionController(const std::string& from, const std::string& to) {
  // The transitions' table names the branch mode's side "hang".
  const auto side = [](const std::string& m) { return m == "brachiation" ? std::string("hang") : m; };
  return transitions::transitionModeName(side(from), side(to));
}

std::string stancePosture(const std::string& mode) {
  return mode == "quadruped" ? "knuckle_stance" : "stand";
}

int nearestBranch(const world::WorldSpec& world, const Eigen::Vector2d& p, double tolerance) {
  int best = -1;
  double best_d = tolerance;
  for (std::size_t i = 0; i < world.branches.size(); ++i) {
    const double d = distanceToBranch(world.branches[i], p);
    if (d <= best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

std::vector<Leg> legsOf(const planner::Route& route, const world::WorldSpec& world) {
  std::vector<Leg> legs;
  for (std::size_t i = 0; i < route.segments.size(); ++i) {
    const planner::RouteSegment& seg = route.segments[i];
    if (isGround(seg.mode))
      addGroundLeg(seg, static_cast<int>(i), legs);
    else
      addBranchLeg(seg, world, static_cast<int>(i), legs);
    if (i >= route.transitions.size() || i + 1 >= route.segments.size()) continue;
    const planner::RouteTransition& t = route.transitions[i];
    // Not when the biped's segment leads to a branch: the change onto it wants the heading the
    // route arrives in (the ditch's bank: a 7 cm biped stretch back beside the branch).
    const bool onto_branch = i + 1 < route.transitions.size() && !isGround(route.transitions[i + 1].to);
    if (isGround(seg.mode) && t.to == "biped" && t.from != "biped" && !onto_branch)
      faceNextBipedSegment(static_cast<int>(i), route.segments[i + 1], legs);
    // A change from a ground mode starts with the settle, planned at its duration.
    if (isGround(t.from)) {
      legs.push_back(settleLeg(t.from, static_cast<int>(i)));
      legs.back().planned_time = kSettleTime;
    }
    Leg leg = transitionLeg(t.from, t.to, static_cast<int>(i));
    leg.planned_time = t.time;
    if (t.to == "brachiation") {
      const planner::RouteSegment& next = route.segments[i + 1];
      leg.goal.branches = {nearestBranch(world, next.waypoints.front().head<2>())};
      if (leg.goal.branches[0] < 0)
        throw core::Error(core::ExitCode::Unreachable,
                          "transition at " + point(t.where) + ": no branch above it to hang from");
    }
    if (t.from == "brachiation") {
      // The change off the branches starts from the route's last branch (over-hand ends a gap
      // with the trailing hook still on the branch before it).
      const int last = nearestBranch(world, route.segments[i].waypoints.back().head<2>());
      if (last >= 0) leg.goal.branches = {last};
      // ... and lands on the side the route goes on (the next segment's end).
      leg.goal.has_target = true;
      leg.goal.target = route.segments[i + 1].waypoints.back().head<2>();
    }
    leg.label = t.from + " -> " + t.to + " at " + point(t.where);
    legs.push_back(leg);
  }
  return legs;
}

}  // namespace mloco::locomotion::supervisor
