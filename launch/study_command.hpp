#pragma once
// The `coflux study` subcommand of the launcher: its options, into a StudyRequest.
#include <CLI/CLI.hpp>

#include "launch/study.hpp"

namespace coflux::launch {

CLI::App* add_study_command(CLI::App& app, StudyRequest& req);

}  // namespace coflux::launch
