/* ev_target_search (core/generate/ev_target.h) on a small lattice with a
 * short protocol: a reachable target is hit within its tolerance and the
 * sample returned is the recorded one; an unreachable one ends after the cap
 * with the closest attempt, the rates rising towards an instantaneous quench
 * (every attempt too ordered); attempt 1 continues the stream and later ones
 * reseed with seed + 1000003 k; the search equals a plain run of attempt 1's
 * rate; a status of the run callback (a signal) is passed on; a cap outside
 * [1, EV_TARGET_MAX_ATTEMPTS] is refused. */
#include "epivae.h"
#include "../ev_test.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static ev_integrate *make(unsigned long seed)
{
    ev_tissue *t = ev_tissue_hex_lattice(6, 6);
    ev_integrate_params p;
    ev_integrate_params_default(&p);
    p.melt_time = 10;
    p.relax_time = 5;
    p.seed = seed;
    ev_integrate *g = ev_integrate_alloc(t, &p);
    ev_tissue_free(t);
    return g;
}

/* run callback: plain runs; after `interrupt_after` calls (>= 0) it reports a signal */
typedef struct runner {
    int calls, interrupt_after, reports;
} runner;

static int run_to(void *ctx, ev_integrate *g, int64_t until, const char *label)
{
    (void)label;
    runner *r = ctx;
    if (r->interrupt_after >= 0 && r->calls >= r->interrupt_after) return EV_EINTR;
    r->calls++;
    return ev_integrate_run(g, INT64_MAX, until);
}

static void count(void *ctx, const ev_target_log *log, size_t k, double target)
{
    (void)target;
    runner *r = ctx;
    if (k + 1 == log->n) r->reports++;
}

static ev_target_log tl;

int main(void)
{
    gsl_set_error_handler_off();
    ev_target_params tp;
    ev_target_params_default(&tp);
    CHECK(isnan(tp.d) && tp.tolerance == 0.005 && tp.max_attempts == 30 && tp.max_quads == -1, "defaults");

    /* a reachable target: a wide tolerance around d of the melted-and-quenched state */
    ev_integrate *g = make(3), *best = NULL;
    runner r = {0, -1, 0};
    tp.d = 0.3;
    tp.tolerance = 0.25;
    tp.first_rate = INFINITY;
    int st = ev_target_search(g, &tp, run_to, count, &r, &tl, &best);
    CHECK(st == EV_OK && best, "reachable: status %d", st);
    if (best) {
        CHECK(tl.reached == 1, "reachable: reached");
        double d = ev_tissue_disorder(best->t);
        CHECK(fabs(d - tp.d) <= tp.tolerance, "reachable: d = %g within %g of %g", d, tp.tolerance, tp.d);
        CHECK(tl.d[tl.best] == d && tl.best == tl.n - 1, "the best attempt is the last, its d recorded");
        CHECK(ev_integrate_test(best), "the sample's protocol is complete");
        CHECK(tl.seed[0] == -1, "attempt 1 continues the stream (seed %lld)", (long long)tl.seed[0]);
        CHECK(r.reports == (int)tl.n, "one report per attempt (%d, %zu)", r.reports, tl.n);
        /* attempt 1 = a plain run of the same protocol at its rate */
        ev_integrate *plain = make(3);
        ev_integrate_set_quench(plain, tl.rate[0], 0, 0);
        ev_integrate_run(plain, INT64_MAX, -1);
        ev_integrate_finish(plain);
        CHECK(tl.n > 1 || !memcmp(plain->t->pos, best->t->pos, 2 * (size_t)best->t->nv * sizeof(double)),
              "attempt 1 equals the plain run");
        CHECK(fabs(ev_tissue_disorder(plain->t) - tl.d[0]) == 0, "attempt 1's d is the plain run's");
        ev_integrate_free(plain);
    }
    ev_integrate_free(best);
    ev_integrate_free(g);

    /* an unreachable target: the cap ends it with the closest attempt */
    g = make(4);
    best = NULL;
    ev_target_params_default(&tp);
    tp.d = 0.99;
    tp.tolerance = 1e-3;
    tp.max_attempts = 4;
    r = (runner){0, -1, 0};
    st = ev_target_search(g, &tp, run_to, NULL, &r, &tl, &best);
    CHECK(st == EV_OK && best && tl.reached == 0 && tl.n == 4, "unreachable: status %d, n %zu", st, tl.n);
    double closest = INFINITY;
    for (size_t k = 0; k < tl.n; k++) closest = fmin(closest, fabs(tl.d[k] - tp.d));
    CHECK(best && fabs(ev_tissue_disorder(best->t) - tp.d) == closest, "the closest attempt is returned");
    CHECK(tl.seed[0] == -1, "attempt 1 keeps the stream");
    for (size_t k = 1; k < tl.n; k++) {
        CHECK(tl.seed[k] == (int64_t)((4UL + 1000003UL * k) & 0xffffffffUL), "attempt %zu's quench seed", k + 1);
        CHECK(tl.d[k - 1] < tp.d && (tl.rate[k] > tl.rate[k - 1] || (isinf(tl.rate[k]) && isinf(tl.rate[k - 1]))),
              "too ordered: attempt %zu quenches faster (%g after %g)", k + 1, tl.rate[k], tl.rate[k - 1]);
    }
    CHECK(fabs(log10(tl.rate[0]) - ev_target_guess_log_rate(0.99)) < 1e-12 || isinf(tl.rate[0]),
          "attempt 1's rate from the paper's map");
    ev_integrate_free(best);
    ev_integrate_free(g);

    /* a signal during attempt 2: passed on, nothing returned */
    g = make(5);
    best = NULL;
    r = (runner){0, 3, 0};
    st = ev_target_search(g, &tp, run_to, NULL, &r, &tl, &best);
    CHECK(st == EV_EINTR && !best, "interrupted: status %d", st);
    ev_integrate_free(g);

    /* caps outside the record */
    g = make(6);
    tp.max_attempts = 0;
    CHECK(ev_target_search(g, &tp, run_to, NULL, &r, &tl, &best) == EV_EINVAL && !best, "0 attempts refused");
    tp.max_attempts = EV_TARGET_MAX_ATTEMPTS + 1;
    CHECK(ev_target_search(g, &tp, run_to, NULL, &r, &tl, &best) == EV_EINVAL, "too many attempts refused");
    ev_integrate_free(g);
    return ev_test_finish("test_target");
}
