/* ev_minimize — see ev_minimize.h. */
#include "ev_minimize.h"

#include "ev_error.h"
#include "ev_lbfgs.h"
#include "ev_newton.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ev_minimize {
    int method;
    size_t n, npair;
    ev_minimize_fdf fdf;
    void *params;
    ev_minimize_opts o;
    double *x, *g, *v; /* current point, gradient, FIRE velocity */
    double f, fmax;
    long iter, nevals;
    int status;        /* last fdf status inside GSL callbacks */
    /* FIRE */
    double dt, alpha;
    int npos;
    /* GSL */
    gsl_multimin_fdfminimizer *gs;
    gsl_vector *gx;
    gsl_multimin_function_fdf gf;
    double *cx, *cg, cf; /* cache of the last evaluation */
    int cvalid, stalls;
    int stalled;       /* why the last run stopped unconverged: 0, EV_MIN_STALLED, EV_MIN_MONITORED */
    ev_minimize_monitor monitor; /* NULL: none */
    long monitor_every;
    double lmax;       /* FIRE: Hessian's largest eigenvalue estimated at init */
    /* L-BFGS */
    ev_lbfgs *lb;
    int lb_memory;     /* memory lb was allocated with */
    /* Newton */
    ev_newton *nw;
    ev_minimize_hess hess;
};

static const char *names[EV_MIN_NMETHODS] = {"fire", "cg", "bfgs", "euler", "lbfgs", "newton"};

int ev_minimize_method_from_name(const char *name)
{
    for (int i = 0; i < EV_MIN_NMETHODS; i++)
        if (strcmp(name, names[i]) == 0) return i;
    return -1;
}

const char *ev_minimize_method_name(int method)
{
    return (method >= 0 && method < EV_MIN_NMETHODS) ? names[method] : "unknown";
}

void ev_minimize_defaults(int method, ev_minimize_opts *o)
{
    o->dt = method == EV_MIN_EULER ? 1e-3 : 0.02;
    o->dt_max = 0.2;
    o->max_move = 0.05;
    o->n_min = 5;
    o->f_inc = 1.1;
    o->f_dec = 0.5;
    o->alpha_start = 0.1;
    o->f_alpha = 0.99;
    o->dt_stiffness = method == EV_MIN_FIRE ? 1.25 : 0.0;
    o->gsl_step = 0.01;
    o->gsl_tol = 0.1;
    o->memory = 10;
}

ev_minimize *ev_minimize_alloc(int method, size_t n, size_t npair)
{
    if (method < 0 || method >= EV_MIN_NMETHODS || n == 0 || 2 * npair > n) {
        ev_error_set(EV_EINVAL, "bad minimizer request (method %d, n %zu, npair %zu)", method, n, npair);
        return NULL;
    }
    ev_minimize *m = calloc(1, sizeof *m);
    if (!m) goto fail;
    m->method = method;
    m->n = n;
    m->npair = npair;
    m->x = calloc(n, sizeof *m->x);
    m->g = calloc(n, sizeof *m->g);
    m->v = calloc(n, sizeof *m->v);
    if (!m->x || !m->g || !m->v) goto fail;
    if (method == EV_MIN_CG || method == EV_MIN_BFGS) {
        gsl_set_error_handler_off();
        m->gs = gsl_multimin_fdfminimizer_alloc(
            method == EV_MIN_CG ? gsl_multimin_fdfminimizer_conjugate_pr : gsl_multimin_fdfminimizer_vector_bfgs2, n);
        m->gx = gsl_vector_alloc(n);
        m->cx = calloc(n, sizeof *m->cx);
        m->cg = calloc(n, sizeof *m->cg);
        if (!m->gs || !m->gx || !m->cx || !m->cg) goto fail;
    }
    return m;
fail:
    ev_minimize_free(m);
    ev_error_set(EV_ENOMEM, "out of memory allocating a minimizer of %zu unknowns", n);
    return NULL;
}

void ev_minimize_free(ev_minimize *m)
{
    if (!m) return;
    free(m->x);
    free(m->g);
    free(m->v);
    if (m->gs) gsl_multimin_fdfminimizer_free(m->gs);
    if (m->gx) gsl_vector_free(m->gx);
    ev_lbfgs_free(m->lb);
    ev_newton_free(m->nw);
    free(m->cx);
    free(m->cg);
    free(m);
}

