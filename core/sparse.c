/* ev_sparse — see ev_sparse.h. */
#include "ev_sparse.h"

#include "ev_error.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct ev_sparse {
    int m;              /* order */
    int *perm, *iperm;  /* [m] permuted position -> unknown, unknown -> position */
    /* A: upper triangle of P A P^T by columns, rows sorted */
    int *Ap, *Ai;       /* [m+1], [nnz] */
    double *Ax;         /* [nnz] */
    /* L D L^T */
    int *parent;        /* [m] elimination tree */
    int *Lp, *Lnz, *Li; /* [m+1], [m], [nnz_L] */
    double *Lx, *D;     /* [nnz_L], [m] */
    double *Y;          /* [m] scratch (kept zero between uses) */
    int *flag, *pattern, *stack; /* [m] scratch */
    double *w;          /* [m] solve scratch */
};

/* ---- exact minimum-degree order of the node graph (bitset elimination graph) ---- */

static int popcount64(uint64_t x) { return __builtin_popcountll(x); }

static int min_degree_order(int nn, const int *ptr, const int *adj, int *order)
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

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return (x > y) - (x < y);
}

/* Elimination tree and column counts of L (the classic symbolic pass: walk
 * up the tree from every off-diagonal row of column k until a node already
 * visited for k). */
static void symbolic(ev_sparse *s)
{
    const int m = s->m;
    for (int k = 0; k < m; k++) {
        s->parent[k] = -1;
        s->flag[k] = k;
        s->Lnz[k] = 0;
        for (int p = s->Ap[k]; p < s->Ap[k + 1]; p++) {
            int i = s->Ai[p];
            while (i < k && s->flag[i] != k) {
                if (s->parent[i] == -1) s->parent[i] = k;
                s->Lnz[i]++;
                s->flag[i] = k;
                i = s->parent[i];
            }
        }
    }
    s->Lp[0] = 0;
    for (int k = 0; k < m; k++) s->Lp[k + 1] = s->Lp[k] + s->Lnz[k];
}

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
    if (min_degree_order(nnode, adj_ptr, adj, order)) goto fail;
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
            qsort(s->Ai + start, nnz - start, sizeof(int), cmp_int);
            size_t w = start; /* drop duplicate neighbours */
            for (size_t p = start; p < nnz; p++)
                if (p == start || s->Ai[p] != s->Ai[w - 1]) s->Ai[w++] = s->Ai[p];
            nnz = w;
        }
    }
    s->Ap[m] = (int)nnz;
    s->Ax = calloc(nnz ? nnz : 1, sizeof(double));
    s->parent = malloc((size_t)m * sizeof(int));
    s->Lp = malloc(((size_t)m + 1) * sizeof(int));
    s->Lnz = malloc((size_t)m * sizeof(int));
    s->flag = malloc((size_t)m * sizeof(int));
    s->pattern = malloc((size_t)m * sizeof(int));
    s->stack = malloc((size_t)m * sizeof(int));
    s->D = malloc((size_t)m * sizeof(double));
    s->Y = calloc((size_t)m, sizeof(double));
    s->w = malloc((size_t)m * sizeof(double));
    if (!s->Ax || !s->parent || !s->Lp || !s->Lnz || !s->flag || !s->pattern || !s->stack || !s->D || !s->Y || !s->w)
        goto nomem;
    symbolic(s);
    size_t nl = (size_t)s->Lp[m];
    s->Li = malloc((nl ? nl : 1) * sizeof(int));
    s->Lx = malloc((nl ? nl : 1) * sizeof(double));
    if (!s->Li || !s->Lx) goto nomem;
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
    free(s->parent);
    free(s->Lp);
    free(s->Lnz);
    free(s->Li);
    free(s->Lx);
    free(s->D);
    free(s->Y);
    free(s->flag);
    free(s->pattern);
    free(s->stack);
    free(s->w);
    free(s);
}

