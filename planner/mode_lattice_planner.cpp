#include "planner/mode_lattice_planner.hpp"

#include <ompl/base/goals/GoalState.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <queue>

#include "planner/ompl_space.hpp"

namespace mloco::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr int kMaxRepairs = 64;

double headingOf(const Eigen::Vector2d& d, double fallback) {
  return d.norm() > 1e-12 ? std::atan2(d.y(), d.x()) : fallback;
}

int dirOf(double yaw) {
  const int d = int(std::lround(yaw / (M_PI / 4)));
  return ((d % 8) + 8) % 8;
}

bool sameYaw(double a, double b) {
  return std::abs(std::remainder(a - b, 2.0 * M_PI)) < 1e-9;
}

bool samePoint(const PlanState& a, const PlanState& b) {
  return (a.position() - b.position()).norm() < 1e-12;
}

// Open-list entry: lowest f first; among equal f the one nearer the goal (lower h), so that with a
// tight heuristic the search runs down one of the many equally fast lattice routes; then node index.
// Open-list entries are 16 bytes: f, then the tie key (h as a float's bits, which order like the
// non-negative floats, then the node): among equal f the one nearer the goal first, so that with a
// tight heuristic the search runs down one of the many equally fast lattice routes.
std::uint64_t tieKey(double h, int node) {
  std::uint32_t bits = 0;
  const float hf = float(h);
  std::memcpy(&bits, &hf, sizeof bits);
  return (std::uint64_t(bits) << 32) | std::uint32_t(node);
}

std::vector<int> modesOfKind(const ModeSet& modes, ModeModel::Kind kind) {
  std::vector<int> out;
  for (int i = 0; i < int(modes.modes.size()); ++i)
    if (modes.modes[i].kind == kind) out.push_back(i);
  return out;
}

}  // namespace

ModeLattice::ModeLattice(const ValidityChecker& checker, const StopFn& stop)
    : checker_(checker),
      map_(checker.map()),
      ground_modes_(modesOfKind(checker.modes(), ModeModel::Kind::Ground)),
      branch_modes_(modesOfKind(checker.modes(), ModeModel::Kind::Branch)),
      steps_(latticeSteps(checker, ground_modes_, stop)) {
  moved_ = narrowOpeningNodes(checker, ground_modes_, steps_);
  retestMovedSteps(checker, ground_modes_, moved_, steps_);
  pollStop(stop);
  if (ground_modes_.size() != 1 || !branch_modes_.empty())
    heuristic_ = std::make_unique<LatticeHeuristic>(checker, ground_modes_, steps_, stop);
  for (int m : ground_modes_) inv_top_speed_ = std::max(inv_top_speed_, checker.modes().modes[m].topSpeed());
  inv_top_speed_ = 1.0 / inv_top_speed_;
  pollStop(stop);
  cells_ = map_.cellCount();
  node_count_ = int(ground_modes_.size()) * cells_;
  ground_nodes_ = node_count_;
  for (int bi = 0; bi < int(branch_modes_.size()); ++bi) {
    branch_base_.push_back(node_count_);
    const auto& net = checker.network(branch_modes_[bi]);
    for (int k = 0; k < int(net.points.size()); ++k)
      if (net.points[k].from_ground)
        if (auto cell = map_.cellAt(net.points[k].position.head<2>()))
          grasp_by_cell_.push_back({map_.linear(cell->x(), cell->y()), bi, k});
    node_count_ += int(net.points.size());
  }
  std::sort(grasp_by_cell_.begin(), grasp_by_cell_.end());
  forbidden_.assignZero(std::size_t(node_count_) + 1);  // + the goal node, never forbidden
  inv_speed_.assign(std::size_t(ground_modes_.size()) * cells_, 0.0f);
  class_ = map_.classCodes();
  for (int gi = 0; gi < int(ground_modes_.size()); ++gi)
    for (int iy = 0; iy < map_.sizeY(); ++iy) {
      pollStop(stop);
      for (int ix = 0; ix < map_.sizeX(); ++ix) {
        const double v = checker.speedAt(ground_modes_[gi], ix, iy);
        inv_speed_[std::size_t(gi) * cells_ + map_.linear(ix, iy)] = v > 0.0 ? float(1.0 / v) : 0.0f;
      }
    }
  if (plainGrid()) {
    // One value on every cell the mode may stand on (the only cells the search touches): the search
    // may use per-direction step costs, the same doubles as its per-cell sums.
    float k = -1.0f;
    for (int c = 0; c < cells_ && k != 0.0f; ++c)
      if (checker.cellPassable(ground_modes_[0], c % map_.sizeX(), c / map_.sizeX()))
        k = k < 0.0f || k == inv_speed_[c] ? inv_speed_[c] : 0.0f;
    uniform_inv_speed_ = std::max(k, 0.0f);
  }
}

