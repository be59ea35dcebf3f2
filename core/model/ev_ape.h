/* ev_ape — the 2D area-and-perimeter-elasticity energy with line tensions
 * (SM II of the paper; docs/generator.md):
 *
 *     E = sum_k [ kA (A_k - 1)^2 + (P_k - P0)^2 ] + sum_j dgamma_j l_j
 *
 * and its analytic gradient with respect to every vertex position, on the
 * periodic box (cells may straddle the boundary: every side is the minimum
 * image of its end points' difference).
 *
 * The evaluation is organised in four passes over contiguous arrays:
 *   1. edges: d_e = minimg(r_head - r_tail), l_e = |d_e|, written as the
 *      edge's side entry (d_e, l_e) (below);
 *   2. cells: areas (shoelace on the cumulated side vectors, from the cell's
 *      first vertex) and perimeters (sums of l_e) from the side entries that
 *      the cell-side table lists (d_e for e's left cell, -d_e for its right),
 *      four cells side by side;
 *   3. edges: with c_k = 2 kA (A_k - 1) and
 *      T_e = dgamma_e + 2 (P_L - P0) + 2 (P_R - P0) (L, R = cells left and
 *      right of e), u_e = d_e / l_e and rot(d) = (d_y, -d_x), the edge's
 *      contributions
 *          to its tail: -T_e u_e + (c_L - c_R)/2 rot(d_e)
 *          to its head: +T_e u_e + (c_L - c_R)/2 rot(d_e)
 *      which is sum_k c_k dA_k/dr + 2 (P_k - P0) dP_k/dr + dgamma dl/dr
 *      regrouped by edge (a side's shoelace term moves both its end points);
 *   4. vertices: dE/dr_v = sum of the contributions of v's edges, added in
 *      increasing edge index (so the sums do not depend on the pass order).
 * Every floating-point operation and the order of every sum are fixed by
 * these formulas (no reassociation, no fused multiply-add), so the SIMD
 * kernels (SSE2 on x86-64, AVX2 where the processor has it) and the scalar
 * ones give the same bits.
 *
 * Side entries (layout contract): es[e] = (d_e.x, d_e.y, l_e, l_e), four
 * doubles per edge, written by the edge passes (one contiguous store per
 * edge), the row es[ne] (ne: the workspace's edge capacity) all zero.
 * Cell-side table: cells go in blocks of four (block b = c / 4 holds cells
 * 4b .. 4b+3); block b owns rows j = 0 .. cap_b - 1 of 4 ints each,
 * starting at boff[b] (cap_b = (boff[b+1] - boff[b]) / 4):
 *     sidx[boff[c/4] + 4 j + c%4]
 * codes side j (vertex j -> j+1) of cell c: 4e when c is edge e's left cell
 * (the side is +d_e), 4e + 1 when its right (-d_e), 4 ne (the zero row) for
 * j >= cell_n[c]; code & ~1 is the entry's offset in es (in doubles), bit 0
 * the sign. The cell passes read four cells' side j together. Every cell of
 * block b has cell_n <= cap_b; cap_b is the largest side count in the block
 * plus one spare row when the table is laid out (at most EV_MAX_SIDES). The
 * table depends on the topology only; it and the per-vertex incidence lists
 * (vh_off, vh) are derived from the tissue's edge arrays by
 * ev_ape_work_bind and repaired after a T1 by ev_ape_work_rebind_cells /
 * _vertices; when a T1 gives a cell more sides than its block has rows, the
 * whole table is laid out anew (O(N), rare). The layout moves no arithmetic:
 * the results are the same bits for any layout.
 *
 * Requires the tissue's derived edge arrays (ev_tissue_build_edges). Arrays:
 * area[nc], perim[nc], grad[nv][2], tension[ne] (NULL = 0). */
#ifndef EV_APE_H
#define EV_APE_H

#include "ev_tissue.h"

#include <stddef.h>

typedef struct ev_ape_params {
    double kA; /* area modulus (paper: 100) */
    double P0; /* preferred perimeter (paper: 3.72) */
} ev_ape_params;

/* Scratch and topology tables for ne edges, nc cells (and, once bound, nv
 * vertices). Owned arrays; sizes rounded up to whole SIMD blocks. */
