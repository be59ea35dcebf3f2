/* ev_fit — see ev_fit.h. */
#include "ev_fit.h"

#include "ev_error.h"

#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit.h>
#include <math.h>
#include <stdlib.h>

int ev_fit_power_law(size_t n, const double *x, const double *y, const double *sy, ev_fit_result *r)
{
    r->a = r->a_err = r->b = r->b_err = r->chisq = NAN;
    r->n = (int)n;
    r->dof = (int)n - 2;
    if (n < 2) return ev_error_set(EV_EINVAL, "a power-law fit needs at least 2 points, got %zu", n);
    double *lx = malloc(3 * n * sizeof *lx);
    if (!lx) return ev_error_set(EV_ENOMEM, "out of memory");
    double *ly = lx + n, *w = lx + 2 * n;
    for (size_t i = 0; i < n; i++) {
        if (!(x[i] > 0 && y[i] > 0) || !isfinite(x[i]) || !isfinite(y[i])) {
            free(lx);
            return ev_error_set(EV_EINVAL, "power-law fit: point %zu (%g, %g) is not positive", i, x[i], y[i]);
        }
        lx[i] = log(x[i]);
        ly[i] = log(y[i]);
        if (sy) {
            if (!(sy[i] > 0)) {
                free(lx);
                return ev_error_set(EV_EINVAL, "power-law fit: error %zu is not positive", i);
            }
            double s = sy[i] / y[i];
            w[i] = 1.0 / (s * s);
        }
    }
    double c0, c1, c00, c01, c11, chisq;
    int g = sy ? gsl_fit_wlinear(lx, 1, w, 1, ly, 1, n, &c0, &c1, &c00, &c01, &c11, &chisq)
               : gsl_fit_linear(lx, 1, ly, 1, n, &c0, &c1, &c00, &c01, &c11, &chisq);
    free(lx);
    if (g) return ev_error_set(EV_EINVAL, "power-law fit failed (degenerate x?)");
    if (!sy) {
        /* gsl_fit_linear's covariance already carries the residual variance
         * chisq/(n-2); with n == 2 it is undefined. */
        if (n == 2) c00 = c11 = NAN;
    }
    r->b = c1;
    r->b_err = sqrt(c11);
    r->a = exp(c0);
    r->a_err = r->a * sqrt(c00);
    r->chisq = chisq;
    return EV_OK;
}

int ev_fit_poly(size_t n, const double *x, const double *y, int deg, double *c, double *err, double *chisq)
{
    size_t p = (size_t)deg + 1;
    for (size_t j = 0; j < p; j++) c[j] = err[j] = NAN;
    if (deg < 0 || n < p) return ev_error_set(EV_EINVAL, "a degree-%d fit needs %zu points, got %zu", deg, p, n);
    gsl_matrix *X = gsl_matrix_alloc(n, p), *cov = gsl_matrix_alloc(p, p);
    gsl_vector *Y = gsl_vector_alloc(n), *C = gsl_vector_alloc(p);
    gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc(n, p);
    int st = EV_OK;
    if (!X || !cov || !Y || !C || !ws) {
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < n; i++) {
        double v = 1;
        for (size_t j = 0; j < p; j++, v *= x[i]) gsl_matrix_set(X, i, j, v);
        gsl_vector_set(Y, i, y[i]);
    }
    double chi;
    if (gsl_multifit_linear(X, Y, C, cov, &chi, ws)) {
        st = ev_error_set(EV_EINVAL, "polynomial fit failed");
        goto done;
    }
    /* gsl_multifit_linear's cov is (X^T X)^-1; scale by chisq/dof. */
    double s2 = n > p ? chi / (double)(n - p) : NAN;
    for (size_t j = 0; j < p; j++) {
        c[j] = gsl_vector_get(C, j);
        err[j] = sqrt(gsl_matrix_get(cov, j, j) * s2);
    }
    if (chisq) *chisq = chi;
done:
    if (ws) gsl_multifit_linear_free(ws);
    if (X) gsl_matrix_free(X);
    if (cov) gsl_matrix_free(cov);
    if (Y) gsl_vector_free(Y);
    if (C) gsl_vector_free(C);
    return st;
}