double ModeLattice::heuristicAt(int node) const {
  if (heuristic_) return heuristic_->at(heuristicNode(node));
  // Octile distance to the goal cell at the top speed: every lattice step is one of the 8 moves and
  // costs at least its length over the top speed, so this is admissible and consistent.
  const int cell = node % cells_;
  const int dx = std::abs(cell % map_.sizeX() - goal_x_);
  const int dy = std::abs(cell / map_.sizeX() - goal_y_);
  // A relative 1e-12 down keeps rounding from lifting it above the lattice's own sums.
  return (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy)) *
         (map_.resolution() * inv_top_speed_ * (1.0 - 1e-12));
}

bool ModeLattice::headingFree(int node, int dir) const {
  return steps_[node] & (1u << (8 + dir % 4));
}

Eigen::Vector2d ModeLattice::cellPoint(int cell) const {
  if (!moved_.empty()) {
    const auto it = std::lower_bound(moved_.begin(), moved_.end(), cell,
                                     [](const MovedNode& n, int c) { return n.cell < c; });
    if (it != moved_.end() && it->cell == cell) return it->point;
  }
  return map_.cellCenter(cell % map_.sizeX(), cell / map_.sizeX());
}

Eigen::Vector2d ModeLattice::nodePosition(int node) const {
  if (node < int(ground_modes_.size()) * cells_) return cellPoint(node % cells_);
  for (int bi = int(branch_base_.size()) - 1; bi >= 0; --bi)
    if (node >= branch_base_[bi])
      return checker_.network(branch_modes_[bi]).points[node - branch_base_[bi]].position.head<2>();
  return Eigen::Vector2d::Zero();
}

int ModeLattice::nodeMode(int node) const {
  if (node < int(ground_modes_.size()) * cells_) return ground_modes_[node / cells_];
  for (int bi = int(branch_base_.size()) - 1; bi >= 0; --bi)
    if (node >= branch_base_[bi]) return branch_modes_[bi];
  return 0;
}

void ModeLattice::beginQuery(Query& q, double weight) {
  q.goal_node = node_count_;
  q.weight = weight;
  // 16-bit stamps: all are cleared once every 32766 queries.
  if (node_.size() != std::size_t(node_count_) + 1 || generation_ >= 0x7ffeu) {
    // Zero bytes: stamp 0 (never reached; g and parent are set on the first reach). Only the first
    // ground layer is written here, the other layers' pages are faulted in as the search reaches them.
    node_.assignZero(std::size_t(node_count_) + 1);
    for (int c = 0; c < cells_; ++c) node_[c].steps = steps_[c];
    in_dir_.assignZero(std::size_t(node_count_) + 1);
    generation_ = 0;
  }
  ++generation_;
  q.reached = std::uint16_t(2 * generation_);
  q.closed = q.reached + 1;
  open_.clear();
}

void ModeLattice::relax(const Query& q, int v, double cost, int u, int dir, double h) {
  if (v != q.goal_node && forbidden_[v]) return;
  if (node_[v].stamp < q.reached) {
    node_[v].stamp = q.reached;
    node_[v].g = kInf;
  }
  if (cost < node_[v].g) {
    node_[v].g = cost;
    node_[v].parent = u;
    in_dir_[v] = std::uint8_t(dir);
    if (h < 0.0) h = v == q.goal_node ? 0.0 : heuristicAt(v);
    // A binary heap in a member vector, reused across queries; top = lowest (f, key).
    pushOpen(cost + q.weight * h, tieKey(h, v));
  }
}

