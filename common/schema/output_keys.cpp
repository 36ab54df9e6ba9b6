// Keys of what a run reports and records.
#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_output_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys) {
  using K = Kind;
  sections.push_back({"output", false, "what a run reports"});
  sections.push_back({"checks", false,
                      "what the run's figures are held against: a reference each, and a "
                      "tolerance (docs/validation.md \"Checks\")"});
  keys.insert(
      keys.end(),
      {
          // A metric listed twice would be computed and recorded twice under one name.
          // The names are checked against what the two solvers can compute (their metric_names()).
          // Each check holds one figure of output.metrics against a reference the particle side
          // computes from the scene and the run (dem_node/solver/check_references.hpp).
          Key("checks.pressure_drop", K::String,
              "the reference for metrics.pressure_drop: \"buoyant_weight\" (of the beads, per "
              "area of the column or the domain) or \"ergun\" (at the bed's measured porosity "
              "and height; several sizes: at their Sauter mean diameter)")
              .one_of({"buoyant_weight", "ergun"}),
          Key("checks.pressure_drop_tolerance", K::Double,
              "largest relative error of the pressure-drop check that passes")
              .gt(0)
              .or_default("0.02"),
          Key("checks.dp_fluidized", K::String,
              "the reference for metrics.dp_fluidized (a sweep's fluidized pressure-drop level): "
              "\"buoyant_weight\", as for checks.pressure_drop")
              .one_of({"buoyant_weight"}),
          Key("checks.dp_fluidized_tolerance", K::Double,
              "largest relative error of the fluidized-level check that passes")
              .gt(0)
              .or_default("0.02"),
          Key("checks.drag_coefficient", K::String,
              "the reference for metrics.drag_coefficient (a fixed sphere's): "
              "\"standard_curve\" (Clift, Grace & Weber's, at metrics.reynolds)")
              .one_of({"standard_curve"}),
          Key("checks.drag_coefficient_tolerance", K::Double,
              "largest relative error of the drag-coefficient check that passes")
              .gt(0)
              .or_default("0.05"),
          Key("checks.bed_height", K::String,
              "the reference for metrics.bed_height: \"drag_balance\" (the height of the 1-D "
              "bed whose drag carries each bead's buoyant weight at the inlet velocity) or "
              "\"poured_packing\" (the beads at the porosity of a random packing poured into the "
              "scene's column, Dixon's correlation)")
              .one_of({"drag_balance", "poured_packing"}),
          Key("checks.bed_height_tolerance", K::Double,
              "largest relative error of the bed-height check that passes")
              .gt(0)
              .or_default("0.05"),
          Key("checks.bed_height_uniform", K::String,
              "the reference for metrics.bed_height_uniform (the height the bed's solid volume "
              "would have at its mean porosity): \"drag_balance\" or \"poured_packing\", as "
              "for checks.bed_height")
              .one_of({"drag_balance", "poured_packing"}),
          Key("checks.bed_height_uniform_tolerance", K::Double,
              "largest relative error of the uniform-bed-height check that passes")
              .gt(0)
              .or_default("0.03"),
          Key("checks.bed_core_porosity", K::String,
              "the reference for metrics.bed_core_porosity: \"random_packing\" (equal spheres "
              "packed at random lie between close packing, porosity 0.36, and loose packing, "
              "0.445: the middle of the two)")
              .one_of({"random_packing"}),
          Key("checks.bed_core_porosity_tolerance", K::Double,
              "largest relative error of the core-porosity check that passes (by default the "
              "half-width of the random packings' range)")
              .gt(0)
              .or_default("0.106"),
          Key("checks.terminal_velocity", K::String,
              "the reference for metrics.terminal_velocity: \"drag_law\" (one bead settling "
              "alone under the scene's drag law)")
              .one_of({"drag_law"}),
          Key("checks.terminal_velocity_tolerance", K::Double,
              "largest relative error of the terminal-velocity check that passes")
              .gt(0)
              .or_default("0.01"),
          Key("output.metrics", K::StringList, "figures of merit the run computes and reports")
              .or_default("[]")
              .no_repeats(),
          // Every step by default: only a run recorded at every step can be replayed (coflux
          // replay). Larger values thin the record for long runs; 0 writes no run.h5 at all.
          Key("output.record_every", K::Int,
              "coupling steps between two recorded steps in run.h5 (0: no record)")
              .ge(0)
              .or_default("1"),
          Key("output.snapshot_every", K::Int,
              "particle snapshots on the recorded steps that are multiples of this (0: none; "
              "default: output.record_every)")
              .ge(0),
          Key("output.vtk_every", K::Int,
              "coupling steps between two VTK files in RUN_DIR/vtk (fields .vtr, particles .vtp) "
              "listed in RUN_DIR/run.pvd for ParaView (0: none); a multiple of the recorded "
              "snapshots' cadence")
              .ge(0)
              .or_default("0"),
          // Each side writes its whole state (RUN_DIR/checkpoints/step_<K>/{fluid,dem,coupler}.h5)
          // before step K, K a multiple of this; `coflux run --resume RUN_DIR` continues from the
          // latest complete one.
          // Deflating every field costs far more time than deflating only the mostly-constant
          // ones, for a file not much smaller (bench-results/recording_costs.txt).
          Key("output.compression", K::String,
              "how recorded fields are stored: \"sparse\" (the fields that are mostly one value, "
              "porosity 1, zero forces, solid velocity and beta, one bead size, skip the 32 KiB "
              "pieces of a row that hold only it; HDF5 reads them back as that value), \"all\" "
              "(also deflate-compress every field: smallest file, ~8x the CPU), \"none\" (every "
              "row whole and raw)")
              .one_of({"sparse", "all", "none"})
              .or_default("\"sparse\""),
          Key("output.checkpoint_every", K::Int,
              "coupling steps between two checkpoints (0: no checkpoints)")
              .ge(0)
              .or_default("0"),
          Key("output.average_from", K::Double,
              "time from which steady figures (pressure drop, bed height) are averaged; default "
              "half of scene.duration; with a fluid.inlet_table each plateau's second half is "
              "averaged, and this moves the start of the final plateau's window")
              .ge(0)
              .in("s"),
          Key("output.progress_every", K::Int, "coupling steps between progress reports")
              .ge(1)
              .or_default("1"),
      });
}

}  // namespace coflux::scene::schema
