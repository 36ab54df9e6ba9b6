// Keys of what a run reports and records.
#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_output_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys) {
  using K = Kind;
  sections.push_back({"output", false, "what a run reports"});
  keys.insert(
      keys.end(),
      {
          // A metric listed twice would be computed and recorded twice under one name.
          // The names are checked against what the two solvers can compute (their metric_names()).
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