void ModeLattice::heapPush(std::vector<OpenSlot>& heap, double f, std::uint64_t key) {
  // Sift up with the new entry held aside: parents move down into the hole.
  std::size_t i = heap.size();
  heap.emplace_back();
  OpenSlot* h = heap.data();
  while (i > 0) {
    const std::size_t p = (i - 1) / 2;
    if (!later(h[p], OpenSlot{f, key})) break;
    h[i] = h[p];
    i = p;
  }
  h[i].f = f;
  h[i].key = key;
}

std::uint64_t ModeLattice::heapPop(std::vector<OpenSlot>& heap) {
  // The top leaves; its hole moves down along the lower child to a leaf (one comparison per level,
  // without a branch), and the last entry sifts up from there (usually not far).
  OpenSlot* h = heap.data();
  const std::uint64_t top = h[0].key;
  const std::size_t n = heap.size() - 1;
  const OpenSlot last = h[n];
  heap.pop_back();
  if (n == 0) return top;
  std::size_t i = 0;
  for (std::size_t c = 1; c < n; c = 2 * i + 1) {
    c += std::size_t(c + 1 < n && later(h[c], h[c + 1]));
    h[i] = h[c];
    i = c;
  }
  while (i > 0) {
    const std::size_t p = (i - 1) / 2;
    if (!later(h[p], last)) break;
    h[i] = h[p];
    i = p;
  }
  h[i] = last;
  return top;
}

bool ModeLattice::seedQuery(Query& q, const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const auto cs = map_.cellAt(from);
  const auto cg = map_.cellAt(to);
  if (!cs || !cg) return false;
  const int start_cell = map_.linear(cs->x(), cs->y());
  q.goal_cell = map_.linear(cg->x(), cg->y());
  const Eigen::Vector2d start_centre = cellPoint(start_cell);
  const Eigen::Vector2d goal_centre = cellPoint(q.goal_cell);
  q.goal_link.assign(ground_modes_.size(), kInf);
  for (int gi = 0; gi < int(ground_modes_.size()); ++gi) {
    const int m = ground_modes_[gi];
    const double yaw = headingOf(start_centre - from, 0.0);
    const PlanState s{from.x(), from.y(), yaw, m};
    const PlanState c{start_centre.x(), start_centre.y(), yaw, m};
    if (checker_.isValid(s) && checker_.motionValid(s, c))
      relax(q, gi * cells_ + start_cell, checker_.motionCost(s, c), -1, dirOf(yaw));
    const double gyaw = headingOf(to - goal_centre, 0.0);
    const PlanState a{goal_centre.x(), goal_centre.y(), gyaw, m};
    const PlanState b{to.x(), to.y(), gyaw, m};
    if (checker_.motionValid(a, b)) q.goal_link[gi] = checker_.motionCost(a, b);
  }
  q.h_step = map_.resolution() * inv_top_speed_ * (1.0 - 1e-12);  // octile heuristic per cell
  return true;
}

