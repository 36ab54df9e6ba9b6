// Keys of the particle side that no one style owns (dem_node: particles, integrator, the choice of
// effects, drag law and contacts). Names of styles are checked against their registries
// (dem_node/solver/scene_check.cpp), and a style's own keys are declared beside its code
// (common/scene_keys.hpp), so a new style needs no line here.
#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_dem_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys) {
  using K = Kind;
  sections.insert(
      sections.end(),
      {
          {"particles", false, "the particles' properties and initial state"},
          {"dem", false, "the DEM integrator and the forces it applies"},
          {"drag", false, "fluid-particle drag law"},
          {"viscous_damping", false,
           "the viscous-damping effect that settles beds (dem.effects = [..., "
           "\"viscous_damping\"])"},
          {"virtual_mass", false,
           "the virtual-mass effect (dem.effects = [..., \"virtual_mass\"])"},
          {"contacts", false, "particle-particle and particle-wall contact model"},
          {"walls", false, "walls the particles collide with (used by the contact model)"},
          {"insertion", false,
           "beads added while the run goes, in boxes, at a rate or all at once "
           "(dem_node/solver/insertion.hpp)"},
      });
  keys.insert(
      keys.end(),
      {
          Key("particles.diameter", K::Double,
              "particle diameter; with particles.diameters, the largest of them (the size the "
              "walls, the lattice pitch, the kernel's width and the neighbour cells are made for)")
              .gt(0)
              .le(1)
              .mandatory()
              .in("m"),
          Key("particles.diameters", K::DoubleList,
              "several sizes (a polydisperse bed, docs/polydisperse.md): each bead of a list, "
              "lattice or pour takes one of them, in the shares particles.fractions, in an order "
              "shuffled from particles.size_seed")
              .in("m"),
          Key("particles.fractions", K::DoubleList,
              "the share of each of particles.diameters, summing to 1 (by number, or by volume: "
              "particles.fractions_by; default equal numbers)"),
          Key("particles.fractions_by", K::String,
              "what particles.fractions count: beads (number) or their solid volume (volume)")
              .one_of({"number", "volume"})
              .or_default(R"("number")"),
          Key("particles.size_seed", K::Int,
              "seed of the order in which the sizes of particles.diameters are dealt to the beads")
              .ge(0)
              .or_default("1"),
          Key("particles.density", K::Double, "particle material density")
              .gt(0)
              .mandatory()
              .in("kg/m^3"),
          Key("particles.shape", K::String,
              "sphere (3-D), or disc: the 2-D DEM's particle, whose centre stays in the domain's "
              "mid-plane across particles.plane_normal and which spins about that normal only; "
              "mass, volume and drag are the bead's (dem_node/solver/plane_of_motion.hpp)")
              .one_of({"sphere", "disc"})
              .or_default(R"("sphere")"),
          Key("particles.plane_normal", K::String,
              "disc: the axis across the plane the discs move in (the domain is one cell across "
              "it)")
              .one_of({"x", "y", "z"})
              .or_default(R"("y")"),
          Key("particles.init", K::String,
              "how the particles start (dem_node/solver/initial_state.hpp)")
              .one_of({"list", "lattice", "pour", "file", "none"})
              .or_default(R"("list")"),
          Key("particles.positions", K::Vec3List, "list: initial particle centres").in("m"),
          Key("particles.lattice_lo", K::Vec3, "lattice: lower corner of the box to fill").in("m"),
          Key("particles.lattice_hi", K::Vec3, "lattice: upper corner of the box to fill").in("m"),
          Key("particles.lattice_spacing", K::Double,
              "lattice: pitch, the distance between nearest neighbours (default 1.05 diameters)")
              .gt(0)
              .in("m"),
          Key("particles.lattice_kind", K::String,
              "lattice: cubic (solid fraction 0.524 at touching) or fcc (face-centred cubic, "
              "0.740 at touching; at the default pitch of 1.05 d it holds a bed of porosity 0.360, "
              "that of the densest random packings)")
              .one_of({"cubic", "fcc"})
              .or_default(R"("cubic")"),
          Key("particles.pour_lo", K::Vec3,
              "pour: lower corner of the box the beads are dropped in (default domain.lo)")
              .in("m"),
          Key("particles.pour_hi", K::Vec3,
              "pour: upper corner of the box the beads are dropped in (default domain.hi)")
              .in("m"),
          Key("particles.pour_seed", K::Int, "pour: seed of the random positions")
              .ge(0)
              .or_default("1"),
          Key("particles.count", K::Int,
              "lattice: number of particles, lowest sites first; pour: number of beads")
              .ge(1)
              .le(100000000),
          Key("particles.file", K::String,
              "file: CSV of x,y,z[,d] or x,y,z,vx,vy,vz[,d] per particle (d: its diameter, within "
              "the "
              "scene's sizes), an .h5 bed (particles.save_file) or a "
              "dem_node checkpoint (RUN/checkpoints/step_K/dem.h5: that run's bed at t_K), "
              "relative to the scene"),
          Key("particles.save_file", K::String,
              "HDF5 file (.h5, relative to the scene) dem_node writes the particles to at the end "
              "of the run, for particles.init = \"file\""),
          Key("particles.velocities", K::Vec3List,
              "initial particle velocities, one per position (at rest if absent)")
              .in("m/s"),

          Key("insertion.region_lo", K::Vec3List,
              "lower corners of the boxes beads are added in, one per region")
              .in("m")
              .mandatory(),
          Key("insertion.region_hi", K::Vec3List,
              "upper corners of the boxes, one per region of insertion.region_lo")
              .in("m")
              .mandatory(),
          Key("insertion.count", K::Int,
              "beads added in all, dealt to the regions by their volumes (0 adds none)")
              .ge(0)
              .le(100000000)
              .mandatory(),
          Key("insertion.rate", K::Double,
              "beads added per second from insertion.start on (absent: all at insertion.start)")
              .gt(0)
              .in("1/s"),
          Key("insertion.start", K::Double, "when the first beads are added")
              .ge(0)
              .or_default("0.0")
              .in("s"),
          Key("insertion.velocity", K::Vec3, "velocity of each added bead")
              .or_default("[0.0, 0.0, 0.0]")
              .in("m/s"),
          Key("insertion.seed", K::Int, "seed of the added beads' positions, sizes and regions")
              .ge(0)
              .or_default("1"),
          Key("insertion.diameters", K::DoubleList,
              "the sizes added, each one of the scene's (default the scene's sizes and shares)")
              .in("m"),
          Key("insertion.fractions", K::DoubleList,
              "the share of each of insertion.diameters, summing to 1 (default equal numbers)"),
          Key("insertion.fractions_by", K::String,
              "what insertion.fractions count: beads (number) or their solid volume (volume)")
              .one_of({"number", "volume"})
              .or_default(R"("number")"),

          Key("dem.fixed", K::Bool,
              "hold every particle where it starts: the fluid forces are computed and exchanged, "
              "nothing moves (a packed bed held by its support)")
              .or_default("false"),
          // The launcher starts the particle side this names (docs/liggghts.md).
          Key("dem.engine", K::String,
              "the DEM code that moves the particles: coflux (dem_node) or liggghts "
              "(liggghts_node)")
              .one_of({"coflux", "liggghts"})
              .or_default(R"("coflux")"),
          Key("dem.substeps", K::Int, "DEM steps per coupling interval")
              .ge(1)
              .le(100000)
              .or_default("10"),
          Key("dem.drag_update", K::String,
              "when the DEM evaluates the forces that depend on a bead's own velocity (drag, "
              "lift): once an interval at v(t_k), the force the fluid takes (interval), or every "
              "substep at the bead's velocity then, with the interval's fluid, the difference's "
              "reaction reaching the fluid with the next exchange (substep)")
              .one_of({"interval", "substep"})
              .or_default(R"("interval")"),
          Key("dem.effects", K::StringList,
              "forces the DEM applies to the particles (names of DEM effects)")
              .or_default(R"(["gravity", "pressure_gradient", "drag"])")
              .no_repeats(),

          // The porosity model names are checked against their registry
          // (dem_node/solver/scene_check.cpp).
          // The kernel by default: smooth in the beads' positions, so a bed's pressure drop is
          // steady; divided and centre jump as a bead crosses a face (docs/validation.md).
          Key("dem.porosity_model", K::String,
              "how particle volume is spread over the cells (name of a porosity model)")
              .or_default(R"("kernel")"),
          Key("dem.min_porosity", K::Double,
              "lowest void fraction passed to the fluid and the drag (each clamp is counted)")
              .gt(0)
              .le(0.99)
              .or_default("0.1"),

          Key("drag.law", K::String, "drag correlation (name of a drag law)")
              .or_default(R"("paper")"),

          // The model names are checked against the contact-model registry
          // (dem_node/solver/scene_check.cpp).
          Key("contacts.model", K::String, "contact model (name of a contact model, or none)")
              .or_default(R"("none")"),
          Key("contacts.restitution", K::Double,
              "normal coefficient of restitution, particle-particle")
              .ge(0)
              .le(1)
              .or_default("0.9"),
          Key("contacts.friction", K::Double, "Coulomb friction coefficient, particle-particle")
              .ge(0)
              .le(10)
              .or_default("0.3"),
          Key("contacts.wall_restitution", K::Double,
              "normal coefficient of restitution, particle-wall")
              .ge(0)
              .le(1)
              .or_default("0.9"),
          Key("contacts.wall_friction", K::Double, "Coulomb friction coefficient, particle-wall")
              .ge(0)
              .le(10)
              .or_default("0.3"),
          // The constant directional torque model (Ai et al. 2011, model A): a torque
          // mu_r r_eff F_n against the pair's relative rolling (dem_node/solver/contacts.cpp);
          // under nscd the same bound on an angular impulse (dem_node/solver/nscd.hpp).
          Key("contacts.rolling_friction", K::Double,
              "rolling friction coefficient mu_r, particle-particle (0: none)")
              .ge(0)
              .le(1)
              .or_default("0.0"),
          Key("contacts.wall_rolling_friction", K::Double,
              "rolling friction coefficient mu_r, particle-wall (0: none)")
              .ge(0)
              .le(1)
              .or_default("0.0"),
          Key("contacts.max_impact_speed", K::Double,
              "highest impact speed the DEM step must resolve (the Hertz contact time shrinks with "
              "it)")
              .gt(0)
              .or_default("1.0")
              .in("m/s"),
          Key("contacts.neighbour_skin", K::Double,
              "Verlet-list skin: pairs closer than this are listed")
              .gt(0)
              .or_default("2.0e-4")
              .in("m"),

          Key("walls.planes", K::StringList,
              "faces of the domain that are walls (z_hi closes the top)")
              .one_of({"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"})
              .or_default("[]")
              .no_repeats(),
          Key("walls.cylinder_axis", K::DoubleList,
              "[x, y] of the vertical axis of a cylindrical column")
              .in("m"),
          Key("walls.cylinder_radius", K::Double, "inner radius of the cylindrical column")
              .gt(0)
              .in("m"),
      });
}

}  // namespace coflux::scene::schema
