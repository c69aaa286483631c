#pragma once
// Cubic spline through knots (t_i, y_i): the shape of every primitive trajectory of a behaviour.
#include <string>
#include <vector>

namespace mloco::core {

/// A C2 piecewise-cubic interpolant. Outside [startTime(), endTime()] it holds the end values
/// (zero first and second derivative), so a trajectory rests where it finished. At the end
/// knots themselves the derivatives are the one-sided values from inside.
class CubicSpline {
 public:
  /// Natural spline: zero second derivative at both ends. Needs >= 2 knots with strictly
  /// increasing, finite times. `source` names the input in error messages (file or field).
  static CubicSpline natural(std::vector<double> t, std::vector<double> y, const std::string& source = "");
  /// Clamped spline: first derivatives `slope_start`, `slope_end` [unit/s] at the ends.
  static CubicSpline clamped(std::vector<double> t, std::vector<double> y, double slope_start,
                             double slope_end, const std::string& source = "");

  double value(double t) const;
  double derivative(double t) const;
  double secondDerivative(double t) const;

  double startTime() const { return t_.front(); }
  double endTime() const { return t_.back(); }
  double startValue() const { return y_.front(); }
  double endValue() const { return y_.back(); }
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return y_; }

 private:
  CubicSpline(std::vector<double> t, std::vector<double> y, std::vector<double> m)
      : t_(std::move(t)), y_(std::move(y)), m_(std::move(m)) {}
  static std::vector<double> solveMoments(const std::vector<double>& t, const std::vector<double>& y,
                                          bool clamped, double slope_start, double slope_end);
  static void validate(const std::vector<double>& t, const std::vector<double>& y, const std::string& source);
  /// Index i of the interval [t_i, t_{i+1}] holding t (t inside the knot range).
  std::size_t interval(double t) const;

  std::vector<double> t_;
  std::vector<double> y_;
  std::vector<double> m_;  ///< second derivative at each knot
};

}  // namespace mloco::core
