/* ev_objective — what every minimizer of a flat double array shares: the
 * objective and callback types, the max-force measure and the round-off
 * slack of energy comparisons. Below the methods (ev_lbfgs, ev_newton) and
 * their driver (ev_minimize), so that none of them depends on another's file.
 *
 * Max force: the first 2*npair components are grouped in 2-vectors (vertex
 * positions) and measured by their Euclidean norm, the remaining components
 * by their absolute value; max force is the largest of these over the
 * gradient. */
#ifndef EV_OBJECTIVE_H
#define EV_OBJECTIVE_H

#include <stddef.h>

/* Relative energy slack below which an energy comparison is round-off: the
 * L-BFGS approximate Wolfe test and Newton's step acceptance use it. */
#define EV_MIN_EPS_F 1e-10

/* Energy and gradient at x[n]: *f = f(x), g[n] = grad f(x). Returns EV_OK or
 * an ev_status (which aborts the minimization). */
typedef int (*ev_minimize_fdf)(const double *x, double *f, double *g, void *params);

/* Hessian at x [n] as a sparse vertex block K (pattern fixed), coupling rows
 * B and a dense corner D (ev_newton.h). */
struct ev_sparse;
typedef int (*ev_minimize_hess)(const double *x, struct ev_sparse *K, double *B, double *D, void *params);

/* A check of trial steps x -> xt [n]: 1 = evaluate, 0 = shorten the step. */
typedef int (*ev_minimize_admissible)(const double *x, const double *xt, void *params);

/* Max force of a gradient g[n] (see above). */
double ev_minimize_force_norm(size_t n, size_t npair, const double *g);

#endif