int ev_minimize_set_hessian(ev_minimize *m, ev_minimize_hess hess, struct ev_sparse *K)
{
    if (m->method != EV_MIN_NEWTON) return ev_error_set(EV_EINVAL, "only the newton minimizer takes a Hessian");
    ev_newton_free(m->nw);
    m->nw = ev_newton_alloc(m->n, m->npair, K);
    if (!m->nw) return EV_ENOMEM;
    m->hess = hess;
    return EV_OK;
}

int ev_minimize_set_admissible(ev_minimize *m, ev_minimize_admissible adm)
{
    if (!m->nw) return ev_error_set(EV_EINVAL, "a step check needs the newton minimizer with its Hessian");
    ev_newton_set_admissible(m->nw, adm);
    return EV_OK;
}

/* GSL adaptors with a one-point cache (GSL asks for f and df at the same x). */
static int cached_eval(ev_minimize *m, const gsl_vector *x)
{
    const double *xd = x->data;
    if (x->stride != 1) return ev_error_set(EV_EINVAL, "strided GSL vector");
    if (m->cvalid && memcmp(xd, m->cx, m->n * sizeof *xd) == 0) return EV_OK;
    memcpy(m->cx, xd, m->n * sizeof *xd);
    m->nevals++;
    int st = m->fdf(m->cx, &m->cf, m->cg, m->params);
    m->cvalid = !st;
    if (st) m->status = st;
    return st;
}

static double gsl_f(const gsl_vector *x, void *p)
{
    ev_minimize *m = p;
    return cached_eval(m, x) ? GSL_NAN : m->cf;
}

static void gsl_df(const gsl_vector *x, void *p, gsl_vector *g)
{
    ev_minimize *m = p;
    if (cached_eval(m, x)) {
        gsl_vector_set_all(g, GSL_NAN);
        return;
    }
    memcpy(g->data, m->cg, m->n * sizeof *m->cg);
}

static void gsl_fdf(const gsl_vector *x, void *p, double *f, gsl_vector *g)
{
    ev_minimize *m = p;
    if (cached_eval(m, x)) {
        *f = GSL_NAN;
        gsl_vector_set_all(g, GSL_NAN);
        return;
    }
    *f = m->cf;
    memcpy(g->data, m->cg, m->n * sizeof *m->cg);
}

static void gsl_sync(ev_minimize *m)
{
    gsl_vector *x = gsl_multimin_fdfminimizer_x(m->gs);
    gsl_vector *g = gsl_multimin_fdfminimizer_gradient(m->gs);
    for (size_t i = 0; i < m->n; i++) {
        m->x[i] = gsl_vector_get(x, i);
        m->g[i] = gsl_vector_get(g, i);
    }
    m->f = gsl_multimin_fdfminimizer_minimum(m->gs);
    m->fmax = ev_minimize_force_norm(m->n, m->npair, m->g);
}

/* Largest Hessian eigenvalue at m->x by power iteration with forward-
 * difference Hessian-vector products (uses m->v as scratch, leaves it zero). */
static int stiffness(ev_minimize *m, int iters, double *lmax)
{
    const size_t n = m->n;
    double *v = m->v, *xp = malloc(n * sizeof *xp), *gp = malloc(n * sizeof *gp);
    if (!xp || !gp) {
        free(xp);
        free(gp);
        return ev_error_set(EV_ENOMEM, "out of memory");
    }
    /* deterministic start: a fixed pseudo-random sign pattern */
    unsigned long long s = 0x9E3779B97F4A7C15ull;
    double nrm = 0.0;
    for (size_t i = 0; i < n; i++) {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        v[i] = (double)(s >> 11) / 9007199254740992.0 - 0.5;
        nrm += v[i] * v[i];
    }
    nrm = sqrt(nrm);
    for (size_t i = 0; i < n; i++) v[i] /= nrm;
    double lam = 0.0, f;
    int st = EV_OK;
    for (int k = 0; k < iters; k++) {
        const double eps = 1e-6;
        for (size_t i = 0; i < n; i++) xp[i] = m->x[i] + eps * v[i];
        m->nevals++;
        if ((st = m->fdf(xp, &f, gp, m->params))) break;
        double dot = 0.0, hn = 0.0;
        for (size_t i = 0; i < n; i++) {
            gp[i] = (gp[i] - m->g[i]) / eps;
            dot += v[i] * gp[i];
            hn += gp[i] * gp[i];
        }
        lam = dot;
        hn = sqrt(hn);
        if (!(hn > 0)) break;
        for (size_t i = 0; i < n; i++) v[i] = gp[i] / hn;
    }
    memset(v, 0, n * sizeof *v);
    free(xp);
    free(gp);
    *lmax = lam;
    return st;
}

