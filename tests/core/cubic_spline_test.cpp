#include "core/cubic_spline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"

namespace mloco::core {
namespace {

// Natural spline through (0,0), (1,1), (2,0): the interior moment solves
// 2(h0+h1) M1 = 6((y2-y1)/h1 - (y1-y0)/h0) -> 4 M1 = -12 -> M1 = -3, M0 = M2 = 0.
TEST(CubicSplineTest, NaturalSplineMatchesHandComputedMoments) {
  const auto s = CubicSpline::natural({0.0, 1.0, 2.0}, {0.0, 1.0, 0.0});
  // On [0,1]: S(t) = -3 t^3/6 + (1 + 3/6) t = -t^3/2 + 1.5 t.
  EXPECT_NEAR(s.value(0.5), -0.0625 + 0.75, 1e-12);
  EXPECT_NEAR(s.derivative(0.0), 1.5, 1e-12);
  EXPECT_NEAR(s.derivative(0.5), -0.375 + 1.5, 1e-12);
  EXPECT_NEAR(s.secondDerivative(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.secondDerivative(1.0), -3.0, 1e-12);
  EXPECT_NEAR(s.secondDerivative(2.0), 0.0, 1e-12);
  // Symmetric about t = 1.
  EXPECT_NEAR(s.value(1.5), s.value(0.5), 1e-12);
  EXPECT_NEAR(s.derivative(1.5), -s.derivative(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.value(1.0), 1.0);
}

// Two knots with zero end slopes give the smoothstep 3t^2 - 2t^3.
TEST(CubicSplineTest, ClampedTwoKnotsIsSmoothstep) {
  const auto s = CubicSpline::clamped({0.0, 1.0}, {0.0, 1.0}, 0.0, 0.0);
  EXPECT_NEAR(s.value(0.25), 3 * 0.0625 - 2 * 0.015625, 1e-12);
  EXPECT_NEAR(s.value(0.5), 0.5, 1e-12);
  EXPECT_NEAR(s.derivative(0.5), 1.5, 1e-12);
  EXPECT_NEAR(s.derivative(0.0), 0.0, 1e-12);
  EXPECT_NEAR(s.secondDerivative(0.0), 6.0, 1e-12);
  EXPECT_NEAR(s.secondDerivative(1.0), -6.0, 1e-12);
}

// A clamped spline with the exact end slopes reproduces a cubic exactly: y = t^3 on [0,3].
TEST(CubicSplineTest, ClampedReproducesCubic) {
  const auto s = CubicSpline::clamped({0.0, 1.0, 2.0, 3.0}, {0.0, 1.0, 8.0, 27.0}, 0.0, 27.0);
  for (double t : {0.3, 1.5, 2.2, 2.9}) {
    EXPECT_NEAR(s.value(t), t * t * t, 1e-10) << t;
    EXPECT_NEAR(s.derivative(t), 3 * t * t, 1e-10) << t;
    EXPECT_NEAR(s.secondDerivative(t), 6 * t, 1e-10) << t;
  }
}

TEST(CubicSplineTest, UnevenKnotsInterpolateAndStayC2) {
  const auto s = CubicSpline::natural({0.0, 0.3, 1.0, 1.2, 2.5}, {1.0, -0.5, 0.25, 2.0, 0.0});
  const std::vector<double> t = s.times(), y = s.values();
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(s.value(t[i]), y[i], 1e-12);
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    const double eps = 1e-9;  // third derivative is O(100) here
    EXPECT_NEAR(s.derivative(t[i] - eps), s.derivative(t[i] + eps), 1e-6);
    EXPECT_NEAR(s.secondDerivative(t[i] - eps), s.secondDerivative(t[i] + eps), 1e-6);
  }
}

TEST(CubicSplineTest, HoldsEndValuesOutsideKnots) {
  const auto s = CubicSpline::clamped({1.0, 2.0}, {0.5, 2.0}, 1.0, -1.0);
  EXPECT_DOUBLE_EQ(s.value(-3.0), 0.5);
  EXPECT_DOUBLE_EQ(s.value(9.0), 2.0);
  EXPECT_DOUBLE_EQ(s.derivative(0.99), 0.0);
  EXPECT_DOUBLE_EQ(s.derivative(2.01), 0.0);
  EXPECT_DOUBLE_EQ(s.secondDerivative(5.0), 0.0);
  // Inside, at the end knots, the slopes are the clamped ones.
  EXPECT_NEAR(s.derivative(1.0), 1.0, 1e-12);
  EXPECT_NEAR(s.derivative(2.0), -1.0, 1e-12);
}

TEST(CubicSplineTest, RejectsBadKnots) {
  EXPECT_THROW(CubicSpline::natural({0.0}, {1.0}), InputError);
  EXPECT_THROW(CubicSpline::natural({0.0, 1.0}, {1.0}), InputError);
  EXPECT_THROW(CubicSpline::natural({0.0, 0.0}, {1.0, 2.0}), InputError);
  EXPECT_THROW(CubicSpline::natural({1.0, 0.5}, {1.0, 2.0}), InputError);
  EXPECT_THROW(CubicSpline::clamped({0.0, 1.0}, {0.0, 1.0}, std::nan(""), 0.0), InputError);
  try {
    CubicSpline::natural({0.0, 2.0, 1.0}, {0.0, 1.0, 2.0}, "leg_swing.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "leg_swing.yaml");
    EXPECT_NE(std::string(e.what()).find("knot 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mloco::core
