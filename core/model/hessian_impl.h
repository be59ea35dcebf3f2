/* Internals shared by the Hessian assemblies (hessian.c, hessian_asym.c). */
#ifndef EV_HESSIAN_IMPL_H
#define EV_HESSIAN_IMPL_H

#include "ev_hessian.h"

#include <stddef.h>

struct ev_hessian_map {
    size_t *start; /* [nc + 1] first position of cell c in idx */
    int *idx;      /* value positions, cell by cell */
};

/* The value positions of cell c's upper triangle, row by row. */
static inline const int *ev_hessian_map_cell(const ev_hessian_map *map, size_t c) { return map->idx + map->start[c]; }

/* Global unknown of a cell's local unknown i (cell vertices cv[n]): i < 2n is
 * coordinate i % 2 of apical vertex cv[i / 2] (unknown 2 v + k), 2n <= i < 4n
 * that of basal vertex cv[(i - 2n) / 2] (node nv + v: unknown 2 (nv + v) + k). */
static inline int ev_hessian_local_unknown(const ev_tissue *t, const int *cv, int n, int i)
{
    return i < 2 * n ? 2 * cv[i / 2] + i % 2 : 2 * (t->nv + cv[(i - 2 * n) / 2]) + i % 2;
}

/* Local gradient out [4n+1] of one geometric quantity of an asymmetric prism
 * from its point gradient g[2n][3] (ev_prism.h): the in-plane components in
 * the local unknowns of ev_hessian_local_unknown, the apical z components
 * summed into the height entry 4n. */
static inline void ev_hessian_local_grad(int n, const double *g, double *out)
{
    double gh = 0.0;
    for (int i = 0; i < 2 * n; i++) {
        out[2 * i] = g[3 * i];
        out[2 * i + 1] = g[3 * i + 1];
        if (i < n) gh += g[3 * i + 2];
    }
    out[4 * n] = gh;
}

/* Add the upper triangle of an asymmetric cell's local block H [m][m]
 * (row-major, m = 4n + 1, the height last; cell vertices cv[n]) into K:
 * through the cell's map positions q, or searched when q is NULL; its height
 * column into hcol [nv][4] (may be NULL). Returns the h-h corner. */
static inline double ev_hessian_add_cell_asym(const ev_tissue *t, const int *cv, int n, const double *H, ev_sparse *K,
                                              const int *q, double *hcol)
{
    const size_t m = 4 * (size_t)n + 1;
    double *Kx = ev_sparse_values(K);
    for (int i = 0; i < 4 * n; i++) {
        const int gi = ev_hessian_local_unknown(t, cv, n, i);
        if (q)
            for (int k = i; k < 4 * n; k++) Kx[*q++] += H[i * m + k];
        else
            for (int k = i; k < 4 * n; k++) ev_sparse_add(K, gi, ev_hessian_local_unknown(t, cv, n, k), H[i * m + k]);
        if (hcol) hcol[gi] += H[i * m + 4 * n];
    }
    return H[(m - 1) * m + m - 1];
}

/* The length Hessian (I - e e^T) s / l of the side from point (xj, yj) to
 * (xn, yn) (entries of a row-major matrix H with leading dimension ld;
 * the side vector (ex, ey), l > 0) added to the upper triangle (row <=
 * column) of its four blocks: +M on the two diagonal ones, -M between. */
static inline void ev_hessian_add_side(double *H, int ld, int xj, int yj, int xn, int yn, double ex, double ey,
                                       double l, double s)
{
    double ux = ex / l, uy = ey / l;
    s /= l;
    double Mxx = s * (1.0 - ux * ux), Myy = s * (1.0 - uy * uy), Mxy = -s * ux * uy;
    H[xj * ld + xj] += Mxx;
    H[yj * ld + yj] += Myy;
    H[xj * ld + yj] += Mxy;
    H[xn * ld + xn] += Mxx;
    H[yn * ld + yn] += Myy;
    H[xn * ld + yn] += Mxy;
    const int rj[2] = {xj, yj}, rn[2] = {xn, yn};
    const double Mb[2][2] = {{Mxx, Mxy}, {Mxy, Myy}};
    for (int p = 0; p < 2; p++)
        for (int q = 0; q < 2; q++) {
            int r = rj[p], col = rn[q];
            if (r < col) H[r * ld + col] -= Mb[p][q];
            else H[col * ld + r] -= Mb[p][q];
        }
}

#endif
