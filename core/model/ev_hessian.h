/* ev_hessian — analytic Hessians of energies that are sums of per-cell
 * functions of the cell's in-plane area A, perimeter P and one shared
 * height h: the symmetric-prism VAE energy (closed form V = A h,
 * S = 2A + P h, A_lat = P h; ev_vae.h) and the projected model (ev_projected.h).
 *
 * For a cell energy E(A, P, h) the vertex block is
 *   E_AA gA gA^T + E_AP (gA gP^T + gP gA^T) + E_PP gP gP^T + E_A d2A + E_P d2P
 * with gA, gP the polygon gradients, d2A the constant shoelace Hessian
 * (d2A/dx_j dy_{j+1} = 1/2, d2A/dy_j dx_{j+1} = -1/2) and d2P the sum over
 * sides of the length Hessian (I - e e^T)/l in the four blocks of the side's
 * end points; the height column is E_Ah gA + E_Ph gP and the corner E_hh.
 * Checked against finite differences of the analytic gradient (tests/relax3d).
 *
 * Asymmetric prisms (SM I geometry, apical and basal vertices independent):
 * ev_hessian_eval_asym, exact as well: outer products of the gradients of V,
 * S and P plus their second derivatives (ev_prism_cell_hess and the side-length
 * Hessians; hessian_asym.c states the formula). */
#ifndef EV_HESSIAN_H
#define EV_HESSIAN_H

#include "ev_sparse.h"
#include "ev_tissue.h"
#include "ev_vae.h"
#include "ev_projected.h"

/* First and second derivatives of one cell's energy with respect to its
 * area A, perimeter P and the height h. */
typedef struct ev_cell_d2 {
    double A, P, h, AA, AP, PP, Ah, Ph, hh;
} ev_cell_d2;

/* Symmetric-prism VAE cell (includes the cell's share kh (h - h0)^2 of the
 * height penalty and the kP apical-perimeter term). */
void ev_hessian_vae_cell(const ev_vae_params *p, double A, double P, double h, ev_cell_d2 *d);
/* Projected-model cell kA (A - 1)^2 + (P - p0)^2 (no h: the h entries are 0). */
void ev_hessian_projected_cell(const ev_projected_params *p, double A, double P, ev_cell_d2 *d);

/* The vertex-graph pattern of t (vertices sharing a cell couple), block 2:
 * unknown 2v + k is coordinate k of vertex v. NULL on failure. */
ev_sparse *ev_hessian_pattern(const ev_tissue *t);
/* The same with `layers` = 1 (as above) or 2: nodes 0 .. nv-1 are the apical
 * vertices, nv .. 2nv-1 the basal ones (unknown 2 (nv + v) + k), and both
 * layers of the vertices of a cell couple (asymmetric prisms). */
ev_sparse *ev_hessian_pattern_layers(const ev_tissue *t, int layers);

/* Where each cell's block goes in K: for every cell c (n sides, m = 2n
 * unknowns) the m (m + 1) / 2 value positions (ev_sparse_index) of its upper
 * triangle, row by row, so that the assembly needs no search. Built once per
 * (tissue topology, pattern); NULL on failure (message set). */
typedef struct ev_hessian_map ev_hessian_map;
ev_hessian_map *ev_hessian_map_alloc(const ev_tissue *t, const ev_sparse *K);
/* For a pattern of ev_hessian_pattern_layers(t, layers): m = 2 layers n
 * unknowns per cell, apical ones first (ev_hessian_eval_asym's order). */
ev_hessian_map *ev_hessian_map_alloc_layers(const ev_tissue *t, const ev_sparse *K, int layers);
void ev_hessian_map_free(ev_hessian_map *map); /* NULL is a no-op */

