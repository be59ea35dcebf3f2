/* ev_fit — see ev_fit.h. */
#include "ev_fit.h"

#include "ev_error.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multifit_nlinear.h>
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

/* ---- power law with the leading correction to scaling ---- */

typedef struct {
    size_t n;
    const double *x, *lx, *ly, *sw; /* sw = sqrt(weight) */
} corr_data;

static int corr_f(const gsl_vector *p, void *vd, gsl_vector *f)
{
    const corr_data *d = vd;
    double la = gsl_vector_get(p, 0), be = gsl_vector_get(p, 1), b = gsl_vector_get(p, 2);
    for (size_t i = 0; i < d->n; i++) {
        double u = 1 + b * d->x[i];
        if (!(u > 0)) return GSL_EDOM;
        gsl_vector_set(f, i, d->sw[i] * (la + be * d->lx[i] + log(u) - d->ly[i]));
    }
    return GSL_SUCCESS;
}

static int corr_df(const gsl_vector *p, void *vd, gsl_matrix *J)
{
    const corr_data *d = vd;
    double b = gsl_vector_get(p, 2);
    for (size_t i = 0; i < d->n; i++) {
        double u = 1 + b * d->x[i];
        if (!(u > 0)) return GSL_EDOM;
        gsl_matrix_set(J, i, 0, d->sw[i]);
        gsl_matrix_set(J, i, 1, d->sw[i] * d->lx[i]);
        gsl_matrix_set(J, i, 2, d->sw[i] * d->x[i] / u);
    }
    return GSL_SUCCESS;
}

int ev_fit_power_law_corrected(size_t n, const double *x, const double *y, const double *sy, ev_fit_corrected *r)
{
    r->a = r->a_err = r->beta = r->beta_err = r->b = r->b_err = r->chisq = NAN;
    r->n = (int)n;
    r->dof = (int)n - 3;
    if (n < 3) return ev_error_set(EV_EINVAL, "a corrected power-law fit needs at least 3 points, got %zu", n);
    ev_fit_result start;
    int st = ev_fit_power_law(n, x, y, sy, &start); /* also checks the points */
    if (st) return st;
    double *buf = malloc(3 * n * sizeof *buf);
    gsl_vector *p0 = gsl_vector_alloc(3);
    gsl_matrix *cov = gsl_matrix_alloc(3, 3);
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace *ws = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, 3);
    if (!buf || !p0 || !cov || !ws) {
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    double *lx = buf, *ly = buf + n, *sw = buf + 2 * n;
    for (size_t i = 0; i < n; i++) {
        lx[i] = log(x[i]);
        ly[i] = log(y[i]);
        sw[i] = sy ? y[i] / sy[i] : 1.0;
    }
    corr_data d = {n, x, lx, ly, sw};
    gsl_multifit_nlinear_fdf fdf = {corr_f, corr_df, NULL, n, 3, &d, 0, 0, 0};
    gsl_vector_set(p0, 0, log(start.a));
    gsl_vector_set(p0, 1, start.b);
    gsl_vector_set(p0, 2, 0.0);
    int info = 0;
    if (gsl_multifit_nlinear_init(p0, &fdf, ws) ||
        gsl_multifit_nlinear_driver(200, 1e-12, 1e-12, 0.0, NULL, NULL, &info, ws)) {
        st = ev_error_set(EV_ENOCONV, "corrected power-law fit did not converge");
        goto done;
    }
    const gsl_vector *p = gsl_multifit_nlinear_position(ws), *f = gsl_multifit_nlinear_residual(ws);
    double chisq;
    gsl_blas_ddot(f, f, &chisq);
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(ws), 0.0, cov);
    double la = gsl_vector_get(p, 0), be = gsl_vector_get(p, 1), b = gsl_vector_get(p, 2);
    for (size_t i = 0; i < n; i++)
        if (!(1 + b * x[i] > 0) || !isfinite(la) || !isfinite(be)) {
            st = ev_error_set(EV_ENOCONV, "corrected power-law fit ended outside its domain (b = %g)", b);
            goto done;
        }
    double s2 = NAN;
    if (n > 3) {
        s2 = chisq / (double)(n - 3);
        if (sy && s2 < 1) s2 = 1;
    } else if (sy) {
        s2 = 1;
    }
    r->a = exp(la);
    r->a_err = r->a * sqrt(gsl_matrix_get(cov, 0, 0) * s2);
    r->beta = be;
    r->beta_err = sqrt(gsl_matrix_get(cov, 1, 1) * s2);
    r->b = b;
    r->b_err = sqrt(gsl_matrix_get(cov, 2, 2) * s2);
    r->chisq = chisq;
