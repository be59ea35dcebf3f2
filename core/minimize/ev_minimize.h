/* ev_minimize — local minimization of a smooth function of a flat double
 * array, in GSL multimin's init / iterate / test shape.
 *
 * Methods:
 *   EV_MIN_FIRE   Fast Inertial Relaxation Engine (Bitzek et al., PRL 97,
 *                 170201 (2006)): semi-implicit Euler MD with velocity mixing
 *                 v <- (1-a) v + a |v| F/|F| and adaptive step; on uphill
 *                 power (F.v <= 0) velocities are zeroed, the step is halved and
 *                 the position is moved back by half a step (the correction of
 *                 Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)).
 *   EV_MIN_CG     GSL gsl_multimin_fdfminimizer_conjugate_pr (Polak-Ribiere).
 *   EV_MIN_BFGS   GSL gsl_multimin_fdfminimizer_vector_bfgs2.
 *   EV_MIN_EULER  explicit Euler gradient descent x <- x - dt g (the paper's
 *                 integrator, dt = Delta t / eta = 1e-3).
 *   EV_MIN_NEWTON damped Newton with the sparse analytic Hessian supplied by
 *                 ev_minimize_set_hessian (ev_newton.h); needs that callback.
 *   EV_MIN_LBFGS  limited-memory BFGS with a round-off-safe (approximate
 *                 Wolfe) line search, ev_lbfgs.h; vertices move at most
 *                 max_move per iteration.
 *
 * Convergence ("max force", ev_minimize_force_norm of ev_objective.h): the
 * test is max force <= ftol.
 *
 * GSL methods can stall when energy differences fall below round-off before
 * the force tolerance is met: iterate then returns EV_ENOCONV (after five
 * consecutive restarts without progress) and the run is reported as not
 * converged. */
#ifndef EV_MINIMIZE_H
#define EV_MINIMIZE_H

#include "ev_objective.h"

#include <stddef.h>

enum ev_minimize_method { EV_MIN_FIRE = 0, EV_MIN_CG, EV_MIN_BFGS, EV_MIN_EULER, EV_MIN_LBFGS, EV_MIN_NEWTON, EV_MIN_NMETHODS };

typedef struct ev_minimize_opts {
    double dt;         /* FIRE initial step, Euler step (default FIRE 0.02, Euler 1e-3) */
    double dt_max;     /* FIRE largest step (default 0.2) */
    double max_move;   /* FIRE: largest change of one component in one step (default 0.05);
                        * L-BFGS: largest vertex displacement in one iteration (default 0.05) */
    int memory;        /* L-BFGS: curvature pairs kept (default 10) */
    double dt_stiffness; /* FIRE: if > 0, dt_max is capped at dt_stiffness / sqrt(lambda_max), with
                          * lambda_max the largest Hessian eigenvalue at the start point (power
                          * iteration, 20 finite-difference Hessian-vector products) */
    int n_min;         /* FIRE: steps of downhill motion before dt grows (5) */
    double f_inc, f_dec, alpha_start, f_alpha; /* FIRE: 1.1, 0.5, 0.1, 0.99 */
    double gsl_step;   /* GSL initial step size (0.01) */
    double gsl_tol;    /* GSL line-search tolerance (0.1 bfgs2, 1e-4... see .c) */
} ev_minimize_opts;

/* Fill o with the defaults of method. */
void ev_minimize_defaults(int method, ev_minimize_opts *o);
/* "fire", "cg", "bfgs", "euler", "lbfgs", "newton" -> method, or -1. */
int ev_minimize_method_from_name(const char *name);
const char *ev_minimize_method_name(int method);

typedef struct ev_minimize ev_minimize;

/* Workspace for n unknowns of which the first 2*npair are grouped as
 * 2-vectors. NULL on failure (message set). */
ev_minimize *ev_minimize_alloc(int method, size_t n, size_t npair);
void ev_minimize_free(ev_minimize *m); /* NULL is a no-op */

