// single_particle_dem: a particle side that coflux did not write, on the participant library and
// docs/protocol.md alone. It takes dem_node's place in a run of one bead,
//
//   ./launch/coflux run launch/scenes/settling_sphere.toml --dem-program
//   build/bin/single_particle_dem
//
// and integrates that bead's own equation of motion,
//
//   m dv/dt = F_fluid + m g,   F_fluid = -V_p rho_f g + 1/8 C_D(Re) pi d^2 rho_f |u - v| (u - v),
//   C_D = 24/Re (1 + 0.15 Re^0.687)  (Schiller and Naumann),  Re = rho_f d |u - v| / mu,
//
// with u the fluid's velocity in the bead's cell, and the buoyancy of the hydrostatic pressure
// (the drag is the force beyond it). As in the paper's scheme 3 the fluid force is taken once per
// coupling interval, at the exchange, and held over the interval's substeps; gravity is taken at
// every substep. The fluid gets -F_fluid in the bead's cell and the porosity 1 - V_p / V_cell
// there. The bead's speed tends to the terminal velocity where drag and buoyancy carry its weight,
// which the run reports as metrics.terminal_velocity (tests/coupler/example_side_test.cpp checks it
// against the same balance solved by bisection).
#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "participant/participant.hpp"
#include "participant/side_main.hpp"

using coflux::participant::Participant;
using coflux::participant::Role;
using coflux::participant::Step;

namespace {

struct Bead {
  double d, rho, mass, volume;
  Eigen::Vector3d x, v = Eigen::Vector3d::Zero();
};

Eigen::Vector3d fluid_force(const Bead& b, const Eigen::Vector3d& u, double rho_f, double mu,
                            const Eigen::Vector3d& g) {
  const Eigen::Vector3d slip = u - b.v;
  const double speed = slip.norm();
  Eigen::Vector3d f = -b.volume * rho_f * g;
  if (speed > 0.0) {
    const double re = rho_f * b.d * speed / mu;
    const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    f += 0.125 * cd * std::numbers::pi * b.d * b.d * rho_f * speed * slip;
  }
  return f;
}

// The cell that holds x (cell index i + nx (j + ny k), docs/protocol.md "Grid and cell layout").
size_t cell_of(const coflux::Grid& g, const Eigen::Vector3d& x) {
  int ijk[3];
  for (int a = 0; a < 3; ++a) {
    const double s = (x[a] - g.lo[a]) / (g.hi[a] - g.lo[a]) * g.n[a];
    if (!(s >= 0.0 && s < g.n[a]))
      throw std::runtime_error("single_particle_dem: the bead left the domain along " +
                               std::string(1, char('x' + a)));
    ijk[a] = int(s);
  }
  return size_t(ijk[0]) + size_t(g.n[0]) * (size_t(ijk[1]) + size_t(g.n[1]) * size_t(ijk[2]));
}

void run(coflux::msgs::Bus& bus, const coflux::scene::Scene& scene) {
  if (scene.get_string("coupling.scheme") == "semi_implicit")
    scene.fail("coupling.scheme", "single_particle_dem speaks the explicit and one_way schemes");
  const auto positions = scene.get_vec3_list("particles.positions");
  if (positions.size() != 1)
    scene.fail("particles.positions", "single_particle_dem moves exactly one bead");
  Bead b;
  b.d = scene.get_double("particles.diameter");
  b.rho = scene.get_double("particles.density");
  b.volume = std::numbers::pi * b.d * b.d * b.d / 6.0;
  b.mass = b.rho * b.volume;
  b.x = positions[0];
  const Eigen::Vector3d g = scene.get_vec3("gravity.g");
  const int substeps = int(scene.get_int("dem.substeps"));

  Participant<Role::dem> p(bus, scene);
  const coflux::Grid& grid = p.grid();
  const size_t n = grid.cells();
  const double cell_volume = grid.cell_volume();
  coflux::msgs::FluidFields fluid;
  coflux::msgs::ParticleFields out;
  out.porosity.assign(n, 1.0);
  out.force_on_fluid.assign(3 * n, 0.0);
  if (p.exchanged().implicit_drag) out.solid_velocity.assign(3 * n, 0.0), out.beta.assign(n, 0.0);
  out.particle_count = 1;
  out.solid_volume = b.volume;

  p.initialize();
  for (Step s; p.advance(s);) {
    if (s.checkpoint)
      throw std::runtime_error(
          "single_particle_dem keeps no checkpoints (output.checkpoint_every)");
    p.receive(s.k, fluid);
    const size_t c = cell_of(grid, b.x);
    const Eigen::Vector3d u(fluid.velocity[3 * c], fluid.velocity[3 * c + 1],
                            fluid.velocity[3 * c + 2]);
    const Eigen::Vector3d f = fluid_force(b, u, fluid.density, fluid.viscosity, g);
    std::fill(out.porosity.begin(), out.porosity.end(), 1.0);
    std::fill(out.force_on_fluid.begin(), out.force_on_fluid.end(), 0.0);
    out.porosity[c] = 1.0 - b.volume / cell_volume;
    for (int a = 0; a < 3; ++a) out.force_on_fluid[3 * c + a] = -f[a];
    out.force_on_particles = {f.x(), f.y(), f.z()};
    p.send(s.k, s.time, out);

    // Symplectic Euler over the substeps; the impulse is what these kicks gave the bead.
    const double h = s.dt / substeps;
    Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
    for (int i = 0; i < substeps; ++i) {
      b.v += h * (f / b.mass + g);
      impulse += h * f;
      b.x += h * b.v;
    }
    p.complete(s.k, {{impulse.x(), impulse.y(), impulse.z()}, {}, {}, {}});
  }
  p.finalize({{"metrics", {{"terminal_velocity", b.v.norm()}, {"particle_count", 1}}},
              {"counters", {{"position", {b.x.x(), b.x.y(), b.x.z()}}}}});
}

}  // namespace

int main(int argc, char** argv) {
  return coflux::participant::side_main(
      argc, argv, "single_particle_dem",
      "single_particle_dem: one bead's own ODE as the particle side of a coflux run", Role::dem,
      [](auto& bus, auto& scene, auto&) { run(bus, scene); });
}
