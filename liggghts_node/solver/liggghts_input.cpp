#include "liggghts_node/solver/liggghts_input.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "common/exchanged_fields.hpp"
#include "common/scene.hpp"
#include "common/scene_keys.hpp"
#include "dem_node/solver/effect.hpp"
#include "dem_node/solver/periodic_box.hpp"

// The scene keys this side reads beyond dem_node's (common/scene_keys.hpp).
COFLUX_SCENE_KEYS(Key("dem.liggghts_script", Kind::String,
                      "a LIGGGHTS input of the user's for the granular part under "
                      "dem.engine = \"liggghts\" (materials, pair style, walls, gravity, "
                      "integration), read instead of the one made from contacts.* and walls.*; "
                      "coflux makes the box and the beads before it and the coupling after it")
                      .or_default(R"("")"))

namespace coflux::liggghts {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

// The face a wall name stands for: its axis and whether it is the upper one.
const char* kFaces[] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};

}  // namespace

void check_liggghts_scene(const scene::Scene& s) {
  for (const auto& name : s.get_strings("dem.effects")) {
    if (name == "gravity") continue;  // LIGGGHTS's fix gravity
    const auto effect = dem::EffectRegistry::instance().make(name, s);
    if (effect->hooks() != dem::kFluidForce)
      s.fail("dem.effects", "'" + name +
                                "' acts inside coflux's own DEM integrator, which the LIGGGHTS "
                                "side does not run: take it out of dem.effects, or run "
                                "dem.engine = \"coflux\"");
  }
  const std::string script = s.get_string("dem.liggghts_script");
  const std::string model = s.get_string("contacts.model");
  if (script.empty() && model != "hertz_mindlin" && model != "none")
    s.fail("contacts.model",
           "the LIGGGHTS side writes hertz_mindlin (pair gran model hertz "
           "tangential history) and none; for '" +
               model + "' give a LIGGGHTS input of your own as dem.liggghts_script");
  if (!script.empty() && !std::ifstream(script))
    s.fail("dem.liggghts_script", "cannot read '" + script + "'");
  if (s.get_string("particles.shape") != "sphere")
    s.fail("particles.shape", "the LIGGGHTS side moves spheres only");
  // Its data file carries each bead's diameter, but no run of several sizes has been held against
  // dem_node's: refused until one is (docs/polydisperse.md).
  if (s.has("particles.diameters"))
    s.fail("particles.diameters",
           "the LIGGGHTS side takes beads of one size (particles.diameter); run several sizes "
           "with dem.engine = \"coflux\"");
  if (s.get_string("dem.drag_update") != "interval")
    s.fail("dem.drag_update",
           "the LIGGGHTS side takes each interval's fluid forces as they were exchanged "
           "(\"interval\"); evaluate the drag every substep with dem.engine = \"coflux\"");
  if (s.has("insertion.count") && s.get_int("insertion.count") > 0)
    s.fail("insertion.count",
           "the LIGGGHTS side adds no beads while it runs (its own fix insert/rate/region is not "
           "driven from the scene); insert with dem.engine = \"coflux\", or set "
           "insertion.count = 0 and give the beads at the start");
  if (exchanged_fields(s).implicit_drag)
    s.fail("coupling.scheme",
           "the LIGGGHTS side couples explicitly (explicit or one_way): its "
           "integrator cannot take the drag implicitly");
  const auto planes = s.get_strings("walls.planes");
  for (int f = 0; f < 6; ++f) {
    const std::string key = std::string("fluid.boundary_") + kFaces[f];
    if (s.has(key) && s.get_string(key) == "outlet" &&
        std::find(planes.begin(), planes.end(), kFaces[f]) == planes.end())
      s.fail("walls.planes", std::string("the outlet ") + kFaces[f] +
                                 " has no wall: beads would leave the LIGGGHTS box, which the "
                                 "LIGGGHTS side does not remove; close it with a wall");
  }
}

