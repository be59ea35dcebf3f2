/* Headers of the physics modules, one per line (each module adds its own). */
#ifndef EV_MODULES_H
#define EV_MODULES_H

#endif
