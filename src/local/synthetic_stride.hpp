// Test support: the timing and angles of the synthetic stride windows of the local direction
// tests (src/local/*_test.cpp).
#pragma once

#include <cmath>
#include <numbers>

#include "walkcompass/types.hpp"

namespace walkcompass::synthetic {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
// Exactly representable timing: 128 Hz, 0.5 s steps (64 samples), heel strike at t = 8 s.
constexpr double kDt = 1.0 / 128.0;
constexpr double kPeriod = 0.5;
constexpr double kStrike = 8.0;
constexpr int kPerStep = 64;

/// Unit horizontal vector at heading_deg (deg, counter-clockwise from +x).
inline Vec3 horizontal(double heading_deg) {
  return Vec3(std::cos(heading_deg * kDeg), std::sin(heading_deg * kDeg), 0.0);
}

/// deg, the angle between two vectors.
inline double angle_deg(const Vec3& a, const Vec3& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

}  // namespace walkcompass::synthetic