LiggghtsInput liggghts_input(const scene::Scene& s, const Grid& grid,
                             const std::string& data_file) {
  LiggghtsInput in;
  const dem::PeriodicBox box = dem::PeriodicBox::from_scene(s, grid);
  std::string boundary;
  for (int a = 0; a < 3; ++a) boundary += box.periodic(a) ? (a ? " p" : "p") : (a ? " f" : "f");
  in.style = {
      "units si",
      "atom_style granular",
      // No spatial sort: LIGGGHTS sorts its atoms now and then, and on the first run after a
      // restart, so a resumed run would sum them in another order than the run that never
      // stopped (LIGGGHTS's own sums, such as the impulse the audit reads, too).
      "atom_modify map array sort 0 0.0",
      "boundary " + boundary,
      "newton off",
      "communicate single vel yes",
      // A column stands along z: ranks split its section, so each holds a share of the bed (a
      // split along z would leave the upper ranks with the freeboard).
      "processors * * 1",
  };
  in.atoms = {"read_data " + data_file};
  in.neighbours = {
      "neighbor " + num(s.get_double("contacts.neighbour_skin")) + " bin",
      "neigh_modify delay 0 every 1 check yes",
  };

  const std::string script = s.get_string("dem.liggghts_script");
  auto& g = in.granular;
  if (!script.empty()) {
    // Read by LiggghtsEngine::file: an `include` through the library queues the file and reads
    // none of it.
    in.granular_file = script;
  } else {
    const std::string model = s.get_string("contacts.model");
    if (model == "hertz_mindlin") {
      // Atom type 1 is the beads, type 2 the walls' material: the pairs (1,1) and (1,2) carry the
      // bead-bead and bead-wall coefficients. Walls are of the beads' E and nu, as in dem_node.
      const double e = s.get_double("contacts.youngs_modulus");
      const double nu = s.get_double("contacts.poisson_ratio");
      auto pair = [&](const char* own, const char* wall) {
        const double a = s.get_double(own), b = s.get_double(wall);
        return num(a) + " " + num(b) + " " + num(b) + " " + num(a);
      };
      g.push_back("fix coflux_m1 all property/global youngsModulus peratomtype " + num(e) + " " +
                  num(e));
      g.push_back("fix coflux_m2 all property/global poissonsRatio peratomtype " + num(nu) + " " +
                  num(nu));
      g.push_back("fix coflux_m3 all property/global coefficientRestitution peratomtypepair 2 " +
                  pair("contacts.restitution", "contacts.wall_restitution"));
      g.push_back("fix coflux_m4 all property/global coefficientFriction peratomtypepair 2 " +
                  pair("contacts.friction", "contacts.wall_friction"));
      std::string law = "model hertz tangential history";
      if (s.get_double("contacts.rolling_friction") > 0 ||
          s.get_double("contacts.wall_rolling_friction") > 0) {
        // dem_node's rolling resistance is the constant directional torque, LIGGGHTS's cdt
        law += " rolling_friction cdt";
        g.push_back(
            "fix coflux_m5 all property/global coefficientRollingFriction peratomtypepair 2 " +
            pair("contacts.rolling_friction", "contacts.wall_rolling_friction"));
      }
      g.push_back("pair_style gran " + law);
      g.push_back("pair_coeff * *");
      const auto planes = s.get_strings("walls.planes");
      for (int f = 0; f < 6; ++f) {
        if (std::find(planes.begin(), planes.end(), kFaces[f]) == planes.end()) continue;
        const int a = f / 2;
        const double at = f % 2 ? grid.hi[a] : grid.lo[a];
        g.push_back(std::string("fix coflux_wall_") + kFaces[f] + " all wall/gran " + law +
                    " primitive type 2 " + char('x' + a) + "plane " + num(at));
      }
      if (s.has("walls.cylinder_radius")) {
        const auto axis = s.get_doubles("walls.cylinder_axis");
        g.push_back("fix coflux_column all wall/gran " + law + " primitive type 2 zcylinder " +
                    num(s.get_double("walls.cylinder_radius")) + " " + num(axis.at(0)) + " " +
                    num(axis.at(1)));
      }
    } else {
      g.push_back("pair_style none");
    }
    const auto effects = s.get_strings("dem.effects");
    if (std::find(effects.begin(), effects.end(), "gravity") != effects.end()) {
      const auto gv = s.get_vec3("gravity.g");
      const double n = std::sqrt(gv[0] * gv[0] + gv[1] * gv[1] + gv[2] * gv[2]);
      if (n > 0)
        g.push_back("fix coflux_gravity all gravity " + num(n) + " vector " + num(gv[0] / n) + " " +
                    num(gv[1] / n) + " " + num(gv[2] / n));
    }
    // A held bed (dem.fixed) is not integrated: its support takes the fluid forces.
    if (!s.get_bool("dem.fixed")) g.push_back("fix coflux_integrate all nve/sphere");
  }

  // The fluid force of each bead, held over the interval, is a per-atom property that fix addforce
  // applies every step; LIGGGHTS itself sums what it applies, every step, into the impulse the
  // momentum audit reads.
  const int n = int(s.get_int("dem.substeps"));
  const double h = s.get_double("coupling.interval") / n;
  in.coupling = {
      std::string("fix ") + kForceFix + " all property/atom " + kForceFix +
          " vector yes no no 0 0 0",
      std::string("variable coflux_fx atom f_") + kForceFix + "[1]",
      std::string("variable coflux_fy atom f_") + kForceFix + "[2]",
      std::string("variable coflux_fz atom f_") + kForceFix + "[3]",
      "fix coflux_fluid all addforce v_coflux_fx v_coflux_fy v_coflux_fz",
      "compute coflux_fsum all reduce sum v_coflux_fx v_coflux_fy v_coflux_fz",
      std::string("fix ") + kImpulseFix + " all ave/time 1 " + std::to_string(n) + " " +
          std::to_string(n) + " c_coflux_fsum[1] c_coflux_fsum[2] c_coflux_fsum[3]",
      std::string("variable ") + kStepVariable + " equal step",
      std::string("fix ") + kSavedForceFix + " all property/atom " + kSavedForceFix +
          " vector yes no no 0 0 0",
      "timestep " + num(h),
      "thermo_style custom step atoms ke",
      "thermo 0",
  };
  return in;
}

