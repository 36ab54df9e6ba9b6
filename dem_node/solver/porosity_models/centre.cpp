// `centre` porosity: the whole particle counts in the cell holding its centre,
//   eps_c = 1 - sum_{i: x_i in c} V_i / V_c.
// Exact for cells much larger than the particles; it jumps as a particle crosses a face.
#include "common/scene.hpp"
#include "dem_node/solver/porosity_model.hpp"

namespace coflux::dem {
namespace {

class CentrePorosity final : public PorosityModel {
 public:
  explicit CentrePorosity(const scene::Scene&) {}
  const char* name() const override { return "centre"; }
  void weights(const Particles& p, const Grid& g, CouplingWeights& w) const override {
    centre_weights(p, g, w);
  }
};

}  // namespace
}  // namespace coflux::dem

COFLUX_REGISTER(coflux::dem::PorosityModelRegistry, "centre", coflux::dem::CentrePorosity)
