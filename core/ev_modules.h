/* Headers of the physics modules, grouped by the part that owns them. */
#ifndef EV_MODULES_H
#define EV_MODULES_H

/* generator physics */

/* relaxer physics */

/* analysis */
#include "ev_tissue_stats.h"   /* sidedness, shape indices, Lewis, Aboav-Weaire, psi6 */
#include "ev_structure.h"      /* structure factor S(k) with FFTW */
#include "ev_atable.h"         /* result tables: text, JSON, HDF5, TSV */
#include "ev_sweep_analysis.h" /* sweep reader, q_min, q*, windows, energies */
#include "ev_fit.h"            /* power-law and polynomial fits, mean-field checks */

#endif
