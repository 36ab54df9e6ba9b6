// A fixed solid sphere immersed in the fluid by Brinkman volume penalisation (Angot, Bruneau &
// Fabrie 1999): on every face whose control volume the sphere covers by a fraction chi,
//   rho eps Du/Dt = ... - beta (u - 0),   beta = rho chi / eta,
// with eta (fluid.sphere_penalty_time) far below any flow time, so that the fluid inside stops
// within eta. beta goes on the diagonal (implicit, like the particles' drag), so no step limit
// follows from it, and the projection's variable coefficient 1 + dt beta / (rho eps) makes the
// sphere all but impermeable to the pressure correction. The penalisation error is of order
// sqrt(nu eta) (the Brinkman layer) plus the smearing of chi over one cell.
//
// The force of the fluid on the sphere is the reaction of the penalty, F = sum_f beta_f u_f V_f,
// evaluated on the velocity each substep starts from; in a steady flow it is the pressure plus
// viscous force on the surface, and the fluid's momentum inside the sphere stays zero. A slip face
// through the sphere's centre is a mirror plane (symmetry): the sphere's other half, outside the
// domain, feels the same, so the reported force counts each such plane twice.
//
// With fluid.sphere_mask = "interpolated" the wall is not a staircase: faces whose centre lies
// inside are stopped as above, and each fluid face next to one (the forcing layer) is held, after
// the momentum update, at the parabola through the true wall (u = 0) and the next two fluid faces
// out along the grid line most normal to the surface, taken at the face's own distance delta to
// the surface along that line (direct forcing by reconstruction, Fadlun et al. 2000; the linear
// profile through one face drags more, its error at the wall being first order where the
// boundary layer curves: docs/sphere-drag.md, "The interpolated wall"). Where the line leaves the
// domain after one face, the linear profile is used. The forcing layer gets no penalty in the
// pressure matrix: the projection moves it as fluid, which keeps every cell's divergence reachable;
// the force counts what holding it took.
//
// Metrics: drag_force (N, along the inflow, +z for an inlet on z_lo), drag_coefficient
// F / (rho U^2 pi d^2 / 8) and reynolds rho U d / mu, U = fluid.inlet_velocity (the free stream).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "fluid_node/solver/models/vans/fluid_effect.hpp"

// The scene keys this style reads (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(
    Key("fluid.sphere_centre", Kind::Vec3,
        "immersed_sphere: centre of the fixed sphere (on a slip face: a symmetry plane)")
        .or_default("[0.0, 0.0, 0.0]")
        .in("m"),
    Key("fluid.sphere_diameter", Kind::Double, "immersed_sphere: diameter of the fixed sphere")
        .gt(0)
        .le(10)
        .or_default("1.0e-3")
        .in("m"),
    Key("fluid.sphere_penalty_time", Kind::Double,
        "immersed_sphere: relaxation time eta of the fluid inside the sphere (beta = rho / "
        "eta); its Brinkman layer sqrt(nu eta) must be far thinner than a cell")
        .gt(0)
        .le(1.0)
        .or_default("1.0e-7")
        .in("s"),
    Key("fluid.sphere_mask", Kind::String,
        "immersed_sphere: which faces the penalty stops: control volume at least half "
        "inside (inner), centre within R + h/2 (centred), or beta in proportion to the "
        "covered fraction (smooth); or centre inside, with the fluid faces beside them held "
        "at "
        "the profile through the true wall (interpolated)")
        .one_of({"inner", "centred", "smooth", "interpolated"})
        .or_default(R"("inner")"))

