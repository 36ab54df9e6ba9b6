/* The code_Saturne end of saturne_node's link; coflux_link.h says what it does, docs/saturne.md
 * lays out the messages. */
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cs_defs.h"
#if defined(HAVE_MPI)
#include <mpi.h>
#endif

#include "coflux_case.h"
#include "coflux_link.h"
#include "cs_headers.h"

BEGIN_C_DECLS

coflux_step_t coflux_step = {0, 0.0, {0, 0, 0}, NULL, {0, 0, 0}, {0, 0, 0}};

enum { TAG_HELLO = 0x4f4c4548, TAG_FIELDS = 0x53444c46, TAG_STEP = 0x50455453 };

typedef struct {
  uint32_t tag, pad;
  uint64_t a;
  double b, c;
} link_header_t;

static int _in = -1, _out = -1; /* rank 0: the FIFOs */
static int _started = 0, _sent_initial = 0;
static cs_gnum_t _n_g = 0;
static double* _g_buf = NULL;     /* rank 0 and broadcast: 7 doubles per global cell */
static double* _l_buf = NULL;     /* this rank's cells for the gather */
static double* _grad_sent = NULL; /* 3 per local cell: the total gradient last sent, Pa/m */

static void _write_all(const void* p, size_t n) {
  const char* c = (const char*)p;
  while (n > 0) {
    ssize_t w = write(_out, c, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0)
      bft_error(__FILE__, __LINE__, 0, "coflux: saturne_node closed the link (write: %s)",
                strerror(errno));
    c += w;
    n -= (size_t)w;
  }
}

static void _read_all(void* p, size_t n) {
  char* c = (char*)p;
  while (n > 0) {
    ssize_t r = read(_in, c, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0)
      bft_error(__FILE__, __LINE__, 0, "coflux: saturne_node closed the link (read: %s)",
                r < 0 ? strerror(errno) : "end of file");
    c += r;
    n -= (size_t)r;
  }
}

static cs_gnum_t _g_num(cs_lnum_t c) {
  const cs_mesh_t* m = cs_glob_mesh;
  return m->global_cell_num != NULL ? m->global_cell_num[c] : (cs_gnum_t)(c + 1);
}

static void _start(void) {
  const cs_mesh_t* m = cs_glob_mesh;
  _n_g = m->n_g_cells;
  if (_n_g != (cs_gnum_t)COFLUX_NX * COFLUX_NY * COFLUX_NZ)
    bft_error(__FILE__, __LINE__, 0, "coflux: the mesh has %llu cells, the coupling grid %d",
              (unsigned long long)_n_g, COFLUX_NX * COFLUX_NY * COFLUX_NZ);
  BFT_MALLOC(_g_buf, 7 * _n_g, double);
  BFT_MALLOC(_l_buf, 8 * (size_t)m->n_cells, double);
  BFT_MALLOC(coflux_step.force, 3 * (size_t)m->n_cells_with_ghosts, double);
  BFT_MALLOC(_grad_sent, 3 * (size_t)m->n_cells, double);
  if (cs_glob_rank_id <= 0) {
    const char* dir = getenv("COFLUX_SATURNE_LINK");
    if (dir == NULL) bft_error(__FILE__, __LINE__, 0, "coflux: COFLUX_SATURNE_LINK is not set");
    char path[4096];
    snprintf(path, sizeof path, "%s/to_saturne", dir);
    _in = open(path, O_RDONLY);
    snprintf(path, sizeof path, "%s/from_saturne", dir);
    _out = open(path, O_WRONLY);
    if (_in < 0 || _out < 0)
      bft_error(__FILE__, __LINE__, 0, "coflux: cannot open the link in %s: %s", dir,
                strerror(errno));
    link_header_t h = {TAG_HELLO, 0, (uint64_t)_n_g, (double)cs_glob_n_ranks, 0.0};
    _write_all(&h, sizeof h);
  }
  _started = 1;
}

