/* ev_tissue_contract — see ev_tissue.h. */
#include "ev_tissue.h"

#include "ev_error.h"

#include <stdlib.h>
#include <string.h>

/* Union-find root with path halving. */
static int root(int *up, int v)
{
    while (up[v] != v) v = up[v] = up[up[v]];
    return v;
}

ev_tissue *ev_tissue_contract(const ev_tissue *t, int nside, const int *edges, int *vmap)
{
    if (!t->edge_v) {
        ev_error_set(EV_EINVAL, "ev_tissue_contract needs the tissue's edges (ev_tissue_build_edges)");
        return NULL;
    }
    const int nv = t->nv, nc = t->nc;
    int *up = malloc(((size_t)nv + 1) * sizeof *up);
    ev_tissue *c = NULL;
    if (!up) goto nomem;
    for (int v = 0; v < nv; v++) up[v] = v;
    for (int k = 0; k < nside; k++) {
        const int e = edges[k];
        if (e < 0 || e >= t->ne) {
            free(up);
            ev_error_set(EV_EINVAL, "edge %d to contract is out of range (0..%d)", e, t->ne - 1);
            return NULL;
        }
        int a = root(up, t->edge_v[2 * e]), b = root(up, t->edge_v[2 * e + 1]);
        if (a != b) up[a > b ? a : b] = a < b ? a : b; /* the smaller index represents */
    }
    /* new indices: representatives in increasing order of their old index */
    int nnew = 0;
    for (int v = 0; v < nv; v++) vmap[v] = root(up, v) == v ? nnew++ : -1;
    for (int v = 0; v < nv; v++) vmap[v] = vmap[root(up, v)];
    free(up);
    up = NULL;
    c = ev_tissue_alloc(nnew, nc);
    if (!c) return NULL;
    c->box[0] = t->box[0];
    c->box[1] = t->box[1];
    c->height = t->height;
    /* a group's position: its representative's (the lowest old index, the first one met) */
    int *seen = calloc((size_t)nnew + 1, sizeof *seen);
    if (!seen) goto nomem;
    for (int v = 0; v < nv; v++)
        if (!seen[vmap[v]]) {
            seen[vmap[v]] = 1;
            c->pos[2 * vmap[v]] = t->pos[2 * v];
            c->pos[2 * vmap[v] + 1] = t->pos[2 * v + 1];
        }
    free(seen);
    for (int cell = 0; cell < nc; cell++) {
        const int *cv = t->cell_v + (size_t)cell * EV_MAX_SIDES, n = t->cell_n[cell];
        int *out = c->cell_v + (size_t)cell * EV_MAX_SIDES, m = 0;
        for (int j = 0; j < n; j++) {
            int w = vmap[cv[j]];
            if (m == 0 || out[m - 1] != w) out[m++] = w;
        }
        while (m > 1 && out[m - 1] == out[0]) m--;
        if (m < 3) {
            ev_tissue_free(c);
            ev_error_set(EV_ETOPOLOGY, "contracting the sides leaves cell %d with %d sides", cell, m);
            return NULL;
        }
        c->cell_n[cell] = m;
    }
    if (ev_tissue_build_edges(c)) {
        ev_tissue_free(c);
        return NULL;
    }
    return c;
nomem:
    free(up);
    ev_tissue_free(c);
    ev_error_set(EV_ENOMEM, "out of memory contracting sides of a tissue of %d vertices", nv);
    return NULL;
}