namespace coflux::fluid::vans {
namespace {

class ImmersedSphere final : public FluidEffect {
 public:
  explicit ImmersedSphere(const scene::Scene& s)
      : centre_(s.get_vec3("fluid.sphere_centre")),
        d_(s.get_double("fluid.sphere_diameter")),
        eta_(s.get_double("fluid.sphere_penalty_time")),
        rho_(s.get_double("fluid.density")),
        mu_(s.get_double("fluid.viscosity")),
        u_inf_(s.get_double("fluid.inlet_velocity")),
        lo_(s.get_vec3("domain.lo")),
        hi_(s.get_vec3("domain.hi")),
        mask_(s.get_string("fluid.sphere_mask")) {
    for (int a = 0; a < 3; ++a) {
      const bool lo_plane = std::abs(centre_[a] - lo_[a]) <= 1e-9 * d_;
      const bool hi_plane = std::abs(centre_[a] - hi_[a]) <= 1e-9 * d_;
      const std::string lo_kind = s.get_string(std::string("fluid.boundary_") + "xyz"[a] + "_lo");
      const std::string hi_kind = s.get_string(std::string("fluid.boundary_") + "xyz"[a] + "_hi");
      if ((lo_plane && lo_kind != "slip") || (hi_plane && hi_kind != "slip"))
        s.fail("fluid.sphere_centre",
               "a sphere centred on a domain face needs that face to be a slip (symmetry) plane");
      if (lo_plane || hi_plane) mirror_ *= 2.0;
      if (centre_[a] < lo_[a] || centre_[a] > hi_[a])
        s.fail("fluid.sphere_centre", "must lie inside the domain (or on a slip face)");
    }
    for (int a = 0; a < 3; ++a)
      if (s.get_string(std::string("fluid.boundary_") + "xyz"[a] + "_lo") == "inlet")
        flow_axis_ = a;
  }
  const char* name() const override { return "immersed_sphere"; }

  void add_terms(const FlowState& s, MomentumTerms& t) override {
    if (!ready_) build(s);
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (const auto& p : faces_) {
      t.beta[p.axis][p.face] += p.beta;
      f[p.axis] += p.beta * s.u[p.axis][p.face] * p.volume;
    }
    // The forcing layer: the reaction to what holding it took last substep (the solver keeps the
    // held faces in the order they were given, and this is the only effect that holds any).
    for (size_t q = 0; q < forcing_.size() && q < s.held.size(); ++q)
      f[forcing_[q].axis] -= s.held[q].force_density * forcing_[q].volume;
    for (const auto& p : forcing_)
      t.held.push_back(
          {p.axis, p.face,
           p.weight * s.u[p.axis][p.neighbour] + p.weight2 * s.u[p.axis][p.neighbour2]});
    force_ = mirror_ * f;
    face_evaluations_ += faces_.size();
    ++calls_;
  }

  nlohmann::json metrics() const override {
    const double fd = flow_axis_ >= 0 ? force_[flow_axis_] : force_.norm();
    const double area = std::numbers::pi * d_ * d_ / 4;
    nlohmann::json m;
    m["drag_force"] = fd;
    m["drag_coefficient"] = u_inf_ > 0 ? fd / (0.5 * rho_ * u_inf_ * u_inf_ * area) : 0.0;
    m["reynolds"] = rho_ * u_inf_ * d_ / mu_;
    return m;
  }

  nlohmann::json counters() const override {
    auto c = FluidEffect::counters();
    c["penalised_faces"] = faces_.size();
    c["forcing_faces"] = forcing_.size();
    c["force"] = {force_.x(), force_.y(), force_.z()};
    c["mirror_factor"] = mirror_;
    return c;
  }

 private:
  struct PenalisedFace {
    int axis;
    size_t face;
    double beta;
    double volume;  // of the face's control volume, m^3
  };
  struct ForcingFace {
    int axis;
    size_t face;
    size_t neighbour;       // the fluid face out along the line
    double weight;          // target = weight * u(neighbour) + weight2 * u(neighbour2)
    double volume;          // m^3
    size_t neighbour2 = 0;  // the next one out (weight2 = 0: the linear profile)
    double weight2 = 0.0;
  };

