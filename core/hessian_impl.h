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

#endif
