#pragma once
// A style declares the scene keys it reads beside its code, in the manner of LAMMPS's style
// macros:
//   COFLUX_SCENE_KEYS(Key("drag.mn", Kind::Double, "...").gt(0).or_default("3.0"))
// in the style's .cpp, with the chainable Key of common/schema/key_builder.hpp. The build collects
// every such block under fluid_node/solver/ and dem_node/solver/ into the one schema every process
// reads (cmake/collect_scene_keys.py, common/CMakeLists.txt), so the coupler and the launcher know
// a style's keys without linking it. In the style's own compile the block is nothing; the schema's
// compile checks it.
#define COFLUX_SCENE_KEYS(...)
