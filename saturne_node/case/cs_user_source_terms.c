/* The particles' force on the fluid (N per cell, coflux's ParticleFields.force_on_fluid) and the
 * coupler's hand-back, as the momentum equation's explicit source. */
#include "coflux_link.h"
#include "cs_defs.h"
#include "cs_headers.h"

BEGIN_C_DECLS

void cs_user_source_terms(cs_domain_t* domain, int f_id, cs_real_t* st_exp, cs_real_t* st_imp) {
  CS_UNUSED(domain);
  CS_UNUSED(st_imp);
  if (cs_field_by_id(f_id) != CS_F_(vel)) return;
  coflux_link_begin_step();
  coflux_link_momentum_source(st_exp);
}

END_C_DECLS
