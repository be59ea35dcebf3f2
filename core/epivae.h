/* epivae — the one public header of libepivae.
 *
 * Reproduces "Reentrant Rigidity Transition in Planar Epithelia with Volume-
 * and Area Elasticity" (Sarkar & Krajnc). Dimensionless units throughout:
 * lengths in V0^(1/3), energies in kS V0^(4/3).
 *
 * Modules (one prefix each, one file each):
 *   ev_error      status codes and the error reporter      error.c
 *   ev_cpu        run-time processor features (AVX2)        cpu.c
 *   ev_tissue     periodic polygonal tissue, lattice        tissue.c
 *   ev_geom       2D polygon geometry with gradients        geom.c
 *   ev_h5         HDF5 files, pipes, atomic output          h5.c
 *   ev_tissue_io  the tissue file contract                  tissue_io.c
 *   ev_cli        tool argument and progress helpers        cli.c
 *   ev_theory     closed-form theory of the paper           theory.c
 * Further modules are listed in their own headers, included below. */
#ifndef EPIVAE_H
#define EPIVAE_H

#include "ev_version.h" /* EV_VERSION, from meson.build */

/* C++: the system headers the modules include come first, outside the extern "C" block (they have
 * their own linkage), then every module's declarations with C linkage. */
#ifdef __cplusplus
#include <gsl/gsl_histogram.h>
#include <gsl/gsl_rng.h>
#include <hdf5.h>
#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
extern "C" {
#endif

#include "ev_error.h"
#include "ev_cpu.h"
#include "ev_tissue.h"
#include "ev_geom.h"
#include "ev_h5.h"
#include "ev_tissue_io.h"
#include "ev_cli.h"
#include "ev_theory.h"
#include "ev_modules.h"

#ifdef __cplusplus
}
#endif

#endif