void ModeLattice::expandGround(const Query& q, int u, const Eigen::Vector2d& pu) {
  const double r = map_.resolution();
  const int gi = u / cells_;
  const int cell = u % cells_;
  const int ix = cell % map_.sizeX();
  const int iy = cell / map_.sizeX();
  const int m = ground_modes_[gi];
  const std::size_t base = std::size_t(gi) * cells_;
  const auto octile = [&](int x, int y) {
    const int dx = std::abs(x - goal_x_), dy = std::abs(y - goal_y_);
    return (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy)) * q.h_step;
  };
  if (cell == q.goal_cell && q.goal_link[gi] < kInf)
    relax(q, q.goal_node, node_[u].g + q.goal_link[gi], u, in_dir_[u]);
  const unsigned steps = steps_[u];
  for (int d = 0; d < 8; ++d) {
    if (!(steps & (1u << d))) continue;
    const int nc = map_.linear(ix + kDx[d], iy + kDy[d]);
    const int v = int(base) + nc;
    if (node_[v].stamp == q.closed || forbidden_[v]) continue;
    const double len = (d & 1) ? r * M_SQRT2 : r;
    relax(q, v, node_[u].g + 0.5 * len * (inv_speed_[base + cell] + inv_speed_[base + nc]), u, d,
          heuristic_ ? -1.0 : octile(ix + kDx[d], iy + kDy[d]));
  }
  const int cls = class_[cell];
  for (int gj = 0; gj < int(ground_modes_.size()); ++gj) {
    if (gj == gi) continue;
    const TransitionModel* t = checker_.modes().transition(m, ground_modes_[gj]);
    const int v = gj * cells_ + cell;
    if (!t || cls < 0 || !t->on[cls] || node_[v].stamp == q.closed || !headingFree(v, in_dir_[u])) continue;
    relax(q, v, node_[u].g + t->time, u, in_dir_[u]);
  }
  const auto grasps =
      std::equal_range(grasp_by_cell_.begin(), grasp_by_cell_.end(), std::array<int, 3>{cell, -1, -1},
                       [](const std::array<int, 3>& a, const std::array<int, 3>& b) { return a[0] < b[0]; });
  for (auto g = grasps.first; g != grasps.second; ++g) {
    const int bi = (*g)[1];
    const int k = (*g)[2];
    const int bm = branch_modes_[bi];
    const int v = branch_base_[bi] + k;
    if (node_[v].stamp == q.closed) continue;
    const Eigen::Vector2d p = checker_.network(bm).points[k].position.head<2>();
    const double yaw = headingOf(p - pu, in_dir_[u] * M_PI / 4);
    const PlanState c{pu.x(), pu.y(), yaw, m};
    const PlanState sg{p.x(), p.y(), yaw, m};
    const PlanState sb{p.x(), p.y(), yaw, bm};
    if (!checker_.motionValid(c, sg) || !checker_.motionValid(sg, sb)) continue;
    relax(q, v, node_[u].g + checker_.motionCost(c, sg) + checker_.motionCost(sg, sb), u, dirOf(yaw));
  }
}

void ModeLattice::expandBranch(const Query& q, int u, const Eigen::Vector2d& pu) {
  int bi = int(branch_base_.size()) - 1;
  while (u < branch_base_[bi]) --bi;
  const int bm = branch_modes_[bi];
  const int k = u - branch_base_[bi];
  const auto& net = checker_.network(bm);
  for (int li : net.links_from[k]) {
    const int to = net.links[li].to;
    const int v = branch_base_[bi] + to;
    if (node_[v].stamp == q.closed) continue;
    const Eigen::Vector2d pq = net.points[to].position.head<2>();
    const double yaw = headingOf(pq - pu, 0.0);
    const PlanState a{pu.x(), pu.y(), yaw, bm};
    const PlanState b{pq.x(), pq.y(), yaw, bm};
    if (!checker_.motionValid(a, b)) continue;
    relax(q, v, node_[u].g + checker_.motionCost(a, b), u, dirOf(yaw));
  }
  if (!net.points[k].from_ground) return;
  const auto cell = map_.cellAt(pu);
  if (!cell) return;
  const int c = map_.linear(cell->x(), cell->y());
  const Eigen::Vector2d centre = cellPoint(c);
  for (int gi = 0; gi < int(ground_modes_.size()); ++gi) {
    const int m = ground_modes_[gi];
    const int v = gi * cells_ + c;
    if (node_[v].stamp == q.closed || !checker_.modes().transition(bm, m)) continue;
    const double yaw = headingOf(centre - pu, in_dir_[u] * M_PI / 4);
    const PlanState sb{pu.x(), pu.y(), yaw, bm};
    const PlanState sg{pu.x(), pu.y(), yaw, m};
    const PlanState sc{centre.x(), centre.y(), yaw, m};
    if (!checker_.motionValid(sb, sg) || !checker_.motionValid(sg, sc)) continue;
    relax(q, v, node_[u].g + checker_.motionCost(sb, sg) + checker_.motionCost(sg, sc), u, dirOf(yaw));
  }
}

