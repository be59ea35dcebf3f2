/* ev_fit — least-squares fits of the mean-field checks (main text Fig. 3,
 * SM III): power laws |Xi| = a T^beta, with the leading correction to
 * scaling a T^beta (1 + b T) and as local exponents, susceptibilities
 * chi = dxi/dgamma at gamma = 0, and the critical isotherm gamma = -c Xi^3.
 * GSL fits (gsl_fit_linear / gsl_fit_wlinear / gsl_fit_mul /
 * gsl_multifit_linear / gsl_multifit_nlinear).
 *
 * Uncertainties are one standard error. Unweighted fits scale the parameter
 * covariance by the residual variance chisq/dof (so exact data give zero
 * error, and dof = 0 gives NAN errors); weighted fits (sy given) use the
 * absolute covariance of the stated errors. */
#ifndef EV_FIT_H
#define EV_FIT_H

#include <stddef.h>

typedef struct ev_fit_result {
    double a, a_err;  /* prefactor (power law) or intercept */
    double b, b_err;  /* exponent (power law) or slope */
    double chisq;     /* residual sum of squares (weighted: chi^2) in the fitted variables */
    int n, dof;       /* points used, degrees of freedom */
} ev_fit_result;

/* y = a x^b from (ln x, ln y); points with x <= 0 or y <= 0 are refused.
 * sy (may be NULL): standard errors of y, giving weights (y/sy)^2 on ln y.
 * Needs n >= 2. */
int ev_fit_power_law(size_t n, const double *x, const double *y, const double *sy, ev_fit_result *r);

/* y = a x^beta (1 + b x): nonlinear least squares on
 * ln y = ln a + beta ln x + ln(1 + b x) (gsl_multifit_nlinear, Levenberg-
 * Marquardt trust region, from the plain power law and b = 0). sy as in
 * ev_fit_power_law (NULL: unweighted). Errors: the parameter covariance times
 * max(1, chisq/dof) when weighted (the stated errors, widened when the model
 * misses the points by more), times chisq/dof when not; dof = n - 3 = 0
 * gives NAN errors. Needs n >= 3 positive points; EV_ENOCONV when the
 * iteration fails or ends with 1 + b x <= 0 at some point. */
typedef struct ev_fit_corrected {
    double a, a_err, beta, beta_err, b, b_err;
    double chisq; /* in the fitted variables, weighted when sy is given */
    int n, dof;
} ev_fit_corrected;
int ev_fit_power_law_corrected(size_t n, const double *x, const double *y, const double *sy, ev_fit_corrected *r);

/* Local exponents of y(x) between neighbours, x strictly increasing, all
 * points positive: beta_i = ln(y[i+1]/y[i]) / ln(x[i+1]/x[i]) at the
 * logarithmic mean xm_i = (x[i+1] - x[i]) / ln(x[i+1]/x[i]), i < n - 1, so
 * that y = a x^beta (1 + b x) gives beta_i = beta + b xm_i + O(x^2). With sy
 * (or NULL) the errors beta_err_i = hypot(sy/y at i, at i+1) / ln(x[i+1]/x[i])
 * (neighbouring beta_i share a point: their errors are correlated, which the
 * extrapolation ignores). The T -> 0 limit: a straight line beta_i =
 * beta0 + slope xm_i (weighted by beta_err when sy is given, errors as in
 * ev_fit_power_law_corrected), and the amplitude a0 = exp of the intercept of
 * the line ln y - beta0 ln x = ln a0 + c x (unweighted; no error given).
 * xm, beta, beta_err have n - 1 entries (the caller's). Needs n >= 3. */
typedef struct ev_fit_local {
    double beta0, beta0_err, slope, slope_err, a0;
    int n_local, dof;
} ev_fit_local;
int ev_fit_local_exponent(size_t n, const double *x, const double *y, const double *sy, double *xm, double *beta,
                          double *beta_err, ev_fit_local *r);

/* Polynomial y = sum_{j<=deg} c[j] x^j; c and err have deg+1 entries.
 * Needs n >= deg + 1. chisq may be NULL. */
int ev_fit_poly(size_t n, const double *x, const double *y, int deg, double *c, double *err, double *chisq);

/* y = c x (through the origin); needs n >= 1. */
int ev_fit_proportional(size_t n, const double *x, const double *y, double *c, double *err);

/* Susceptibility from equilibrium states (gamma_i, xi_i) at one S0,
 * T = S0 - S0*. T < 0: one branch, xi = xi0 + chi gamma (+ c2 gamma^2 when
 * n >= 4), chi_neg = chi_pos = chi. T > 0: the discontinuous transition
 * splits the data into the gamma > 0 (columnar, xi-) and gamma < 0 (squamous,
 * xi+) branches, each fitted the same way; chi is the mean of the two slopes.
 * Points at gamma == 0 are left out for T > 0. */
typedef struct ev_fit_chi {
    double T;
    double chi, chi_err;          /* slope dxi/dgamma at gamma = 0 */
    double chi_pos, chi_pos_err;  /* gamma > 0 branch (all points for T < 0) */
    double chi_neg, chi_neg_err;  /* gamma < 0 branch (all points for T < 0) */
    int n_pos, n_neg;
    double amplitude;             /* chi |T| (theory: -3^(1/4)/(4 sqrt 2) for T<0, half that for T>0) */
} ev_fit_chi;
int ev_fit_susceptibility(size_t n, const double *gamma, const double *xi, double T, ev_fit_chi *r);

/* Critical isotherm at T = 0 from (gamma_i, Xi_i = xi_i - xi*): c of
 * gamma = -c Xi^3 (through the origin) and the free exponent delta of
 * |gamma| = c' |Xi|^delta (theory 3); points with Xi == 0 or gamma == 0 are
 * left out of the exponent fit. */
typedef struct ev_fit_isotherm {
    double c, c_err;
    double delta, delta_err, c_free, c_free_err;
    int n;
} ev_fit_isotherm;
int ev_fit_critical_isotherm(size_t n, const double *gamma, const double *Xi, ev_fit_isotherm *r);

#endif
