#include "dem_node/solver/core_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace coflux::dem {

namespace {

constexpr double kPi = std::numbers::pi;

// The area two circles of radii a and b, centres s apart, share.
double lens_area(double a, double b, double s) {
  if (s >= a + b) return 0.0;
  if (s <= std::abs(a - b)) return kPi * std::pow(std::min(a, b), 2);
  const double ca = std::clamp((s * s + a * a - b * b) / (2 * s * a), -1.0, 1.0);
  const double cb = std::clamp((s * s + b * b - a * a) / (2 * s * b), -1.0, 1.0);
  const double k = (-s + a + b) * (s + a - b) * (s - a + b) * (s + a + b);
  return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * std::sqrt(std::max(0.0, k));
}

// The volume of a sphere of radius a between heights u0 < u1 measured from its centre.
double slice_volume(double a, double u0, double u1) {
  u0 = std::clamp(u0, -a, a), u1 = std::clamp(u1, -a, a);
  return kPi * (a * a * (u1 - u0) - (u1 * u1 * u1 - u0 * u0 * u0) / 3.0);
}

// 16-point Gauss-Legendre on [-1, 1], nodes by Newton's method on P_16 (computed once).
struct GaussLegendre {
  static constexpr int n = 16;
  std::array<double, n> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < n; ++i) {
      double t = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = t;
        for (int k = 2; k <= n; ++k) {
          const double pk = ((2 * k - 1) * t * p1 - (k - 1) * p0) / k;
          p0 = p1, p1 = pk;
        }
        dp = n * (t * p1 - p0) / (t * t - 1);
        const double step = p1 / dp;
        t -= step;
        if (std::abs(step) < 1e-16) break;
      }
      x[size_t(i)] = t;
      w[size_t(i)] = 2.0 / ((1 - t * t) * dp * dp);
    }
  }
};

}  // namespace

double CylinderSlab::volume() const { return kPi * radius * radius * std::max(0.0, z1 - z0); }

double sphere_volume_inside(const CylinderSlab& c, double x, double y, double z, double a) {
  const double u0 = std::max(c.z0 - z, -a), u1 = std::min(c.z1 - z, a);
  if (u1 <= u0) return 0.0;
  const double s = std::hypot(x - c.cx, y - c.cy), big = c.radius;
  if (s + a <= big) return slice_volume(a, u0, u1);  // no slice reaches the wall
  if (s - a >= big) return 0.0;
  static const GaussLegendre gl;
  // The slice at height u is a circle of radius rho = sqrt(a^2 - u^2); the lens's area has kinks
  // where rho = |R - s| (the circle touches the cylinder from inside or outside).
  std::array<double, 4> cuts{u0, u1, u0, u1};
  size_t nc = 2;
  const double touch = std::abs(big - s);
  if (touch < a) {
    const double u = std::sqrt(a * a - touch * touch);
    for (double v : {-u, u})
      if (v > u0 && v < u1) cuts[nc++] = v;
  }
  std::sort(cuts.begin(), cuts.begin() + std::ptrdiff_t(nc));
  double vol = 0.0;
  for (size_t p = 0; p + 1 < nc; ++p) {
    const double lo = cuts[p], hi = cuts[p + 1], mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    for (int i = 0; i < GaussLegendre::n; ++i) {
      const double u = mid + half * gl.x[size_t(i)];
      vol += half * gl.w[size_t(i)] * lens_area(std::sqrt(std::max(0.0, a * a - u * u)), big, s);
    }
  }
  return vol;
}

}  // namespace coflux::dem
