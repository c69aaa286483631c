#include "core/cubic_spline.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace mloco::core {

void CubicSpline::validate(const std::vector<double>& t, const std::vector<double>& y,
                           const std::string& source) {
  if (t.size() != y.size())
    throw InputError(source, "knots",
                     "times and values differ in length (" + std::to_string(t.size()) + " vs " +
                         std::to_string(y.size()) + ")");
  if (t.size() < 2)
    throw InputError(source, "knots", "a spline needs at least 2 knots, got " + std::to_string(t.size()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i]) || !std::isfinite(y[i]))
      throw InputError(source, "knots", "knot " + std::to_string(i) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw InputError(source, "knots", "knot times must increase strictly (knot " + std::to_string(i) + ")");
  }
}

CubicSpline CubicSpline::natural(std::vector<double> t, std::vector<double> y, const std::string& source) {
  validate(t, y, source);
  auto m = solveMoments(t, y, false, 0.0, 0.0);
  return CubicSpline(std::move(t), std::move(y), std::move(m));
}

CubicSpline CubicSpline::clamped(std::vector<double> t, std::vector<double> y, double slope_start,
                                 double slope_end, const std::string& source) {
  validate(t, y, source);
  if (!std::isfinite(slope_start) || !std::isfinite(slope_end))
    throw InputError(source, "slopes", "end slopes must be finite");
  auto m = solveMoments(t, y, true, slope_start, slope_end);
  return CubicSpline(std::move(t), std::move(y), std::move(m));
}

std::vector<double> CubicSpline::solveMoments(const std::vector<double>& t, const std::vector<double>& y,
                                              bool clamped, double slope_start, double slope_end) {
  // Tridiagonal system a_i M_{i-1} + b_i M_i + c_i M_{i+1} = d_i for the knot moments M_i
  // (second derivatives), solved by the Thomas algorithm (diagonally dominant, no pivoting).
  const std::size_t n = t.size();
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 0.0), d(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
    a[i] = h0;
    b[i] = 2.0 * (h0 + h1);
    c[i] = h1;
    d[i] = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
  }
  if (clamped) {
    const double h0 = t[1] - t[0], hn = t[n - 1] - t[n - 2];
    b[0] = 2.0 * h0;
    c[0] = h0;
    d[0] = 6.0 * ((y[1] - y[0]) / h0 - slope_start);
    a[n - 1] = hn;
    b[n - 1] = 2.0 * hn;
    d[n - 1] = 6.0 * (slope_end - (y[n - 1] - y[n - 2]) / hn);
  }  // natural: rows 0 and n-1 stay M = 0
  for (std::size_t i = 1; i < n; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    d[i] -= w * d[i - 1];
  }
  std::vector<double> m(n);
  m[n - 1] = d[n - 1] / b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) m[i] = (d[i] - c[i] * m[i + 1]) / b[i];
  return m;
}

std::size_t CubicSpline::interval(double t) const {
  const auto it = std::upper_bound(t_.begin(), t_.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - t_.begin());
  return std::min(i == 0 ? 0 : i - 1, t_.size() - 2);
}

double CubicSpline::value(double t) const {
  if (t <= t_.front()) return y_.front();
  if (t >= t_.back()) return y_.back();
  const std::size_t i = interval(t);
  const double h = t_[i + 1] - t_[i], a = t_[i + 1] - t, b = t - t_[i];
  return (m_[i] * a * a * a + m_[i + 1] * b * b * b) / (6.0 * h) + (y_[i] / h - m_[i] * h / 6.0) * a +
         (y_[i + 1] / h - m_[i + 1] * h / 6.0) * b;
}

double CubicSpline::derivative(double t) const {
  if (t < t_.front() || t > t_.back()) return 0.0;  // held outside the knots
  const std::size_t i = interval(t);
  const double h = t_[i + 1] - t_[i], a = t_[i + 1] - t, b = t - t_[i];
  return (m_[i + 1] * b * b - m_[i] * a * a) / (2.0 * h) + (y_[i + 1] - y_[i]) / h -
         (m_[i + 1] - m_[i]) * h / 6.0;
}

double CubicSpline::secondDerivative(double t) const {
  if (t < t_.front() || t > t_.back()) return 0.0;  // held outside the knots
  const std::size_t i = interval(t);
  const double h = t_[i + 1] - t_[i];
  return (m_[i] * (t_[i + 1] - t) + m_[i + 1] * (t - t_[i])) / h;
}

}  // namespace mloco::core
