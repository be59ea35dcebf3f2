/* ev_newton — see ev_newton.h. */
#include "ev_newton.h"

#include "ev_error.h"
#include "qn_pairs.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TRIES 40
#define LS_MAX 30 /* halvings of a Newton step */
#define LS_EXPAND 12 /* doublings of a damped step */
#define KMAX 4 /* collective unknowns supported */
#define QN_PAIRS 5 /* L-BFGS memory on top of a reused factor */

struct ev_newton {
    size_t n, m, k;
    ev_sparse *K;   /* borrowed */
    double *B, *D;  /* [k][m], [k][k] */
    double *z;      /* [k+1][m] solves: z0 = (K+mu)^-1 (-g_r), zj = (K+mu)^-1 B_j */
    double *p;      /* [n] step */
    double *xt, *gt;/* [n] trial */
    double *x2, *g2;/* [n] second trial: expansion, negative-curvature step */
    double *v, *hv; /* [n] negative-curvature direction, H v */
    double mu;      /* damping for the next fresh factor (0 = the floor) */
    double floor;   /* EV_NEWTON_MU_FLOOR * max|diag| of the last Hessian */
    double fmu;     /* damping of the current factor */
    int have_factor, refresh;
    int zcur;       /* z1 .. zk belong to the current factor (they do not depend on g) */
    ev_qn qn;       /* curvature pairs of the steps taken with the current factor (chord steps use them) */
    double *q;      /* [n] scratch: the right-hand side of the chord step's factor solve */
    ev_newton_admissible adm; /* NULL: every trial is evaluated */
};

ev_newton *ev_newton_alloc(size_t n, size_t npair, ev_sparse *K)
{
    size_t m = 2 * npair;
    if (m > n || n - m > KMAX || !K || (size_t)ev_sparse_order(K) != m) {
        ev_error_set(EV_EINVAL, "bad Newton request (n %zu, npair %zu)", n, npair);
        return NULL;
    }
    ev_newton *w = calloc(1, sizeof *w);
    if (!w) goto nomem;
    w->n = n;
    w->m = m;
    w->k = n - m;
    w->K = K;
    w->B = calloc(w->k * m + 1, sizeof *w->B);
    w->D = calloc(w->k * w->k + 1, sizeof *w->D);
    w->z = calloc((w->k + 1) * m, sizeof *w->z);
    w->p = calloc(n, sizeof *w->p);
    w->xt = calloc(n, sizeof *w->xt);
    w->gt = calloc(n, sizeof *w->gt);
    w->x2 = calloc(n, sizeof *w->x2);
    w->g2 = calloc(n, sizeof *w->g2);
    w->v = calloc(n, sizeof *w->v);
    w->hv = calloc(n, sizeof *w->hv);
    w->q = calloc(n, sizeof *w->q);
    if (ev_qn_init(&w->qn, n, QN_PAIRS) || !w->q) goto nomem;
    if (!w->B || !w->D || !w->z || !w->p || !w->xt || !w->gt || !w->x2 || !w->g2 || !w->v || !w->hv) goto nomem;
    return w;
nomem:
    ev_newton_free(w);
    ev_error_set(EV_ENOMEM, "out of memory allocating Newton steps for %zu unknowns", n);
    return NULL;
}

void ev_newton_free(ev_newton *w)
{
    if (!w) return;
    free(w->B);
    free(w->D);
    free(w->z);
    free(w->p);
    free(w->xt);
    free(w->gt);
    free(w->x2);
    free(w->g2);
    free(w->v);
    free(w->hv);
    ev_qn_release(&w->qn);
    free(w->q);
    free(w);
}

void ev_newton_reset(ev_newton *w) { w->mu = 0.0; }

void ev_newton_forget(ev_newton *w)
{
    w->mu = 0.0;
    w->have_factor = 0;
    w->refresh = 1;
    w->zcur = 0;
    ev_qn_forget(&w->qn);
}

/* Carry layout: have_factor, refresh, floor, fmu, mu, pair count, then the
 * values of K [nnz], B [k m], D [k k], the pairs oldest first (s [n], y [n]
 * each) and their rho, unused pair slots zero. */
