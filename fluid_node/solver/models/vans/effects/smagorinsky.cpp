// Smagorinsky (1963) large-eddy model: the unresolved eddies act as an extra viscosity
//   nu_t = (C_s Delta)^2 |S|,  |S| = sqrt(2 S_ij S_ij),  S_ij = (d_j u_i + d_i u_j) / 2,
// Delta = the cube root of the cell volume (over the axes with more than one cell), C_s =
// fluid.smagorinsky_constant (0.17 for isotropic turbulence; near walls the model is known to be
// too dissipative, and no damping is applied). The term added is div(nu_t grad u) on each MAC
// face, nu_t at the control-volume faces the mean of the faces either side, the same 7-point
// stencil and wall ghosts as the viscosity effect (so it needs no effect of its own at walls).
// nu_t is explicit: the solver's substep keeps 2 nu_t dt / h^2 per axis inside fluid.cfl with the
// largest nu_t of the last evaluation (extra_diffusivity).
#include <algorithm>
#include <cmath>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "common/state_block.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("fluid.smagorinsky_constant", Kind::Double,
                      "smagorinsky: the model constant C_s")
                      .gt(0)
                      .le(1)
                      .or_default("0.17"))

namespace coflux::fluid::vans {
namespace {

class Smagorinsky final : public FluidEffect {
 public:
  explicit Smagorinsky(const scene::Scene& s) : cs_(s.get_double("fluid.smagorinsky_constant")) {}
  const char* name() const override { return "smagorinsky"; }
  double extra_diffusivity() const override { return nu_max_; }

  void add_terms(const FlowState& s, MomentumTerms& t) override {
    const MacLayout& m = s.mac;
    if (nu_cell_.size() != m.cells()) nu_cell_.assign(m.cells(), 0.0);
    int dims = 0;
    for (int b = 0; b < 3; ++b) dims += m.n[b] > 1;
    // Delta per cell: a stretched grid's cells differ.
    auto c2_of = [&](const std::array<int, 3>& q) {
      double volume = 1.0;
      for (int b = 0; b < 3; ++b)
        if (m.n[b] > 1) volume *= m.h(b, q[b]);
      const double delta = std::pow(volume, 1.0 / std::max(1, dims));
      return (cs_ * delta) * (cs_ * delta);
    };
    const double c2_uniform = c2_of({0, 0, 0});
    // Velocity component a at the centre of cell q (q may be up to one layer outside the grid: the
    // boundary ghosts of FlowState::velocity).
    auto centre = [&](int a, std::array<int, 3> q) {
      auto q1 = q;
      ++q1[a];
      return 0.5 * (s.velocity(a, q) + s.velocity(a, q1));
    };
    nu_max_ = 0.0;
    for (int k = 0; k < m.n[2]; ++k)
      for (int j = 0; j < m.n[1]; ++j)
        for (int i = 0; i < m.n[0]; ++i) {
          const std::array<int, 3> q{i, j, k};
          double g[3][3] = {};  // g[a][b] = d u_a / d x_b
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
              if (m.n[b] == 1) continue;
              if (a == b) {
                auto q1 = q;
                ++q1[a];
                g[a][b] = (s.velocity(a, q1) - s.velocity(a, q)) / m.h(b, q[b]);
              } else {
                auto qm = q, qp = q;
                --qm[b];
                ++qp[b];
                // The central difference over the two neighbouring centres (2 h when uniform).
                const auto gaps = s.centre_gaps(b, q[b]);
                g[a][b] = (centre(a, qp) - centre(a, qm)) / (gaps[0] + gaps[1]);
              }
            }
          double ss = 0.0;
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b) {
              const double sab = 0.5 * (g[a][b] + g[b][a]);
              ss += sab * sab;
            }
          const double nu = (m.uniform ? c2_uniform : c2_of(q)) * std::sqrt(2.0 * ss);
          nu_cell_[m.cell(i, j, k)] = nu;
          nu_max_ = std::max(nu_max_, nu);
        }
    // nu_t on the a-face p: the mean of its two cells (wrapped or clamped at the boundary).
    auto nu_face = [&](int a, std::array<int, 3> p) {
      for (int b = 0; b < 3; ++b) {
        if (b == a) continue;
        p[b] = std::clamp(p[b], 0, m.n[b] - 1);
      }
      auto l = p;
      --l[a];
      auto wrap = [&](int x) {
        if (s.bc.periodic(a)) return ((x % m.n[a]) + m.n[a]) % m.n[a];
        return std::clamp(x, 0, m.n[a] - 1);
      };
      p[a] = wrap(p[a]);
      l[a] = wrap(l[a]);
      return 0.5 * (nu_cell_[m.cell(p[0], p[1], p[2])] + nu_cell_[m.cell(l[0], l[1], l[2])]);
    };
    uint64_t evaluations = 0;
    for_each_solved_face(s, [&](int a, int i, int j, int k, size_t f) {
      const std::array<int, 3> p{i, j, k};
      const double u0 = s.u[a][f], nu0 = nu_face(a, p);
      double div = 0.0;
      for (int b = 0; b < 3; ++b) {
        if (m.n[b] == 1) continue;
        auto pm = p, pp = p;
        --pm[b];
        ++pp[b];
        const double nm = 0.5 * (nu0 + nu_face(a, pm)), np = 0.5 * (nu0 + nu_face(a, pp));
        if (m.uniform) {
          div += (np * (s.velocity(a, pp) - u0) - nm * (u0 - s.velocity(a, pm))) /
                 (m.spacing(b) * m.spacing(b));
        } else {
          const auto gaps = s.face_gaps(a, p, b);
          div +=
              (np * (s.velocity(a, pp) - u0) / gaps[1] - nm * (u0 - s.velocity(a, pm)) / gaps[0]) /
              (0.5 * (gaps[0] + gaps[1]));
        }
      }
      t.acceleration[a][f] += div;
      ++evaluations;
    });
    face_evaluations_ += evaluations;
    ++calls_;
  }

  nlohmann::json counters() const override {
    auto c = FluidEffect::counters();
    c["max_eddy_viscosity"] = nu_max_;
    return c;
  }

  // A resumed run's first substep is sized with the nu_max_ of the last one before the checkpoint.
  void save_state(StateBlock& s, const std::string& p) const override {
    FluidEffect::save_state(s, p);
    s.put_real(p + "nu_max", nu_max_);
  }
  void load_state(const StateBlock& s, const std::string& p) override {
    FluidEffect::load_state(s, p);
    nu_max_ = s.real(p + "nu_max");
  }

 private:
  double cs_;
  double nu_max_ = 0.0;
  std::vector<double> nu_cell_;
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::vans::FluidEffectRegistry, "smagorinsky",
                coflux::fluid::vans::Smagorinsky)