  // Which faces the penalty stops. On the MAC grid a stopped face holds u = 0 at its centre and
  // the viscous stencil of its fluid neighbour puts the wall there, so the discrete sphere's
  // surface lies on the outermost stopped faces:
  //   inner    stop a face whose control volume (a cell-sized box centred on it) is at least half
  //            inside (default): the stopped volume is the sphere's to O(h^2/d^2); along the
  //            normal the outermost stopped face lies in [R - h, R];
  //   centred  stop a face whose centre is within R + h/2 of the sphere's centre: the outermost
  //            stopped face is spread over [R - h/2, R + h/2], no mean offset along the normal;
  //            measured, it drags more than inner by about as much as inner drags less than the
  //            true sphere (docs/sphere-drag.md): the staircase's extra wetted area counts too;
  //   smooth   beta in proportion to the covered fraction chi of the control volume (8^3 sample
  //            points); with eta this small any chi > 0 stops a face almost fully, so the sphere
  //            grows by about h/2;
  //   interpolated  stop a face whose centre is inside; hold each fluid face next to one at the
  //            profile through the true wall (see the top).
  // On a stretched grid the control volume runs from the centre below to the centre above along
  // the face's axis and over its cell across, so it need not be centred on the face.
  static void control_volume(const MacLayout& m, int a, const std::array<int, 3>& p,
                             Eigen::Vector3d& below, Eigen::Vector3d& size) {
    for (int b = 0; b < 3; ++b) {
      if (b != a) {
        size[b] = m.h(b, p[b]);
        below[b] = 0.5 * size[b];
      } else {
        const double w_lo = m.h(a, p[a] > 0 ? p[a] - 1 : m.n[a] - 1);
        const double w_hi = m.h(a, p[a] < m.n[a] ? p[a] : 0);
        below[b] = 0.5 * w_lo;
        size[b] = 0.5 * (w_lo + w_hi);
      }
    }
  }

  void build(const FlowState& s) {
    const MacLayout& m = s.mac;
    const double r = 0.5 * d_;
    constexpr int kSub = 8;
    for (int a = 0; a < 3; ++a) {
      const auto dims = m.face_dims(a);
      for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
          for (int i = 0; i < dims[0]; ++i) {
            const std::array<int, 3> p{i, j, k};
            if (!s.solved_face(a, p[a])) continue;
            Eigen::Vector3d x, below, size;
            const auto at = m.face_position(a, p);
            for (int b = 0; b < 3; ++b) x[b] = lo_[b] + at[size_t(b)];
            control_volume(m, a, p, below, size);
            const Eigen::Vector3d& half = below;  // the face's offset from the box's lower corner
            const Eigen::Vector3d reach = (size - half).cwiseMax(half);
            const double volume = size.prod();
            const double h_min = size.minCoeff();
            if ((x - centre_).norm() > r + reach.norm()) continue;
            double chi = 0.0;
            if (mask_ == "interpolated") {
              chi = (x - centre_).norm() < r ? 1.0 : 0.0;
            } else if (mask_ == "centred") {
              chi = (x - centre_).norm() < r + 0.5 * h_min ? 1.0 : 0.0;
            } else {
              int inside = 0;
              for (int sk = 0; sk < kSub; ++sk)
                for (int sj = 0; sj < kSub; ++sj)
                  for (int si = 0; si < kSub; ++si) {
                    const Eigen::Vector3d y =
                        x - half +
                        Eigen::Vector3d((si + 0.5) * size[0], (sj + 0.5) * size[1],
                                        (sk + 0.5) * size[2]) /
                            kSub;
                    inside += (y - centre_).squaredNorm() < r * r;
                  }
              chi = double(inside) / (kSub * kSub * kSub);
              if (mask_ == "inner") chi = chi >= 0.5 ? 1.0 : 0.0;
            }
            if (chi == 0.0) continue;
            faces_.push_back({a, m.face(a, i, j, k), rho_ * chi / eta_, volume});
          }
    }
    if (mask_ == "interpolated") add_forcing_layer(s);
    ready_ = true;
  }