#define CARRY_HEAD 6

size_t ev_newton_carry_size(const ev_newton *w)
{
    return CARRY_HEAD + ev_sparse_nnz(w->K) + w->k * w->m + w->k * w->k + (size_t)w->qn.memory * (2 * w->n + 1);
}

void ev_newton_carry_save(const ev_newton *w, double *buf)
{
    const size_t nnz = ev_sparse_nnz(w->K), n = w->n, mem = (size_t)w->qn.memory;
    double *b = buf;
    *b++ = w->have_factor;
    *b++ = w->refresh;
    *b++ = w->floor;
    *b++ = w->fmu;
    *b++ = w->mu;
    *b++ = w->qn.count;
    memcpy(b, ev_sparse_values(w->K), nnz * sizeof *b);
    b += nnz;
    memcpy(b, w->B, w->k * w->m * sizeof *b);
    b += w->k * w->m;
    memcpy(b, w->D, w->k * w->k * sizeof *b);
    b += w->k * w->k;
    memset(b, 0, mem * (2 * n + 1) * sizeof *b);
    for (int a = 0; a < w->qn.count; a++) {
        const size_t j = (size_t)((w->qn.head + a) % w->qn.memory);
        memcpy(b + 2 * n * (size_t)a, w->qn.s + j * n, n * sizeof *b);
        memcpy(b + 2 * n * (size_t)a + n, w->qn.y + j * n, n * sizeof *b);
        b[2 * n * mem + (size_t)a] = w->qn.rho[j];
    }
}

int ev_newton_carry_load(ev_newton *w, const double *buf, size_t size)
{
    const size_t nnz = ev_sparse_nnz(w->K), n = w->n, mem = (size_t)w->qn.memory;
    if (size != ev_newton_carry_size(w))
        return ev_error_set(EV_EINVAL, "a Newton carry of %zu values, expected %zu", size, ev_newton_carry_size(w));
    const double *b = buf;
    const double hf = b[0], rf = b[1], cnt = b[5];
    if (!(hf == 0 || hf == 1) || !(rf == 0 || rf == 1) || !(cnt >= 0 && cnt <= (double)mem && cnt == floor(cnt)) ||
        !isfinite(b[2]) || !isfinite(b[3]) || !isfinite(b[4]))
        return ev_error_set(EV_EINVAL, "a Newton carry with a bad header");
    w->have_factor = (int)hf;
    w->refresh = (int)rf;
    w->floor = b[2];
    w->fmu = b[3];
    w->mu = b[4];
    b += CARRY_HEAD;
    memcpy(ev_sparse_values(w->K), b, nnz * sizeof *b);
    b += nnz;
    memcpy(w->B, b, w->k * w->m * sizeof *b);
    b += w->k * w->m;
    memcpy(w->D, b, w->k * w->k * sizeof *b);
    b += w->k * w->k;
    ev_qn_forget(&w->qn);
    w->qn.count = (int)cnt;
    for (int a = 0; a < w->qn.count; a++) {
        memcpy(w->qn.s + (size_t)a * n, b + 2 * n * (size_t)a, n * sizeof *b);
        memcpy(w->qn.y + (size_t)a * n, b + 2 * n * (size_t)a + n, n * sizeof *b);
        w->qn.rho[a] = b[2 * n * mem + (size_t)a];
    }
    w->zcur = 0; /* the solves with B are made again with the new factor */
    if (w->have_factor && ev_sparse_factor(w->K, w->fmu)) {
        w->have_factor = 0;
        return ev_error_set(EV_ENOCONV, "the kept Newton matrix of a carry does not factor");
    }
    return EV_OK;
}

void ev_newton_set_admissible(ev_newton *w, ev_newton_admissible adm) { w->adm = adm; }

static int admissible(const ev_newton *w, const double *x, const double *xt, void *params)
{
    return !w->adm || w->adm(x, xt, params);
}

/* Solve the bordered system with K + mu I factored: p = -(H + mu I)^-1 g.
 * The solves zj = (K + mu I)^-1 B_j are made once per factor (w->zcur).
 * EV_ENOCONV when the Schur complement is not positive definite. */
