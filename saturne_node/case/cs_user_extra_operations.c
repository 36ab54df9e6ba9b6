/* The last user hook of a time step: the fluid at the step's end goes back to saturne_node. */
#include "coflux_link.h"
#include "cs_defs.h"
#include "cs_headers.h"

BEGIN_C_DECLS

void cs_user_extra_operations(cs_domain_t* domain) {
  CS_UNUSED(domain);
  coflux_link_end_step();
}

END_C_DECLS
