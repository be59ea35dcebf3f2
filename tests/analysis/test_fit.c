/* Fits: power laws (exact and noisy data, unweighted and weighted),
 * polynomials, and the mean-field checks on the exact free-box equilibria of
 * the regular hexagonal tissue (fixtures.h): chi-, chi+, their ratio and the
 * critical isotherm approach the Landau values of SM III as T -> 0. */
#include "epivae.h"
#include "../ev_test.h"
#include "fixtures.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

/* chi at S0 = S0* + T from 8 equilibria with |gamma| <= gmax (gmax ~ |T|^(3/2)
 * keeps the cubic term of the equation of state, ~ Xi^2/T, a fixed small
 * fraction) */
static ev_fit_chi chi_at(double T, double gmax)
{
    const double q6 = ev_theory_q6(), S0 = ev_theory_S0_star(q6, 0) + T;
    double g[8], xi[8];
    for (int i = 0; i < 8; i++) {
        g[i] = gmax * (i < 4 ? -(4 - i) : (i - 3)) / 4.0;
        xi[i] = fx_hex_equilibrium(S0, g[i], 0.3, 2.5);
    }
    ev_fit_chi r;
    int st = ev_fit_susceptibility(8, g, xi, T, &r);
    CHECK(st == EV_OK, "susceptibility at T=%g: %s", T, ev_error_message());
    return r;
}

