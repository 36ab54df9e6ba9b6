#include "launch/run_credentials.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "runtime/child_process.hpp"

namespace coflux::launch {
namespace fs = std::filesystem;

namespace {

std::string openssl_path() {
  if (auto p = runtime::program_in_path("openssl"); !p.empty()) return p;
  throw std::runtime_error(
      "the run's DDS credentials need the openssl command (Debian openssl; launch/setup.sh), or "
      "run with --insecure");
}

void openssl(const std::string& dir, const std::string& step, std::vector<std::string> args) {
  static const std::string program = openssl_path();
  args.insert(args.begin(), program);
  runtime::SpawnOptions o;
  o.stdout_file = (fs::path(dir) / "openssl.log").string();
  o.stderr_file = "=stdout";
  runtime::ChildProcess p(args, o);
  const auto code = p.wait_for(std::chrono::seconds(30));
  if (!code || *code != 0) {
    std::ifstream log(o.stdout_file);
    std::stringstream s;
    s << log.rdbuf();
    throw std::runtime_error("making the run's DDS credentials: openssl " + step +
                             " failed: " + s.str());
  }
}

std::string utc(std::time_t t) {
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", std::gmtime(&t));
  return buf;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + p.string());
}

// Every participant must authenticate (no unauthenticated participant is matched), may join only
// with its permissions; every topic's discovery, liveliness and data are encrypted (AES-GCM, which
// also authenticates them: a sample nobody of the run wrote is dropped) and its submessages signed
// (encrypting them as well encrypts each sample twice: bench-results/security_overhead.txt).
const char* kGovernance = R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>SIGN</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";

}  // namespace

RunCredentials make_run_credentials(const std::string& dir_name, const std::string& run_id,
                                    int days) {
  const fs::path dir = fs::absolute(dir_name);
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_all, fs::perm_options::replace);
  const std::string d = dir.string();
  auto in = [&](const char* name) { return (dir / name).string(); };
  const std::string subject = "/CN=coflux " + run_id;
  const std::string days_s = std::to_string(days);

  // Keys readable by their owner only; the launcher's own mask back at the end.
  struct Umask {
    mode_t saved = ::umask(077);
    ~Umask() { ::umask(saved); }
  } umask_for_keys;
  openssl(d, "ecparam (authority key)",
          {"ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", in("ca.key")});
  openssl(d, "req (authority certificate)",
          {"req", "-x509", "-new", "-key", in("ca.key"), "-sha256", "-days", days_s, "-subj",
           "/CN=coflux run authority " + run_id, "-out", in("ca.pem")});
  openssl(d, "genpkey (identity key)",
          {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-out",
           in("identity.key")});
  openssl(
      d, "req (identity request)",
      {"req", "-new", "-key", in("identity.key"), "-subj", subject, "-out", in("identity.csr")});
  openssl(d, "x509 (identity certificate)",
          {"x509", "-req", "-in", in("identity.csr"), "-CA", in("ca.pem"), "-CAkey", in("ca.key"),
           "-set_serial", "1", "-sha256", "-days", days_s, "-out", in("identity.pem")});

  const std::time_t now = std::time(nullptr);
  write(dir / "governance.xml", kGovernance);
  // The run's one identity may publish and subscribe every topic of every partition: no one else
  // holds a certificate of this authority.
  write(dir / "permissions.xml", std::string(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="coflux_run">
      <subject_name>CN=coflux )") + run_id +
                                     R"(</subject_name>
      <validity><not_before>)" + utc(now - 3600) +
                                     "</not_before><not_after>" +
                                     utc(now + std::time_t(days) * 86400) +
                                     R"(</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics><topic>*</topic></topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)");
  for (const char* doc : {"governance", "permissions"})
    openssl(
        d, std::string("smime -sign (") + doc + ")",
        {"smime", "-sign", "-in", in((std::string(doc) + ".xml").c_str()), "-text", "-out",
         in((std::string(doc) + ".p7s").c_str()), "-signer", in("ca.pem"), "-inkey", in("ca.key")});
  fs::remove(dir / "ca.key");
  fs::remove(dir / "identity.csr");
  fs::remove(dir / "openssl.log");

  auto file = [&](const char* name) { return "file:" + in(name); };
  write(dir / "security.xml",
        "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"any\"><Security>\n"
        "  <Authentication>\n"
        "    <Library path=\"dds_security_auth\" initFunction=\"init_authentication\" "
        "finalizeFunction=\"finalize_authentication\"/>\n"
        "    <IdentityCA>" +
            file("ca.pem") +
            "</IdentityCA>\n"
            "    <IdentityCertificate>" +
            file("identity.pem") +
            "</IdentityCertificate>\n"
            "    <PrivateKey>" +
            file("identity.key") +
            "</PrivateKey>\n"
            "  </Authentication>\n"
            "  <AccessControl>\n"
            "    <Library path=\"dds_security_ac\" initFunction=\"init_access_control\" "
            "finalizeFunction=\"finalize_access_control\"/>\n"
            "    <PermissionsCA>" +
            file("ca.pem") +
            "</PermissionsCA>\n"
            "    <Governance>" +
            file("governance.p7s") +
            "</Governance>\n"
            "    <Permissions>" +
            file("permissions.p7s") +
            "</Permissions>\n"
            "  </AccessControl>\n"
            "  <Cryptographic>\n"
            "    <Library path=\"dds_security_crypto\" initFunction=\"init_crypto\" "
            "finalizeFunction=\"finalize_crypto\"/>\n"
            "  </Cryptographic>\n"
            "</Security></Domain></CycloneDDS>\n");
  return {d, in("security.xml")};
}

std::string secured_dds_uri(const std::string& base_config, const RunCredentials& c) {
  return "file://" + fs::absolute(base_config).string() + ",file://" + c.dds_fragment;
}

}  // namespace coflux::launch
