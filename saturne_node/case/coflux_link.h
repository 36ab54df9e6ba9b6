/* The code_Saturne end of saturne_node's link (docs/saturne.md, "The link"): rank 0 reads each
 * coupling step's particle fields from saturne_node and writes back the fluid's, over two FIFOs in
 * the folder $COFLUX_SATURNE_LINK; the other ranks get and give their cells through MPI. Cells are
 * the coupling grid's, numbered as the mesh file writes them, i + nx (j + ny k), which is
 * code_Saturne's global cell number less one. */
#ifndef COFLUX_LINK_H
#define COFLUX_LINK_H

#include "cs_defs.h"

BEGIN_C_DECLS

/* The step's particle fields, once cs_user_physical_properties has received them. */
typedef struct {
  int received_nt;          /* the time step they are for */
  double inlet_velocity;    /* superficial, m/s, at the step's end */
  double source[3];         /* N s: the coupler's hand-back over the step */
  double* force;            /* N per local cell, 3 each: the particles' force on the fluid */
  double applied[3];        /* N s of the particles' force this rank's source terms applied */
  double source_applied[3]; /* N s of the hand-back they applied */
} coflux_step_t;

extern coflux_step_t coflux_step;

/* Receives step nt's fields (and sends the initial fluid first); sets the porosity. */
void coflux_link_begin_step(void);

/* Adds the particles' force and the hand-back to the momentum equation's explicit source (N per
 * cell), counting what it adds. */
void coflux_link_momentum_source(cs_real_t* st_exp);

/* Sends the fluid at the step's end: cell velocity, total pressure gradient, pressure, and the
 * impulse the step's source terms applied. */
void coflux_link_end_step(void);

END_C_DECLS

#endif
