/* The fluid of the coflux scene (coflux_case.h, written by saturne_node from it): laminar,
 * incompressible, constant properties, one time step per coupling interval, and porosity when the
 * fluid feels the particles. No GUI file: everything is set here. */
#include "coflux_case.h"
#include "cs_defs.h"
#include "cs_headers.h"

BEGIN_C_DECLS

void cs_user_model(void) {
  cs_get_glob_turb_model()->iturb = CS_TURB_NONE;
  cs_get_glob_thermal_model()->itherm = 0;
  cs_glob_porous_model = COFLUX_POROUS;
}

void cs_user_parameters(cs_domain_t* domain) {
  cs_fluid_properties_t* fp = cs_get_glob_fluid_properties();
  fp->ro0 = COFLUX_DENSITY;
  fp->viscl0 = COFLUX_VISCOSITY;
  fp->irovar = 0;
  fp->ivivar = 0;
  cs_physical_constants_t* pc = cs_get_glob_physical_constants();
  pc->gravity[0] = COFLUX_GX;
  pc->gravity[1] = COFLUX_GY;
  pc->gravity[2] = COFLUX_GZ;
  cs_get_glob_time_step_options()->idtvar = 0;
  domain->time_step->dt_ref = COFLUX_DT;
  domain->time_step->nt_max = COFLUX_STEPS;
  /* The pressure gradient balances the body forces at the boundaries (the particles' force and
   * gravity): without it the first cells at the inlet carry a spurious velocity. */
  cs_get_glob_stokes_model()->iphydr = 1;
}

END_C_DECLS
