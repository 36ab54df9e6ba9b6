#pragma once
// A small text file (a run's summary, the coupler's account) written so that a reader never sees
// half of it and a full disk is an error, not a file cut short: written beside its final name,
// checked, fsynced, renamed over it, and the folder fsynced (docs/reliability.md).
#include <string>

namespace coflux {

// Throws std::runtime_error naming the file and the system's reason (e.g. "No space left on
// device"); the file keeps its previous content then.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace coflux
