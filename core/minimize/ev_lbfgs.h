/* ev_lbfgs — limited-memory BFGS with a line search that stays reliable when
 * energy differences reach round-off (the regime of tight force tolerances on
 * large tissues, where GSL's vector_bfgs2 stalls).
 *
 * Method (Nocedal, Math. Comp. 35, 773 (1980); Liu & Nocedal, Math. Prog. 45,
 * 503 (1989)): direction d = -H g from the two-loop recursion over the last
 * `memory` pairs (s, y), initial matrix H0 = (s.y / y.y) I. Line search on
 * phi(a) = f(x + a d): a step is accepted when it satisfies the weak Wolfe
 * conditions
 *     phi(a) <= phi(0) + delta a phi'(0),   phi'(a) >= sigma phi'(0)
 * or, below round-off, the approximate Wolfe conditions of Hager & Zhang
 * (SIAM J. Optim. 16, 170 (2005)):
 *     sigma phi'(0) <= phi'(a) <= (2 delta - 1) phi'(0),  phi(a) <= phi(0) + eps |phi(0)|
 * with delta = 0.1, sigma = 0.9, eps = EV_MIN_EPS_F (ev_objective.h). The second set uses
 * only the directional derivative, which stays accurate when f does not.
 * Brackets are shrunk by safeguarded secant steps on phi'. A vertex (each of
 * the first npair 2-vectors of the unknowns) moves at most max_move per
 * iteration; the remaining components are not capped.
 *
 * Ownership: the workspace owns its arrays; x, f, g are the caller's. */
#ifndef EV_LBFGS_H
#define EV_LBFGS_H

#include "ev_objective.h"

#include <stddef.h>


typedef struct ev_lbfgs ev_lbfgs;

/* Workspace for n unknowns, the first 2*npair grouped as vertices, keeping
 * `memory` (>= 1) curvature pairs. NULL on failure (message set). */
ev_lbfgs *ev_lbfgs_alloc(size_t n, size_t npair, int memory);
void ev_lbfgs_free(ev_lbfgs *w); /* NULL is a no-op */

/* Forget the curvature pairs (the next direction is steepest descent). */
void ev_lbfgs_reset(ev_lbfgs *w);

/* One iteration from x[n] with energy *f and gradient g[n] (consistent with
 * fdf at x). On EV_OK, x, *f, g are the accepted point. When the line search
 * finds no acceptable step, the memory is reset and the best point seen is
 * kept if it lowered f; after two such failures in a row EV_ENOCONV is
 * returned. A non-zero status of fdf is returned as is. *nevals is increased
 * by the number of fdf calls. */
int ev_lbfgs_iterate(ev_lbfgs *w, ev_minimize_fdf fdf, void *params, double max_move, double *x, double *f,
                     double *g, long *nevals);

#endif
