/* Quasi-Newton curvature pairs and the L-BFGS two-loop recursion, shared by
 * ev_lbfgs (initial matrix (s.y / y.y) I) and ev_newton (chord steps: a
 * reused sparse factor as the initial inverse Hessian). Not a public header.
 *
 * The last `memory` pairs (s, y) are kept in a ring (head = the oldest).
 * Ownership: the pair arrays belong to the ev_qn; the caller owns the struct. */
#ifndef EV_QN_PAIRS_H
#define EV_QN_PAIRS_H

#include <stddef.h>

typedef struct ev_qn {
    size_t n;        /* unknowns */
    int memory;      /* pairs kept */
    int count, head; /* pairs stored; index of the oldest */
    double *s, *y;   /* [memory][n] steps and gradient changes */
    double *rho;     /* [memory] 1 / (y.s) */
    double *alpha;   /* [memory] two-loop scratch */
} ev_qn;

/* Arrays for `memory` pairs of n unknowns, none stored. EV_OK or EV_ENOMEM
 * (no message: the caller names what it was allocating). */
int ev_qn_init(ev_qn *q, size_t n, int memory);
void ev_qn_release(ev_qn *q); /* frees the arrays; a zeroed ev_qn is a no-op */
static inline void ev_qn_forget(ev_qn *q) { q->count = q->head = 0; }

/* Store s = x1 - x0, y = g1 - g0 (all [n]) when y.s > min_ratio y.y, y.y > 0
 * and both are finite (else keep the pairs as they are); a full ring drops
 * its oldest pair. */
void ev_qn_store(ev_qn *q, const double *x0, const double *x1, const double *g0, const double *g1, double min_ratio);

/* d [n] = -H g by the two-loop recursion over the stored pairs, newest to
 * oldest and back: d = -g, the first loop, then h0(d, ctx) applies the
 * initial inverse Hessian to d in place (a non-zero status is returned as
 * is), then the second loop. */
int ev_qn_direction(ev_qn *q, const double *g, double *d, int (*h0)(double *d, void *ctx), void *ctx);

#endif
