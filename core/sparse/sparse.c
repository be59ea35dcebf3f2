/* ev_sparse — see ev_sparse.h. */
#include "sparse_impl.h"

#include "ev_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

ev_sparse *ev_sparse_alloc_graph(int nnode, int block, const int *adj_ptr, const int *adj)
{
    if (nnode < 1 || block < 1) {
        ev_error_set(EV_EINVAL, "bad sparse pattern (%d nodes, block %d)", nnode, block);
        return NULL;
    }
    ev_sparse *s = calloc(1, sizeof *s);
    int *order = malloc((size_t)nnode * sizeof *order), *npos = malloc((size_t)nnode * sizeof *npos);
    if (!s || !order || !npos) goto nomem;
    const int m = nnode * block;
    s->m = m;
    if (ev_sparse_fill_order(nnode, adj_ptr, adj, order)) goto fail;
    for (int q = 0; q < nnode; q++) npos[order[q]] = q;
    s->perm = malloc((size_t)m * sizeof(int));
    s->iperm = malloc((size_t)m * sizeof(int));
    s->Ap = malloc(((size_t)m + 1) * sizeof(int));
    if (!s->perm || !s->iperm || !s->Ap) goto nomem;
    for (int q = 0; q < nnode; q++)
        for (int r = 0; r < block; r++) {
            s->perm[q * block + r] = order[q] * block + r;
            s->iperm[order[q] * block + r] = q * block + r;
        }
    /* column counts: node column q holds the nodes at positions <= q among
     * itself and its neighbours; within a node the upper block triangle */
    size_t nnz = 0, cap = 0;
    for (int i = 0; i < nnode; i++) cap += (size_t)(adj_ptr[i + 1] - adj_ptr[i]) + 1;
    cap *= (size_t)block * block;
    s->Ai = malloc(cap * sizeof(int));
    if (!s->Ai) goto nomem;
    for (int q = 0; q < nnode; q++) {
        int v = order[q];
        for (int r = 0; r < block; r++) {
            int col = q * block + r;
            s->Ap[col] = (int)nnz;
            size_t start = nnz;
            for (int p = adj_ptr[v]; p < adj_ptr[v + 1]; p++) {
                int u = adj[p];
                if (u == v || npos[u] > q) continue;
                for (int rr = 0; rr < block; rr++) s->Ai[nnz++] = npos[u] * block + rr;
            }
            for (int rr = 0; rr <= r; rr++) s->Ai[nnz++] = q * block + rr;
            qsort(s->Ai + start, nnz - start, sizeof(int), ev_sparse_cmp_int);
            size_t w = start; /* drop duplicate neighbours */
            for (size_t p = start; p < nnz; p++)
                if (p == start || s->Ai[p] != s->Ai[w - 1]) s->Ai[w++] = s->Ai[p];
            nnz = w;
        }
    }
    s->Ap[m] = (int)nnz;
    s->Ax = calloc(nnz ? nnz : 1, sizeof(double));
    if (!s->Ax) goto nomem;
    if (ev_sparse_analyse(s)) goto fail;
    free(order);
    free(npos);
    return s;
nomem:
    ev_error_set(EV_ENOMEM, "out of memory allocating a sparse matrix of %d nodes", nnode);
fail:
    free(order);
    free(npos);
    ev_sparse_free(s);
    return NULL;
}

void ev_sparse_free(ev_sparse *s)
{
    if (!s) return;
    free(s->perm);
    free(s->iperm);
    free(s->Ap);
    free(s->Ai);
    free(s->Ax);
    free(s->sfirst);
    free(s->rowp);
    free(s->rows);
    free(s->lxp);
    free(s->colsup);
    free(s->ap);
    free(s->asrc);
    free(s->adst);
    free(s->Lx);
    free(s->map);
    free(s->rel);
    free(s->head);
    free(s->next);
    free(s->pos);
    free(s->C);
    free(s->w);
    free(s);
}

int ev_sparse_order(const ev_sparse *s) { return s->m; }
size_t ev_sparse_nnz(const ev_sparse *s) { return (size_t)s->Ap[s->m]; }
size_t ev_sparse_nnz_L(const ev_sparse *s) { return s->nnz_L; }

void ev_sparse_zero(ev_sparse *s) { memset(s->Ax, 0, (size_t)s->Ap[s->m] * sizeof *s->Ax); }

/* Index of permuted entry (row i, column j), i <= j, or -1. */
static int find(const ev_sparse *s, int i, int j)
{
    int lo = s->Ap[j], hi = s->Ap[j + 1] - 1;
    while (lo <= hi) {
        int mid = (lo + hi) / 2, r = s->Ai[mid];
        if (r == i) return mid;
        if (r < i) lo = mid + 1;
        else hi = mid - 1;
    }
    return -1;
}

int ev_sparse_index(const ev_sparse *s, int i, int j)
{
    if (i < 0 || j < 0 || i >= s->m || j >= s->m) return -1;
    int pi = s->iperm[i], pj = s->iperm[j];
    return pi <= pj ? find(s, pi, pj) : find(s, pj, pi);
}

int ev_sparse_add(ev_sparse *s, int i, int j, double v)
{
    int p = ev_sparse_index(s, i, j);
    if (p < 0) return -1;
    s->Ax[p] += v;
    return 0;
}

double *ev_sparse_values(ev_sparse *s) { return s->Ax; }

double ev_sparse_get(const ev_sparse *s, int i, int j)
{
    int p = ev_sparse_index(s, i, j);
    return p < 0 ? 0.0 : s->Ax[p];
}

void ev_sparse_mul(const ev_sparse *s, const double *x, double *y)
{
    const int m = s->m;
    memset(y, 0, (size_t)m * sizeof *y);
    for (int j = 0; j < m; j++) {
        int uj = s->perm[j];
        for (int p = s->Ap[j]; p < s->Ap[j + 1]; p++) {
            int ui = s->perm[s->Ai[p]];
            y[ui] += s->Ax[p] * x[uj];
            if (ui != uj) y[uj] += s->Ax[p] * x[ui];
        }
    }
}

int ev_sparse_factor(ev_sparse *s, double shift) { return ev_sparse_factor_modified(s, shift, 0.0, NULL); }

int ev_sparse_factor_modified(ev_sparse *s, double shift, double delta, int *nmod)
{
    return ev_sparse_factor_numeric(s, shift, delta, nmod);
}

double ev_sparse_factor_flops(const ev_sparse *s) { return s->flops; }