void ModeLattice::searchPlainGrid(const Query& q, const Eigen::Vector2d& to,
                                  const std::function<bool()>& stop, Result& result) {
  const int sx = map_.sizeX();
  const double r = map_.resolution();
  const Eigen::Vector2d o = map_.origin();
  int offset[8];
  double half_length[8];
  double step_cost[8];  // with one speed everywhere: the step's cost, exactly the per-cell sum's value
  const float k = uniform_inv_speed_;
  for (int d = 0; d < 8; ++d) {
    offset[d] = kDy[d] * sx + kDx[d];
    half_length[d] = 0.5 * ((d & 1) ? r * M_SQRT2 : r);
    step_cost[d] = half_length[d] * (k + k);
  }
  const bool uniform = k > 0.0f;
  const bool forbidden = any_forbidden_;
  Node* const node = node_.data();  // no vector re-reads between the heap's writes
  double best_distance2 = (result.closest - to).squaredNorm();
  const double goal_link = q.goal_link[0];
  // The open list plus one entry held beside it, lower than all of the heap's: a cell pushed below the
  // heap's top (along a corridor, the next one often is) is popped without passing through the heap.
  OpenSlot hot{0.0, 0};
  bool has_hot = false;
  auto push = [&](double f, std::uint64_t key) {
    const OpenSlot e{f, key};
    if ((open_.empty() || later(open_[0], e)) && (!has_hot || later(hot, e))) {
      if (has_hot) pushOpen(hot.f, hot.key);
      hot = e;
      has_hot = true;
    } else {
      pushOpen(f, key);
    }
  };
  while (has_hot || !open_.empty()) {
    const int u = int(std::uint32_t(has_hot ? hot.key : popOpen()));
    has_hot = false;
    if (node[u].stamp == q.closed) continue;
    node[u].stamp = q.closed;
    if (u == q.goal_node) break;
    if ((++result.expansions & 1023u) == 0 && stop()) {
      result.status = Status::Timeout;
      return;
    }
    const int ix = u % sx;
    const int iy = u / sx;
    const double px = o.x() + (ix + 0.5) * r - to.x();
    const double py = o.y() + (iy + 0.5) * r - to.y();
    if (px * px + py * py < best_distance2) {
      best_distance2 = px * px + py * py;
      result.closest = map_.cellCenter(ix, iy);
    }
    const double gu = node[u].g;
    // Arrival headings are not needed on a plain grid (no mode changes): in_dir_ is not kept.
    if (u == q.goal_cell && goal_link < kInf) {  // relax() of the goal node, into this open list
      Node& goal = node[q.goal_node];
      if (goal.stamp < q.reached) {
        goal.stamp = q.reached;
        goal.g = kInf;
      }
      if (gu + goal_link < goal.g) {
        goal.g = gu + goal_link;
        goal.parent = u;
        push(goal.g, tieKey(0.0, q.goal_node));
      }
    }
    const unsigned steps = node[u].steps;
    const float inv_u = uniform ? 0.0f : inv_speed_[u];
    for (int d = 0; d < 8; ++d) {
      if (!(steps & (1u << d))) continue;
      const int v = u + offset[d];
      if (node[v].stamp == q.closed || (forbidden && forbidden_[v])) continue;
      const double cost = gu + (uniform ? step_cost[d] : half_length[d] * (inv_u + inv_speed_[v]));
      if (node[v].stamp < q.reached) {
        node[v].stamp = q.reached;
        node[v].g = kInf;
      }
      if (!(cost < node[v].g)) continue;
      node[v].g = cost;
      node[v].parent = u;
      const int dx = std::abs(ix + kDx[d] - goal_x_), dy = std::abs(iy + kDy[d] - goal_y_);
      const double h = (std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy)) * q.h_step;
      push(cost + q.weight * h, tieKey(h, v));
      // v is often expanded soon: fetch the rows above and below it (its own row is at hand).
      if (v >= sx) __builtin_prefetch(&node[v - sx]);
      if (v + sx < cells_) __builtin_prefetch(&node[v + sx]);
    }
  }
  result.closest_distance = best_distance2;  // squared; runOnce takes the root
}

