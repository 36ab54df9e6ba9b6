// A side of another protocol version (docs/protocol.md, "Versions") is refused at the handshake,
// the message naming both versions, and the run ends with an error before any step.
#include <gtest/gtest.h>

#include "msgs/messages.hpp"
#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

TEST(ProtocolVersion, ASideOfAnotherVersionIsRefusedAtTheHandshake) {
  const auto r =
      run({source("launch/scenes/settling_sphere.toml"), "--dem-program", bin("old_protocol_node")},
          fresh_dir("protocol-old"));
  EXPECT_NE(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.summary.value("status", ""), "error") << r.summary.dump(2);
  const std::string want = "refusing to start: dem_node speaks protocol " +
                           std::to_string(msgs::kProtocolVersion - 1) + ", the coupler " +
                           std::to_string(msgs::kProtocolVersion);
  EXPECT_NE(r.summary.value("error", "").find(want), std::string::npos) << r.summary.dump(2);
  EXPECT_EQ(r.summary["steps"].get<int>(), 0);
}

}  // namespace
}  // namespace coflux::test
