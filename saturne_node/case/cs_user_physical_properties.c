/* The first user hook code_Saturne calls in a time step: the step's particle fields are received
 * here (coflux_link.h), before the boundary conditions and the momentum equation need them. */
#include "coflux_link.h"
#include "cs_defs.h"
#include "cs_headers.h"

BEGIN_C_DECLS

void cs_user_physical_properties(cs_domain_t* domain) {
  CS_UNUSED(domain);
  if (cs_glob_time_step->nt_cur >= 1) coflux_link_begin_step();
}

END_C_DECLS
