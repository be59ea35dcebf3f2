/* ev_meanfield: the window fit recovers a known power law (a, beta not the
 * theory's) from synthetic windows, what qualifies as a window or an
 * equilibrium point, the susceptibility ratio and isotherm on the exact
 * hexagonal free-box equilibria (fixtures.h), and the refusals. */
#include "epivae.h"
#include "../ev_test.h"
#include "fixtures.h"

static double get(const ev_atable_section *s, const char *key)
{
    double v = NAN;
    if (!ev_atable_get_num(s, key, &v)) return NAN;
    return v;
}

int main(void)
{
    gsl_set_error_handler_off();
    const double q6 = ev_theory_q6(), xs = ev_theory_xi_star(q6), S0s = ev_theory_S0_star(q6, 0);

    /* synthetic windows xi+- = xi* +- a T^beta + c T (the O(T) shift of both
     * edges cancels in the half width) with a = 0.9, beta = 0.6 */
    {
        ev_meanfield *m = ev_meanfield_alloc(q6);
        CHECK(m != NULL, "alloc: %s", ev_error_message());
        const double a = 0.9, beta = 0.6, c = 0.3;
        for (int i = 0; i < 8; i++) {
            double T = 0.002 * pow(2.0, i), X = a * pow(T, beta);
            CHECK(ev_meanfield_add_window(m, S0s + T, xs - X + c * T, 1e-6, xs + X + c * T, 1e-6) == EV_OK,
                  "add window %d", i);
        }
        ev_atable_section *s = ev_atable_alloc("mean_field");
        int any = 0;
        CHECK(ev_meanfield_write(m, s, &any) == EV_OK && any, "write: %s", ev_error_message());
        CHECK_CLOSE(get(s, "Xi_half_a"), a, 1e-9, "half-width amplitude");
        CHECK_CLOSE(get(s, "Xi_half_beta"), beta, 1e-9, "half-width exponent");
        CHECK(get(s, "window_n") == 8 && get(s, "window_weighted") == 1, "8 weighted windows");
        /* the branches carry the shift: their exponents differ from beta */
        CHECK(fabs(get(s, "Xi_minus_beta") - beta) > 0.01 && fabs(get(s, "Xi_plus_beta") - beta) > 0.01,
              "branch exponents %g, %g carry the O(T) shift", get(s, "Xi_minus_beta"), get(s, "Xi_plus_beta"));
        CHECK_CLOSE(get(s, "xi_star"), xs, 1e-15, "xi*");
        CHECK_CLOSE(get(s, "S0_star"), S0s, 1e-15, "S0*");
        CHECK(isnan(get(s, "chi_ratio")), "no equilibria, no chi");
        ev_atable_free(s);
        ev_meanfield_free(m);
    }

    /* the exact windows of Eq. 7 (hexagons, T = 0.001 ... 0.1, the paper's
     * range): the plain fit is off by the finite-T correction, the fit with
     * the correction to scaling and the local exponents' limit land on the
     * theory, beta = 1/2 and a = 3^(2/3) 2^(-5/6) */
    {
        const double Ts[] = {0.1, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05}; /* any order */
        ev_meanfield *m = ev_meanfield_alloc(q6);
        for (int i = 0; i < 7; i++) {
            double lo, hi;
            CHECK(ev_theory_window(S0s + Ts[i], q6, 0, &lo, &hi) == 1, "window at T = %g", Ts[i]);
            ev_meanfield_add_window(m, S0s + Ts[i], lo, 1e-6, hi, 1e-6);
        }
        ev_atable_section *s = ev_atable_alloc("mean_field");
        int any = 0;
        CHECK(ev_meanfield_write(m, s, &any) == EV_OK && any, "write: %s", ev_error_message());
        const double a = ev_theory_xi_amplitude();
        fprintf(stderr, "Eq. 7 windows, T = 0.001..0.1: plain beta %.5f a %.5f; corrected beta %.6f a %.6f b %.4f; "
                "local beta0 %.6f a0 %.6f (theory a %.6f)\n", get(s, "Xi_half_beta"), get(s, "Xi_half_a"),
                get(s, "Xi_half_corr_beta"), get(s, "Xi_half_corr_a"), get(s, "Xi_half_corr_b"),
                get(s, "Xi_half_local_beta0"), get(s, "Xi_half_local_a0"), a);
        CHECK(fabs(get(s, "Xi_half_a") / a - 1) > 0.01, "the plain fit's a is off by > 1%%");
        CHECK(fabs(get(s, "Xi_half_corr_beta") / 0.5 - 1) < 1e-4, "corrected beta");
        CHECK(fabs(get(s, "Xi_half_corr_a") / a - 1) < 1e-4, "corrected a");
        CHECK(fabs(get(s, "Xi_half_local_beta0") / 0.5 - 1) < 1e-3, "local beta0");
        CHECK(fabs(get(s, "Xi_half_local_a0") / a - 1) < 1e-3, "local a0");
        CHECK_CLOSE(get(s, "window_T_min"), 0.001, 1e-12, "T range from");
        CHECK_CLOSE(get(s, "window_T_max"), 0.1, 1e-12, "T range to");
        ev_atable_free(s);
        ev_meanfield_free(m);
    }

    /* what qualifies from analysed sweeps */
    {
        ev_meanfield *m = ev_meanfield_alloc(q6);
        ev_sweep_analysis_data d;
        ev_sweep_analysis_result r;
        memset(&d, 0, sizeof d);
        memset(&r, 0, sizeof r);
        double ctl[3] = {-0.01, 0.0, 0.01}, xi[3] = {0.9, 0.93, 0.96};
        int conv[3] = {1, 0, 1};
        d.n = 3;
        d.control = ctl;
        d.xi = xi;
        d.converged = conv;
        strcpy(d.control_name, "xi");
        d.S0 = S0s + 0.01;
        d.gamma = 0;
        d.free_box = 0;
        r.xi_minus_est = xs - 0.1;
        r.xi_plus_est = xs + 0.1;
        r.xi_minus_err = r.xi_plus_err = 1e-5;
        CHECK(ev_meanfield_add(m, &d, &r) == EV_OK && ev_meanfield_n_windows(m) == 1, "xi sweep at gamma 0");
        d.gamma = 0.01;
        ev_meanfield_add(m, &d, &r);
        d.gamma = NAN;
        d.free_box = 1;
        ev_meanfield_add(m, &d, &r); /* free box with no gamma: neither */
        d.free_box = 0;
        d.S0 = S0s - 0.01;
        ev_meanfield_add(m, &d, &r);
        d.S0 = S0s + 0.02;
        r.xi_plus_est = NAN;
        ev_meanfield_add(m, &d, &r);
        CHECK(ev_meanfield_n_windows(m) == 1 && ev_meanfield_n_equilibria(m) == 0,
              "gamma != 0, free box, S0 < S0*, an open window: no window (%zu, %zu)", ev_meanfield_n_windows(m),
              ev_meanfield_n_equilibria(m));
        strcpy(d.control_name, "gamma");
        CHECK(ev_meanfield_add(m, &d, &r) == EV_OK && ev_meanfield_n_equilibria(m) == 2,
              "a gamma sweep: its 2 converged rows (%zu)", ev_meanfield_n_equilibria(m));
        strcpy(d.control_name, "xi");
        d.free_box = 1;
        d.gamma = 0.003;
        CHECK(ev_meanfield_add(m, &d, &r) == EV_OK && ev_meanfield_n_equilibria(m) == 3,
              "a free-box sweep: its last converged row");
        d.S0 = NAN;
        ev_meanfield_add(m, &d, &r);
        CHECK(ev_meanfield_n_equilibria(m) == 3, "no S0: nothing");
        CHECK(ev_meanfield_add_window(m, S0s - 0.1, 0.8, 0, 1.0, 0) == EV_EINVAL, "window below S0* refused");
        CHECK(ev_meanfield_add_equilibrium(m, S0s, NAN, 0.9) == EV_EINVAL, "non-finite gamma refused");
        ev_meanfield_free(m);
        CHECK(ev_meanfield_alloc(0.0) == NULL, "q = 0 refused");
    }

    /* susceptibility and isotherm from the exact free-box equilibria: the
     * same checks as test_fit, through the accumulator */
    {
        ev_meanfield *m = ev_meanfield_alloc(q6);
        const double Ts[] = {-0.01, 0.01, 0.0};
        for (int j = 0; j < 3; j++) {
            double gmax = Ts[j] == 0 ? 1e-5 * 4 : 0.1 * pow(fabs(Ts[j]), 1.5);
            for (int i = 0; i < 8; i++) {
                double g = gmax * (i < 4 ? -(4 - i) : (i - 3)) / 4.0;
                double xi = fx_hex_equilibrium(S0s + Ts[j], g, 0.3, 2.5);
                CHECK(ev_meanfield_add_equilibrium(m, S0s + Ts[j], g, xi) == EV_OK, "add equilibrium");
            }
        }
        ev_atable_section *s = ev_atable_alloc("mean_field");
        int any = 0;
        CHECK(ev_meanfield_write(m, s, &any) == EV_OK && any, "write: %s", ev_error_message());
        fprintf(stderr, "chi ratio %.5f, isotherm c %.4f (theory %.4f), delta %.4f\n", get(s, "chi_ratio"),
                get(s, "isotherm_c"), ev_theory_isotherm_coefficient(), get(s, "isotherm_delta"));
        CHECK(fabs(get(s, "chi_ratio") - 2) < 0.01, "chi-/chi+ = %g", get(s, "chi_ratio"));
        CHECK(fabs(get(s, "isotherm_c") / ev_theory_isotherm_coefficient() - 1) < 0.1, "isotherm c");
        CHECK(fabs(get(s, "isotherm_delta") - 3) < 0.1, "isotherm delta");
        CHECK(isnan(get(s, "window_n")), "no windows, no window fit");
        ev_atable_free(s);
        ev_meanfield_free(m);
    }
    return ev_test_finish("test_meanfield");
}