static int bordered_solve(ev_newton *w, double mu, const double *g)
{
    const size_t m = w->m, k = w->k;
    double *z0 = w->z;
    for (size_t i = 0; i < m; i++) z0[i] = -g[i];
    ev_sparse_solve(w->K, z0, z0);
    if (k == 0) {
        memcpy(w->p, z0, m * sizeof *z0);
        return EV_OK;
    }
    double S[KMAX * KMAX], r[KMAX];
    for (size_t a = 0; a < k && !w->zcur; a++) ev_sparse_solve(w->K, w->B + a * m, w->z + (a + 1) * m);
    w->zcur = 1;
    for (size_t a = 0; a < k; a++) {
        double ra = -g[m + a];
        for (size_t i = 0; i < m; i++) ra -= w->B[a * m + i] * z0[i];
        r[a] = ra;
    }
    for (size_t a = 0; a < k; a++)
        for (size_t b = 0; b < k; b++) {
            double s = w->D[a * k + b] + (a == b ? mu : 0.0);
            const double *zb = w->z + (b + 1) * m;
            for (size_t i = 0; i < m; i++) s -= w->B[a * m + i] * zb[i];
            S[a * k + b] = s;
        }
    /* dense Cholesky S = C C^T in place (lower), then S q = r */
    for (size_t j = 0; j < k; j++) {
        double d = S[j * k + j];
        for (size_t q = 0; q < j; q++) d -= S[j * k + q] * S[j * k + q];
        if (!(d > 0.0)) return EV_ENOCONV;
        d = sqrt(d);
        S[j * k + j] = d;
        for (size_t i = j + 1; i < k; i++) {
            double s = S[i * k + j];
            for (size_t q = 0; q < j; q++) s -= S[i * k + q] * S[j * k + q];
            S[i * k + j] = s / d;
        }
    }
    for (size_t i = 0; i < k; i++) {
        double s = r[i];
        for (size_t q = 0; q < i; q++) s -= S[i * k + q] * r[q];
        r[i] = s / S[i * k + i];
    }
    for (size_t ii = k; ii-- > 0;) {
        double s = r[ii];
        for (size_t q = ii + 1; q < k; q++) s -= S[q * k + ii] * r[q];
        r[ii] = s / S[ii * k + ii];
    }
    for (size_t i = 0; i < m; i++) {
        double s = z0[i];
        for (size_t a = 0; a < k; a++) s -= r[a] * w->z[(a + 1) * m + i];
        w->p[i] = s;
    }
    for (size_t a = 0; a < k; a++) w->p[m + a] = r[a];
    return EV_OK;
}

static double max_force(const ev_newton *w, const double *g)
{
    return ev_minimize_force_norm(w->n, w->m / 2, g);
}

/* The largest multiple a of the direction d [n] within the move caps: no
 * vertex moves more than max_move, no collective unknown more than
 * max_move sqrt(npair); INFINITY without a cap (max_move <= 0 or d = 0). */
static double move_cap(const ev_newton *w, const double *d, double max_move)
{
    const size_t m = w->m, k = w->k;
    double vmax = 0.0, cmax = 0.0, a = INFINITY;
    for (size_t i = 0; i < m / 2; i++) vmax = fmax(vmax, hypot(d[2 * i], d[2 * i + 1]));
    for (size_t c = 0; c < k; c++) cmax = fmax(cmax, fabs(d[m + c]));
    if (max_move > 0 && vmax > 0) a = max_move / vmax;
    if (max_move > 0 && cmax > 0) a = fmin(a, max_move * sqrt((double)(m / 2)) / cmax);
    return a;
}

/* Backtracking line search along w->p (scaled to the move caps) from x:
 * accepts the first a = 1, 1/2, 1/4, ... with Armijo decrease, or with an
 * energy change within round-off (slack) and a lower max force. 1 when a step
 * was accepted (w->xt, w->gt, *ft, *fm hold it), 0 if none, < 0 an fdf error. */