int ev_minimize_init(ev_minimize *m, ev_minimize_fdf fdf, void *params, const double *x0,
                     const ev_minimize_opts *opts)
{
    m->fdf = fdf;
    m->params = params;
    if (opts) m->o = *opts;
    else ev_minimize_defaults(m->method, &m->o);
    m->iter = m->nevals = 0;
    m->status = EV_OK;
    memcpy(m->x, x0, m->n * sizeof *x0);
    memset(m->v, 0, m->n * sizeof *m->v);
    m->dt = m->o.dt;
    m->alpha = m->o.alpha_start;
    m->npos = 0;
    m->stalls = 0;
    if (m->gs) {
        m->cvalid = 0;
        memcpy(m->gx->data, x0, m->n * sizeof *x0);
        m->gf.n = m->n;
        m->gf.f = gsl_f;
        m->gf.df = gsl_df;
        m->gf.fdf = gsl_fdf;
        m->gf.params = m;
        int gst = gsl_multimin_fdfminimizer_set(m->gs, &m->gf, m->gx, m->o.gsl_step, m->o.gsl_tol);
        if (m->status) return m->status;
        if (gst) return ev_error_set(EV_EINVAL, "GSL minimizer set: %s", gsl_strerror(gst));
        gsl_sync(m);
        return EV_OK;
    }
    m->nevals++;
    int st = fdf(m->x, &m->f, m->g, params);
    if (st) return st;
    m->fmax = ev_minimize_force_norm(m->n, m->npair, m->g);
    m->lmax = NAN;
    if (m->method == EV_MIN_LBFGS) {
        if (!m->lb || m->lb_memory != m->o.memory) {
            ev_lbfgs_free(m->lb);
            m->lb = ev_lbfgs_alloc(m->n, m->npair, m->o.memory);
            if (!m->lb) return EV_ENOMEM;
            m->lb_memory = m->o.memory;
        }
        ev_lbfgs_reset(m->lb);
    }
    if (m->method == EV_MIN_NEWTON) {
        if (!m->nw) return ev_error_set(EV_EINVAL, "the newton minimizer needs a Hessian (ev_minimize_set_hessian)");
        ev_newton_reset(m->nw);
    }
    if (m->method == EV_MIN_FIRE && m->o.dt_stiffness > 0) {
        if ((st = stiffness(m, 20, &m->lmax))) return st;
        if (m->lmax > 0) {
            double cap = m->o.dt_stiffness / sqrt(m->lmax);
            if (cap < m->o.dt_max) m->o.dt_max = cap;
            if (m->dt > m->o.dt_max) m->dt = m->o.dt_max;
        }
    }
    return EV_OK;
}

double ev_minimize_stiffness(const ev_minimize *m) { return m->lmax; }
double ev_minimize_dt_max(const ev_minimize *m) { return m->o.dt_max; }

static int fire_step(ev_minimize *m)
{
    const size_t n = m->n;
    double *x = m->x, *g = m->g, *v = m->v;
    double P = 0.0, vv = 0.0, ff = 0.0;
    for (size_t i = 0; i < n; i++) P -= g[i] * v[i];
    if (P > 0.0) {
        if (++m->npos > m->o.n_min) {
            m->dt = fmin(m->dt * m->o.f_inc, m->o.dt_max);
            m->alpha *= m->o.f_alpha;
        }
    } else {
        m->npos = 0;
        for (size_t i = 0; i < n; i++) x[i] -= 0.5 * m->dt * v[i];
        memset(v, 0, n * sizeof *v);
        m->dt *= m->o.f_dec;
        m->alpha = m->o.alpha_start;
    }
    const double dt = m->dt;
    for (size_t i = 0; i < n; i++) {
        v[i] -= dt * g[i];
        vv += v[i] * v[i];
        ff += g[i] * g[i];
    }
    if (ff > 0.0) {
        double s = m->alpha * sqrt(vv / ff);
        for (size_t i = 0; i < n; i++) v[i] = (1.0 - m->alpha) * v[i] - s * g[i];
    }
    double vmax = 0.0;
    for (size_t i = 0; i < n; i++)
        if (fabs(v[i]) > vmax) vmax = fabs(v[i]);
    double scale = (vmax * dt > m->o.max_move) ? m->o.max_move / (vmax * dt) : 1.0;
    for (size_t i = 0; i < n; i++) x[i] += scale * dt * v[i];
    m->nevals++;
    return m->fdf(x, &m->f, g, m->params);
}

