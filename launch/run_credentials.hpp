#pragma once
// The run's credentials for DDS Security (docs/security.md): a certificate authority made for
// this run alone, one identity it signs for the run's processes, and the governance and
// permissions documents it signs, with which Cyclone DDS's authentication, access-control and
// cryptography plugins admit only the run's own participants and encrypt every topic. Made with
// the openssl command (Debian openssl). The authority's key is deleted once it has signed, so no
// further identity of the run can be made, even by the user.
#include <string>

namespace coflux::launch {

struct RunCredentials {
  std::string dir;           // RUN_DIR/security
  std::string dds_fragment;  // the Cyclone DDS configuration's <Security> part, security.xml
};

// Makes them in `dir` (created, mode 0700; keys 0600) for the run `run_id`, valid for `days`.
// Throws naming the openssl step that failed and its output.
RunCredentials make_run_credentials(const std::string& dir, const std::string& run_id,
                                    int days = 30);

// CYCLONEDDS_URI for a run: the base configuration (the loopback one), then the credentials'
// security part, which Cyclone DDS merges into it.
std::string secured_dds_uri(const std::string& base_config, const RunCredentials& c);

}  // namespace coflux::launch
