// Viscous stress of the fluid phase, with tau = mu grad u (the transpose part, zero for a
// divergence-free uniform-porosity flow, is left out as in most CFD-DEM codes):
//   model B:  (1 / (rho eps)) div(mu grad u)
//   model A:  (1 / (rho eps)) div(eps mu grad u)
// discretised with the 7-point Laplacian on the MAC faces (on a stretched axis, the three-point
// second difference at the faces' own distances); wall ghosts give second order at walls.
// Next to a column mask the ghost is linear through the true wall position.
#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"

// The scene keys this style reads (common/scene_keys.hpp). Implicit: backward Euler for the
// viscous term (Jacobi sweeps with the exact diagonal), so the substep is bound by advection
// alone; for resolved flows at low Re, whose explicit step is the viscous limit h^2 / (12 nu).
COFLUX_SCENE_KEYS(
    Key("fluid.viscous_scheme", Kind::String,
        "time stepping of the viscous term: explicit, or implicit (backward Euler; resolved "
        "flows without particles or column)")
        .one_of({"explicit", "implicit"})
        .or_default(R"("explicit")"))

namespace coflux::fluid::vans {
namespace {

class Viscosity final : public FluidEffect {
 public:
  explicit Viscosity(const scene::Scene& s)
      : implicit_(s.get_string("fluid.viscous_scheme") == "implicit") {}
  const char* name() const override { return "viscosity"; }
  bool implicit() const override { return implicit_; }

  void add_terms(const FlowState& s, MomentumTerms& t) override {
    if (!implicit_) add_implicit(s, t.acceleration);
  }

  void add_implicit(const FlowState& s, FaceField& acceleration) override {
    const bool model_a = s.model == VansModel::A;
    std::array<double, 3> inv_h2{};
    if (s.mac.uniform)
      for (int b = 0; b < 3; ++b) inv_h2[b] = 1.0 / (s.mac.spacing(b) * s.mac.spacing(b));
    uint64_t evaluations = 0;
    for_each_solved_face(s, [&](int a, int i, int j, int k, size_t f) {
      const std::array<int, 3> p{i, j, k};
      const double u0 = s.u[a][f];
      const double eps0 = s.eps_face[a][f];
      double lap = 0.0;
      if (interior(s, a, p)) {
        acceleration[a][f] += s.viscosity / (s.density * eps0) *
                              interior_laplacian(s, a, p, f, u0, eps0, model_a, inv_h2);
        ++evaluations;
        return;
      }
      for (int b = 0; b < 3; ++b) {
        if (s.mac.n[b] == 1) continue;  // nothing varies along a collapsed axis
        auto pm = p, pp = p;
        --pm[b];
        ++pp[b];
        double um = s.velocity(a, pm), up = s.velocity(a, pp);
        // Next to the column's staircase the neighbour is a closed face; the ghost goes through
        // the true (curved) wall instead, so the wall shear does not depend on the staircase.
        if (b != 2 && s.column.active) {
          if (s.closed_face(a, pm)) um = u0 * (1.0 - 1.0 / s.wall_fraction(a, p, b, -1));
          if (s.closed_face(a, pp)) up = u0 * (1.0 - 1.0 / s.wall_fraction(a, p, b, +1));
        }
        // A stretched axis: the three-point second difference at the faces' own distances
        // (exact for a parabola, as the uniform one).
        std::array<double, 2> gaps{};
        if (!s.mac.uniform) gaps = s.face_gaps(a, p, b);
        if (!model_a) {
          lap += axis_term(s.mac.uniform, um, u0, up, inv_h2[b], gaps);
          continue;
        }
        double eps_m, eps_p;
        if (b == a) {  // the control volume's faces along a are cell centres
          eps_p = s.eps[s.mac.cell(p[0], p[1], p[2])];
          auto c = pm;
          for (int d = 0; d < 3; ++d)
            if (c[d] < 0) c[d] += s.mac.n[d];
          eps_m = s.eps[s.mac.cell(c[0], c[1], c[2])];
        } else {  // edges: mean of the two faces, the outer one taken equal past a boundary
          eps_m =
              pm[b] < 0 ? eps0 : 0.5 * (eps0 + s.eps_face[a][s.mac.face(a, pm[0], pm[1], pm[2])]);
          eps_p = pp[b] >= s.mac.n[b]
                      ? eps0
                      : 0.5 * (eps0 + s.eps_face[a][s.mac.face(a, pp[0], pp[1], pp[2])]);
        }
        lap += axis_term_a(s.mac.uniform, um, u0, up, inv_h2[b], gaps, eps_m, eps_p);
      }
      acceleration[a][f] += s.viscosity / (s.density * eps0) * lap;
      ++evaluations;
    });
    face_evaluations_ += evaluations;
    ++calls_;
  }

