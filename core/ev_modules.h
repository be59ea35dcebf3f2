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
#include "ev_sweep_io.h"
#include "ev_relax.h"

/* analysis */

#endif
