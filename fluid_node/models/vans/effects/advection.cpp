// Advection of the interstitial velocity, u . grad u, written from the conservative flux of the
// superficial velocity so that it stays consistent with the porous continuity equation:
//   u . grad u = (1/eps) [ div(eps u u) - u div(eps u) ]
// on each face's control volume. The transported velocity at a control-volume face is
// reconstructed from the upwind side, either first-order upwind or second order with the van
// Leer limiter (TVD, so no new extrema appear): phi_f = phi_C + psi(r)(phi_D - phi_C)/2,
// r = (phi_C - phi_U)/(phi_D - phi_C), psi(r) = (r + |r|)/(1 + |r|). On a stretched axis the
// control volume's lengths and face fluxes are the cells' own; the reconstruction keeps the
// uniform weights, an error of the order of the growth ratio less one (below 0.3) times the
// limited slope.
#include <cmath>

#include "common/scene.hpp"
#include "fluid_node/models/vans/fluid_effect.hpp"

namespace coflux::fluid::vans {
namespace {

class Advection final : public FluidEffect {
 public:
  explicit Advection(const scene::Scene& s)
      : limited_(s.get_string("fluid.advection_scheme") == "van_leer") {}
  const char* name() const override { return "advection"; }

  void add_terms(const FlowState& s, MomentumTerms& t) override {
    uint64_t evaluations = 0;
    for_each_solved_face(s, [&](int a, int i, int j, int k, size_t f) {
      const std::array<int, 3> p{i, j, k};
      const double u0 = s.u[a][f];
      double net = 0.0;
      for (int b = 0; b < 3; ++b) {
        if (s.mac.n[b] == 1) continue;
        auto pm = p;
        --pm[b];
        double fp, fm;
        const double mp = mass_flux(s, a, b, p, fp);
        const double mm = mass_flux(s, a, b, pm, fm);
        // The control volume of an a-face spans centre to centre along a and one cell across.
        const double length = b == a ? s.mac.gap(a, p[a]) : s.mac.h(b, p[b]);
        net += (mp * (fp - u0) - mm * (fm - u0)) / length;
      }
      t.acceleration[a][f] -= net / s.eps_face[a][f];
      ++evaluations;
    });
    face_evaluations_ += evaluations;
    ++calls_;
  }

 private:
  // Superficial velocity along b through the upper b-side of the control volume of a-face p, and
  // the transported u_a there (phi).
  double mass_flux(const FlowState& s, int a, int b, const std::array<int, 3>& p,
                   double& phi) const {
    const MacLayout& m = s.mac;
    double mass;
    bool on_boundary = false;
    int side = 0;
    if (b == a) {  // through the cell centre between faces p and p + e_a
      auto q = p;
      wrap(s, a, q);
      auto q1 = q;
      ++q1[a];
      mass = 0.5 * (superficial(s, a, q) + superficial(s, a, q1));
    } else {  // through the edge between a-faces p and p + e_b: mean of the two b-faces there
      auto c0 = p, c1 = p;
      --c0[a];  // the cells either side of the a-face, along a
      ++c0[b];
      ++c1[b];
      wrap(s, a, c0);
      wrap(s, a, c1);
      const int e = p[b] + 1;
      if (!s.bc.periodic(b) && (e == 0 || e == m.n[b])) {
        on_boundary = true;
        side = e == 0 ? 0 : 1;
      }
      if (s.bc.periodic(b)) {
        c0[b] = (c0[b] % m.n[b] + m.n[b]) % m.n[b];
        c1[b] = (c1[b] % m.n[b] + m.n[b]) % m.n[b];
      }
      if (m.uniform) {
        mass = 0.5 * (superficial(s, b, c0) + superficial(s, b, c1));
      } else {  // each side's b-face covers half its cell's width of the control volume's face
        const double w0 = m.h(a, c0[a]), w1 = m.h(a, c1[a]);
        mass = (w0 * superficial(s, b, c0) + w1 * superficial(s, b, c1)) / (w0 + w1);
      }
    }
    if (on_boundary) {
      const FaceBoundary& fb = s.bc.face(b, side);
      auto inner = p;
      if (side == 0) inner[b] = 0;
      switch (fb.kind) {
        case BoundaryKind::Wall:
          phi = fb.wall_velocity[a];
          break;
        case BoundaryKind::Inlet:
          phi = 0.0;
          break;
        default:
          phi = s.velocity(a, inner);
          break;
      }
      return mass;
    }
    auto c = p, d = p, up = p;
    if (mass >= 0) {
      ++d[b];
      --up[b];
    } else {
      ++c[b];
      up[b] += 2;
    }
    const double vc = s.velocity(a, c), vd = s.velocity(a, d);
    phi = vc;
    if (limited_) {
      const double vu = s.velocity(a, up);
      const double jump = vd - vc;
      if (jump != 0.0) {
        const double r = (vc - vu) / jump;
        phi += 0.5 * (r + std::abs(r)) / (1.0 + std::abs(r)) * jump;
      }
    }
    return mass;
  }

  static void wrap(const FlowState& s, int a, std::array<int, 3>& q) {
    if (q[a] < 0) q[a] += s.mac.n[a];
  }
  static double superficial(const FlowState& s, int a, const std::array<int, 3>& q) {
    const size_t f = s.mac.face(a, q[0], q[1], q[2]);
    return s.eps_face[a][f] * s.u[a][f];
  }

  bool limited_;
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::vans::FluidEffectRegistry, "advection",
                coflux::fluid::vans::Advection)