int ev_fit_proportional(size_t n, const double *x, const double *y, double *c, double *err)
{
    *c = *err = NAN;
    if (n < 1) return ev_error_set(EV_EINVAL, "a proportional fit needs a point");
    double c1, cov, sumsq;
    if (gsl_fit_mul(x, 1, y, 1, n, &c1, &cov, &sumsq)) return ev_error_set(EV_EINVAL, "proportional fit failed");
    *c = c1;
    /* gsl_fit_mul's cov carries sumsq/(n-1); undefined for n == 1. */
    *err = n > 1 ? sqrt(cov) : NAN;
    return EV_OK;
}

/* Slope of xi(gamma) on one branch: linear, quadratic from 4 points on. */
static int branch_slope(size_t n, const double *g, const double *xi, double *chi, double *err)
{
    double c[3], e[3];
    *chi = *err = NAN;
    if (n < 2) return ev_error_set(EV_EINVAL, "a susceptibility branch needs at least 2 states, got %zu", n);
    int st = ev_fit_poly(n, g, xi, n >= 4 ? 2 : 1, c, e, NULL);
    if (st) return st;
    *chi = c[1];
    *err = e[1];
    return EV_OK;
}

int ev_fit_susceptibility(size_t n, const double *gamma, const double *xi, double T, ev_fit_chi *r)
{
    r->T = T;
    r->chi = r->chi_err = r->chi_pos = r->chi_pos_err = r->chi_neg = r->chi_neg_err = r->amplitude = NAN;
    r->n_pos = r->n_neg = 0;
    int st;
    if (T < 0) {
        r->n_pos = r->n_neg = (int)n;
        if ((st = branch_slope(n, gamma, xi, &r->chi, &r->chi_err))) return st;
        r->chi_pos = r->chi_neg = r->chi;
        r->chi_pos_err = r->chi_neg_err = r->chi_err;
    } else {
        double *buf = malloc(4 * (n + 1) * sizeof *buf);
        if (!buf) return ev_error_set(EV_ENOMEM, "out of memory");
        double *gp = buf, *xp = buf + n + 1, *gn = buf + 2 * (n + 1), *xn = buf + 3 * (n + 1);
        size_t np = 0, nn = 0;
        for (size_t i = 0; i < n; i++) {
            if (gamma[i] > 0) {
                gp[np] = gamma[i];
                xp[np++] = xi[i];
            } else if (gamma[i] < 0) {
                gn[nn] = gamma[i];
                xn[nn++] = xi[i];
            }
        }
        r->n_pos = (int)np;
        r->n_neg = (int)nn;
        st = branch_slope(np, gp, xp, &r->chi_pos, &r->chi_pos_err);
        if (!st) st = branch_slope(nn, gn, xn, &r->chi_neg, &r->chi_neg_err);
        free(buf);
        if (st) return ev_error_prefix(st, "T = %g > 0 (two branches)", T);
        r->chi = 0.5 * (r->chi_pos + r->chi_neg);
        r->chi_err = 0.5 * hypot(r->chi_pos_err, r->chi_neg_err);
    }
    r->amplitude = r->chi * fabs(T);
    return EV_OK;
}

int ev_fit_critical_isotherm(size_t n, const double *gamma, const double *Xi, ev_fit_isotherm *r)
{
    r->c = r->c_err = r->delta = r->delta_err = r->c_free = r->c_free_err = NAN;
    r->n = (int)n;
    double *buf = calloc(3 * (n + 1), sizeof *buf);
    if (!buf) return ev_error_set(EV_ENOMEM, "out of memory");
    double *x = buf, *ax = buf + n + 1, *ag = buf + 2 * (n + 1);
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        x[i] = -Xi[i] * Xi[i] * Xi[i];
        if (Xi[i] != 0 && gamma[i] != 0) {
            ax[m] = fabs(Xi[i]);
            ag[m++] = fabs(gamma[i]);
        }
    }
    int st = ev_fit_proportional(n, x, gamma, &r->c, &r->c_err);
    if (!st && m >= 2) {
        ev_fit_result pr;
        if (ev_fit_power_law(m, ax, ag, NULL, &pr) == EV_OK) {
            r->delta = pr.b;
            r->delta_err = pr.b_err;
            r->c_free = pr.a;
            r->c_free_err = pr.a_err;
        }
    }
    free(buf);
    return st;
}