/* Hessian of the model at positions pos[nv][2] (and height h): K (pattern of
 * ev_hessian_pattern(t)) is overwritten with the vertex block; when hcol
 * [nv][2] is not NULL it receives d2W/dpos dh and *hh d2W/dh2. vae NULL
 * selects the projected model with proj. map (from ev_hessian_map_alloc(t,
 * K), or NULL to search K's pattern for every entry) gives the same values. */
void ev_hessian_eval(const ev_tissue *t, const ev_vae_params *vae, const ev_projected_params *proj,
                     const double *pos, double h, ev_sparse *K, const ev_hessian_map *map, double *hcol,
                     double *hh);

/* The Gauss-Newton matrix of the projected model: w = |F|^2 with the
 * residuals F = (sqrt(kA) (A_k - 1), P_k - p0) of every cell, and K (pattern
 * of ev_hessian_pattern(t)) = 2 J^T J = sum_k [2 kA gA gA^T + 2 gP gP^T]:
 * the Hessian of ev_hessian_eval without the terms E_A d2A + E_P d2P, which
 * vanish where every residual does (a compatible state). Positive
 * semidefinite. map as for ev_hessian_eval. The compatibility solve of
 * ev_relax_decide uses it. */
void ev_hessian_eval_gauss_newton(const ev_tissue *t, const ev_projected_params *proj, const double *pos,
                                  ev_sparse *K, const ev_hessian_map *map);

/* Hessian of the symmetric-prism VAE energy (closed-form geometry, not
 * p->asymmetric nor p->general) in a box scaled isotropically by lambda:
 * W(x, h, sigma) = W(lambda x, h) with sigma = ln lambda, x the positions in
 * the frame of the box at lambda = 1 (ev_relax's free box). pos [nv][2] are
 * the scaled positions r = lambda x, in t's box (which must be the scaled
 * box); on return, all in the units of x, h and sigma:
 *   K (pattern of ev_hessian_pattern(t)) = d2W/dx2 = lambda^2 d2W/dr2;
 *   hcol [nv][2] = d2W/dx dh = lambda d2W/dr dh;
 *   scol [nv][2] = d2W/dx dsigma = lambda sum_cells [(2 E_A + 2A E_AA + P E_AP) gA
 *                                                  + (E_P + 2A E_AP + P E_PP) gP];
 *   corner = {d2W/dh2, d2W/dh dsigma, d2W/dsigma2} with
 *     d2W/dh dsigma = sum_cells 2A E_Ah + P E_Ph,
 *     d2W/dsigma2 = sum_cells 4A^2 E_AA + 4AP E_AP + P^2 E_PP + 4A E_A + P E_P
 * (A, P, gA, gP of the scaled cells; E_* of ev_hessian_vae_cell: a cell's
 * A scales as lambda^2, P as lambda, so dA/dsigma = 2A, dP/dsigma = P).
 * hcol, scol and corner must not be NULL. map as for ev_hessian_eval. With
 * lambda = 1, K and hcol are those of ev_hessian_eval. */
void ev_hessian_eval_box(const ev_tissue *t, const ev_vae_params *p, const double *pos, double lambda, double h,
                         ev_sparse *K, const ev_hessian_map *map, double *hcol, double *scol, double corner[3]);

/* Hessian of the asymmetric-prism VAE energy (p->asymmetric; every term of
 * ev_vae.h) at apical pos[nv][2], basal basal[nv][2] and height h: K (pattern
 * of ev_hessian_pattern_layers(t, 2)) is overwritten with the vertex block
 * (unknowns: apical 2v + k, basal 2 (nv + v) + k); hcol [nv][4] (may be NULL)
 * receives d2W/du dh in the same order and *hh (may be NULL) d2W/dh2. map from
 * ev_hessian_map_alloc_layers(t, K, 2) or NULL (searched). EV_OK or EV_ENOMEM. */
int ev_hessian_eval_asym(const ev_tissue *t, const ev_vae_params *p, const double *pos, const double *basal, double h,
                         ev_sparse *K, const ev_hessian_map *map, double *hcol, double *hh);

#endif
