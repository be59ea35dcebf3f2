/* ev_vae — the 3D Volume-and-Area-Elasticity energy of a prism monolayer
 * (main text Eq. 1, SM I; docs/relax3d.md) and its analytic gradient.
 *
 *   W = sum_k [ kV (V_k - 1)^2 + (S_k - S0)^2 - (gamma/2) A_k^(l) ]
 *       + sum_k kh (h - h0)^2 + sum_k kP (P_k^apical - L0)^2
 *
 * Units: lengths V0^(1/3), energies kS V0^(4/3). Degrees of freedom: the
 * in-plane apical positions pos[nv][2], the in-plane basal positions
 * basal[nv][2] (asymmetric mode only; symmetric mode has basal = apical), and
 * the one tissue height h (apical z = h, basal z = 0). The box is t->box.
 *
 * Geometry: the symmetric mode uses the exact closed form of a right prism
 * (V = A h, S = 2A + P h, A^(l) = P h, A and P from the shoelace formula and
 * edge lengths), unless general = 1; the asymmetric mode (and general = 1)
 * uses the SM I triangulated geometry of ev_prism. Both agree to round-off
 * on symmetric prisms whose polygons are star-shaped about their vertex mean. */
#ifndef EV_VAE_H
#define EV_VAE_H

#include "ev_tissue.h"

typedef struct ev_vae_params {
    double S0;      /* preferred surface area */
    double gamma;   /* lateral adhesion tension (enters as -gamma/2 per lateral area) */
    double kV;      /* volume modulus (paper: 100) */
    double kh;      /* height-penalty modulus (0 = off), SM Fig. S5 */
    double h0;      /* preferred height */
    double kP;      /* apical-perimeter modulus (0 = off), SM Fig. S6 */
    double L0;      /* preferred apical perimeter */
    int asymmetric; /* 1: basal positions are independent degrees of freedom */
    int general;    /* 1: SM I triangulated geometry also in symmetric mode */
} ev_vae_params;

/* Total energy W. Gradients are optional (NULL skips) and overwritten:
 *   g_pos[nv][2]   dW/d(apical in-plane position); in symmetric mode it is
 *                  the total derivative (apical and basal points move together)
 *   g_basal[nv][2] dW/d(basal in-plane position), asymmetric mode only
 *   g_h            dW/dh
 *   virial         dW/d(ln lambda) for the isotropic in-plane dilation
 *                  r -> lambda r, box -> lambda box at fixed h (free box)
 * basal is read only in asymmetric mode (must then be non-NULL). */
double ev_vae_energy(const ev_vae_params *p, const ev_tissue *t, const double *pos, const double *basal, double h,
                     double *g_pos, double *g_basal, double *g_h, double *virial);

/* The same with an edge workspace (ev_prism_ws_alloc(t)): the symmetric
 * closed-form path then computes each edge once (about twice as fast); ws
 * NULL, or the SM I geometry, take the per-cell path of ev_vae_energy. */
struct ev_prism_ws;
double ev_vae_energy_ws(const ev_vae_params *p, const ev_tissue *t, const double *pos, const double *basal, double h,
                        double *g_pos, double *g_basal, double *g_h, double *virial, struct ev_prism_ws *ws);

/* Per-cell geometry [nc] (each array optional): apical and basal shoelace
 * area and perimeter, volume, total surface and lateral area, computed with
 * the same geometry as ev_vae_energy. basal NULL = symmetric. */
void ev_vae_cells(const ev_vae_params *p, const ev_tissue *t, const double *pos, const double *basal, double h,
                  double *A_ap, double *P_ap, double *A_bas, double *P_bas, double *V, double *S, double *A_lat);

#endif