ModeLattice::Result ModeLattice::runOnce(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                         const std::function<bool()>& stop, double weight,
                                         std::vector<int>& nodes) {
  Result result;
  Query q;
  beginQuery(q, weight);
  if (!seedQuery(q, from, to)) return result;
  // The start itself is reached: the closest point is never a made-up one.
  double best_distance2 = (from - to).squaredNorm();
  result.closest = from;
  if (plainGrid()) {
    searchPlainGrid(q, to, stop, result);
    if (result.status == Status::Timeout) return result;
    best_distance2 = result.closest_distance;
    open_.clear();  // the search is over: the general loop below has nothing left to do
  }
  while (!open_.empty()) {
    const int u = int(std::uint32_t(popOpen()));
    if (node_[u].stamp == q.closed) continue;
    node_[u].stamp = q.closed;
    if (u == q.goal_node) break;
    if ((++result.expansions & 1023u) == 0 && stop()) {
      result.status = Status::Timeout;
      return result;
    }
    const Eigen::Vector2d pu = nodePosition(u);
    const double du2 = (pu - to).squaredNorm();
    if (du2 < best_distance2) {
      best_distance2 = du2;
      result.closest = pu;
    }
    if (u < int(ground_modes_.size()) * cells_)
      expandGround(q, u, pu);
    else
      expandBranch(q, u, pu);
  }
  result.closest_distance = std::sqrt(best_distance2);
  if (node_[q.goal_node].stamp != q.closed) {
    result.status = Status::Unreachable;
    return result;
  }
  result.status = Status::Found;
  result.cost = node_[q.goal_node].g;
  nodes.clear();
  for (int v = node_[q.goal_node].parent; v >= 0; v = node_[v].parent) nodes.push_back(v);
  std::reverse(nodes.begin(), nodes.end());
  result.closest = to;
  result.closest_distance = 0.0;
  return result;
}

std::vector<PlanState> ModeLattice::statesOf(const std::vector<int>& nodes, const Eigen::Vector2d& from,
                                             const Eigen::Vector2d& to, std::vector<int>& state_node) const {
  std::vector<PlanState> states;
  state_node.clear();
  auto push = [&](PlanState s, int node) {
    if (!states.empty()) {
      const PlanState last = states.back();
      const bool same_pos = (last.position() - s.position()).norm() < 1e-12;
      if (same_pos && last.mode == s.mode && sameYaw(last.yaw, s.yaw)) return;
      if (same_pos && last.mode != s.mode) s.yaw = last.yaw;
      if (!same_pos && last.mode == s.mode && !sameYaw(last.yaw, s.yaw)) {
        states.push_back({last.x, last.y, s.yaw, last.mode});  // turn on the spot, then move
        state_node.push_back(state_node.back());
      }
    }
    states.push_back(s);
    state_node.push_back(node);
  };
  auto moveTo = [&](const Eigen::Vector2d& p, int mode, int node) {
    const PlanState& last = states.back();
    push({p.x(), p.y(), headingOf(p - last.position(), last.yaw), mode}, node);
  };
  const Eigen::Vector2d c0 = nodePosition(nodes.front());
  push({from.x(), from.y(), headingOf(c0 - from, 0.0), nodeMode(nodes.front())}, nodes.front());
  moveTo(c0, nodeMode(nodes.front()), nodes.front());
  const int ground_nodes = int(ground_modes_.size()) * cells_;
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    const int a = nodes[i - 1];
    const int b = nodes[i];
    const int ma = nodeMode(a);
    const int mb = nodeMode(b);
    const Eigen::Vector2d pb = nodePosition(b);
    if (a < ground_nodes && b < ground_nodes) {
      if (ma == mb)
        moveTo(pb, mb, b);
      else
        push({states.back().x, states.back().y, states.back().yaw, mb}, b);
    } else if (a < ground_nodes) {
      moveTo(pb, ma, a);
      push({pb.x(), pb.y(), states.back().yaw, mb}, b);
    } else if (b < ground_nodes) {
      push({states.back().x, states.back().y, states.back().yaw, mb}, b);
      moveTo(pb, mb, b);
    } else {
      moveTo(pb, mb, b);
    }
  }
  moveTo(to, nodeMode(nodes.back()), nodes.back());
  return states;
}

