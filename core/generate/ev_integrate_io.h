/* ev_integrate_io — the HDF5 side of ev_integrate: the generator file's
 * /history datasets and the checkpoint of a run for a bit-exact resume
 * (docs/FORMAT-generator.md). */
#ifndef EV_INTEGRATE_IO_H
#define EV_INTEGRATE_IO_H

#include "ev_integrate.h"

#include <hdf5.h>

/* Write /history (time, sigma, energy, d, t1_count, each [nhist]) under loc. */
int ev_integrate_write_history(hid_t loc, const ev_integrate *g);

/* Write the T1 log (g->log_t1) under loc: t1_events/time float64[n], t1_events/edge int32[n],
 * t1_events/vertices int32[n,2] (the edge's end points),
 * t1_events/cells int32[n,4] (lost: left, right of the old edge; gained: left, right of the new
 * one), t1_events/length float64[n]; n = g->n_t1log, which may be 0. */
int ev_integrate_write_t1_log(hid_t loc, const ev_integrate *g);

/* Write the units and description attributes of the generator's datasets present under loc
 * (/history, /target, /t1_events, /checkpoint; the tissue's own are written with it). */
int ev_integrate_describe(hid_t loc);

/* Complete state for a bit-exact resume: tissue with its derived edge arrays
 * (edge numbering and orientation matter), tensions, generator state,
 * counters, parameters and history, under loc. */
int ev_integrate_write_checkpoint(hid_t loc, const ev_integrate *g);
/* Read it back; validates the tissue and every array shape; restores the T1 log when the
 * checkpoint has one (and sets log_t1). */
int ev_integrate_read_checkpoint(hid_t loc, ev_integrate **g);

#endif