typedef struct ev_ape_work {
    int ne, nc;       /* capacity [edges], [cells] */
    int nv;           /* vertices the incidence lists were made for (0: none yet) */
    int deg3;         /* 1 when every vertex is three-fold (lists at 3 v; T1s keep degrees) */
    double *area;     /* [nc] signed cell areas */
    double *perim;    /* [nc] cell perimeters */
    double *ap;       /* [nc][2] (area, perim) again, interleaved for the AVX2 contribution
                         passes; written by the AVX2 cell pass and the scalar one (SSE2 path: unused) */
    double *es;       /* [ne + 1][4] side entries (d_e.x, d_e.y, l_e, l_e), see above */
    int *sidx;        /* cell-side table (see above): boff[nblocks] (+1) ints in use */
    size_t sidx_n;    /* ints allocated in sidx */
    int *boff;        /* [nblocks(nc) + 1] first int of each block's rows in sidx */
    long layouts;     /* times the side table was laid out (bind + T1 overflows) */
    ptrdiff_t *pv;    /* [ne][2] 2 * edge_v: offsets of each edge's end points in the positions */
    double *contrib;  /* [ne][4] gradient contributions: tail (x, y), head (x, y) */
    int *vh_off;      /* [nv + 1] start of each vertex's list in vh */
    int *vh;          /* [2 ne] 4 e (v is e's tail) or 4 e + 2 (head), increasing e */
} ev_ape_work;

ev_ape_work *ev_ape_work_alloc(int ne, int nc); /* NULL on failure (message set) */
void ev_ape_work_free(ev_ape_work *w);          /* NULL is a no-op */

/* Derive the cell-side table and the vertex incidence lists from t (edges
 * built); the side entries are written by the next edge pass. EV_EINVAL if
 * w does not fit t, EV_ETOPOLOGY if an edge has the same cell on both sides,
 * EV_ENOMEM. */
int ev_ape_work_bind(ev_ape_work *w, const ev_tissue *t);
/* After a topology change (T1) confined to the listed cells / vertices:
 * rebuild their rows of the cell-side table / their incidence lists (the
 * side entries of the edges whose end points moved are the caller's: one
 * ev_ape_edge_vector1 each). If a listed cell no longer fits its block, the
 * table is laid out anew (EV_ENOMEM if it cannot grow; w is then unusable
 * until the next successful bind). */
int ev_ape_work_rebind_cells(ev_ape_work *w, const ev_tissue *t, const int *cells, int ncells);
void ev_ape_work_rebind_vertices(ev_ape_work *w, const ev_tissue *t, const int *verts, int nverts);

/* Pass 1 for all edges from positions p ([nv][2]): the side entries w->es.
 * If shortlist is not NULL, the edges with l_e < lth are listed there in
 * increasing order and their number returned (0 otherwise). Exact minimum
 * image for any positions; fastest when positions are wrapped into the box. */
int ev_ape_edge_vectors(const ev_tissue *t, const double *p, ev_ape_work *w, double lth, int *shortlist);

/* Pass 1 for edge e only (after a local change). */
void ev_ape_edge_vector1(const ev_tissue *t, const double *p, ev_ape_work *w, int e);

/* Pass 2: w->area, w->perim from the side entries. */
void ev_ape_cell_geometry(const ev_tissue *t, ev_ape_work *w);

/* Energy from geometry already computed (tension may be NULL). */
double ev_ape_energy_geom(const ev_tissue *t, const ev_ape_params *par, const double *tension,
                          const ev_ape_work *w);

/* Length of edge e as the last edge pass (or ev_ape_edge_vector1) left it. */
static inline double ev_ape_edge_len(const ev_ape_work *w, int e) { return w->es[4 * (size_t)e + 2]; }

/* Passes 3 and 4: the gradient dE/dr ([nv][2], overwritten). */
void ev_ape_gradient(const ev_tissue *t, const ev_ape_params *par, const double *tension, ev_ape_work *w,
                     double *grad);

/* Passes 3 and 4 fused with an explicit Euler step: p <- p - dt dE/dr, each
 * coordinate then wrapped once into [0, L) (x < 0: + L; x >= L: - L). */
void ev_ape_descend(const ev_tissue *t, const ev_ape_params *par, const double *tension, ev_ape_work *w,
                    double *p, double dt);

/* Energy at positions p; if grad is not NULL, also the gradient ([nv][2],
 * overwritten). Binds w to t first (so any tissue of at most w's sizes).
 * w must fit t (EV_EINVAL otherwise, energy NAN). */
double ev_ape_energy(const ev_tissue *t, const double *p, const ev_ape_params *par,
                     const double *tension, ev_ape_work *w, double *grad);

#endif
