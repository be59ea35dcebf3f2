/* ev_target — see ev_target.h. */
#include "ev_target.h"

#include "ev_error.h"
#include "ev_tissue.h"

#include <math.h>
#include <stdio.h>

void ev_target_params_default(ev_target_params *tp)
{
    *tp = (ev_target_params){.d = NAN, .tolerance = 0.005, .max_attempts = 30, .max_quads = -1,
                             .quench_quads_limit = -1, .min_side = 0.0, .first_rate = NAN};
}

double ev_target_guess_log_rate(double D)
{
    double x0 = log10(1.0 / 500.0), x1 = log10(1.0 / 10.0);
    return x0 + (D - 0.213) * (x1 - x0) / (0.437 - 0.213);
}

static void log_attempt(ev_target_log *tl, double rate, int64_t seed, double d, int64_t quads, int64_t quads_quench,
                        double min_side)
{
    tl->rate[tl->n] = rate;
    tl->seed[tl->n] = seed;
    tl->d[tl->n] = d;
    tl->quads[tl->n] = quads;
    tl->quads_quench[tl->n] = quads_quench;
    tl->min_side[tl->n] = min_side;
    tl->n++;
}

/* The next log10 rate: secant between the closest attempts on either side of
 * D, else half a decade towards it; above xmax: instantaneous (inf). */
static double next_log_rate(const ev_target_log *tl, double D, double x, double xmin, double xmax)
{
    double lo_x = NAN, lo_d = -INFINITY, hi_x = NAN, hi_d = INFINITY;
    for (size_t i = 0; i < tl->n; i++) {
        double xi = isinf(tl->rate[i]) ? xmax + 0.5 : log10(tl->rate[i]);
        if (tl->d[i] < D && tl->d[i] > lo_d) { lo_d = tl->d[i]; lo_x = xi; }
        if (tl->d[i] > D && tl->d[i] < hi_d) { hi_d = tl->d[i]; hi_x = xi; }
    }
    double xc = isinf(x) ? xmax + 0.5 : x;
    if (!isnan(lo_x) && !isnan(hi_x)) {
        xc = lo_x + (D - lo_d) * (hi_x - lo_x) / (hi_d - lo_d);
    } else if (!isnan(lo_x)) {
        xc = lo_x + 0.5; /* too ordered: quench faster */
    } else {
        xc = hi_x - 0.5; /* too disordered: quench slower */
    }
    return xc > xmax ? INFINITY : (xc < xmin ? xmin : xc);
}

int ev_target_search(ev_integrate *g, const ev_target_params *tp, ev_target_run_fn run, ev_target_report_fn report,
                     void *ctx, ev_target_log *tl, ev_integrate **best_out)
{
    *best_out = NULL;
    tl->n = 0;
    tl->reached = 0;
    tl->best = 0;
    if (!(tp->max_attempts >= 1 && tp->max_attempts <= EV_TARGET_MAX_ATTEMPTS))
        return ev_error_set(EV_EINVAL, "target d: max_attempts must lie in [1, %d], got %ld", EV_TARGET_MAX_ATTEMPTS,
                            tp->max_attempts);
    int st = run(ctx, g, g->quench_start, "");
    if (st) return st;
    const double D = tp->d, xmax = 1.0, xmin = -5.0;
    double x = isnan(tp->first_rate) ? ev_target_guess_log_rate(D)
                                     : (isinf(tp->first_rate) ? INFINITY : log10(tp->first_rate));
    if (x > xmax) x = INFINITY;
    if (x < xmin) x = xmin;
    ev_integrate *best = NULL;
    double best_err = INFINITY;
    for (long k = 0; k < tp->max_attempts; k++) {
        ev_integrate *trial = ev_integrate_copy(g);
        if (!trial) {
            st = EV_ENOMEM;
            break;
        }
        double rate = isinf(x) ? INFINITY : pow(10.0, x);
        unsigned long qs = (unsigned long)((g->par.seed + 1000003UL * (unsigned long)k) & 0xffffffffUL);
        int reseed = k > 0 || tp->has_quench_seed;
        if (k == 0 && tp->has_quench_seed) qs = tp->quench_seed;
        if ((st = ev_integrate_set_quench(trial, rate, reseed, qs))) {
            ev_integrate_free(trial);
            break;
        }
        char label[48];
        snprintf(label, sizeof label, "try %ld ", k + 1);
        /* to the end of the quench (same trajectory as one run), then the relaxation */
        int64_t quench_end = trial->quench_start + trial->n_quench;
        if ((st = run(ctx, trial, quench_end, label))) {
            ev_integrate_free(trial);
            break;
        }
        int quads_quench = ev_tissue_count_sided(trial->t, 4);
        if (tp->quench_quads_limit >= 0 && quads_quench > tp->quench_quads_limit) {
            /* not relaxed: recorded with d = NaN and -1 quadrilaterals; the rate stays */
            log_attempt(tl, rate, reseed ? (int64_t)qs : -1, NAN, -1, quads_quench, NAN);
            if (report) report(ctx, tl, tl->n - 1, D);
            ev_integrate_free(trial);
            continue;
        }
        if ((st = run(ctx, trial, -1, label)) || (st = ev_integrate_finish(trial))) {
            ev_integrate_free(trial);
            break;
        }
        double d = ev_tissue_disorder(trial->t);
        int quads = ev_tissue_count_sided(trial->t, 4);
        double lmin = ev_tissue_min_side(trial->t);
        log_attempt(tl, rate, reseed ? (int64_t)qs : -1, d, quads, quads_quench, lmin);
        if (report) report(ctx, tl, tl->n - 1, D);
        /* an attempt with too many quadrilaterals or too short a side ranks behind every one within the limits */
        int limits_ok = (tp->max_quads < 0 || quads <= tp->max_quads) && lmin >= tp->min_side;
        double err = fabs(d - D) + (limits_ok ? 0.0 : 2.0);
        if (err < best_err) {
            ev_integrate_free(best);
            best = trial;
            best_err = err;
            tl->best = tl->n - 1;
        } else {
            ev_integrate_free(trial);
        }
        if (limits_ok && err <= tp->tolerance) {
            tl->reached = 1;
            break;
        }
        x = next_log_rate(tl, D, x, xmin, xmax);
    }
    if (st) {
        ev_integrate_free(best);
        return st;
    }
    if (!best)
        return ev_error_set(EV_ENOCONV, "target d = %.4f: all %zu attempts had more than %ld quadrilaterals after the quench (none relaxed)",
                            D, tl->n, tp->quench_quads_limit);
    *best_out = best;
    return EV_OK;
}
