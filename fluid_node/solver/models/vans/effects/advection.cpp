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
#include "common/scene_keys.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("fluid.advection_scheme", Kind::String,
                      "reconstruction of the advected velocity")
                      .one_of({"upwind", "van_leer"})
                      .or_default(R"("van_leer")"))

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
        if (interior_along(s, a, b, p)) {
          net += interior_term(s, a, b, p, f, u0);
          continue;
        }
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
    const double vc = s.velocity(a, c);
    phi = limited_ ? van_leer(vc, s.velocity(a, d), s.velocity(a, up)) : vc;
    return mass;
  }

  // The face value from the upwind cell vc, the downwind one vd and the one beyond upwind vu.
  static double van_leer(double vc, double vd, double vu) {
    const double jump = vd - vc;
    if (jump == 0.0) return vc;
    const double r = (vc - vu) / jump;
    return vc + 0.5 * (r + std::abs(r)) / (1.0 + std::abs(r)) * jump;
  }

  // Does the stencil of a-face p along b lie inside the grid: no ghost, wrap or boundary edge?
  // (Along a the upwind reads go two faces either way; across, two cells, and the fluxes read the
  // b-faces of the cells p - e_a and p.)
  static bool interior_along(const FlowState& s, int a, int b, const std::array<int, 3>& p) {
    if (b == a) return p[a] >= 2 && p[a] <= s.mac.n[a] - 2;
    return p[a] >= 1 && p[b] >= 2 && p[b] <= s.mac.n[b] - 3;
  }

  // The transported u_a through the side whose lower a-face is at flat index q, with stride sb
  // along b: mass_flux()'s upwind reconstruction on flat indices.
  double upwind(const std::vector<double>& u, size_t q, size_t sb, double mass) const {
    size_t c = q, d = q + sb, up = q - sb;
    if (!(mass >= 0)) c = q + sb, d = q, up = q + 2 * sb;
    return limited_ ? van_leer(u[c], u[d], u[up]) : u[c];
  }

  // add_terms()' term along b for a stencil inside the grid: the same arithmetic as mass_flux()
  // in the same order (so the same bits), on flat indices. Most terms take this way; the general
  // one, with its boundary and wrap tests on every read, was half of a resolved sphere's run.
  double interior_term(const FlowState& s, int a, int b, const std::array<int, 3>& p, size_t f,
                       double u0) const {
    const MacLayout& m = s.mac;
    const std::vector<double>& ua = s.u[a];
    const auto da = m.face_dims(a);
    const size_t sb = b == 0 ? 1 : b == 1 ? size_t(da[0]) : size_t(da[0]) * size_t(da[1]);
    double mp, mm, length;
    if (b == a) {
      const std::vector<double>& e = s.eps_face[a];
      mp = 0.5 * (e[f] * ua[f] + e[f + sb] * ua[f + sb]);
      mm = 0.5 * (e[f - sb] * ua[f - sb] + e[f] * ua[f]);
      length = m.gap(a, p[a]);
    } else {
      // The b-faces at p - e_a and p (below the control volume's edge) and at those + e_b.
      const auto db = m.face_dims(b);
      const size_t stride_b[3] = {1, size_t(db[0]), size_t(db[0]) * size_t(db[1])};
      const size_t g = m.face(b, p[0], p[1], p[2]), ga = stride_b[a], gb = stride_b[b];
      const std::vector<double>& e = s.eps_face[b];
      const std::vector<double>& ub = s.u[b];
      auto sup = [&](size_t x) { return e[x] * ub[x]; };
      if (m.uniform) {
        mp = 0.5 * (sup(g - ga + gb) + sup(g + gb));
        mm = 0.5 * (sup(g - ga) + sup(g));
      } else {
        const double w0 = m.h(a, p[a] - 1), w1 = m.h(a, p[a]);
        mp = (w0 * sup(g - ga + gb) + w1 * sup(g + gb)) / (w0 + w1);
        mm = (w0 * sup(g - ga) + w1 * sup(g)) / (w0 + w1);
      }
      length = m.h(b, p[b]);
    }
    const double fp = upwind(ua, f, sb, mp), fm = upwind(ua, f - sb, sb, mm);
    return (mp * (fp - u0) - mm * (fm - u0)) / length;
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
