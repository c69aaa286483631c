#pragma once
// Lattice nodes on the middle lines of narrow openings between walls. A lattice of cell centres passes
// an opening only where a row of centres runs within (opening - passage width) / 2 of its middle; an
// opening with less than a cell of slack for a mode is so passed or refused by where the grid happens
// to lie. Here the nodes of the cells along such an opening's middle line are moved onto that line
// (within their cells), and the lattice steps into and out of them are tested with the checker at the
// moved points, so the same opening gives the same answer at any offset against the grid. See
// docs/planner.md ("Narrow openings").
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "planner/validity_checker.hpp"

namespace mloco::planner {

/// A lattice node moved off its cell's centre to `point` (inside the cell's closed square).
struct MovedNode {
  int cell = 0;
  Eigen::Vector2d point{0.0, 0.0};
};

/// The moved nodes of the checker's map, sorted by cell. An opening is the gap between two walls' boxes
/// (square caps included, world::WallSpec::boxLength) at their closest points; it is narrow when some
/// ground mode's passage width (footprint width plus twice its margin) fits it with less than a cell
/// diagonal to spare. The cells whose centres lie within half a cell of its middle line (through the
/// closest points' midpoint, perpendicular to the gap), along the stretch where the two boxes face each
/// other and a footprint's reach plus a cell before and after it, get their node projected onto that line.
/// A node is not moved where that would lose a heading some ground mode is free at on the centre (`steps`
/// from latticeSteps()).
std::vector<MovedNode> narrowOpeningNodes(const ValidityChecker& checker,
                                          const std::vector<int>& ground_modes,
                                          const std::vector<std::uint16_t>& steps);

/// Re-tests, in `steps` (latticeSteps() layout), the headings of the moved nodes and every step that
/// starts or ends at one: the footprint at the moved point at each of the four headings, and a step as
/// the checker's motion between the two nodes' points (both cells passable, no corner cutting).
void retestMovedSteps(const ValidityChecker& checker, const std::vector<int>& ground_modes,
                      const std::vector<MovedNode>& moved, std::vector<std::uint16_t>& steps);

}  // namespace mloco::planner
