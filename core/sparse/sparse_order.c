/* ev_sparse fill-reducing order: METIS nested dissection of the node graph
 * and the postorder of its elimination tree (see sparse_impl.h). */
#include "sparse_impl.h"

#include "ev_error.h"

#include <metis.h>
#include <stdlib.h>
#include <string.h>

/* METIS's random choices (matchings, initial separators) start from this
 * seed: the same graph gives the same order on every run. */
#define ND_SEED 1

/* Nested-dissection order of the node graph (METIS_NodeND): order[q] = node
 * at position q. METIS gets the graph without self loops and duplicates. */
static int nested_dissection(int nn, const int *ptr, const int *adj, int *order)
{
    int st = EV_OK;
    idx_t *xadj = malloc(((size_t)nn + 1) * sizeof *xadj), *adjncy = malloc(((size_t)ptr[nn] + 1) * sizeof *adjncy);
    idx_t *perm = malloc((size_t)nn * sizeof *perm), *iperm = malloc((size_t)nn * sizeof *iperm);
    int *mark = malloc((size_t)nn * sizeof *mark);
    if (!xadj || !adjncy || !perm || !iperm || !mark) {
        st = ev_error_set(EV_ENOMEM, "out of memory ordering a sparse matrix of %d nodes", nn);
        goto done;
    }
    idx_t ne = 0;
    for (int i = 0; i < nn; i++) mark[i] = -1;
    for (int i = 0; i < nn; i++) {
        xadj[i] = ne;
        mark[i] = i;
        for (int p = ptr[i]; p < ptr[i + 1]; p++)
            if (mark[adj[p]] != i) {
                mark[adj[p]] = i;
                adjncy[ne++] = adj[p];
            }
    }
    xadj[nn] = ne;
    idx_t options[METIS_NOPTIONS], nv = nn;
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_NUMBERING] = 0;
    options[METIS_OPTION_SEED] = ND_SEED;
    int r = METIS_NodeND(&nv, xadj, adjncy, NULL, options, perm, iperm);
    if (r != METIS_OK) {
        st = ev_error_set(r == METIS_ERROR_MEMORY ? EV_ENOMEM : EV_EINVAL,
                          "METIS_NodeND failed (status %d) ordering a sparse matrix of %d nodes", r, nn);
        goto done;
    }
    for (int q = 0; q < nn; q++) order[q] = (int)perm[q];
done:
    free(xadj);
    free(adjncy);
    free(perm);
    free(iperm);
    free(mark);
    return st;
}

/* Elimination tree of the node graph in the order order[] (parent[q] is a
 * position, -1 for a root; Liu's walk with a visit stamp), then a depth-first
 * postorder (children in increasing position, roots likewise). */
static int postorder(int nn, const int *ptr, const int *adj, int *order)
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

int ev_sparse_fill_order(int nn, const int *ptr, const int *adj, int *order)
{
    int st = nested_dissection(nn, ptr, adj, order);
    return st ? st : postorder(nn, ptr, adj, order);
}