/* Newton: the Hessian callback (ev_minimize_hess, called with the params
 * given to init) and the sparse matrix it fills (borrowed; order 2*npair).
 * Call before init. EV_EINVAL for other methods. */
int ev_minimize_set_hessian(ev_minimize *m, ev_minimize_hess hess, struct ev_sparse *K);
/* Newton: a check of trial steps x -> xt [n] (1 = evaluate, 0 = shorten the
 * step; ev_newton_admissible), called with the params given to init. Call
 * after ev_minimize_set_hessian. EV_EINVAL otherwise. */
int ev_minimize_set_admissible(ev_minimize *m, ev_minimize_admissible adm);

/* Start from x0[n] (copied); evaluates f and g once. opts NULL = defaults.
 * The fdf/params pair must stay valid until the next init or free. */
int ev_minimize_init(ev_minimize *m, ev_minimize_fdf fdf, void *params, const double *x0,
                     const ev_minimize_opts *opts);
/* One step. EV_OK, EV_ENOCONV (the method can make no more progress), or
 * the status returned by fdf. */
int ev_minimize_iterate(ev_minimize *m);
/* 1 when max force <= ftol at the current point, else 0. */
int ev_minimize_test(const ev_minimize *m, double ftol);

const double *ev_minimize_x(const ev_minimize *m);  /* current point [n] */
const double *ev_minimize_g(const ev_minimize *m);  /* its gradient [n] */
double ev_minimize_f(const ev_minimize *m);
double ev_minimize_max_force(const ev_minimize *m);
long ev_minimize_iterations(const ev_minimize *m);   /* iterate calls since init */
long ev_minimize_evaluations(const ev_minimize *m);  /* fdf calls since init */

/* FIRE: the stiffness lambda_max estimated at init (NAN if not), the dt_max in use. */
double ev_minimize_stiffness(const ev_minimize *m);
double ev_minimize_dt_max(const ev_minimize *m);

/* Why the last ev_minimize_run stopped without converging: 0 (converged, or
 * max_steps), EV_MIN_STALLED (the method made no progress) or
 * EV_MIN_MONITORED (the monitor asked to stop). */
#define EV_MIN_STALLED 1
#define EV_MIN_MONITORED 2
int ev_minimize_stalled(const ev_minimize *m);

/* What the minimizer carries from one run (init) to the next, for
 * checkpoints of a sweep: Newton keeps its factor, damping and curvature
 * pairs (ev_newton_carry_*); the other methods start every run afresh and
 * carry nothing (size 0). _save writes ev_minimize_carry_size doubles into
 * buf; _load puts them back (EV_EINVAL for a size that does not fit m, as
 * ev_newton_carry_load), so that the next run takes the same steps. */
size_t ev_minimize_carry_size(const ev_minimize *m);
void ev_minimize_carry_save(const ev_minimize *m, double *buf);
int ev_minimize_carry_load(ev_minimize *m, const double *buf, size_t size);
/* Drop what the minimizer carries (Newton: its kept factor and pairs), so
 * that the next run starts afresh; a no-op for the other methods. */
void ev_minimize_forget(ev_minimize *m);

/* A check that ev_minimize_run makes every `every` iterations on the current
 * point x [n] (called with the params given to init): nonzero stops the run
 * (not converged, ev_minimize_stalled = EV_MIN_MONITORED). NULL removes it. */
typedef int (*ev_minimize_monitor)(const double *x, void *params);
void ev_minimize_set_monitor(ev_minimize *m, ev_minimize_monitor fn, long every);

/* Iterate until converged (max force <= ftol) or max_steps iterations or the
 * method stalls. *converged = 1/0. Returns EV_OK (also when not converged) or
 * an error status from fdf. */
int ev_minimize_run(ev_minimize *m, double ftol, long max_steps, int *converged);

#endif
