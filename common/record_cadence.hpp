#pragma once
// Which steps run.h5 records: the exchanged fields every output.record_every steps (every step,
// so that a run can be replayed), the particle snapshots on those of them that are multiples of
// output.snapshot_every (by default the same): the snapshots are the record's largest stream and
// what ParaView and the plots look at, the fields what a replay needs.
#include <cstdint>
#include <string>

#include "common/scene.hpp"

namespace coflux {

struct RecordCadence {
  uint64_t fields = 0, snapshots = 0;

  static RecordCadence from_scene(const scene::Scene& s) {
    RecordCadence c;
    c.fields = uint64_t(s.get_int("output.record_every"));
    if (c.fields == 0) {  // no record: no snapshots either
      if (s.get_int("output.vtk_every") > 0)
        s.fail("output.vtk_every",
               "needs the record (output.record_every > 0): the VTK files are written from it");
      return c;
    }
    c.snapshots =
        s.has("output.snapshot_every") ? uint64_t(s.get_int("output.snapshot_every")) : c.fields;
    // The VTK files are written from the record's samples, on steps that have a snapshot.
    const auto vtk = uint64_t(s.get_int("output.vtk_every"));
    if (vtk > 0 && (c.snapshots == 0 || vtk % c.fields != 0 || vtk % c.snapshots != 0))
      s.fail("output.vtk_every",
             std::to_string(vtk) + " is not a multiple of output.record_every (" +
                 std::to_string(c.fields) + ") and of output.snapshot_every (" +
                 std::to_string(c.snapshots) +
                 "): the VTK files are written on the steps the record keeps with their particles");
    return c;
  }
  bool fields_at(uint64_t k) const { return fields > 0 && k % fields == 0; }
  // A snapshot is recorded with its step's fields: at the recorded steps that are multiples of
  // output.snapshot_every (with record_every 50 and snapshot_every 25, every 50th step).
  bool snapshot_at(uint64_t k) const { return fields_at(k) && snapshots > 0 && k % snapshots == 0; }
};

}  // namespace coflux
