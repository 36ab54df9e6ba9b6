#pragma once
// The layout of run.h5, the record of one run, shared by the writer (coupler/recorder.hpp) and
// the readers (coflux replay, the tests). S is the number of recorded steps (one row each, every
// output.record_every coupling steps), P the number of particle snapshots (every
// output.snapshot_every steps, on recorded steps: common/record_cadence.hpp), K the number of
// coupling steps done, C the grid's cells, N the particles; 3-vectors are the last dimension. The
// optional arrays are recorded only when the run's exchange carries them
// (common/exchanged_fields.hpp).
//
//   /                    attributes run_id, scheme, record_every, snapshot_every (u64), format
//                        ("coflux-run 1")
//   /scene               attributes canonical (resolved TOML), original (the text as read),
//                        source (file name), hash (u64, FNV-1a of canonical)
//   /grid                attributes lo [3], hi [3] (m), cells [3] (u64), hash (u64); on a stretched
//                        grid also x_faces, y_faces, z_faces [cells + 1] (m)
//   /grid/open_share     [C] f64, with a column (walls.cylinder_radius): the share of each cell
//                        the fluid and the beads may fill, 0 outside the column
//                        (common/column_cells.hpp)
//   /steps/step          [S] u64      coupling step k of each recorded row
//   /steps/time          [S]          t_k (s)
//   /fields/fluid/velocity           [S, C, 3]  interstitial u_f (m/s)
//   /fields/fluid/pressure_gradient  [S, C, 3]  (Pa/m); only when the particles read it
//   /fields/fluid/pressure           [S, C]     (Pa) at the cell centres, hydrostatic part
//                                               included, when the fluid gives it (its record
//                                               copy alone carries it); NaN in a row it did not
//   /fields/fluid/density, viscosity [S]
//   /fields/fluid/pressure_drop      [S]        (Pa) over the bed, as the fluid measures it for
//                                               its metrics; NaN when the scene asks for none
//   /fields/particles/porosity       [S, C]
//   /fields/particles/solid_velocity [S, C, 3]  (m/s); this and beta only in semi_implicit runs
//   /fields/particles/force_on_fluid [S, C, 3]  (N per cell)
//   /fields/particles/beta           [S, C]     (kg/s)
//   /fields/particles/force_on_particles [S, 3] (N), particle_count [S] u64, solid_volume [S] (m^3)
//   /particles/position  [P, N, 3] (m), velocity [P, N, 3] (m/s), diameter [P, N] (m), 32-bit
//                        floats (readers also take 64-bit ones and convert), count [P, 1] u64: N
//                        is the first snapshot's count plus insertion.count (the beads the
//                        scene adds while it runs); a row of fewer particles (removed at an
//                        outlet, not yet inserted) holds count particles first and NaN after; step
//                        [P] u64 and time [P] (s) of each snapshot (a record without them has a
//                        snapshot on every recorded row, P = S); id [P, N] u64 (the bead's index in
//                        the initial bed, an inserted bead's the next unused; 2^64 - 1 past
//                        count), spin [P, N, 3] (rad/s) and, from
//                        a side that gives it, fluid_force [P, N, 3] (N), in records of protocol 4
//   /xdmf/mesh/points    [(nx+1)(ny+1)(nz+1), 3] f64 (m), hexahedra [C, 8] u64 (VTK's corner
//                        order): the fields' mesh for run.xdmf (coupler/xdmf_writer.hpp)
//   /xdmf/steps/<s>/<field>  virtual datasets [C] or [C, 3], each reading row s of its /fields
//                        dataset, for readers that take whole datasets only (meshio)
//   /balance/step        [K] u64, time [K] (s), one row per coupling step, recorded or not:
//   /balance/impulse_particles, impulse_fluid, impulse_boundary, source_applied,
//            impulse_deferred,
//            cum_impulse_particles, cum_impulse_fluid [K, 3] (N s), rel_imbalance,
//            cum_rel_imbalance [K] (docs/protocol.md, "The momentum audit")
//
// A resumed run (coflux run --resume) cuts every dataset back to its length at the checkpoint and
// appends from there; the root attribute `resumed` gets a line per resume ("step K by run ID").
//
// Row k of /fields holds the fields exchanged at t_k. After each step is flushed, the root
// attribute `complete_rows` = [rows of /steps, rows of /balance] is written and flushed in turn:
// a reader of a killed run reads that many rows and no more. The datasets' own lengths may run
// ahead of their data, since HDF5 can write a grown extent before the chunk it grew into.
namespace coflux::record {

inline constexpr const char* kFormat = "coflux-run 1";

}  // namespace coflux::record
