/* ev_sparse — sparse symmetric matrices with a fixed pattern and their
 * LDL^T factorization (for Newton steps on a tissue's Hessian).
 *
 * The pattern is given as a graph of nnode nodes with `block` unknowns each
 * (unknown b*node + r, r < block): node i couples to node j (all block x block
 * entries) when i == j or j is a neighbour of i. At allocation the nodes are
 * put in a fill-reducing order, METIS nested dissection (METIS_NodeND with a
 * fixed seed: the same pattern gives the same order and so the same bits on
 * every run) followed by the postorder of its elimination tree; the unknowns
 * of a node stay together and in their order. The factor's structure is
 * computed once (elimination tree, column counts). Every later factorization
 * is numeric only: A + shift I = L D L^T in the permuted order (supernodal,
 * left-looking; sparse_impl.h), L unit lower triangular.
 *
 * Shapes: order m = block * nnode; the stored values are the upper triangle
 * of the permuted matrix by columns (each unordered pair once). */
#ifndef EV_SPARSE_H
#define EV_SPARSE_H

#include <stddef.h>

typedef struct ev_sparse ev_sparse;

/* Pattern from a symmetric adjacency in CSR form: the neighbours of node i are
 * adj[adj_ptr[i] .. adj_ptr[i+1]-1] (self loops and duplicates are ignored;
 * j in i's list must imply i in j's). NULL on failure (message set). */
ev_sparse *ev_sparse_alloc_graph(int nnode, int block, const int *adj_ptr, const int *adj);
void ev_sparse_free(ev_sparse *s); /* NULL is a no-op */

int ev_sparse_order(const ev_sparse *s);     /* m */
size_t ev_sparse_nnz(const ev_sparse *s);    /* stored entries of A (one triangle) */
size_t ev_sparse_nnz_L(const ev_sparse *s);  /* strictly lower entries of L */
double ev_sparse_factor_flops(const ev_sparse *s); /* floating-point operations of one factorization */

/* Set every value to zero. */
void ev_sparse_zero(ev_sparse *s);
/* Entry (i, j) (and so (j, i)) += v, i and j unknowns in 0..m-1. Returns 0,
 * or -1 when (i, j) is not in the pattern. */
int ev_sparse_add(ev_sparse *s, int i, int j, double v);
/* Position of entry (i, j) in the value array (ev_sparse_values), or -1 when
 * it is not in the pattern: for callers that add to the same entries many
 * times (a Hessian assembled at every Newton step). */
int ev_sparse_index(const ev_sparse *s, int i, int j);
/* The value array [ev_sparse_nnz(s)] (owned by s). */
double *ev_sparse_values(ev_sparse *s);
/* Value of entry (i, j) (0 outside the pattern). */
double ev_sparse_get(const ev_sparse *s, int i, int j);
/* y[m] = A x[m] (without any shift). */
void ev_sparse_mul(const ev_sparse *s, const double *x, double *y);

/* Factor A + shift I. EV_OK, or EV_ENOCONV when a pivot is not positive
 * (the matrix is not positive definite; the factor is then unusable). */
int ev_sparse_factor(ev_sparse *s, double shift);
/* The same, but every pivot d < delta (delta > 0) is replaced by
 * max(|d|, delta): the factor of A + shift I + E, E >= 0 diagonal in the
 * permuted order, is positive definite (a modified LDL^T, for Newton steps on
 * an indefinite Hessian; the sign flip turns negative-curvature directions
 * downhill). *nmod (may be NULL) receives the number of modified pivots. */
int ev_sparse_factor_modified(ev_sparse *s, double shift, double delta, int *nmod);
/* Solve (A + shift I) x = b with the last successful factor; b, x [m], may alias. */
void ev_sparse_solve(ev_sparse *s, const double *b, double *x);

#endif
