/* The scene's boundaries on the mesh saturne_node writes, whose boundary faces are grouped by the
 * side of the box they lie on ("1" x_lo, "2" x_hi, "3" y_lo, "4" y_hi, "5" z_lo, "6" z_hi;
 * code_Saturne 6.0 reads GMSH's groups by number). A periodic pair has no boundary faces left. */
#include "coflux_case.h"
#include "coflux_link.h"
#include "cs_defs.h"
#include "cs_headers.h"

BEGIN_C_DECLS

/* The kinds coflux_case.h gives each side. */
enum { SIDE_WALL = 0, SIDE_SLIP = 1, SIDE_INLET = 2, SIDE_OUTLET = 3, SIDE_PERIODIC = 4 };

void cs_user_boundary_conditions(int nvar, int bc_type[], int icodcl[], cs_real_t rcodcl[]) {
  CS_UNUSED(nvar);
  CS_UNUSED(icodcl);
  const int kinds[6] = {COFLUX_SIDE_X_LO, COFLUX_SIDE_X_HI, COFLUX_SIDE_Y_LO,
                        COFLUX_SIDE_Y_HI, COFLUX_SIDE_Z_LO, COFLUX_SIDE_Z_HI};
  const cs_lnum_t n_b_faces = cs_glob_mesh->n_b_faces;
  const int ivar_u = cs_field_get_key_int(CS_F_(vel), cs_field_key_id("variable_id")) - 1;
  const cs_real_3_t* normal = (const cs_real_3_t*)cs_glob_mesh_quantities->b_face_normal;
  const cs_real_t* surface = cs_glob_mesh_quantities->b_face_surf;
  cs_lnum_t n = 0, *faces = NULL;
  BFT_MALLOC(faces, n_b_faces, cs_lnum_t);
  for (int side = 0; side < 6; side++) {
    if (kinds[side] == SIDE_PERIODIC) continue;
    char group[8];
    snprintf(group, sizeof group, "%d", side + 1);
    cs_selector_get_b_face_list(group, &n, faces);
    for (cs_lnum_t i = 0; i < n; i++) {
      const cs_lnum_t f = faces[i];
      switch (kinds[side]) {
        case SIDE_WALL:
          bc_type[f] = CS_SMOOTHWALL;
          break;
        case SIDE_SLIP:
          bc_type[f] = CS_SYMMETRY;
          break;
        case SIDE_OUTLET:
          bc_type[f] = CS_OUTLET;
          break;
        case SIDE_INLET: {
          bc_type[f] = CS_INLET;
          /* Into the domain, against the face's outward normal; code_Saturne's porous velocity
           * is the interstitial one, and the scene gives the superficial. */
          const double eps = COFLUX_POROUS ? CS_F_(poro)->val[cs_glob_mesh->b_face_cells[f]] : 1.0;
          for (int d = 0; d < 3; d++)
            rcodcl[(ivar_u + d) * n_b_faces + f] =
                -coflux_step.inlet_velocity / eps * normal[f][d] / surface[f];
          break;
        }
      }
    }
  }
  BFT_FREE(faces);
}

END_C_DECLS
