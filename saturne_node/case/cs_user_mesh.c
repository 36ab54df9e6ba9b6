/* The scene's periodic sides: each pair of faces of the box joined by a translation. */
#include "coflux_case.h"
#include "cs_defs.h"
#include "cs_headers.h"

BEGIN_C_DECLS

void cs_user_periodicity(void) {
  if (COFLUX_SIDE_X_LO == 4) {
    const double t[3] = {COFLUX_HI_X - COFLUX_LO_X, 0.0, 0.0};
    cs_join_perio_add_translation("1 or 2", 0.1, 0.8, 0, 0, t);
  }
  if (COFLUX_SIDE_Y_LO == 4) {
    const double t[3] = {0.0, COFLUX_HI_Y - COFLUX_LO_Y, 0.0};
    cs_join_perio_add_translation("3 or 4", 0.1, 0.8, 0, 0, t);
  }
  if (COFLUX_SIDE_Z_LO == 4) {
    const double t[3] = {0.0, 0.0, COFLUX_HI_Z - COFLUX_LO_Z};
    cs_join_perio_add_translation("5 or 6", 0.1, 0.8, 0, 0, t);
  }
}

END_C_DECLS
