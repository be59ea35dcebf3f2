/* ev_newton — damped Newton (Levenberg-Marquardt) steps with a sparse
 * Hessian, for minimizations whose unknowns are 2*npair vertex coordinates
 * followed by k = n - 2*npair collective unknowns (a tissue height, ...).
 *
 * The Hessian is supplied by a callback as a sparse vertex block K [m][m]
 * (m = 2*npair, fixed pattern, ev_sparse.h), coupling rows B [k][m] and a
 * dense corner D [k][k]. A step solves
 *     ( [K B^T; B D] + mu I ) p = -g
 * by the bordered (Schur complement) elimination: K + mu I is factored once
 * (LDL^T), k + 1 sparse solves, a k x k dense solve. mu >= mu_floor =
 * EV_NEWTON_MU_FLOOR * max|diag K| keeps translations (zero modes) harmless;
 * mu grows x10 when K + mu I is not positive definite or the step is
 * rejected, and shrinks /10 after an accepted step. A step is accepted when
 * it lowers the energy, or (below round-off) when it raises it by at most
 * EV_MIN_EPS_F |f| and lowers the max force.
 *
 * Factor reuse (a chord method): the factor of K + mu I is kept across steps
 * -- and across relaxations, e.g. the states of a quasistatic sweep, whose
 * Hessians change little -- as long as every accepted step reduces the max
 * force by the factor EV_NEWTON_REUSE or more; otherwise, or when a step with
 * the old factor is rejected, the Hessian is evaluated and factored afresh.
 * A reused factor M = H_old + mu I is the initial inverse Hessian of an
 * L-BFGS two-loop recursion over the (up to 5) accepted steps since it was
 * made (pairs without positive curvature s.y are skipped), which corrects
 * the chord steps for the change of the Hessian along the way. The pairs,
 * like the factor, are kept across relaxations (dropping them at every
 * ev_newton_reset measured slower: 95.5 vs 84.7 s CPU for the 3D benchmark
 * sweep of docs/relax3d.md). Vertices move at most max_move
 * per step, collective unknowns at most max_move * sqrt(npair) (they are
 * extensive: ev_relax scales the height by sqrt(nv)). */
#ifndef EV_NEWTON_H
#define EV_NEWTON_H

#include "ev_objective.h"
#include "ev_sparse.h"

#include <stddef.h>

#define EV_NEWTON_MU_FLOOR 1e-9
#define EV_NEWTON_REUSE 0.25 /* keep a factor while each step cuts the max force at least this much */

/* The Hessian callback (ev_minimize_hess): fill K (values; pattern fixed),
 * B [k][m] and D [k][k] with the Hessian at x [n]. */
typedef ev_minimize_hess ev_newton_hess;

typedef struct ev_newton ev_newton;

/* Optional check of a trial step x -> xt (both [n]): 1 to evaluate it, 0 to
 * treat it like a failed evaluation (the line search halves the step). */
typedef int (*ev_newton_admissible)(const double *x, const double *xt, void *params);

/* n unknowns, 2*npair of them vertex coordinates; K is the caller's matrix
 * (order 2*npair), borrowed until free. NULL on failure. */
ev_newton *ev_newton_alloc(size_t n, size_t npair, ev_sparse *K);
void ev_newton_free(ev_newton *w); /* NULL is a no-op; does not free K */
/* Install (or, with NULL, remove) the step check; called with the params of
 * ev_newton_iterate. */
void ev_newton_set_admissible(ev_newton *w, ev_newton_admissible adm);
/* mu back to the floor (the factor is kept). */
void ev_newton_reset(ev_newton *w);
/* mu back to the floor, the kept factor and the curvature pairs dropped: the
 * next iterate evaluates and factors the Hessian afresh (after the Hessian
 * callback changed its meaning, e.g. to a Gauss-Newton matrix). */
void ev_newton_forget(ev_newton *w);

/* What a solver carries from one run to the next (above: the kept factor's
 * matrix K, B and D, its damping, the refresh flag and the curvature
 * pairs), for checkpoints of a sweep: ev_newton_carry_size doubles (fixed
 * for w); _save copies it into buf [size]; _load puts a saved carry back and
 * factors the kept matrix again (the factor depends on K and the damping
 * only), so that the following steps are those of the solver it was saved
 * from, bit for bit. EV_EINVAL when buf [size] is not a carry of a solver of
 * w's shape, EV_ENOCONV when the kept matrix does not factor. */
size_t ev_newton_carry_size(const ev_newton *w);
void ev_newton_carry_save(const ev_newton *w, double *buf);
int ev_newton_carry_load(ev_newton *w, const double *buf, size_t size);

/* One step from x [n], *f, g [n] (consistent with fdf at x); on EV_OK they are
 * the accepted point. EV_ENOCONV when no damping gives an acceptable step.
 * *nevals counts fdf calls. */
int ev_newton_iterate(ev_newton *w, ev_minimize_fdf fdf, ev_newton_hess hess, void *params, double max_move,
                      double *x, double *f, double *g, long *nevals);

/* The lowest curvature of the Hessian at x [n] (hess as for iterate) in the
 * subspace orthogonal to the two rigid translations of the vertex
 * coordinates (every x, every y coordinate of the 2*npair vertex unknowns
 * moved together; zero modes of a periodic tissue). H + mu I is factored
 * for mu = floor, 10 floor, 100 floor, ... (floor = EV_NEWTON_MU_FLOOR
 * max|diag H|) until it is positive definite, so *lower = -mu is a lower
 * bound of every eigenvalue; then `iters` steps of inverse iteration with
 * that factor from a fixed start vector, and *upper = the Rayleigh quotient
 * v.Hv / v.v of the last iterate, an upper bound of the lowest eigenvalue in
 * that subspace (upper = +INFINITY for iters = 0). *scale = max|diag H|.
 * With iters = 0 it is the check "is H + floor I positive definite", i.e. is
 * x a minimum rather than a saddle (one factorization). Overwrites the kept
 * factor (the next iterate evaluates a fresh Hessian). EV_OK, EV_ENOCONV when
 * no mu up to 1e3 max|diag H| factors, or the status of hess. */
int ev_newton_lowest_mode(ev_newton *w, ev_newton_hess hess, void *params, const double *x, int iters,
                          double *upper, double *lower, double *scale);

#endif