static int line_search(ev_newton *w, ev_minimize_fdf fdf, void *params, double max_move, const double *x, double f0,
                       const double *g, double fmax0, int expand, double *ft, double *fm, long *nevals, double *a_out)
{
    const size_t n = w->n;
    double gp = 0.0;
    for (size_t i = 0; i < n; i++) gp += g[i] * w->p[i];
    if (!(gp < 0.0)) return 0; /* not downhill */
    const double amax = move_cap(w, w->p, max_move);
    double a = fmin(1.0, amax);
    const double slack = EV_MIN_EPS_F * fabs(f0);
    for (int q = 0; q < LS_MAX; q++, a *= 0.5) {
        for (size_t i = 0; i < n; i++) w->xt[i] = x[i] + a * w->p[i];
        if (!admissible(w, x, w->xt, params)) continue;
        (*nevals)++;
        int st = fdf(w->xt, ft, w->gt, params);
        if (st == EV_ENOCONV) continue; /* e.g. a non-positive height: shorter step */
        if (st) return -st;
        if (!isfinite(*ft)) continue;
        *fm = max_force(w, w->gt);
        int armijo = *ft <= f0 + 1e-4 * a * gp;
        if (armijo || (*ft <= f0 + slack && *fm < fmax0)) {
            /* a damped full step that went well: try longer ones while the energy keeps falling */
            for (int e = 0; expand && armijo && q == 0 && e < LS_EXPAND && 2.0 * a <= amax; e++) {
                double a2 = 2.0 * a, f2;
                for (size_t i = 0; i < n; i++) w->x2[i] = x[i] + a2 * w->p[i];
                if (!admissible(w, x, w->x2, params)) break;
                (*nevals)++;
                int st2 = fdf(w->x2, &f2, w->g2, params);
                if (st2 && st2 != EV_ENOCONV) return -st2;
                if (st2 || !isfinite(f2) || !(f2 < *ft) || !(f2 <= f0 + 1e-4 * a2 * gp)) break;
                a = a2;
                *ft = f2;
                memcpy(w->xt, w->x2, n * sizeof *w->xt);
                memcpy(w->gt, w->g2, n * sizeof *w->gt);
            }
            *fm = max_force(w, w->gt);
            *a_out = a;
            return 1;
        }
    }
    return 0;
}

/* H v with the assembled (unshifted) Hessian: hv [n]. */
static void hessian_times(ev_newton *w, const double *v, double *hv)
{
    const size_t m = w->m, k = w->k;
    ev_sparse_mul(w->K, v, hv);
    for (size_t a = 0; a < k; a++) {
        const double *Ba = w->B + a * m;
        double s = 0.0;
        for (size_t i = 0; i < m; i++) {
            hv[i] += Ba[i] * v[m + a];
            s += Ba[i] * v[i];
        }
        for (size_t b = 0; b < k; b++) s += w->D[a * k + b] * v[m + b];
        hv[m + a] = s;
    }
}

/* Negative curvature (the Hessian at x is indefinite, K + mu I factored):
 * the lowest eigenvector v by inverse iteration from the damped Newton step
 * in w->p, and if its Rayleigh quotient is negative, the longest step along
 * -sign(g.v) v (up to the move caps, halving) whose energy is below fbest.
 * 1 when found (w->x2, w->g2, *fn), 0 if not, < 0 an fdf error. */
