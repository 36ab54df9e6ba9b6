#pragma once
// saturne_node's end of the link to code_Saturne (saturne_node/case/coflux_link.c is the other):
// two FIFOs in one folder, to_saturne and from_saturne, carrying fixed-layout binary messages on
// this host (docs/saturne.md, "The link"). Every wait polls, so a code_Saturne that dies or hangs
// ends the wait with an error naming it instead of holding the run.
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace coflux::saturne {

struct SaturneFields {
  uint64_t time_step = 0;  // code_Saturne's nt, 0 for the initial fields
  double time = 0.0;
  std::vector<double> velocity;  // 3 per cell, m/s
  std::vector<double> gradient;  // 3 per cell, Pa/m, hydrostatic part included
  std::vector<double> pressure;  // 1 per cell, Pa, code_Saturne's (hydrostatic part removed)
  double impulse[3]{};           // N s of the particles' force its momentum source applied
  double source_applied[3]{};    // N s of the coupler's hand-back it applied
};

class SaturneLink {
 public:
  // `alive` says whether code_Saturne still runs; `what` names it in errors.
  SaturneLink(const std::string& dir, std::function<bool()> alive, std::string what);
  ~SaturneLink();
  SaturneLink(const SaturneLink&) = delete;
  SaturneLink& operator=(const SaturneLink&) = delete;

  // Waits for code_Saturne to open its ends and greet; returns the number of cells and ranks it
  // has.
  std::pair<uint64_t, int> connect(std::chrono::milliseconds timeout);
  void read_fields(SaturneFields& f, size_t cells, std::chrono::milliseconds timeout);
  void write_step(double dt, double inlet_velocity, const double source[3],
                  const std::vector<double>& porosity, const std::vector<double>& force);

 private:
  void read_all(void* p, size_t n, std::chrono::milliseconds timeout);
  void write_all(const void* p, size_t n);

  std::string dir_, what_;
  std::function<bool()> alive_;
  int to_ = -1, from_ = -1;
};

}  // namespace coflux::saturne
