#pragma once
// Fault injection for the momentum audit's own test (tests/coupler/audit_test.cpp): a share of
// the particles' force that particle_coupling leaves out of the fluid's equations, as a bug would.
// Zero unless a test program sets it; no scene key or option of the product reaches it.
namespace coflux::fluid::vans::fault {

void drop_particle_force_share(double share);
double dropped_particle_force_share();

}  // namespace coflux::fluid::vans::fault