/* The cell-centred fields of the fluid now into this rank's buffer (and _grad_sent). */
static void _send_prepare(void) {
  const cs_mesh_t* m = cs_glob_mesh;
  const cs_lnum_t n = m->n_cells;
  const cs_real_3_t* u = (const cs_real_3_t*)CS_F_(vel)->val;
  const cs_real_t* p = CS_F_(p)->val;
  cs_real_3_t* grad = NULL;
  BFT_MALLOC(grad, m->n_cells_with_ghosts, cs_real_3_t);
  cs_field_gradient_scalar(CS_F_(p), false, 1, true, grad);
  /* code_Saturne solves for the pressure less the hydrostatic rho0 g.x; the particles take the
   * whole gradient. */
  const double rg[3] = {COFLUX_DENSITY * COFLUX_GX, COFLUX_DENSITY * COFLUX_GY,
                        COFLUX_DENSITY * COFLUX_GZ};
  for (cs_lnum_t c = 0; c < n; c++) {
    double* l = _l_buf + 8 * c;
    l[0] = (double)_g_num(c);
    for (int d = 0; d < 3; d++) {
      l[1 + d] = u[c][d];
      l[4 + d] = grad[c][d] + rg[d];
      _grad_sent[3 * c + d] = l[4 + d];
    }
    l[7] = p[c];
  }
  BFT_FREE(grad);
}

/* The prepared fields gathered in global order on rank 0 and sent, with the step's impulses. */
static void _send_gathered(double impulse[6]) {
  const cs_mesh_t* m = cs_glob_mesh;
  const cs_lnum_t n = m->n_cells;
  double* all = NULL;
  int *counts = NULL, *displs = NULL;
  if (cs_glob_rank_id <= 0) BFT_MALLOC(all, 8 * _n_g, double);
#if defined(HAVE_MPI)
  if (cs_glob_n_ranks > 1) {
    int cnt = 8 * (int)n;
    if (cs_glob_rank_id == 0) {
      BFT_MALLOC(counts, cs_glob_n_ranks, int);
      BFT_MALLOC(displs, cs_glob_n_ranks, int);
    }
    MPI_Gather(&cnt, 1, MPI_INT, counts, 1, MPI_INT, 0, cs_glob_mpi_comm);
    if (cs_glob_rank_id == 0) {
      displs[0] = 0;
      for (int r = 1; r < cs_glob_n_ranks; r++) displs[r] = displs[r - 1] + counts[r - 1];
    }
    MPI_Gatherv(_l_buf, cnt, MPI_DOUBLE, all, counts, displs, MPI_DOUBLE, 0, cs_glob_mpi_comm);
    BFT_FREE(counts);
    BFT_FREE(displs);
  } else
#endif
    memcpy(all, _l_buf, 8 * (size_t)n * sizeof(double));
  if (cs_glob_rank_id <= 0) {
    /* In global order: velocity (3 n), gradient (3 n), pressure (n). */
    double* out = NULL;
    BFT_MALLOC(out, 7 * _n_g, double);
    for (cs_gnum_t e = 0; e < _n_g; e++) {
      const double* l = all + 8 * e;
      const cs_gnum_t g = (cs_gnum_t)l[0] - 1;
      for (int d = 0; d < 3; d++) {
        out[3 * g + d] = l[1 + d];
        out[3 * _n_g + 3 * g + d] = l[4 + d];
      }
      out[6 * _n_g + g] = l[7];
    }
    link_header_t h = {TAG_FIELDS, 0, (uint64_t)cs_glob_time_step->nt_cur, cs_glob_time_step->t_cur,
                       0.0};
    _write_all(&h, sizeof h);
    _write_all(out, 7 * _n_g * sizeof(double));
    _write_all(impulse, 6 * sizeof(double));
    BFT_FREE(out);
    BFT_FREE(all);
  }
}