ModeLattice::Result ModeLattice::search(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                        const std::function<bool()>& stop, double weight) {
  std::vector<int> nodes;
  std::size_t expansions = 0;
  const auto cs = map_.cellAt(from);
  const auto cg = map_.cellAt(to);
  if (!cs || !cg) return Result{};
  const int start_cell = map_.linear(cs->x(), cs->y());
  const int goal_cell = map_.linear(cg->x(), cg->y());
  goal_x_ = cg->x();
  goal_y_ = cg->y();
  if (heuristic_ && (goal_cell != heuristic_goal_ || start_cell != heuristic_start_)) {
    heuristic_goal_ = -1;
    if (!heuristic_->compute(goal_cell, start_cell, stop)) {
      Result r;
      r.status = Status::Timeout;
      return r;
    }
    heuristic_goal_ = goal_cell;
    heuristic_start_ = start_cell;
  }
  if (any_forbidden_) forbidden_.clear();  // each query: the same lattice
  any_forbidden_ = false;
  for (int round = 0; round < kMaxRepairs; ++round) {
    Result r = runOnce(from, to, stop, weight, nodes);
    expansions += r.expansions;
    r.expansions = expansions;
    if (r.status != Status::Found) return r;
    std::vector<int> state_node;
    r.states = statesOf(nodes, from, to, state_node);
    bool ok = true;
    double cost = 0.0;
    for (std::size_t i = 0; i + 1 < r.states.size(); ++i) {
      if (!checker_.motionValid(r.states[i], r.states[i + 1])) {
        // The lattice's edge tests missed this motion (a turn on the spot, or a sample between cell
        // centres): drop the node it happens at and search again.
        const bool in_place = (r.states[i].position() - r.states[i + 1].position()).norm() < 1e-12;
        int bad = in_place ? state_node[i] : state_node[i + 1];
        if (i + 2 == r.states.size()) bad = state_node[i];
        forbidden_[bad] = 1;
        any_forbidden_ = true;
        ok = false;
        break;
      }
      cost += checker_.motionCost(r.states[i], r.states[i + 1]);
    }
    if (ok) {
      r.cost = cost;
      return r;
    }
  }
  Result r;
  r.status = Status::Timeout;
  r.expansions = expansions;
  return r;
}

ModeLatticePlanner::ModeLatticePlanner(const ompl::base::SpaceInformationPtr& si, ModeLattice& lattice)
    : ompl::base::Planner(si, "ModeLattice"), lattice_(lattice) {
  specs_.optimizingPaths = true;
  specs_.approximateSolutions = false;
}

ompl::base::PlannerStatus ModeLatticePlanner::solve(const ompl::base::PlannerTerminationCondition& ptc) {
  checkValidity();
  const ompl::base::State* start = pdef_->getStartState(0);
  const auto* goal = pdef_->getGoal()->as<ompl::base::GoalState>();
  const PlanState s = fromOmpl(start);
  const PlanState g = fromOmpl(goal->getState());
  last_ = lattice_.search(
      s.position(), g.position(), [&ptc] { return ptc(); }, weight_);
  switch (last_.status) {
    case ModeLattice::Status::Found: {
      // The same curve with its straight runs as single motions (a lattice route has a state per cell).
      auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
      ompl::base::State* state = si_->allocState();
      const auto& st = last_.states;
      for (std::size_t i = 0; i < st.size(); ++i) {
        const bool straight_on = i > 0 && i + 1 < st.size() && st[i - 1].mode == st[i].mode &&
                                 st[i + 1].mode == st[i].mode && sameYaw(st[i - 1].yaw, st[i].yaw) &&
                                 sameYaw(st[i + 1].yaw, st[i].yaw) && !samePoint(st[i - 1], st[i]) &&
                                 !samePoint(st[i], st[i + 1]);
        if (straight_on) continue;
        toOmpl(st[i], state);
        path->append(state);
      }
      si_->freeState(state);
      pdef_->addSolutionPath(path, false, 0.0, getName());
      return ompl::base::PlannerStatus::EXACT_SOLUTION;
    }
    case ModeLattice::Status::Unreachable:
      // OMPL 1.5 has no "infeasible" status; ABORT plus lastResult() carries the proof.
      return ompl::base::PlannerStatus::ABORT;
    case ModeLattice::Status::Timeout:
      break;
  }
  return ompl::base::PlannerStatus::TIMEOUT;
}

}  // namespace mloco::planner