  // The fluid faces with a stopped face beside them (along any axis), each held at the profile
  // through the wall along the grid line of the largest normal component.
  void add_forcing_layer(const FlowState& s) {
    const MacLayout& m = s.mac;
    const double r = 0.5 * d_;
    std::array<std::vector<char>, 3> stopped;
    for (int a = 0; a < 3; ++a) stopped[a].assign(m.faces(a), 0);
    for (const auto& p : faces_) stopped[p.axis][p.face] = 1;
    const size_t n_stopped = faces_.size();
    for (size_t q = 0; q < n_stopped; ++q) {
      const int a = faces_[q].axis;
      const auto dims = m.face_dims(a);
      const size_t f0 = faces_[q].face;
      const std::array<int, 3> p0{int(f0 % size_t(dims[0])),
                                  int(f0 / size_t(dims[0]) % size_t(dims[1])),
                                  int(f0 / (size_t(dims[0]) * size_t(dims[1])))};
      for (int b = 0; b < 3; ++b)
        for (int side : {-1, 1}) {
          auto p = p0;
          p[b] += side;
          if (p[b] < 0 || p[b] >= dims[b] || !s.solved_face(a, p[a])) continue;
          const size_t f = m.face(a, p[0], p[1], p[2]);
          if (stopped[a][f]) continue;
          stopped[a][f] = 2;  // taken into the forcing layer once
          add_forcing_face(s, a, p, r);
        }
    }
  }

  void add_forcing_face(const FlowState& s, int a, const std::array<int, 3>& p, double r) {
    const MacLayout& m = s.mac;
    const auto dims = m.face_dims(a);
    Eigen::Vector3d x;
    const auto at = m.face_position(a, p);
    for (int b = 0; b < 3; ++b) x[b] = lo_[b] + at[size_t(b)];
    const Eigen::Vector3d rel = x - centre_;
    int b = -1;
    for (int c = 0; c < 3; ++c)
      if (m.n[c] > 1 && (b < 0 || std::abs(rel[c]) > std::abs(rel[b]))) b = c;
    const int side = rel[b] >= 0 ? 1 : -1;
    auto q = p;
    q[b] += side;
    if (q[b] < 0 || q[b] >= dims[b] || !s.solved_face(a, q[a])) return;  // no fluid beyond
    const double across2 = rel.squaredNorm() - rel[b] * rel[b];
    // Distance back to the surface along the line (the normal distance if the line misses it).
    const double delta =
        across2 < r * r ? std::abs(rel[b]) - std::sqrt(r * r - across2) : rel.norm() - r;
    const double gap = std::abs(m.face_position(a, q)[size_t(b)] - at[size_t(b)]);
    Eigen::Vector3d below, size;
    control_volume(m, a, p, below, size);
    ForcingFace face{a, m.face(a, p[0], p[1], p[2]), m.face(a, q[0], q[1], q[2]),
                     delta / (delta + gap), size.prod()};
    auto q2 = q;
    q2[b] += side;
    if (q2[b] >= 0 && q2[b] < dims[b] && s.solved_face(a, q2[a])) {
      // The parabola through the wall (0), u_n at y1 and u_n2 at y2, taken at y = delta.
      const double y = delta, y1 = delta + gap,
                   y2 = y1 + std::abs(m.face_position(a, q2)[size_t(b)] -
                                      m.face_position(a, q)[size_t(b)]);
      face.weight = y * (y - y2) / (y1 * (y1 - y2));
      face.neighbour2 = m.face(a, q2[0], q2[1], q2[2]);
      face.weight2 = y * (y - y1) / (y2 * (y2 - y1));
    }
    forcing_.push_back(face);
  }

  Eigen::Vector3d centre_;
  double d_, eta_, rho_, mu_, u_inf_;
  Eigen::Vector3d lo_, hi_;
  double mirror_ = 1.0;
  int flow_axis_ = -1;
  std::string mask_;
  bool ready_ = false;
  std::vector<PenalisedFace> faces_;
  std::vector<ForcingFace> forcing_;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
};

}  // namespace
}  // namespace coflux::fluid::vans

COFLUX_REGISTER(coflux::fluid::vans::FluidEffectRegistry, "immersed_sphere",
                coflux::fluid::vans::ImmersedSphere)
