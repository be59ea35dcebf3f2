/* ev_lbfgs — see ev_lbfgs.h. */
#include "ev_lbfgs.h"

#include "ev_error.h"
#include "qn_pairs.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LS_DELTA 0.1  /* sufficient decrease */
#define LS_SIGMA 0.9  /* curvature */
#define LS_MAX_EVALS 40

struct ev_lbfgs {
    size_t n, npair;
    ev_qn qn;        /* the last `memory` curvature pairs */
    double *d;       /* [n] search direction */
    double *xt, *gt; /* [n] trial point and its gradient */
    double *xb, *gb; /* [n] best point of a failed search */
    int failures;    /* consecutive failed line searches */
};

ev_lbfgs *ev_lbfgs_alloc(size_t n, size_t npair, int memory)
{
    if (n == 0 || memory < 1 || 2 * npair > n) {
        ev_error_set(EV_EINVAL, "bad L-BFGS request (n %zu, npair %zu, memory %d)", n, npair, memory);
        return NULL;
    }
    ev_lbfgs *w = calloc(1, sizeof *w);
    if (!w) goto fail;
    w->n = n;
    w->npair = npair;
    int qst = ev_qn_init(&w->qn, n, memory);
    w->d = malloc(n * sizeof *w->d);
    w->xt = malloc(n * sizeof *w->xt);
    w->gt = malloc(n * sizeof *w->gt);
    w->xb = malloc(n * sizeof *w->xb);
    w->gb = malloc(n * sizeof *w->gb);
    if (qst || !w->d || !w->xt || !w->gt || !w->xb || !w->gb) goto fail;
    return w;
fail:
    ev_lbfgs_free(w);
    ev_error_set(EV_ENOMEM, "out of memory allocating L-BFGS for %zu unknowns", n);
    return NULL;
}

void ev_lbfgs_free(ev_lbfgs *w)
{
    if (!w) return;
    ev_qn_release(&w->qn);
    free(w->d);
    free(w->xt);
    free(w->gt);
    free(w->xb);
    free(w->gb);
    free(w);
}

void ev_lbfgs_reset(ev_lbfgs *w)
{
    ev_qn_forget(&w->qn);
    w->failures = 0;
}

static double dot(size_t n, const double *a, const double *b)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

/* The initial inverse Hessian (s.y / y.y) I of the newest pair (none: I). */
static int scaled_identity(double *d, void *ctx)
{
    const ev_qn *q = ctx;
    if (q->count == 0) return EV_OK;
    int jn = (q->head + q->count - 1) % q->memory;
    const double *yn = q->y + (size_t)jn * q->n;
    double gamma = 1.0 / (q->rho[jn] * dot(q->n, yn, yn)); /* s.y / y.y */
    for (size_t i = 0; i < q->n; i++) d[i] *= gamma;
    return EV_OK;
}

/* w->d = -H g by the two-loop recursion (steepest descent without pairs). */
static void direction(ev_lbfgs *w, const double *g) { ev_qn_direction(&w->qn, g, w->d, scaled_identity, &w->qn); }

int ev_lbfgs_iterate(ev_lbfgs *w, ev_minimize_fdf fdf, void *params, double max_move, double *x, double *f,
                     double *g, long *nevals)
{
    const size_t n = w->n;
    direction(w, g);
    double gd0 = dot(n, g, w->d);
    if (!(gd0 < 0.0)) { /* not a descent direction: start afresh */
        ev_lbfgs_reset(w);
        direction(w, g);
        gd0 = dot(n, g, w->d);
        if (!(gd0 < 0.0)) return EV_ENOCONV; /* zero gradient */
    }
    const double f0 = *f, slack = EV_MIN_EPS_F * fabs(f0);
    double vmax = ev_minimize_force_norm(2 * w->npair, w->npair, w->d); /* largest vertex move of d */
    double amax = (max_move > 0 && vmax > 0) ? max_move / vmax : INFINITY;
    double a = fmin(1.0, amax);
    double lo = 0.0, dlo = gd0, hi = INFINITY, dhi = NAN;
    double fbest = f0;
    int have_best = 0;
    for (int k = 0; k < LS_MAX_EVALS; k++) {
        for (size_t i = 0; i < n; i++) w->xt[i] = x[i] + a * w->d[i];
        double ft;
        (*nevals)++;
        int st = fdf(w->xt, &ft, w->gt, params);
        if (st) return st;
        double dphi = dot(n, w->gt, w->d);
        int finite = isfinite(ft) && isfinite(dphi);
        int armijo = finite && ft <= f0 + LS_DELTA * a * gd0;
        int approx = finite && ft <= f0 + slack && dphi <= (2.0 * LS_DELTA - 1.0) * gd0;
        int curv = finite && dphi >= LS_SIGMA * gd0;
        if (finite && ft < fbest) {
            fbest = ft;
            have_best = 1;
            memcpy(w->xb, w->xt, n * sizeof *x);
            memcpy(w->gb, w->gt, n * sizeof *g);
        }
        if ((armijo || approx) && (curv || a >= amax)) {
            ev_qn_store(&w->qn, x, w->xt, g, w->gt, 0.0); /* kept when y.s > 0 */
            memcpy(x, w->xt, n * sizeof *x);
            memcpy(g, w->gt, n * sizeof *g);
            *f = ft;
            w->failures = 0;
            return EV_OK;
        }
        if ((armijo || approx) && !curv) { /* still steeply downhill: go further */
            lo = a;
            dlo = dphi;
        } else { /* overshot (energy up or slope too positive) */
            hi = a;
            dhi = finite ? dphi : NAN;
        }
        if (isinf(hi)) {
            a = fmin(4.0 * a, amax);
        } else {
            double width = hi - lo;
            if (!(width > 1e-15 * hi)) break;
            double next = 0.5 * (lo + hi);
            if (isfinite(dhi) && dhi > dlo) { /* secant zero of phi' */
                double sec = lo - dlo * width / (dhi - dlo);
                if (sec > lo + 0.1 * width && sec < hi - 0.1 * width) next = sec;
            }
            a = next;
        }
    }
    /* No acceptable step: keep the best point if it lowered f, forget the
     * curvature, and give up after the second failure in a row. */
    ev_qn_forget(&w->qn);
    w->failures++;
    if (have_best) {
        memcpy(x, w->xb, n * sizeof *x);
        memcpy(g, w->gb, n * sizeof *g);
        *f = fbest;
    }
    return w->failures >= 2 ? EV_ENOCONV : EV_OK;
}