static int negative_curvature(ev_newton *w, ev_minimize_fdf fdf, void *params, double max_move, double mu,
                              const double *x, const double *g, double fbest, double *fn, long *nevals)
{
    const size_t n = w->n;
    double *v = w->v;
    memcpy(v, w->p, n * sizeof *v);
    for (int it = 0; it < 4; it++) {
        double nv = 0.0;
        for (size_t i = 0; i < n; i++) nv += v[i] * v[i];
        nv = sqrt(nv);
        if (!(nv > 0) || !isfinite(nv)) return 0;
        for (size_t i = 0; i < n; i++) w->hv[i] = -v[i] / nv; /* rhs -v: p = (H + mu I)^-1 v */
        if (bordered_solve(w, mu, w->hv)) return 0;
        memcpy(v, w->p, n * sizeof *v);
    }
    double vv = 0.0, vhv = 0.0, gv = 0.0;
    hessian_times(w, v, w->hv);
    for (size_t i = 0; i < n; i++) {
        vv += v[i] * v[i];
        vhv += v[i] * w->hv[i];
        gv += g[i] * v[i];
    }
    if (!(vv > 0) || !(vhv / vv < -w->floor)) return 0;
    double sgn = gv > 0 ? -1.0 : 1.0, a = move_cap(w, v, max_move);
    if (!isfinite(a)) return 0;
    for (int q = 0; q < 12; q++, a *= 0.5) {
        for (size_t i = 0; i < n; i++) w->x2[i] = x[i] + sgn * a * v[i];
        if (!admissible(w, x, w->x2, params)) continue;
        (*nevals)++;
        int st = fdf(w->x2, fn, w->g2, params);
        if (st == EV_ENOCONV) continue;
        if (st) return -st;
        if (isfinite(*fn) && *fn < fbest) return 1;
    }
    return 0;
}

/* The initial inverse Hessian of the chord steps' two-loop recursion: d <-
 * M^-1 d with the kept factor M = H_old + mu I (bordered_solve gives
 * -M^-1 of its argument; d is w->p). */
static int chord_h0(double *d, void *ctx)
{
    ev_newton *w = ctx;
    for (size_t i = 0; i < w->n; i++) w->q[i] = -d[i];
    return bordered_solve(w, w->fmu, w->q);
}

/* Chord direction w->p = -H g: L-BFGS over the pairs of the steps taken since
 * the kept factor was made, the factor as the initial inverse Hessian.
 * EV_ENOCONV as bordered_solve. */
static int chord_direction(ev_newton *w, const double *g) { return ev_qn_direction(&w->qn, g, w->p, chord_h0, w); }

int ev_newton_iterate(ev_newton *w, ev_minimize_fdf fdf, ev_newton_hess hess, void *params, double max_move,
                      double *x, double *f, double *g, long *nevals)
{
    const size_t n = w->n, m = w->m, k = w->k;
    const double f0 = *f, fmax0 = max_force(w, g);
    int fresh = !w->have_factor || w->refresh; /* factor the Hessian at x (else reuse the last factor) */
    int assembled = 0, indefinite = 0;
    double mu = 0.0, floor = w->floor;
    for (int tries = 0; tries < MAX_TRIES; tries++) {
        if (fresh) {
            if (!assembled) {
                int st = hess(x, w->K, w->B, w->D, params);
                if (st) return st;
                double dmax = 0.0;
                for (size_t i = 0; i < m; i++) dmax = fmax(dmax, fabs(ev_sparse_get(w->K, (int)i, (int)i)));
                for (size_t a = 0; a < k; a++) dmax = fmax(dmax, fabs(w->D[a * k + a]));
                floor = w->floor = EV_NEWTON_MU_FLOOR * (dmax > 0 ? dmax : 1.0);
                mu = fmax(w->mu, floor);
                assembled = 1;
            }
            w->have_factor = 0;
            w->zcur = 0; /* the solves with B belong to the old factor */
            if (ev_sparse_factor(w->K, mu) || bordered_solve(w, mu, g)) {
                indefinite = 1;
                mu *= 10.0;
                continue;
            }
            w->have_factor = 1;
            w->fmu = mu;
            ev_qn_forget(&w->qn);
        } else if (chord_direction(w, g)) {
            fresh = 1;
            continue;
        }
        double ft = NAN, fm = INFINITY, a = 0.0;
        int expand = fresh && mu > 10.0 * floor; /* a damped step: the model is poor, the valley may be long */
        int acc = line_search(w, fdf, params, max_move, x, f0, g, fmax0, expand, &ft, &fm, nevals, &a);
        if (acc < 0) return -acc;
        if (fresh && indefinite) { /* a saddle region: also try the lowest mode */
            double fn;
            int nc = negative_curvature(w, fdf, params, max_move, mu, x, g, acc ? ft : f0, &fn, nevals);
            if (nc < 0) return -nc;
            if (nc) {
                memcpy(x, w->x2, n * sizeof *x);
                memcpy(g, w->g2, n * sizeof *g);
                *f = fn;
                w->refresh = 1;
                return EV_OK;
            }
        }
        if (acc) {
            ev_qn_store(&w->qn, x, w->xt, g, w->gt, 1e-12); /* pairs without positive curvature s.y are skipped */
            memcpy(x, w->xt, n * sizeof *x);
            memcpy(g, w->gt, n * sizeof *g);
            *f = ft;
            /* keep the factor while it contracts the force well */
            w->refresh = !(fm <= EV_NEWTON_REUSE * fmax0);
            if (fresh) w->mu = a < 1.0 ? mu : (mu / 10.0 < floor ? 0.0 : mu / 10.0);
            return EV_OK;
        }
        if (fresh) mu *= 10.0; /* damp more */
        else fresh = 1;        /* the old factor failed here: a fresh Hessian */
    }
    ev_error_clear();
    w->refresh = 1;
    return EV_ENOCONV;
}


