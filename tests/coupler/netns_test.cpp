// Three hosts in one machine: the coupler, fluid_node and the particle side (dem_node, or
// liggghts_node on two MPI ranks) each in a network namespace of
// its own, joined by veth pairs to a bridge in a fourth namespace, with addresses 10.200.0.1-3
// that exist only inside those namespaces. Each process gets a DDS configuration naming its own
// interface and the other two addresses as peers, and the run's DDS Security credentials
// (`coflux credentials`, docs/security.md): the run must give the same result, bit for bit, as the
// single-host run over loopback. The namespaces are removed afterwards; where the machine
// refuses to make them (no root, no CAP_NET_ADMIN), the test is skipped and says why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <random>

#include "tests/run_helpers.hpp"

namespace coflux::test {
namespace {

int sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

// runtime::ChildProcess execs without a PATH search.
std::string ip_path() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (std::filesystem::exists(p)) return p;
  return {};
}

// Makes the namespaces and removes them in its destructor, whatever happened in between.
struct Namespaces {
  std::string prefix = "cfx" + std::to_string(::getpid() % 100000);
  std::vector<std::string> made;
  std::string error;

  std::string ns(char role) const { return prefix + role; }
  bool run(const std::string& cmd) {
    if (sh(cmd) != 0) {
      error = "'" + cmd + "' failed";
      return false;
    }
    return true;
  }
  bool add(const std::string& name) {
    if (!run("ip netns add " + name)) return false;
    made.push_back(name);
    return run("ip -n " + name + " link set lo up");
  }
  bool build() {
    const std::string br = ns('b');
    if (!add(br) || !run("ip -n " + br + " link add br0 type bridge") ||
        !run("ip -n " + br + " link set br0 up"))
      return false;
    int octet = 1;
    for (char role : {'c', 'f', 'd'}) {
      const std::string n = ns(role), host = std::string("e") + role,
                        peer = std::string("n") + role;
      if (!add(n) || !run("ip -n " + br + " link add " + host + " type veth peer name " + peer) ||
          !run("ip -n " + br + " link set " + peer + " netns " + n) ||
          !run("ip -n " + br + " link set " + host + " master br0 up") ||
          !run("ip -n " + n + " addr add 10.200.0." + std::to_string(octet++) + "/24 dev " +
               peer) ||
          !run("ip -n " + n + " link set " + peer + " up"))
        return false;
    }
    return true;
  }
  ~Namespaces() {
    for (auto it = made.rbegin(); it != made.rend(); ++it) sh("ip netns del " + *it);
  }
};

std::string dds_config(const std::string& dir, char role, const std::string& iface,
                       const std::vector<int>& peers) {
  const std::string path = dir + "/cyclonedds-" + role + ".xml";
  std::ofstream f(path);
  f << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><General><Interfaces>"
    << "<NetworkInterface name=\"" << iface << "\" multicast=\"false\"/></Interfaces>"
    << "<AllowMulticast>false</AllowMulticast><MaxMessageSize>65500B</MaxMessageSize>"
    << "<FragmentSize>65000B</FragmentSize></General><Discovery><ParticipantIndex>auto</"
       "ParticipantIndex>"
    << "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers>";
  for (int p : peers) f << "<Peer address=\"10.200.0." << p << "\"/>";
  f << "</Peers></Discovery></Domain></CycloneDDS>\n";
  return path;
}

// The particle side of a three-host run: its program, the launcher's arguments that choose it for
// the single-host reference, and how it is started in its namespace.
struct ParticleSide {
  const char* name;
  std::vector<std::string> run_args;  // for `coflux run`
  std::vector<std::string> scene_sets;
  bool mpi = false;  // under mpirun -np 2, as `coflux run --dem-ranks 2` starts it
};

void PrintTo(const ParticleSide& p, std::ostream* os) { *os << p.name; }

class NetworkNamespaces : public ::testing::TestWithParam<ParticleSide> {};

TEST_P(NetworkNamespaces, ThreeHostRunEqualsTheSingleHostRun) {
  if (::geteuid() != 0) GTEST_SKIP() << "network namespaces need root (ip netns add)";
  if (ip_path().empty() || sh("ip -V") != 0) GTEST_SKIP() << "the ip command (iproute2) is missing";
  Namespaces spaces;
  if (!spaces.build()) GTEST_SKIP() << "this machine refuses the namespaces: " << spaces.error;
  const ParticleSide side = GetParam();

  std::vector<std::string> scene_args{"--scene", source("launch/scenes/settling_sphere.toml"),
                                      "--set", "scene.duration=0.5"};
  for (const auto& set : side.scene_sets) scene_args.insert(scene_args.end(), {"--set", set});
  const std::string local = fresh_dir(std::string("netns-local-") + side.name);
  std::vector<std::string> local_args{source("launch/scenes/settling_sphere.toml"), "--set",
                                      "scene.duration=0.5"};
  local_args.insert(local_args.end(), side.run_args.begin(), side.run_args.end());
  const auto reference = run(local_args, local);
  ASSERT_EQ(reference.exit_code, 0) << reference.output;

  const std::string out = fresh_dir(std::string("netns-") + side.name);
  const std::string run_id =
      "netns-" + std::to_string(::getpid()) + "-" + std::to_string(std::random_device{}());
  // The run's credentials, as a user starting the nodes on several hosts makes them
  // (docs/security.md): every process then holds the run's identity and the bus is secured.
  runtime::SpawnOptions quiet;
  quiet.stdout_file = out + "/credentials.out";
  runtime::ChildProcess credentials(
      {bin("coflux"), "credentials", out + "/security", "--run-id", run_id}, quiet);
  const auto made = credentials.wait_for(std::chrono::seconds(30));
  ASSERT_TRUE(made && *made == 0) << read_file(quiet.stdout_file);
  auto start = [&](char role, const std::string& prog, int self, std::vector<std::string> extra,
                   std::vector<std::string> wrapper = {}) {
    std::vector<int> peers;
    for (int p : {1, 2, 3})
      if (p != self) peers.push_back(p);
    runtime::SpawnOptions o;
    o.env["CYCLONEDDS_URI"] = "file://" + dds_config(out, role, std::string("n") + role, peers) +
                              ",file://" + out + "/security/security.xml";
    o.stdout_file = out + "/" + prog + ".log";
    o.stderr_file = "=stdout";
    std::vector<std::string> argv{ip_path(), "netns", "exec", spaces.ns(role)};
    argv.insert(argv.end(), wrapper.begin(), wrapper.end());
    argv.insert(argv.end(), {bin(prog), "--run-id", run_id});
    argv.insert(argv.end(), scene_args.begin(), scene_args.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<runtime::ChildProcess>(argv, o);
  };
  auto coupler = start('c', "coupler", 1, {"--out", out});
  auto fluid = start('f', "fluid_node", 2, {});
  // The LIGGGHTS side's two ranks share their namespace's host: shared memory between them, its
  // loopback for mpirun's daemons; only rank 0 speaks DDS, over the namespace's own interface.
  std::vector<std::string> mpirun;
  if (side.mpi)
    mpirun = {"/usr/bin/mpirun",
              "-np",
              "2",
              "--bind-to",
              "none",
              "--oversubscribe",
              "--mca",
              "btl",
              "self,vader",
              "--mca",
              "oob_tcp_if_include",
              "lo",
              "--allow-run-as-root"};
  const std::string program = side.mpi ? "liggghts_node" : "dem_node";
  auto dem = start('d', program, 3,
                   side.mpi ? std::vector<std::string>{"--liggghts-log", out + "/liggghts.log"}
                            : std::vector<std::string>{},
                   mpirun);
  const auto cc = coupler->wait_for(std::chrono::seconds(60));
  const auto fc = fluid->wait_for(std::chrono::seconds(10)),
             dc = dem->wait_for(std::chrono::seconds(10));
  ASSERT_TRUE(cc && fc && dc) << "a process did not end";
  EXPECT_EQ(*cc, 0) << read_file(out + "/coupler.log");
  EXPECT_EQ(*fc, 0) << read_file(out + "/fluid_node.log");
  EXPECT_EQ(*dc, 0) << read_file(out + "/" + program + ".log");
  for (const std::string& log : {std::string("coupler"), std::string("fluid_node"), program})
    EXPECT_EQ(read_file(out + "/" + log + ".log").find("UNSECURED"), std::string::npos) << log;
  const auto result = read_json(out + "/coupler.json");
  ASSERT_EQ(result.value("status", ""), "ok") << result.dump(2);
  // Deterministic solvers, the same samples over another wire: the same bits.
  EXPECT_EQ(result["metrics"]["terminal_velocity"].get<double>(),
            reference.summary["metrics"]["terminal_velocity"].get<double>());
  EXPECT_EQ(result["balance"]["cum_impulse_particles"],
            reference.summary["balance"]["cum_impulse_particles"]);
  EXPECT_EQ(result["steps"], 500);
  EXPECT_EQ(result["engine"]["dem"]["name"], reference.summary["engine"]["dem"]["name"]);
}

INSTANTIATE_TEST_SUITE_P(Sides, NetworkNamespaces,
                         ::testing::Values(ParticleSide{"dem_node", {}, {}, false},
                                           ParticleSide{"liggghts_node_2_ranks",
                                                        {"--set", "dem.engine=\"liggghts\"",
                                                         "--dem-ranks", "2"},
                                                        {"dem.engine=\"liggghts\""},
                                                        true}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace coflux::test