int ev_sparse_order(const ev_sparse *s) { return s->m; }
size_t ev_sparse_nnz(const ev_sparse *s) { return (size_t)s->Ap[s->m]; }
size_t ev_sparse_nnz_L(const ev_sparse *s) { return (size_t)s->Lp[s->m]; }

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

static int slot(const ev_sparse *s, int i, int j)
{
    if (i < 0 || j < 0 || i >= s->m || j >= s->m) return -1;
    int pi = s->iperm[i], pj = s->iperm[j];
    return pi <= pj ? find(s, pi, pj) : find(s, pj, pi);
}

int ev_sparse_add(ev_sparse *s, int i, int j, double v)
{
    int p = slot(s, i, j);
    if (p < 0) return -1;
    s->Ax[p] += v;
    return 0;
}

double ev_sparse_get(const ev_sparse *s, int i, int j)
{
    int p = slot(s, i, j);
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
    if (nmod) *nmod = 0;
    const int m = s->m;
    double *Y = s->Y;
    for (int k = 0; k < m; k++) {
        /* row k of L: solve L[0:k,0:k] D y = A[0:k,k] over the tree reach */
        int top = m;
        s->flag[k] = k;
        s->Lnz[k] = 0;
        for (int p = s->Ap[k]; p < s->Ap[k + 1]; p++) {
            int i = s->Ai[p];
            Y[i] += s->Ax[p];
            int len = 0;
            while (i < k && s->flag[i] != k) {
                s->stack[len++] = i;
                s->flag[i] = k;
                i = s->parent[i];
            }
            while (len > 0) s->pattern[--top] = s->stack[--len];
        }
        double d = Y[k] + shift;
        Y[k] = 0.0;
        for (int t = top; t < m; t++) {
            int i = s->pattern[t];
            double yi = Y[i];
            Y[i] = 0.0;
            int p0 = s->Lp[i], p1 = p0 + s->Lnz[i];
            for (int p = p0; p < p1; p++) Y[s->Li[p]] -= s->Lx[p] * yi;
            double lki = yi / s->D[i];
            d -= lki * yi;
            s->Li[p1] = k;
            s->Lx[p1] = lki;
            s->Lnz[i]++;
        }
        if (delta > 0.0 && !(d >= delta)) { /* modified factor: pivot max(|d|, delta) */
            d = isfinite(d) ? fmax(fabs(d), delta) : delta;
            if (nmod) (*nmod)++;
        }
        if (!(d > 0.0)) {
            /* leave the scratch clean for the next attempt */
            for (int t = top; t < m; t++) Y[s->pattern[t]] = 0.0;
            return ev_error_set(EV_ENOCONV, "matrix not positive definite (pivot %d of %d: %g)", k, m, d);
        }
        s->D[k] = d;
    }
    return EV_OK;
}

void ev_sparse_solve(ev_sparse *s, const double *b, double *x)
{
    const int m = s->m;
    double *w = s->w;
    for (int k = 0; k < m; k++) w[k] = b[s->perm[k]];
    for (int j = 0; j < m; j++) { /* L w = b: column j of L holds rows > j */
        double wj = w[j];
        for (int p = s->Lp[j]; p < s->Lp[j] + s->Lnz[j]; p++) w[s->Li[p]] -= s->Lx[p] * wj;
    }
    for (int k = 0; k < m; k++) w[k] /= s->D[k];
    for (int j = m - 1; j >= 0; j--) { /* L^T x = w */
        double wj = w[j];
        for (int p = s->Lp[j]; p < s->Lp[j] + s->Lnz[j]; p++) wj -= s->Lx[p] * w[s->Li[p]];
        w[j] = wj;
    }
    for (int k = 0; k < m; k++) x[s->perm[k]] = w[k];
}

double ev_sparse_factor_flops(const ev_sparse *s)
{
    double f = 0.0;
    for (int j = 0; j < s->m; j++) {
        double c = s->Lp[j + 1] - s->Lp[j];
        f += c * (c + 3.0) / 2.0 * 2.0; /* column j: c divisions-ish + c(c+1)/2 multiply-adds */
    }
    return f;
}