 private:
  // One axis's second difference from the neighbours um and up of u0: model B's d2u, and model
  // A's d(eps du) with eps_m, eps_p at the control volume's faces. inv_h2 on a uniform axis, the
  // centres' distances below and above (gaps) on a stretched one.
  static double axis_term(bool uniform, double um, double u0, double up, double inv_h2,
                          const std::array<double, 2>& gaps) {
    if (uniform) return (up - 2.0 * u0 + um) * inv_h2;
    return ((up - u0) / gaps[1] - (u0 - um) / gaps[0]) / (0.5 * (gaps[0] + gaps[1]));
  }
  static double axis_term_a(bool uniform, double um, double u0, double up, double inv_h2,
                            const std::array<double, 2>& gaps, double eps_m, double eps_p) {
    if (uniform) return (eps_p * (up - u0) - eps_m * (u0 - um)) * inv_h2;
    return (eps_p * (up - u0) / gaps[1] - eps_m * (u0 - um) / gaps[0]) /
           (0.5 * (gaps[0] + gaps[1]));
  }

  // Do the a-face p's neighbours along every axis lie inside the face grid, away from a column?
  static bool interior(const FlowState& s, int a, const std::array<int, 3>& p) {
    if (s.column.active) return false;
    for (int b = 0; b < 3; ++b) {
      if (s.mac.n[b] == 1) continue;
      const int hi = b == a ? s.mac.n[b] - 1 : s.mac.n[b] - 2;
      if (p[b] < 1 || p[b] > hi) return false;
    }
    return true;
  }

  // add_implicit()'s Laplacian for an interior face, the same arithmetic in the same order, on
  // flat indices (no ghost or wrap tests on the reads).
  static double interior_laplacian(const FlowState& s, int a, const std::array<int, 3>& p, size_t f,
                                   double u0, double eps0, bool model_a,
                                   const std::array<double, 3>& inv_h2) {
    const MacLayout& m = s.mac;
    const std::vector<double>& ua = s.u[a];
    const auto da = m.face_dims(a);
    const size_t stride[3] = {1, size_t(da[0]), size_t(da[0]) * size_t(da[1])};
    double lap = 0.0;
    for (int b = 0; b < 3; ++b) {
      if (m.n[b] == 1) continue;
      const size_t sb = stride[b];
      const double um = ua[f - sb], up = ua[f + sb];
      std::array<double, 2> gaps{};
      if (!m.uniform)
        gaps = b == a ? std::array<double, 2>{m.h(a, p[a] - 1), m.h(a, p[a])}
                      : std::array<double, 2>{m.gap(b, p[b]), m.gap(b, p[b] + 1)};
      if (!model_a) {
        lap += axis_term(m.uniform, um, u0, up, inv_h2[b], gaps);
        continue;
      }
      double eps_m, eps_p;
      if (b == a) {
        const size_t c = m.cell(p[0], p[1], p[2]);
        eps_p = s.eps[c];
        eps_m = s.eps[c - (a == 0 ? 1 : a == 1 ? size_t(m.n[0]) : size_t(m.n[0]) * m.n[1])];
      } else {
        eps_m = 0.5 * (eps0 + s.eps_face[a][f - sb]);
        eps_p = 0.5 * (eps0 + s.eps_face[a][f + sb]);
      }
      lap += axis_term_a(m.uniform, um, u0, up, inv_h2[b], gaps, eps_m, eps_p);
    }
    return lap;
  }

  bool implicit_;
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::vans::FluidEffectRegistry, "viscosity",
                coflux::fluid::vans::Viscosity)
