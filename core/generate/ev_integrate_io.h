/* ev_integrate_io — the HDF5 side of ev_integrate: the generator file's
 * /history datasets and the checkpoint of a run for a bit-exact resume
 * (docs/FORMAT-generator.md). */
#ifndef EV_INTEGRATE_IO_H
#define EV_INTEGRATE_IO_H

#include "ev_integrate.h"

#include <hdf5.h>

/* Write /history (time, sigma, energy, d, t1_count, each [nhist]) under loc. */
int ev_integrate_write_history(hid_t loc, const ev_integrate *g);

/* Write the units and description attributes of the generator's datasets present under loc
 * (/history, /target, /checkpoint; the tissue's own are written with it). */
int ev_integrate_describe(hid_t loc);

/* Complete state for a bit-exact resume: tissue with its derived edge arrays
 * (edge numbering and orientation matter), tensions, generator state,
 * counters, parameters and history, under loc. */
int ev_integrate_write_checkpoint(hid_t loc, const ev_integrate *g);
/* Read it back; validates the tissue and every array shape. */
int ev_integrate_read_checkpoint(hid_t loc, ev_integrate **g);

#endif
