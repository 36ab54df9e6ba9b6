#pragma once
// `coflux eval` (dem_eval): the formulas a person draws beside a run, evaluated by the code the
// run itself used, so no second copy of a drag law, of the plateaus or of the v_mf fit exists
// elsewhere (the plots ask here). A request names the run's scene and what to evaluate:
//   {"scene": "<TOML text>",
//    "drag":              {"porosity": [..], "slip": [..]}   -> [N, ..]  the scene's drag law on a
//                                                               bead at rest (interstitial slip)
//    "bed_porosity":      {"velocity": [..]}                 -> [eps or null, ..]  1-D bed balance
//    "terminal_velocity": {}                                 -> m/s or null
//    "richardson_zaki":   {}                                 -> {"v_t", "n", "v_i"}
//    "ergun":             {"porosity": e, "velocity": [..]}  -> [Pa/m, ..]
//    "plateaus":          {}                                 -> [{"begin", "end", "velocity",
//                                                                "rising"}, ..]
//    "min_fluidization":  {"velocity": [..], "pressure_drop": [..]}
//                                         -> {"v_mf", "dp_fluidized", "slope", "packed_points"}
//                                            or null}
//    "min_fluidization_velocity": {"porosity": [..]}   -> {"law", "ergun", "kozeny_carman"}: each
//                                         [m/s, ..], the U at which a packed bed of that porosity
//                                         carries its buoyant weight (the law's: its 1-D balance)
// and the answer holds one entry per question asked, plus "drag_law", the law's name. All SI.
#include <nlohmann/json.hpp>

namespace coflux::dem {

// Throws std::invalid_argument naming what is missing or malformed, and scene errors as the
// loader words them.
nlohmann::json evaluate_formulas(const nlohmann::json& request);

}  // namespace coflux::dem
