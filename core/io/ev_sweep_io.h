/* ev_sweep_io — the sweep part of the file contract (schema "epivae-sweep";
 * every dataset is documented in docs/FORMAT-sweep.md).
 *
 * A sweep (ev_sweep.h) is a list of rows, one relaxed state per control
 * value, kept in memory and written in one go. Layout under /sweep (n rows,
 * nc cells, nv vertices):
 *   control, xi, p0, energy, w, mean_p, height, max_force, xi_measured  float64[n]
 *   start_control float64[n] (optional when read: NAN where absent)
 *   box float64[n,2]; converged, refined int32[n]; iterations int64[n]
 *   cell_p, cell_area, cell_volume float64[n,nc]; position float64[n,nv,2]
 *   asymmetric runs also: position_basal float64[n,nv,2],
 *                         cell_p_basal, cell_q_apical, cell_q_basal float64[n,nc]
 * and the input tissue under /input (ev_tissue_write). Root attributes:
 * provenance (ev_h5_write_provenance) plus the parameters, written by the
 * producer; the reader takes "model" and "control" from them. */
#ifndef EV_SWEEP_IO_H
#define EV_SWEEP_IO_H

#include "ev_sweep.h"
#include "ev_tissue.h"

#include <hdf5.h>

#define EV_SWEEP_SCHEMA "epivae-sweep"
#define EV_SWEEP_SCHEMA_VERSION 1

/* Write the /sweep datasets under loc (the file root). */
int ev_sweep_write(hid_t loc, const ev_sweep *s);

/* Read /sweep from an open file (schema checked by the caller or by
 * ev_sweep_load). *s is NULL on failure. */
int ev_sweep_read(hid_t file, ev_sweep **s);

/* Open path ("-" = stdin), check the schema, read the sweep and (if input is
 * not NULL) the /input tissue. Messages are prefixed with the path. If file is
 * not NULL the open file id is returned (caller closes), else closed. */
int ev_sweep_load(const char *path, ev_sweep **s, ev_tissue **input, hid_t *file);

#endif
