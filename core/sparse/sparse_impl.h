/* ev_sparse internals shared by sparse.c (pattern, values, API),
 * sparse_order.c (fill-reducing order), sparse_symbolic.c (elimination tree,
 * supernodes, assembly map, the int comparator) and sparse_factor.c (numeric
 * supernodal Cholesky and the solve). sparse.c uses the other three, none of
 * them uses sparse.c. Not a public header.
 *
 * The factor: A + shift I = L L^T in the permuted order (L lower, positive
 * diagonal; this is the LDL^T of ev_sparse.h with L_ldl = L D^-1/2, D =
 * diag(L)^2). L is stored by supernodes: supernode S owns the contiguous
 * columns sfirst[S] .. sfirst[S+1]-1 (width w) and the sorted row list
 * rows[rowp[S] .. rowp[S+1]-1] (nr rows; the first w are its own columns),
 * and a dense column-major nr x w block Lx + lxp[S] (leading dimension nr;
 * the strictly upper part of the leading w x w block is unused). Relaxed
 * (amalgamated) supernodes hold explicit zeros. */
#ifndef EV_SPARSE_IMPL_H
#define EV_SPARSE_IMPL_H

#include "ev_sparse.h"

#include <stddef.h>

struct ev_sparse {
    int m;              /* order */
    int *perm, *iperm;  /* [m] permuted position -> unknown, unknown -> position */
    /* A: upper triangle of P A P^T by columns, rows sorted */
    int *Ap, *Ai;       /* [m+1], [nnz] */
    double *Ax;         /* [nnz] */
    /* symbolic facts of the exact (unrelaxed) factor */
    size_t nnz_L;       /* strictly lower entries */
    double flops;       /* operations of one factorization (column counts) */
    /* supernodal structure */
    int ns;             /* number of supernodes */
    int *sfirst;        /* [ns+1] first column */
    int *rowp, *rows;   /* [ns+1], [rowp[ns]] row lists */
    size_t *lxp;        /* [ns+1] block offsets in Lx */
    int *colsup;        /* [m] supernode owning each column */
    int *ap;            /* [ns+1] assembly list of each supernode in asrc/adst */
    int *asrc;          /* [nnz] index into Ax */
    int *adst;          /* [nnz] offset inside the supernode's block */
    int maxnr;          /* largest nr */
    double *Lx;         /* [lxp[ns] + pad] factor values (zero-initialized) */
    /* numeric workspace, sizes fixed at allocation */
    int *map;           /* [m] row -> position in the current supernode */
    int *rel;           /* [maxnr] positions of an update's rows in the current supernode */
    int *head, *next, *pos; /* [ns] lists of supernodes waiting to update a supernode */
    double *C;          /* [(maxnr + 8) * (maxnr + 4)] update buffer */
    double *w;          /* [m] solve scratch */
    int avx2;           /* use the AVX2 build of the dense kernels */
};

/* Padding (doubles) after the last block of Lx: kernels may read up to this
 * far beyond a block (into values they then ignore). */
#define EV_SPARSE_LX_PAD 16

/* Fill-reducing order of a node graph (CSR adjacency, symmetric, self loops
 * and duplicates ignored): METIS nested dissection (METIS_NodeND, fixed seed:
 * the same graph gives the same order), then the postorder of the
 * elimination tree in that order (children before parents; fill-equivalent,
 * and it makes the columns of every subtree contiguous). order[q] = node at
 * position q. EV_OK, EV_ENOMEM or EV_EINVAL (METIS refused the graph). */
int ev_sparse_fill_order(int nn, const int *ptr, const int *adj, int *order);

/* From s->m, s->Ap, s->Ai: column counts, flops, supernodes, row lists,
 * assembly map and the numeric workspace. EV_OK or EV_ENOMEM. */
int ev_sparse_analyse(ev_sparse *s);

/* qsort comparator of ints (increasing; sparse_symbolic.c). */
int ev_sparse_cmp_int(const void *a, const void *b);

/* Numeric factorization into s->Lx (see ev_sparse_factor_modified). */
int ev_sparse_factor_numeric(ev_sparse *s, double shift, double delta, int *nmod);

#endif
