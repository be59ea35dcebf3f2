/* ev_sparse fill-reducing order: exact minimum degree on the node graph and
 * the postorder of its elimination tree (see sparse_impl.h). */
#include "sparse_impl.h"

#include "ev_error.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ---- exact minimum-degree order of the node graph (bitset elimination graph) ---- */

static int popcount64(uint64_t x) { return __builtin_popcountll(x); }

int ev_sparse_min_degree(int nn, const int *ptr, const int *adj, int *order)
{
    const size_t W = ((size_t)nn + 63) / 64;
    uint64_t *g = calloc((size_t)nn * W, sizeof *g), *nb = calloc(W, sizeof *nb);
    int *deg = malloc((size_t)nn * sizeof *deg);
    char *alive = malloc((size_t)nn);
    if (!g || !nb || !deg || !alive) {
        free(g);
        free(nb);
        free(deg);
        free(alive);
        return ev_error_set(EV_ENOMEM, "out of memory ordering a sparse matrix of %d nodes", nn);
    }
    for (int i = 0; i < nn; i++)
        for (int p = ptr[i]; p < ptr[i + 1]; p++) {
            int j = adj[p];
            if (j == i) continue;
            g[(size_t)i * W + (size_t)j / 64] |= 1ull << (j % 64);
            g[(size_t)j * W + (size_t)i / 64] |= 1ull << (i % 64);
        }
    for (int i = 0; i < nn; i++) {
        int d = 0;
        for (size_t k = 0; k < W; k++) d += popcount64(g[(size_t)i * W + k]);
        deg[i] = d;
        alive[i] = 1;
    }
    for (int s = 0; s < nn; s++) {
        int v = -1;
        for (int i = 0; i < nn; i++)
            if (alive[i] && (v < 0 || deg[i] < deg[v])) v = i;
        order[s] = v;
        alive[v] = 0;
        uint64_t *gv = g + (size_t)v * W;
        memcpy(nb, gv, W * sizeof *nb);
        /* eliminating v joins its neighbours into a clique */
        for (size_t k = 0; k < W; k++)
            for (uint64_t bits = nb[k]; bits; bits &= bits - 1) {
                int u = (int)(k * 64) + __builtin_ctzll(bits);
                uint64_t *gu = g + (size_t)u * W;
                int d = 0;
                for (size_t q = 0; q < W; q++) {
                    gu[q] |= nb[q];
                    if (q == (size_t)u / 64) gu[q] &= ~(1ull << (u % 64));
                    if (q == (size_t)v / 64) gu[q] &= ~(1ull << (v % 64));
                    d += popcount64(gu[q]);
                }
                deg[u] = d;
            }
        memset(gv, 0, W * sizeof *gv);
    }
    free(g);
    free(nb);
    free(deg);
    free(alive);
    return EV_OK;
}

/* Elimination tree of the node graph in the order order[] (parent[q] is a
 * position, -1 for a root; Liu's walk with a visit stamp), then a depth-first
 * postorder (children in increasing position, roots likewise). */
int ev_sparse_postorder(int nn, const int *ptr, const int *adj, int *order)
{
    int *npos = malloc((size_t)nn * sizeof *npos), *parent = malloc((size_t)nn * sizeof *parent);
    int *flag = malloc((size_t)nn * sizeof *flag), *head = malloc((size_t)nn * sizeof *head);
    int *next = malloc((size_t)nn * sizeof *next), *stack = malloc((size_t)nn * sizeof *stack);
    int *out = malloc((size_t)nn * sizeof *out);
    int st = EV_OK;
    if (!npos || !parent || !flag || !head || !next || !stack || !out) {
        st = ev_error_set(EV_ENOMEM, "out of memory ordering a sparse matrix of %d nodes", nn);
        goto done;
    }
    for (int q = 0; q < nn; q++) npos[order[q]] = q;
    for (int k = 0; k < nn; k++) {
        parent[k] = -1;
        flag[k] = k;
        int v = order[k];
        for (int p = ptr[v]; p < ptr[v + 1]; p++) {
            int i = npos[adj[p]];
            while (i < k && flag[i] != k) {
                if (parent[i] == -1) parent[i] = k;
                flag[i] = k;
                i = parent[i];
            }
        }
    }
    /* children lists in increasing order: insert from the largest child down */
    for (int k = 0; k < nn; k++) head[k] = -1;
    for (int k = nn - 1; k >= 0; k--)
        if (parent[k] >= 0) {
            next[k] = head[parent[k]];
            head[parent[k]] = k;
        }
    int n = 0;
    for (int r = 0; r < nn; r++) {
        if (parent[r] >= 0) continue;
        int top = 0;
        stack[top++] = r;
        while (top > 0) {
            int v = stack[top - 1], c = head[v];
            if (c >= 0) { /* descend into the next unvisited child */
                head[v] = next[c];
                stack[top++] = c;
            } else {
                top--;
                out[n++] = order[v];
            }
        }
    }
    memcpy(order, out, (size_t)nn * sizeof *order);
done:
    free(npos);
    free(parent);
    free(flag);
    free(head);
    free(next);
    free(stack);
    free(out);
    return st;
}
