/* Headers of the physics modules, grouped by the part that owns them. */
#ifndef EV_MODULES_H
#define EV_MODULES_H

/* generator physics */
#include "ev_ape.h"
#include "ev_ou.h"
#include "ev_t1.h"
#include "ev_integrate.h"

/* relaxer physics */
#include "ev_prism.h"
#include "ev_vae.h"
#include "ev_projected.h"
#include "ev_minimize.h"
#include "ev_lbfgs.h"
#include "ev_sparse.h"
#include "ev_hessian.h"
#include "ev_newton.h"
#include "ev_sweep_io.h"
#include "ev_relax.h"

/* analysis */
#include "ev_tissue_stats.h"   /* sidedness, shape indices, Lewis, Aboav-Weaire, psi6 */
#include "ev_structure.h"      /* structure factor S(k) with FFTW */
#include "ev_atable.h"         /* result tables: text, JSON, HDF5, TSV */
#include "ev_sweep_analysis.h" /* sweep reader, q_min, q*, windows, energies */
#include "ev_fit.h"            /* power-law and polynomial fits, mean-field checks */

#endif