std::vector<std::string> LiggghtsInput::head() const {
  std::vector<std::string> all;
  for (const auto* part : {&style, &atoms, &neighbours})
    all.insert(all.end(), part->begin(), part->end());
  return all;
}

std::vector<std::string> LiggghtsInput::head_from_restart(const std::string& restart_file) const {
  // Before the box: what a restart does not restore (the atom map, the decomposition).
  std::vector<std::string> all;
  for (const auto& c : style)
    if (c.rfind("atom_modify", 0) == 0 || c.rfind("processors", 0) == 0) all.push_back(c);
  all.push_back("read_restart " + restart_file);
  for (const auto& c : style)  // nor the pair's Newton setting and the ghosts' velocities
    if (c.rfind("newton", 0) == 0 || c.rfind("communicate", 0) == 0) all.push_back(c);
  all.insert(all.end(), neighbours.begin(), neighbours.end());
  return all;
}

void write_data_file(const std::string& path, const Particles& p, const Grid& grid) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write the LIGGGHTS data file " + path);
  f.precision(17);
  f << "LIGGGHTS data file of a coflux scene's initial beads\n\n"
    << p.size() << " atoms\n2 atom types\n\n";
  for (int a = 0; a < 3; ++a)
    f << grid.lo[a] << " " << grid.hi[a] << " " << char('x' + a) << "lo " << char('x' + a)
      << "hi\n";
  f << "\nAtoms\n\n";
  for (size_t i = 0; i < p.size(); ++i)
    f << i + 1 << " 1 " << p.diameter[i] << " " << p.mass[i] / p.volume[i] << " " << p.x[i] << " "
      << p.y[i] << " " << p.z[i] << "\n";
  f << "\nVelocities\n\n";
  for (size_t i = 0; i < p.size(); ++i)
    f << i + 1 << " " << p.vx[i] << " " << p.vy[i] << " " << p.vz[i] << " " << p.wx[i] << " "
      << p.wy[i] << " " << p.wz[i] << "\n";
  if (!f) throw std::runtime_error("could not write all of " + path);
}

}  // namespace coflux::liggghts
