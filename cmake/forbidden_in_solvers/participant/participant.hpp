// Found instead of the real header when a solver library includes it (CMakeLists.txt,
// coflux_forbid_dds): a solver is built on no header of the bus (docs/architecture.md).
#error \
    "participant/participant.hpp is a header of the bus: a solver library may not include it (docs/architecture.md, The floors)"
