/* Headers of the physics modules, grouped by the part that owns them. */
#ifndef EV_MODULES_H
#define EV_MODULES_H

/* generator physics */

/* relaxer physics */

/* analysis */

#endif