done:
    if (ws) gsl_multifit_nlinear_free(ws);
    if (cov) gsl_matrix_free(cov);
    if (p0) gsl_vector_free(p0);
    free(buf);
    return st;
}

/* ---- local exponents and their T -> 0 limit ---- */

int ev_fit_local_exponent(size_t n, const double *x, const double *y, const double *sy, double *xm, double *beta,
                          double *beta_err, ev_fit_local *r)
{
    r->beta0 = r->beta0_err = r->slope = r->slope_err = r->a0 = NAN;
    r->n_local = n > 0 ? (int)n - 1 : 0;
    r->dof = (int)n - 3;
    if (n < 3) return ev_error_set(EV_EINVAL, "local exponents need at least 3 points, got %zu", n);
    for (size_t i = 0; i < n; i++) {
        if (!(x[i] > 0 && y[i] > 0) || !isfinite(x[i]) || !isfinite(y[i]) || (sy && !(sy[i] > 0)))
            return ev_error_set(EV_EINVAL, "local exponents: point %zu (%g, %g) is not positive", i, x[i], y[i]);
        if (i && !(x[i] > x[i - 1]))
            return ev_error_set(EV_EINVAL, "local exponents: x is not strictly increasing at point %zu", i);
    }
    size_t m = n - 1;
    double *w = malloc(2 * n * sizeof *w);
    if (!w) return ev_error_set(EV_ENOMEM, "out of memory");
    double *z = w + n;
    for (size_t i = 0; i < m; i++) {
        double l = log(x[i + 1] / x[i]);
        xm[i] = (x[i + 1] - x[i]) / l;
        beta[i] = log(y[i + 1] / y[i]) / l;
        beta_err[i] = sy ? hypot(sy[i] / y[i], sy[i + 1] / y[i + 1]) / l : NAN;
        if (sy) w[i] = 1.0 / (beta_err[i] * beta_err[i]);
    }
    double c0, c1, c00, c01, c11, chisq;
    int g = sy ? gsl_fit_wlinear(xm, 1, w, 1, beta, 1, m, &c0, &c1, &c00, &c01, &c11, &chisq)
               : gsl_fit_linear(xm, 1, beta, 1, m, &c0, &c1, &c00, &c01, &c11, &chisq);
    int st = EV_OK;
    if (g) {
        st = ev_error_set(EV_EINVAL, "local-exponent extrapolation failed");
        goto done;
    }
    /* gsl_fit_linear's covariance carries chisq/(m-2); the weighted one is
     * absolute: widened by chisq/dof when larger than 1 */
    if (m == 2 && !sy) c00 = c11 = NAN;
    if (sy && m > 2 && chisq / (double)(m - 2) > 1) {
        c00 *= chisq / (double)(m - 2);
        c11 *= chisq / (double)(m - 2);
    }
    r->beta0 = c0;
    r->slope = c1;
    r->beta0_err = sqrt(c00);
    r->slope_err = sqrt(c11);
    for (size_t i = 0; i < n; i++) z[i] = log(y[i]) - c0 * log(x[i]);
    if (gsl_fit_linear(x, 1, z, 1, n, &c0, &c1, &c00, &c01, &c11, &chisq)) {
        st = ev_error_set(EV_EINVAL, "local-amplitude extrapolation failed");
        goto done;
    }
    r->a0 = exp(c0);
done:
    free(w);
    return st;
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
