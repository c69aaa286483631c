#include "locomotion/biped/dcm.hpp"

#include <cmath>

#include "core/check.hpp"

namespace mloco::locomotion::biped {

Eigen::Vector2d endOfPhaseDcm(const std::vector<Eigen::Vector2d>& supports, double b) {
  MLOCO_DEMAND(!supports.empty(), "a DCM plan without supports");
  if (supports.size() == 1) return supports.front();
  Eigen::Vector2d xi = supports.back();  // at rest over the terminal support
  for (std::size_t k = supports.size() - 1; k >= 1; --k) {
    // The end of phase k - 1 is the start of phase k: xi_start = p_k + (xi_end_k - p_k) b.
    xi = supports[k] + (xi - supports[k]) * b;
  }
  return xi;
}

Eigen::Vector2d dcmBefore(const Eigen::Vector2d& p, const Eigen::Vector2d& xi_end, double omega,
                          double left) {
  return p + (xi_end - p) * std::exp(-omega * left);
}

Eigen::Vector2d predictDcm(const Eigen::Vector2d& xi, const Eigen::Vector2d& cop, double omega, double left) {
  return cop + (xi - cop) * std::exp(omega * left);
}

}  // namespace mloco::locomotion::biped
