// Every received sample is checked before use: run id, step, grid hash, array lengths, finite
// values. Each kind of bad sample is refused with its own reason; a good one passes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "msgs/validate.hpp"

namespace coflux::msgs {
namespace {

const Expected kExpect{"run-a", 7, 0xabcdef, 4, {}, {}};

ParticleFields good_particles() {
  ParticleFields m;
  m.header = {"run-a", 7, 0.007, 0xabcdef, 1};
  m.cells = 4;
  m.porosity.assign(4, 0.9);
  m.solid_velocity.assign(12, 0.0);
  m.force_on_fluid.assign(12, 1e-6);
  m.beta.assign(4, 10.0);
  m.solid_volume = 1e-8;
  return m;
}

FluidFields good_fluid() {
  FluidFields m;
  m.header = {"run-a", 7, 0.007, 0xabcdef, 1};
  m.cells = 4;
  m.density = 1000;
  m.viscosity = 1e-3;
  m.velocity.assign(12, 0.01);
  m.pressure_gradient.assign(12, -9810);
  return m;
}

// A sample of another protocol version (docs/protocol.md, "Versions") is refused with both.
TEST(SampleValidation, AnotherProtocolVersionIsRefusedNamingBoth) {
  auto p = good_particles();
  p.header.protocol_version = kProtocolVersion - 1;
  EXPECT_EQ(check(p, kExpect), "protocol version " + std::to_string(kProtocolVersion - 1) +
                                   " (this side speaks " + std::to_string(kProtocolVersion) + ")");
  auto f = good_fluid();
  f.header.protocol_version = kProtocolVersion + 1;
  EXPECT_NE(check(f, kExpect).find("protocol version " + std::to_string(kProtocolVersion + 1)),
            std::string::npos);
  StepCommand c;
  c.header = {"run-a", 7, 0.007, 0xabcdef, 1, kProtocolVersion + 1};
  c.dt = 1e-3;
  EXPECT_NE(check(c, kExpect).find("protocol version"), std::string::npos);
}

TEST(SampleValidation, GoodSamplesPass) {
  EXPECT_EQ(check(good_particles(), kExpect), "");
  EXPECT_EQ(check(good_fluid(), kExpect), "");
}

// A scene whose exchange leaves the optional arrays out (common/exchanged_fields.hpp) expects them
// empty: a sample that carries them anyway, or one that lacks them where the scene needs them, is
// refused, so both sides agree on what crosses the bus.
TEST(SampleValidation, OptionalArraysAreEmptyExactlyWhenTheSceneLeavesThemOut) {
  Expected lean = kExpect;
  lean.fields = {false, false};
  auto p = good_particles();
  auto f = good_fluid();
  EXPECT_NE(check(p, lean).find("solid_velocity has 12 values, expected none"), std::string::npos);
  EXPECT_NE(check(f, lean).find("pressure_gradient has 12 values, expected none"),
            std::string::npos);
  p.solid_velocity.clear();
  p.beta.clear();
  f.pressure_gradient.clear();
  EXPECT_EQ(check(p, lean), "");
  EXPECT_EQ(check(f, lean), "");
  EXPECT_NE(check(p, kExpect).find("solid_velocity has 0 values, expected 12"), std::string::npos);
  EXPECT_NE(check(f, kExpect).find("pressure_gradient has 0 values, expected 12"),
            std::string::npos);
  p.beta.assign(4, 10.0);  // one of the pair carried, the other not
  EXPECT_NE(check(p, lean).find("beta has 4 values, expected none"), std::string::npos);
  lean.fields.implicit_drag = true;
  EXPECT_NE(check(p, lean).find("solid_velocity has 0 values, expected 12"), std::string::npos);
}

TEST(SampleValidation, EachDefectIsRefusedWithItsReason) {
  auto p = good_particles();
  p.header.run_id = "run-b";
  EXPECT_NE(check(p, kExpect).find("foreign run id"), std::string::npos);

  p = good_particles();
  p.header.step = 6;
  EXPECT_NE(check(p, kExpect).find("stale step"), std::string::npos);

  p = good_particles();
  p.header.grid_hash = 1;
  EXPECT_NE(check(p, kExpect).find("grid hash"), std::string::npos);

  p = good_particles();
  p.force_on_fluid.resize(11);
  EXPECT_NE(check(p, kExpect).find("force_on_fluid has 11 values, expected 12"), std::string::npos);

  p = good_particles();
  p.beta[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(check(p, kExpect).find("beta[2] is not finite"), std::string::npos);

  p = good_particles();
  p.porosity[1] = 1.5;
  EXPECT_NE(check(p, kExpect).find("outside [0, 1]"), std::string::npos);

  auto f = good_fluid();
  f.velocity[5] = std::numeric_limits<double>::infinity();
  EXPECT_NE(check(f, kExpect).find("velocity[5] is not finite"), std::string::npos);

  f = good_fluid();
  f.cells = 5;
  EXPECT_NE(check(f, kExpect).find("cells = 5"), std::string::npos);

  f = good_fluid();
  f.viscosity = -1;
  EXPECT_NE(check(f, kExpect).find("viscosity"), std::string::npos);

  // The bed's pressure drop may be NaN (not measured), never infinite.
  f = good_fluid();
  f.pressure_drop = 850.0;
  EXPECT_EQ(check(f, kExpect), "");
  f.pressure_drop = -std::numeric_limits<double>::infinity();
  EXPECT_NE(check(f, kExpect).find("pressure_drop is infinite"), std::string::npos);
}

}  // namespace
}  // namespace coflux::msgs
