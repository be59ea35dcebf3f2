/* ev_ape — the 2D area-and-perimeter-elasticity energy with line tensions
 * (DESIGN §2.1, SM II):
 *
 *     E = sum_k [ kA (A_k - 1)^2 + (P_k - P0)^2 ] + sum_j dgamma_j l_j
 *
 * and its analytic gradient with respect to every vertex position, on the
 * periodic box (cells may straddle the boundary: every side is the minimum
 * image of its end points' difference).
 *
 * The evaluation is organised per edge, once per call:
 *   1. edge vectors d_e = minimg(r_head - r_tail) and lengths l_e;
 *   2. cell areas (shoelace on the cumulated side vectors) and perimeters
 *      (sums of l_e) from the edge vectors, no per-cell unwrap;
 *   3. the gradient, scattered edge by edge. Writing c_k = 2 kA (A_k - 1) and
 *      T_e = dgamma_e + 2 (P_L - P0) + 2 (P_R - P0) (L, R = cells left and
 *      right of e), with u_e = d_e / l_e and rot(d) = (d_y, -d_x):
 *          dE/dr_tail += -T_e u_e + (c_L - c_R)/2 rot(d_e)
 *          dE/dr_head += +T_e u_e + (c_L - c_R)/2 rot(d_e)
 *      which is sum_k c_k dA_k/dr + 2 (P_k - P0) dP_k/dr + dgamma dl/dr
 *      regrouped by edge (a side's shoelace term moves both its end points).
 *
 * Requires the tissue's derived edge arrays (ev_tissue_build_edges). Arrays:
 * d[ne][2], len[ne], area[nc], perim[nc], grad[nv][2], tension[ne] (NULL = 0). */
#ifndef EV_APE_H
#define EV_APE_H

#include "ev_tissue.h"

typedef struct ev_ape_params {
    double kA; /* area modulus (paper: 100) */
    double P0; /* preferred perimeter (paper: 3.72) */
} ev_ape_params;

/* Edge vectors and lengths from positions p ([nv][2]). Exact minimum image for
 * any positions; fastest when positions are wrapped into the box. */
void ev_ape_edge_vectors(const ev_tissue *t, const double *p, double *d, double *len);

/* Recompute edge e's vector and length only (after a local change). */
void ev_ape_edge_vector1(const ev_tissue *t, const double *p, int e, double *d, double *len);

/* Cell areas (signed, positive counter-clockwise) and perimeters from the edge
 * vectors and lengths. */
void ev_ape_cell_geometry(const ev_tissue *t, const double *d, const double *len, double *area,
                          double *perim);

/* Energy from geometry already computed (tension may be NULL). */
double ev_ape_energy_geom(const ev_tissue *t, const ev_ape_params *par, const double *tension,
                          const double *len, const double *area, const double *perim);

/* Gradient dE/dr ([nv][2], overwritten) from geometry already computed. */
void ev_ape_gradient_geom(const ev_tissue *t, const ev_ape_params *par, const double *tension,
                          const double *d, const double *len, const double *area,
                          const double *perim, double *grad);

/* Scratch arrays for the one-call interface; sized for ne edges, nc cells. */
typedef struct ev_ape_work {
    int ne, nc;
    double *d, *len, *area, *perim;
} ev_ape_work;

ev_ape_work *ev_ape_work_alloc(int ne, int nc); /* NULL on failure (message set) */
void ev_ape_work_free(ev_ape_work *w);          /* NULL is a no-op */

/* Energy at positions p; if grad is not NULL, also the gradient ([nv][2],
 * overwritten). w must fit t (EV_EINVAL otherwise, energy NAN). */
double ev_ape_energy(const ev_tissue *t, const double *p, const ev_ape_params *par,
                     const double *tension, ev_ape_work *w, double *grad);

#endif
