#pragma once
// The error that ends a run: the coupler stops the nodes and writes coupler.json with its reason.
#include <stdexcept>

namespace coflux::coupler {

class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace coflux::coupler