void coflux_link_begin_step(void) {
  const int nt = cs_glob_time_step->nt_cur;
  if (_started && coflux_step.received_nt == nt) return;
  if (!_started) _start();
  if (!_sent_initial) {
    double none[6] = {0, 0, 0, 0, 0, 0};
    _send_prepare();
    _send_gathered(none);
    _sent_initial = 1;
  }
  double head[5] = {0, 0, 0, 0, 0}; /* dt, inlet velocity, source x y z */
  if (cs_glob_rank_id <= 0) {
    link_header_t h;
    _read_all(&h, sizeof h);
    if (h.tag != TAG_STEP)
      bft_error(__FILE__, __LINE__, 0, "coflux: expected a step on the link, got tag %x", h.tag);
    head[0] = h.b;
    head[1] = h.c;
    _read_all(head + 2, 3 * sizeof(double));
    _read_all(_g_buf, 4 * _n_g * sizeof(double)); /* porosity (n), force (3 n) */
  }
#if defined(HAVE_MPI)
  if (cs_glob_n_ranks > 1) {
    MPI_Bcast(head, 5, MPI_DOUBLE, 0, cs_glob_mpi_comm);
    MPI_Bcast(_g_buf, 4 * (int)_n_g, MPI_DOUBLE, 0, cs_glob_mpi_comm);
  }
#endif
  coflux_step.received_nt = nt;
  coflux_step.inlet_velocity = head[1];
  for (int d = 0; d < 3; d++) {
    coflux_step.source[d] = head[2 + d];
    coflux_step.applied[d] = 0.0;
    coflux_step.source_applied[d] = 0.0;
  }
  const cs_mesh_t* m = cs_glob_mesh;
  cs_mesh_quantities_t* mq = cs_glob_mesh_quantities;
  /* The particles' force holds the reaction of the pressure gradient on their volume, which
   * code_Saturne's porous equations (-eps grad p) already leave to the fluid: the source is the
   * rest, the drag's reaction (docs/saturne.md, "Porosity and the particles' force"). */
  for (cs_lnum_t c = 0; c < m->n_cells; c++) {
    const cs_gnum_t g = _g_num(c) - 1;
    const double solid = (1.0 - _g_buf[g]) * mq->cell_vol[c];
    for (int d = 0; d < 3; d++)
      coflux_step.force[3 * c + d] =
          _g_buf[_n_g + 3 * g + d] - (COFLUX_POROUS ? solid * _grad_sent[3 * c + d] : 0.0);
  }
#if COFLUX_POROUS
  cs_field_t* poro = CS_F_(poro);
  for (cs_lnum_t c = 0; c < m->n_cells; c++) poro->val[c] = _g_buf[_g_num(c) - 1];
  cs_field_synchronize(poro, CS_HALO_STANDARD);
  if (poro->n_time_vals > 1)
    for (cs_lnum_t c = 0; c < m->n_cells_with_ghosts; c++) poro->val_pre[c] = poro->val[c];
  for (cs_lnum_t c = 0; c < m->n_cells_with_ghosts; c++)
    mq->cell_f_vol[c] = poro->val[c] * mq->cell_vol[c];
#else
  CS_UNUSED(mq);
#endif
}

void coflux_link_momentum_source(cs_real_t* st_exp) {
  const cs_mesh_t* m = cs_glob_mesh;
  const cs_real_t* vol = cs_glob_mesh_quantities->cell_vol;
  const double dt = cs_glob_time_step->dt_ref;
  /* The hand-back spread over the domain as a body force, by cell volume. */
  const double total_volume = cs_glob_mesh_quantities->tot_vol;
  cs_real_3_t* se = (cs_real_3_t*)st_exp;
  for (cs_lnum_t c = 0; c < m->n_cells; c++)
    for (int d = 0; d < 3; d++) {
      const double f = coflux_step.force[3 * c + d];
      const double s = coflux_step.source[d] / dt * vol[c] / total_volume;
      se[c][d] += f + s;
      coflux_step.applied[d] += f * dt;
      coflux_step.source_applied[d] += s * dt;
    }
}

void coflux_link_end_step(void) {
  /* What the step applied of the particles' force: its source, and the part of the pressure
   * gradient on the particles' volume that the porous equations carry, at the gradient they
   * solved (sent next; the particles took the previous one). */
  double impulse[6];
  _send_prepare();
  for (int d = 0; d < 3; d++) {
    impulse[d] = coflux_step.applied[d];
    impulse[3 + d] = coflux_step.source_applied[d];
  }
#if COFLUX_POROUS
  const cs_mesh_t* m = cs_glob_mesh;
  const cs_real_t* eps = CS_F_(poro)->val;
  const double dt = cs_glob_time_step->dt_ref;
  for (cs_lnum_t c = 0; c < m->n_cells; c++)
    for (int d = 0; d < 3; d++)
      impulse[d] +=
          (1.0 - eps[c]) * cs_glob_mesh_quantities->cell_vol[c] * _grad_sent[3 * c + d] * dt;
#endif
  cs_parall_sum(6, CS_DOUBLE, impulse);
  _send_gathered(impulse);
}

END_C_DECLS
