/* Headers of the layers above core/base, core/mesh and core/io (those epivae.h
 * includes itself), one group per folder of core/ (docs/architecture.md). */
#ifndef EV_MODULES_H
#define EV_MODULES_H

/* core/mesh */
#include "ev_t1.h"

/* core/io: the in-memory sweep and its file */
#include "ev_sweep.h"
#include "ev_sweep_io.h"

/* core/minimize: the methods' common interface (the sparse factorization, L-BFGS and Newton
 * behind it are the solvers' internals: ev_sparse.h, ev_lbfgs.h, ev_newton.h, not installed) */
#include "ev_objective.h"
#include "ev_minimize.h"

/* core/model: the energies */
#include "ev_ape.h"
#include "ev_prism.h"
#include "ev_vae.h"
#include "ev_projected.h"
/* ev_hessian.h (the sparse Hessians behind Newton) is the solvers' internal too */

/* core/generate */
#include "ev_ou.h"
#include "ev_integrate.h"
#include "ev_integrate_io.h"
#include "ev_target.h"       /* the search for a target d */
#include "ev_generate_io.h"  /* a sample's root attributes and search record */

/* core/relax */
#include "ev_relax.h"

/* core/analyze */
#include "ev_tissue_stats.h"   /* sidedness, shape indices, Lewis, Aboav-Weaire, psi6 */
#include "ev_structure.h"      /* structure factor S(k) with FFTW */
#include "ev_atable.h"         /* result tables: text, JSON, HDF5, TSV */
#include "ev_sweep_analysis.h" /* sweep reader, q_min, q*, windows, energies */
#include "ev_fit.h"            /* power-law and polynomial fits, mean-field checks */
#include "ev_meanfield.h"      /* the mean-field checks over several sweeps */
#include "ev_ensemble.h"       /* aggregates over independent samples */

#endif