int ev_minimize_iterate(ev_minimize *m)
{
    int st = EV_OK;
    m->iter++;
    switch (m->method) {
    case EV_MIN_FIRE:
        st = fire_step(m);
        break;
    case EV_MIN_LBFGS:
        st = ev_lbfgs_iterate(m->lb, m->fdf, m->params, m->o.max_move, m->x, &m->f, m->g, &m->nevals);
        if (st == EV_ENOCONV) {
            m->fmax = ev_minimize_force_norm(m->n, m->npair, m->g);
            return st;
        }
        break;
    case EV_MIN_NEWTON:
        st = ev_newton_iterate(m->nw, m->fdf, m->hess, m->params, m->o.max_move, m->x, &m->f, m->g, &m->nevals);
        if (st == EV_ENOCONV) {
            m->fmax = ev_minimize_force_norm(m->n, m->npair, m->g);
            return st;
        }
        break;
    case EV_MIN_EULER:
        for (size_t i = 0; i < m->n; i++) m->x[i] -= m->o.dt * m->g[i];
        m->nevals++;
        st = m->fdf(m->x, &m->f, m->g, m->params);
        break;
    default: {
        int gst = gsl_multimin_fdfminimizer_iterate(m->gs);
        if (m->status) return m->status;
        gsl_sync(m);
        if (gst == GSL_SUCCESS) {
            m->stalls = 0;
        } else if (gst == GSL_ENOPROG || gst == GSL_CONTINUE) {
            /* No progress: start the method afresh at the current point (steepest
             * descent, initial step size); give up after five in a row. */
            if (++m->stalls > 5) return EV_ENOCONV;
            memcpy(m->gx->data, m->x, m->n * sizeof *m->x);
            gst = gsl_multimin_fdfminimizer_set(m->gs, &m->gf, m->gx, m->o.gsl_step, m->o.gsl_tol);
            if (m->status) return m->status;
            if (gst) return ev_error_set(EV_ENOCONV, "GSL minimizer restart: %s", gsl_strerror(gst));
            gsl_sync(m);
        } else {
            return ev_error_set(EV_ENOCONV, "GSL minimizer: %s", gsl_strerror(gst));
        }
        return EV_OK;
    }
    }
    if (st) return st;
    m->fmax = ev_minimize_force_norm(m->n, m->npair, m->g);
    return EV_OK;
}

int ev_minimize_test(const ev_minimize *m, double ftol) { return m->fmax <= ftol; }
const double *ev_minimize_x(const ev_minimize *m) { return m->x; }
const double *ev_minimize_g(const ev_minimize *m) { return m->g; }
double ev_minimize_f(const ev_minimize *m) { return m->f; }
double ev_minimize_max_force(const ev_minimize *m) { return m->fmax; }
long ev_minimize_iterations(const ev_minimize *m) { return m->iter; }
long ev_minimize_evaluations(const ev_minimize *m) { return m->nevals; }
int ev_minimize_stalled(const ev_minimize *m) { return m->stalled; }

void ev_minimize_forget(ev_minimize *m)
{
    if (m->nw) ev_newton_forget(m->nw);
}

size_t ev_minimize_carry_size(const ev_minimize *m) { return m->nw ? ev_newton_carry_size(m->nw) : 0; }

void ev_minimize_carry_save(const ev_minimize *m, double *buf)
{
    if (m->nw) ev_newton_carry_save(m->nw, buf);
}

int ev_minimize_carry_load(ev_minimize *m, const double *buf, size_t size)
{
    if (m->nw) return ev_newton_carry_load(m->nw, buf, size);
    return size == 0 ? EV_OK : ev_error_set(EV_EINVAL, "a minimizer carry of %zu values for a %s minimizer, which carries none", size, names[m->method]);
}

void ev_minimize_set_monitor(ev_minimize *m, ev_minimize_monitor fn, long every)
{
    m->monitor = fn;
    m->monitor_every = every > 0 ? every : 1;
}

int ev_minimize_run(ev_minimize *m, double ftol, long max_steps, int *converged)
{
    *converged = 0;
    m->stalled = 0;
    while (!ev_minimize_test(m, ftol)) {
        if (m->monitor && m->iter > 0 && m->iter % m->monitor_every == 0 && m->monitor(m->x, m->params)) {
            m->stalled = EV_MIN_MONITORED;
            return EV_OK;
        }
        if (m->iter >= max_steps) return EV_OK;
        int st = ev_minimize_iterate(m);
        if (st == EV_ENOCONV) {
            m->stalled = EV_MIN_STALLED;
            return EV_OK;
        }
        if (st) return st;
        if (!isfinite(m->f)) return ev_error_set(EV_ENOCONV, "minimization diverged (energy %g)", m->f);
    }
    *converged = 1;
    return EV_OK;
}
