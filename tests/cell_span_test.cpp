// ParticleFields crosses the bus as the span of cells that hold particles (msgs/cell_span.hpp):
// what arrives must be what was sent, bit for bit, however much of the grid is empty; a value
// that is not exactly "no particle" keeps its cell in the span; a span that does not fit its
// grid is refused with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "msgs/validate.hpp"
#include "msgs/wire_traits.hpp"

namespace coflux::msgs {
namespace {

constexpr uint32_t kCells = 1000;
const Expected kExpect{"run-a", 3, 0x42, kCells, {}, {}};

// A bed in the bottom of a column: particles in cells [120, 380), water above and below.
ParticleFields bed(bool implicit_drag) {
  ParticleFields m;
  m.header = {"run-a", 3, 6e-4, 0x42, 7};
  m.cells = kCells;
  m.porosity.assign(kCells, 1.0);
  m.force_on_fluid.assign(3 * kCells, 0.0);
  if (implicit_drag) m.solid_velocity.assign(3 * kCells, 0.0), m.beta.assign(kCells, 0.0);
  for (uint32_t c = 120; c < 380; ++c) {
    m.porosity[c] = 0.4 + 1e-4 * c;
    for (int a = 0; a < 3; ++a) m.force_on_fluid[3 * c + a] = -1e-5 * (c + a);
    if (implicit_drag) m.beta[c] = 1e4 + c, m.solid_velocity[3 * c + 2] = 1e-3 * c;
  }
  m.force_on_particles = {1, 2, 3};
  m.particle_count = 500;
  m.solid_volume = 2e-6;
  return m;
}

struct OverTheWire {
  coflux_wire_ParticleFields wire{};
  ParticleFields received;
  explicit OverTheWire(const ParticleFields& sent) {
    WireTraits<ParticleFields>::to_wire(sent, wire);
    WireTraits<ParticleFields>::from_wire(wire, received);
  }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(CellSpan, ABedCrossesAsItsOccupiedCellsAndArrivesBitForBit) {
  for (bool implicit_drag : {false, true}) {
    const ParticleFields sent = bed(implicit_drag);
    const OverTheWire x(sent);
    EXPECT_EQ(x.wire.first_cell, 120u);
    EXPECT_EQ(x.wire.span_cells, 260u);
    EXPECT_EQ(x.wire.porosity._length, 260u);
    EXPECT_EQ(x.wire.force_on_fluid._length, 780u);
    EXPECT_EQ(x.wire.beta._length, implicit_drag ? 260u : 0u);
    EXPECT_EQ(x.received.malformed, "");
    EXPECT_TRUE(same_bits(x.received.porosity, sent.porosity));
    EXPECT_TRUE(same_bits(x.received.force_on_fluid, sent.force_on_fluid));
    EXPECT_TRUE(same_bits(x.received.solid_velocity, sent.solid_velocity));
    EXPECT_TRUE(same_bits(x.received.beta, sent.beta));
    EXPECT_EQ(x.received.particle_count, 500u);
    EXPECT_EQ(check(x.received, {"run-a", 3, 0x42, kCells, {.implicit_drag = implicit_drag}, {}}),
              "");
  }
}

TEST(CellSpan, AnythingButExactlyNoParticleKeepsItsCell) {
  ParticleFields sent = bed(false);
  sent.force_on_fluid[3 * 900 + 1] = -0.0;  // equal to 0.0, but not its bits
  EXPECT_EQ(OverTheWire(sent).wire.span_cells, 901u - 120u);
  EXPECT_TRUE(same_bits(OverTheWire(sent).received.force_on_fluid, sent.force_on_fluid));

  sent = bed(false);
  sent.porosity[kCells - 1] = std::numeric_limits<double>::quiet_NaN();
  const OverTheWire x(sent);
  EXPECT_EQ(x.wire.first_cell + x.wire.span_cells, kCells);
  EXPECT_NE(check(x.received, kExpect).find("porosity[999]"), std::string::npos)
      << check(x.received, kExpect);
}

TEST(CellSpan, AnEmptyGridSendsOneCellAndLeftOutArraysStayLeftOut) {
  ParticleFields sent = bed(false);
  std::fill(sent.porosity.begin(), sent.porosity.end(), 1.0);
  std::fill(sent.force_on_fluid.begin(), sent.force_on_fluid.end(), 0.0);
  const OverTheWire x(sent);
  EXPECT_EQ(x.wire.span_cells, 1u);
  EXPECT_TRUE(same_bits(x.received.porosity, sent.porosity));
  EXPECT_TRUE(x.received.beta.empty());
  EXPECT_TRUE(x.received.solid_velocity.empty());
}

TEST(CellSpan, ASpanThatDoesNotFitItsGridOrItsArraysIsRefusedWithAReason) {
  OverTheWire x(bed(false));
  x.wire.first_cell = 900;  // 900 + 260 > 1000
  WireTraits<ParticleFields>::from_wire(x.wire, x.received);
  EXPECT_NE(check(x.received, kExpect).find("cell span [900, 1160) is not inside the 1000 cells"),
            std::string::npos)
      << check(x.received, kExpect);

  x = OverTheWire(bed(false));
  x.wire.force_on_fluid._length = 779;
  WireTraits<ParticleFields>::from_wire(x.wire, x.received);
  EXPECT_NE(check(x.received, kExpect).find("force_on_fluid: 779 values for a span of 260 cells"),
            std::string::npos)
      << check(x.received, kExpect);

  // A whole-grid array of the wrong length goes as it is, and is refused as before.
  ParticleFields sent = bed(false);
  sent.porosity.resize(3);
  EXPECT_EQ(check(OverTheWire(sent).received, kExpect), "porosity has 3 values, expected 1000");
}

FluidFields column_flow() {
  FluidFields m;
  m.header = {"run-a", 3, 6e-4, 0x42, 7};
  m.cells = kCells;
  m.density = 1000;
  m.viscosity = 1e-3;
  m.velocity.resize(3 * kCells);
  for (uint32_t i = 0; i < 3 * kCells; ++i) m.velocity[i] = 1e-3 * std::sin(0.01 * i);
  return m;
}

TEST(CellSpan, FluidFieldsCarryOnlyTheCellsTheDemAskedForAndNoneItDidNot) {
  FluidFields sent = column_flow();
  sent.sent = {120, 260};
  coflux_wire_FluidFields wire{};
  WireTraits<FluidFields>::to_wire(sent, wire);
  EXPECT_EQ(wire.velocity._length, 780u);
  FluidFields got;
  WireTraits<FluidFields>::from_wire(wire, got);
  ASSERT_EQ(got.velocity.size(), 3u * kCells);
  EXPECT_EQ(std::memcmp(got.velocity.data() + 360, sent.velocity.data() + 360, 780 * 8), 0);
  EXPECT_TRUE(std::isnan(got.velocity[359]) && std::isnan(got.velocity[1140]));
  Expected e{"run-a", 3, 0x42, kCells, {.pressure_gradient = false}, {130, 200}};
  EXPECT_EQ(check(got, e), "");
  e.needed = {100, 200};  // more than it carries
  EXPECT_EQ(check(got, e), "carries cells [120, 380), the particles need cells [100, 300)");
  e.needed = {};  // every cell (the coupler's record, or a DEM that asked for none)
  EXPECT_EQ(check(got, e), "carries cells [120, 380), the particles need every cell");

  sent.sent = {};  // the record copy: every cell
  WireTraits<FluidFields>::to_wire(sent, wire);
  WireTraits<FluidFields>::from_wire(wire, got);
  EXPECT_TRUE(got.sent.all());
  EXPECT_EQ(got.velocity, sent.velocity);
  EXPECT_EQ(check(got, e), "");
}

}  // namespace
}  // namespace coflux::msgs
