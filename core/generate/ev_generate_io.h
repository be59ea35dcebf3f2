/* ev_generate_io — the HDF5 side of a generated sample's description: the
 * root attributes naming the protocol that made it and the /target record of
 * a --target-d search (docs/FORMAT-generator.md). */
#ifndef EV_GENERATE_IO_H
#define EV_GENERATE_IO_H

#include "ev_integrate.h"
#include "ev_target.h"

#include <hdf5.h>

/* What made a sample: the preset's name ("none" without one), the lattice,
 * the integrator's parameters, the quench seed, the search's parameters
 * (target->d NAN: no search). */
typedef struct ev_generate_desc {
    const char *preset;
    int nx, ny;
    const ev_integrate_params *par;
    int has_quench_seed;
    unsigned long quench_seed;
    const ev_target_params *target;
} ev_generate_desc;

/* Root attributes of file: preset, nx, ny, kA, P0, tau, sigma, dt,
 * melt_time, quench_rate, relax_time, t1_threshold, t1_length,
 * t1_new_edge_length, t1_tension, seed, quench_seed (-1: none),
 * history_interval, target_d (NaN: no search), d_tolerance,
 * target_max_attempts, target_max_quads, target_quench_quads_limit,
 * target_min_side, rng. EV_OK or the HDF5 error. */
int ev_generate_write_params(hid_t file, const ev_generate_desc *d);

/* The search's record: /target/{quench_rate, quench_seed, d, quadrilaterals,
 * quadrilaterals_quench, min_side} [log->n] and the root attributes
 * target_attempts, target_reached. */
int ev_target_write_log(hid_t file, const ev_target_log *log);

#endif
