/* Newton's step check (ev_minimize_set_admissible): a trial step the check
 * refuses is shortened, never taken.
 *
 * Toy problem: two "vertices" (4 coordinates) and one collective unknown,
 * f = k/2 |x - c|^2 with k = 3 (Hessian k I, a 2-node sparse pattern). From
 * x = 0 an unchecked Newton step lands on c in one step (|step| = 1.2); with
 * a check that refuses any coordinate moving more than 0.3, every accepted
 * step moves each coordinate <= 0.3, the check sees every trial, and the
 * minimum is still reached. Without the move cap (max_move 0).
 * The run monitor (ev_minimize_set_monitor): a monitor that asks to stop once
 * x[0] > 0.5 ends the run there, not converged, with ev_minimize_stalled =
 * EV_MIN_MONITORED, and is called every `every` iterations only. */
#include "epivae.h"
#include "ev_sparse.h"
#include "../ev_test.h"

#include <string.h>

enum { N = 5, NPAIR = 2 };
static const double C[N] = {1.2, -0.4, 0.3, 0.9, 0.5};
static const double K = 3.0;
static long checks, refused;

static int fdf(const double *x, double *f, double *g, void *params)
{
    (void)params;
    *f = 0.0;
    for (int i = 0; i < N; i++) {
        *f += 0.5 * K * (x[i] - C[i]) * (x[i] - C[i]);
        g[i] = K * (x[i] - C[i]);
    }
    return EV_OK;
}

static int hess(const double *x, ev_sparse *S, double *B, double *D, void *params)
{
    (void)x;
    (void)params;
    ev_sparse_zero(S);
    for (int i = 0; i < 2 * NPAIR; i++) ev_sparse_add(S, i, i, K);
    for (int i = 0; i < 2 * NPAIR; i++) B[i] = 0.0;
    D[0] = K;
    return EV_OK;
}

static int check(const double *x, const double *xt, void *params)
{
    (void)params;
    checks++;
    for (int i = 0; i < N; i++)
        if (fabs(xt[i] - x[i]) > 0.3) {
            refused++;
            return 0;
        }
    return 1;
}

static long monitor_calls;
static int stop_past_half(const double *x, void *params)
{
    (void)params;
    monitor_calls++;
    return x[0] > 0.5;
}

/* A Newton minimizer of the toy problem from x = 0 without a move cap, with
 * the step check when with_check; *S receives the sparse Hessian to free. */
static ev_minimize *toy_newton(int with_check, ev_sparse **S)
{
    const int adj_ptr[3] = {0, 1, 2}, adj[2] = {1, 0};
    *S = ev_sparse_alloc_graph(NPAIR, 2, adj_ptr, adj);
    ev_minimize *m = ev_minimize_alloc(EV_MIN_NEWTON, N, NPAIR);
    CHECK(*S && m, "alloc failed: %s", ev_error_message());
    CHECK(ev_minimize_set_hessian(m, hess, *S) == EV_OK, "set_hessian: %s", ev_error_message());
    if (with_check) CHECK(ev_minimize_set_admissible(m, check) == EV_OK, "set_admissible: %s", ev_error_message());
    ev_minimize_opts o;
    ev_minimize_defaults(EV_MIN_NEWTON, &o);
    o.max_move = 0.0;
    double x0[N] = {0};
    ev_minimize_init(m, fdf, NULL, x0, &o);
    return m;
}

static void check_monitor(void)
{
    ev_sparse *S;
    ev_minimize *m = toy_newton(1, &S);
    ev_minimize_set_monitor(m, stop_past_half, 2);
    int conv = 1;
    CHECK(ev_minimize_run(m, 1e-12, 100, &conv) == EV_OK, "run failed: %s", ev_error_message());
    long it = ev_minimize_iterations(m);
    CHECK(!conv && ev_minimize_stalled(m) == EV_MIN_MONITORED, "monitor: converged %d, stalled %d", conv,
          ev_minimize_stalled(m));
    CHECK(ev_minimize_x(m)[0] > 0.5 && it % 2 == 0 && monitor_calls == it / 2,
          "monitor: x0 %.3g after %ld iterations, %ld calls", ev_minimize_x(m)[0], it, monitor_calls);
    fprintf(stderr, "monitor stopped the run after %ld iterations (x0 = %.3g)\n", it, ev_minimize_x(m)[0]);
    ev_minimize_free(m);
    ev_sparse_free(S);
}

static double run(int with_check, double *first_step, double *max_step, long *iters)
{
    ev_sparse *S;
    ev_minimize *m = toy_newton(with_check, &S);
    double prev[N];
    *max_step = 0.0;
    *first_step = NAN;
    for (*iters = 0; *iters < 100 && !ev_minimize_test(m, 1e-12); (*iters)++) {
        memcpy(prev, ev_minimize_x(m), sizeof prev);
        CHECK(ev_minimize_iterate(m) == EV_OK, "iterate failed: %s", ev_error_message());
        double s = 0.0;
        for (int i = 0; i < N; i++) s = fmax(s, fabs(ev_minimize_x(m)[i] - prev[i]));
        if (*iters == 0) *first_step = s;
        *max_step = fmax(*max_step, s);
    }
    double fm = ev_minimize_max_force(m);
    ev_minimize_free(m);
    ev_sparse_free(S);
    return fm;
}

int main(void)
{
    double first, maxs;
    long it;
    double fm = run(0, &first, &maxs, &it);
    CHECK(fm <= 1e-12 && first > 1.0, "unchecked: first step %.3g (expected the full 1.2), force %.3g", first, fm);
    fprintf(stderr, "unchecked: first step %.3g, %ld iterations\n", first, it);
    /* a check on a minimizer other than newton is refused */
    ev_minimize *f = ev_minimize_alloc(EV_MIN_FIRE, N, NPAIR);
    CHECK(ev_minimize_set_admissible(f, check) == EV_EINVAL, "FIRE accepted a step check");
    ev_minimize_free(f);
    checks = refused = 0;
    fm = run(1, &first, &maxs, &it);
    CHECK(fm <= 1e-12, "checked: max force %.3g after %ld iterations", fm, it);
    CHECK(maxs <= 0.3, "checked: a step moved a coordinate by %.3g > 0.3", maxs);
    CHECK(refused > 0 && checks > refused, "checked: %ld checks, %ld refused", checks, refused);
    fprintf(stderr, "checked: largest step %.3g, %ld iterations, %ld checks (%ld refused)\n", maxs, it, checks,
            refused);
    check_monitor();
    return ev_test_finish("test_newton_check");
}
