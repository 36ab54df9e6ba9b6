// Keys of the run as a whole: what it is, its grid, how the two sides are coupled, gravity.
#include "common/schema/key_builder.hpp"

namespace coflux::scene::schema {

void add_run_keys(std::vector<SectionSpec>& sections, std::vector<KeySpec>& keys) {
  using K = Kind;
  sections.insert(sections.end(),
                  {
                      {"scene", true, "what the run is and how long it lasts"},
                      {"domain", true, "the fluid grid: box corners and cells"},
                      {"coupling", true, "how and how often fluid and DEM exchange data"},
                      {"gravity", false, "body acceleration"},
                  });
  keys.insert(
      keys.end(),
      {
          Key("scene.name", K::String, "name of the scene, used in run records").mandatory(),
          Key("scene.duration", K::Double, "simulated time to run").gt(0).mandatory().in("s"),
          Key("scene.description", K::String, "free text about the scene"),

          Key("domain.lo", K::Vec3, "lower corner of the fluid domain").mandatory().in("m"),
          Key("domain.hi", K::Vec3, "upper corner of the fluid domain").mandatory().in("m"),
          Key("domain.cells", K::Int3, "number of fluid cells along x, y, z")
              .ge(1)
              .le(4096)
              .mandatory(),
          Key("domain.core_lo", K::Vec3,
              "stretched grid: lower corner of the core of uniform cells (resolved flows without "
              "particles; cells grow geometrically outside it)")
              .in("m"),
          Key("domain.core_hi", K::Vec3, "stretched grid: upper corner of the core").in("m"),
          Key("domain.core_cells", K::Int3,
              "stretched grid: cells along x, y, z inside the core (of domain.cells)")
              .ge(1)
              .le(4096),

          Key("coupling.scheme", K::String, "coupling scheme between fluid and DEM")
              .one_of({"explicit", "semi_implicit", "one_way"})
              .or_default(R"("explicit")"),
          Key("coupling.interval", K::Double, "simulated time between two data exchanges")
              .gt(0)
              .le(1)
              .mandatory()
              .in("s"),
          Key("coupling.ready_timeout", K::Double,
              "how long the coupler waits for the nodes to come up")
              .gt(0)
              .or_default("30.0")
              .in("s"),
          Key("coupling.step_deadline", K::Double, "longest wall time one coupling step may take")
              .gt(0)
              .or_default("60.0")
              .in("s"),
          Key("coupling.balance_tolerance", K::Double,
              "largest relative imbalance of the exchanged momentum, per interval and in all, "
              "before the run ends with an error (default 1e-10; 0.5 in semi_implicit, whose two "
              "drags are discretized apart: docs/protocol.md, \"The momentum audit\")")
              .gt(0)
              .le(1),

          Key("gravity.g", K::Vec3, "gravitational acceleration")
              .or_default("[0.0, 0.0, -9.81]")
              .in("m/s^2"),
      });
}

}  // namespace coflux::scene::schema