int main(void)
{
    gsl_set_error_handler_off();
    /* exact power law */
    double T[30], y[30], sy[30];
    for (int i = 0; i < 30; i++) {
        T[i] = 0.001 * pow(1.25, i);
        y[i] = ev_theory_xi_amplitude() * sqrt(T[i]);
    }
    ev_fit_result r;
    CHECK(ev_fit_power_law(30, T, y, NULL, &r) == EV_OK, "fit: %s", ev_error_message());
    CHECK_CLOSE(r.b, 0.5, 1e-12, "exact exponent");
    CHECK_CLOSE(r.a, ev_theory_xi_amplitude(), 1e-12, "exact amplitude");
    CHECK(r.b_err < 1e-10, "exact data give ~zero error (%g)", r.b_err);

    /* noisy power law y = 2 T^0.75 (1 + 0.02 eps): beta within 3 sigma,
     * and the error bar is of the expected size */
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    int inside = 0, trials = 200;
    double mean_err = 0;
    for (int t = 0; t < trials; t++) {
        for (int i = 0; i < 30; i++) {
            y[i] = 2 * pow(T[i], 0.75) * (1 + 0.02 * gsl_ran_gaussian(rng, 1.0));
            sy[i] = 0.02 * 2 * pow(T[i], 0.75);
        }
        ev_fit_result a, b;
        CHECK(ev_fit_power_law(30, T, y, NULL, &a) == EV_OK, "noisy fit");
        CHECK(ev_fit_power_law(30, T, y, sy, &b) == EV_OK, "weighted fit");
        if (fabs(a.b - 0.75) < a.b_err) inside++;
        CHECK(fabs(b.b - 0.75) < 5 * b.b_err, "weighted beta %g +- %g", b.b, b.b_err);
        mean_err += a.b_err / trials;
    }
    /* one-sigma coverage of a correct error bar is 68% */
    CHECK(inside > 0.55 * trials && inside < 0.80 * trials, "1-sigma coverage %d/%d", inside, trials);
    fprintf(stderr, "noisy power law: 1-sigma coverage %d/%d, mean beta error %.4f\n", inside, trials, mean_err);
    gsl_rng_free(rng);
    double bad[2] = {1, -1};
    CHECK(ev_fit_power_law(2, bad, bad, NULL, &r) == EV_EINVAL, "non-positive data refused");

    /* power law with the leading correction: exact data y = 0.8 x^0.7 (1 + 0.4 x),
     * x = 0.001 ... 0.128, recovered; the local exponents of the same data tend
     * to 0.7 as x -> 0 (beta_i = beta + b xm_i + O(x^2)); a pure power law
     * gives beta_i = beta */
    {
        double x[8], yc[8], syc[8], xm[7], bl[7], be[7];
        for (int i = 0; i < 8; i++) {
            x[i] = 0.001 * pow(2.0, i);
            yc[i] = 0.8 * pow(x[i], 0.7) * (1 + 0.4 * x[i]);
            syc[i] = 1e-6 * yc[i];
        }
        ev_fit_corrected c;
        CHECK(ev_fit_power_law_corrected(8, x, yc, NULL, &c) == EV_OK, "corrected fit: %s", ev_error_message());
        CHECK_CLOSE(c.a, 0.8, 1e-9, "corrected amplitude");
        CHECK_CLOSE(c.beta, 0.7, 1e-9, "corrected exponent");
        CHECK_CLOSE(c.b, 0.4, 1e-7, "correction b");
        CHECK(ev_fit_power_law_corrected(8, x, yc, syc, &c) == EV_OK && fabs(c.beta - 0.7) < 1e-9 &&
                  c.beta_err > 0 && c.beta_err < 1e-5,
              "weighted corrected fit: beta %g +- %g", c.beta, c.beta_err);
        ev_fit_result plain;
        ev_fit_power_law(8, x, yc, NULL, &plain);
        CHECK(fabs(plain.b - 0.7) > 0.005, "the plain fit carries the correction (%g)", plain.b);
        CHECK(ev_fit_power_law_corrected(2, x, yc, NULL, &c) == EV_EINVAL, "corrected fit needs 3 points");
        ev_fit_local l;
        CHECK(ev_fit_local_exponent(8, x, yc, syc, xm, bl, be, &l) == EV_OK, "local: %s", ev_error_message());
        CHECK(bl[6] > bl[0] && bl[0] > 0.7, "local exponents grow with x: %g .. %g", bl[0], bl[6]);
        CHECK_CLOSE(xm[0], 0.001 / log(2.0), 1e-15, "logarithmic mean of 0.001, 0.002");
        CHECK(fabs(l.beta0 - 0.7) < 5e-4 && fabs(l.beta0 - 0.7) < fabs(bl[0] - 0.7) / 4, "beta0 = %.6f", l.beta0);
        CHECK(fabs(l.slope - 0.4) < 0.05, "slope %g ~ b", l.slope);
        CHECK(fabs(l.a0 / 0.8 - 1) < 1e-3, "a0 = %g", l.a0);
        for (int i = 0; i < 8; i++) yc[i] = 0.8 * pow(x[i], 0.7);
        CHECK(ev_fit_local_exponent(8, x, yc, NULL, xm, bl, be, &l) == EV_OK, "local, pure power law");
        CHECK_CLOSE(bl[3], 0.7, 1e-12, "pure power law: local exponent = beta");
        CHECK_CLOSE(l.beta0, 0.7, 1e-12, "pure power law: beta0");
        double xs[3] = {0.01, 0.01, 0.02};
        CHECK(ev_fit_local_exponent(3, xs, yc, NULL, xm, bl, be, &l) == EV_EINVAL, "equal x refused");
    }

    /* polynomial */
    double x[6], z[6], c[3], e[3];
    for (int i = 0; i < 6; i++) {
        x[i] = i - 2.5;
        z[i] = 1.5 - 0.25 * x[i] + 0.125 * x[i] * x[i];
    }
    CHECK(ev_fit_poly(6, x, z, 2, c, e, NULL) == EV_OK, "poly");
    CHECK_CLOSE(c[0], 1.5, 1e-12, "c0");
    CHECK_CLOSE(c[1], -0.25, 1e-12, "c1");
    CHECK_CLOSE(c[2], 0.125, 1e-12, "c2");

    /* Mean field on the exact hexagonal free-box equilibria. For T < 0 the
     * minimum of F stays at xi* and chi- = -a1/(2 a2) holds at every T; the
     * fit window's cubic term (a fixed fraction, see chi_at) leaves ~3e-4.
     * For T > 0 the two branches differ at O(T^(1/2)) (the cubic a3); their
     * mean approaches chi+ and the ratio approaches 2 as T -> 0. */
    double err_prev = 0;
    for (int j = 0; j < 3; j++) {
        double Tm = -0.04 / pow(4.0, j);
        ev_fit_chi m = chi_at(Tm, 0.1 * pow(fabs(Tm), 1.5));
        double th = ev_theory_chi(Tm), rel = fabs(m.chi / th - 1);
        fprintf(stderr, "chi-(T=%g) = %.6g (theory %.6g, rel. dev %.3g)\n", Tm, m.chi, th, rel);
        CHECK(rel < 1e-3, "chi- within 1e-3 of theory at T = %g", Tm);
        err_prev = fmax(err_prev, rel);
    }
    double ratio_prev = INFINITY;
    for (int j = 0; j < 3; j++) {
        double Tp = 0.04 / pow(4.0, j);
        ev_fit_chi m = chi_at(-Tp, 0.1 * pow(Tp, 1.5)), p = chi_at(Tp, 0.1 * pow(Tp, 1.5));
        double ratio = m.amplitude / p.amplitude;
        fprintf(stderr, "T=%g: chi+ = %.6g (theory %.6g; branches %.6g, %.6g), chi-/chi+ = %.5f\n", Tp, p.chi,
                ev_theory_chi(Tp), p.chi_pos, p.chi_neg, ratio);
        CHECK(fabs(ratio - 2) < ratio_prev, "chi-/chi+ approaches 2 as T -> 0");
        ratio_prev = fabs(ratio - 2);
    }
    CHECK(ratio_prev < 0.1, "chi-/chi+ within 0.1 of 2 at T = 0.0025 (%g)", ratio_prev);

    /* critical isotherm at T = 0 */
    {
        const double q6 = ev_theory_q6(), S0 = ev_theory_S0_star(q6, 0), xs = ev_theory_xi_star(q6);
        double g[10], Xi[10];
        for (int i = 0; i < 10; i++) {
            g[i] = 1e-5 * (i < 5 ? -(5 - i) : (i - 4));
            Xi[i] = fx_hex_equilibrium(S0, g[i], 0.3, 2.5) - xs;
        }
        ev_fit_isotherm iso;
        CHECK(ev_fit_critical_isotherm(10, g, Xi, &iso) == EV_OK, "isotherm: %s", ev_error_message());
        double th = ev_theory_isotherm_coefficient();
        fprintf(stderr, "critical isotherm: c = %.5g +- %.2g (theory %.5g), delta = %.4f +- %.2g\n", iso.c, iso.c_err,
                th, iso.delta, iso.delta_err);
        CHECK(fabs(iso.c / th - 1) < 0.1, "isotherm coefficient %g vs %g", iso.c, th);
        CHECK(fabs(iso.delta - 3) < 0.1, "isotherm exponent %g", iso.delta);
    }
    return ev_test_finish("test_fit");
}
