/* ev_projected — the 2D-projected model (kV -> infinity; main text Eq. 4-5,
 * docs/relax3d.md) and its analytic gradient.
 *
 * Unit-area cells in a fixed box of area N (the number of cells), so a cell's
 * perimeter P_k is its renormalized perimeter p_k:
 *   w = sum_k [ kA (A_k - 1)^2 + (P_k - p0)^2 ]
 * kA enforces the unit in-plane area (the paper keeps it fixed at 1). The 3D
 * energy it stands for is W = (w + N w0)/A with A = xi^(2/3) and
 * w0 = gamma A (16A - 8 S0 - gamma)/16 (Eq. 4). */
#ifndef EV_PROJECTED_H
#define EV_PROJECTED_H

#include "ev_tissue.h"

typedef struct ev_projected_params {
    double kA; /* area modulus (renormalized units) */
    double p0; /* preferred renormalized perimeter */
} ev_projected_params;

/* w at positions pos[nv][2] in the box t->box; g_pos[nv][2] (optional,
 * overwritten) receives dw/dpos. */
double ev_projected_energy(const ev_projected_params *p, const ev_tissue *t, const double *pos, double *g_pos);

/* The same over an edge workspace (ev_prism_ws_alloc(t)); ws NULL = the
 * per-cell path above. */
struct ev_prism_ws;
double ev_projected_energy_ws(const ev_projected_params *p, const ev_tissue *t, const double *pos, double *g_pos,
                              struct ev_prism_ws *ws);

/* The 3D-equivalent energy W = (w + N w0(xi, S0, gamma)) / xi^(2/3). */
double ev_projected_W(double w, int ncells, double xi, double S0, double gamma);

#endif
