// Each drag law against its published formula, written here independently (in the authors' own
// form: a per-volume beta, a normalised force, or a force at the superficial slip) at five
// (Re, eps) points from Stokes flow to Re = 3000 and from a packed bed to a dilute suspension.
// The law gives a coefficient c with F_D = c (u_f - v); the tests compare c |slip| with the force.
// Tolerance 1e-12 relative: the two are the same arithmetic in another order.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_node/solver/drag_law.hpp"
#include "tests/dem/dem_test_scene.hpp"

namespace coflux::dem {
namespace {

constexpr double kD = 2e-3, kRho = 1000, kMu = 1e-3, kPi = std::numbers::pi;
const std::vector<std::pair<double, double>> kPoints{
    {0.1, 0.4}, {5.0, 0.55}, {50.0, 0.7}, {500.0, 0.85}, {3000.0, 0.97}};

// Re = eps rho d |slip| / mu (superficial), so the interstitial slip is:
double slip_of(double re, double eps) { return re * kMu / (eps * kRho * kD); }

double law_force(const std::string& name, double re, double eps) {
  const auto s = test::bead_scene({Eigen::Vector3d(0.01, 0.01, 0.01)}, {Eigen::Vector3d::Zero()},
                                  {"drag.law=" + name});
  const auto law = DragLawRegistry::instance().make(name, s);
  const double slip = slip_of(re, eps);
  return law->coefficient({kD, slip, eps, kRho, kMu}) * slip;
}

double cd_schiller_naumann(double re) {
  return re < 1000 ? 24.0 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
}

double wen_yu_force(double re, double eps) {
  const double slip = slip_of(re, eps), vp = kPi * kD * kD * kD / 6;
  const double beta =
      0.75 * cd_schiller_naumann(re) * eps * (1 - eps) * kRho * slip / kD * std::pow(eps, -2.65);
  return beta * vp / (1 - eps) * slip;
}

TEST(DragLaws, DiFeliceMatchesItsFormula) {
  for (auto [re, eps] : kPoints) {
    const double us = eps * slip_of(re, eps);  // superficial slip
    const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
    const double force = 0.5 * cd * kRho * kPi * kD * kD / 4 * us * us * std::pow(eps, -chi);
    EXPECT_NEAR(law_force("di_felice", re, eps), force, 1e-12 * force)
        << "Re " << re << " eps " << eps;
  }
}

TEST(DragLaws, RongMatchesItsFormula) {
  // Rong, Dong & Yu (2013), eq. 12 and 13: F = 0.5 C_d0 rho pi d^2 / 4 eps^2 |u - v| (u - v)
  // eps^(-beta) with the interstitial velocity, here written with the superficial slip.
  for (auto [re, eps] : kPoints) {
    const double us = eps * slip_of(re, eps);
    const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    const double beta = 2.65 * (eps + 1) - (5.3 - 3.5 * eps) * eps * eps *
                                               std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
    const double force = 0.5 * cd * kRho * kPi * kD * kD / 4 * us * us * std::pow(eps, -beta);
    EXPECT_NEAR(law_force("rong", re, eps), force, 1e-12 * force) << "Re " << re << " eps " << eps;
  }
}

TEST(DragLaws, WenYuMatchesItsFormula) {
  for (auto [re, eps] : kPoints) {
    const double force = wen_yu_force(re, eps);
    EXPECT_NEAR(law_force("wen_yu", re, eps), force, 1e-12 * force)
        << "Re " << re << " eps " << eps;
  }
}

TEST(DragLaws, GidaspowIsErgunBelowPointEightAndWenYuAbove) {
  for (auto [re, eps] : kPoints) {
    const double slip = slip_of(re, eps), vp = kPi * kD * kD * kD / 6;
    double force;
    if (eps < 0.8) {
      const double beta =
          150 * (1 - eps) * (1 - eps) * kMu / (eps * kD * kD) + 1.75 * (1 - eps) * kRho * slip / kD;
      force = beta * vp / (1 - eps) * slip;
    } else {
      force = wen_yu_force(re, eps);
    }
    EXPECT_NEAR(law_force("gidaspow", re, eps), force, 1e-12 * force)
        << "Re " << re << " eps " << eps;
  }
}

TEST(DragLaws, BeetstraMatchesItsFormula) {
  for (auto [re, eps] : kPoints) {
    const double phi = 1 - eps, us = eps * slip_of(re, eps);
    const double f = 10 * phi / std::pow(1 - phi, 2) +
                     std::pow(1 - phi, 2) * (1 + 1.5 * std::sqrt(phi)) +
                     0.413 * re / (24 * std::pow(1 - phi, 2)) *
                         (1 / (1 - phi) + 3 * phi * (1 - phi) + 8.4 * std::pow(re, -0.343)) /
                         (1 + std::pow(10, 3 * phi) * std::pow(re, -(1 + 4 * phi) / 2));
    const double force =
        3 * kPi * kMu * kD * us * f;  // Stokes drag at the superficial slip, times F
    EXPECT_NEAR(law_force("beetstra", re, eps), force, 1e-12 * force)
        << "Re " << re << " eps " << eps;
  }
}

// A physical check on top of the formulas: in the dilute limit at Re -> 0 every law tends to the
// drag of a lone sphere, 3 pi mu d U (Stokes), within 1% at Re = 1e-4 (the Schiller-Naumann
// correction is 0.15 Re^0.687 ~ 2e-4 there) -- except Di Felice's, whose Dallavalle C_D
// (0.63 + 4.8/sqrt(Re))^2 tends to 23.04/Re: 0.96 of Stokes, as published.
TEST(DragLaws, DiluteStokesLimitIsStokesDrag) {
  const double re = 1e-4, eps = 1.0 - 1e-9, slip = slip_of(re, eps),
               stokes = 3 * kPi * kMu * kD * slip;
  for (const char* name : {"wen_yu", "gidaspow", "beetstra", "paper"})
    EXPECT_NEAR(law_force(name, re, eps), stokes, 0.01 * stokes) << name;
  EXPECT_NEAR(law_force("di_felice", re, eps), 0.96 * stokes, 0.01 * stokes);
}

}  // namespace
}  // namespace coflux::dem