/* Remove the two translation components from v [n] (vertex x's and y's). */
static void project_translations(const ev_newton *w, double *v)
{
    const size_t nvert = w->m / 2;
    for (int k = 0; k < 2; k++) {
        double s = 0.0;
        for (size_t i = 0; i < nvert; i++) s += v[2 * i + k];
        s /= (double)nvert;
        for (size_t i = 0; i < nvert; i++) v[2 * i + k] -= s;
    }
}

int ev_newton_lowest_mode(ev_newton *w, ev_newton_hess hess, void *params, const double *x, int iters,
                          double *upper, double *lower, double *scale)
{
    const size_t n = w->n, m = w->m, k = w->k;
    *upper = INFINITY;
    *lower = -INFINITY;
    *scale = NAN;
    w->have_factor = 0;
    w->zcur = 0;
    w->refresh = 1;
    int st = hess(x, w->K, w->B, w->D, params);
    if (st) return st;
    double dmax = 0.0;
    for (size_t i = 0; i < m; i++) dmax = fmax(dmax, fabs(ev_sparse_get(w->K, (int)i, (int)i)));
    for (size_t a = 0; a < k; a++) dmax = fmax(dmax, fabs(w->D[a * k + a]));
    if (!(dmax > 0)) dmax = 1.0;
    *scale = dmax;
    double *v = w->v, mu = EV_NEWTON_MU_FLOOR * dmax;
    for (size_t i = 0; i < n; i++) w->hv[i] = 0.0;
    int pd = 0;
    for (; mu <= 1e3 * dmax; mu *= 10.0) {
        w->zcur = 0;
        if (!ev_sparse_factor(w->K, mu) && !bordered_solve(w, mu, w->hv)) {
            pd = 1;
            break;
        }
    }
    if (!pd) {
        ev_error_clear();
        return EV_ENOCONV;
    }
    *lower = -mu;
    if (iters <= 0) return EV_OK;
    for (size_t i = 0; i < n; i++) v[i] = sin(0.7 * (double)i + 0.3) + 0.5 * cos(1.9 * (double)i);
    for (int it = 0; it < iters; it++) {
        project_translations(w, v);
        double nv = 0.0;
        for (size_t i = 0; i < n; i++) nv += v[i] * v[i];
        nv = sqrt(nv);
        if (!(nv > 0) || !isfinite(nv)) return EV_ENOCONV;
        for (size_t i = 0; i < n; i++) w->hv[i] = -v[i] / nv; /* p = (H + mu I)^-1 v / |v| */
        if (bordered_solve(w, mu, w->hv)) return EV_ENOCONV;
        memcpy(v, w->p, n * sizeof *v);
    }
    project_translations(w, v);
    double vv = 0.0, vhv = 0.0;
    hessian_times(w, v, w->hv);
    for (size_t i = 0; i < n; i++) {
        vv += v[i] * v[i];
        vhv += v[i] * w->hv[i];
    }
    if (!(vv > 0)) return EV_ENOCONV;
    *upper = vhv / vv;
    return EV_OK;
}
