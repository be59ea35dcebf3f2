/* Closed-form theory: the paper's quoted numbers, internal consistency of the
 * Landau expansion with F(xi), and the mean-field constants. */
#include "epivae.h"
#include "../ev_test.h"

int main(void)
{
    double q6 = ev_theory_q6();
    CHECK_CLOSE(q6, 3.7224, 1e-4, "q6");
    CHECK_CLOSE(ev_theory_xi_star(q6), pow(2.0, -0.5) * pow(3.0, 0.25), 1e-14, "xi* closed form");
    CHECK_CLOSE(ev_theory_xi_star(q6), 0.9306, 1e-4, "xi* = 0.9306");
    CHECK_CLOSE(ev_theory_S0_star(q6, 0), pow(3.0, 7.0 / 6.0) * pow(2.0, 2.0 / 3.0), 1e-12, "S0* closed form");
    CHECK_CLOSE(ev_theory_S0_star(q6, 0), 5.7191, 1e-4, "S0* = 5.7191");
    /* The boundary touches S0* at xi*, with zero slope. */
    double xs = ev_theory_xi_star(q6), S0s = ev_theory_S0_star(q6, 0.3);
    CHECK_CLOSE(ev_theory_boundary_S0(xs, q6, 0.3), S0s, 1e-12, "boundary at xi*");
    double h = 1e-5;
    CHECK(fabs(ev_theory_boundary_S0(xs + h, q6, 0) - ev_theory_boundary_S0(xs - h, q6, 0)) < 1e-9, "slope at xi*");
    /* Hexagons, gamma = 0, S0 = 5.75: window [0.7445, 1.1570] (relax3d issue); 5.70: none. */
    double lo, hi;
    CHECK(ev_theory_window(5.75, q6, 0, &lo, &hi) == 1, "window exists at 5.75");
    CHECK_CLOSE(lo, 0.7445, 5e-4, "xi-");
    CHECK_CLOSE(hi, 1.1570, 5e-4, "xi+");
    CHECK_CLOSE(ev_theory_boundary_S0(lo, q6, 0), 5.75, 1e-10, "xi- on boundary");
    CHECK_CLOSE(ev_theory_boundary_S0(hi, q6, 0), 5.75, 1e-10, "xi+ on boundary");
    CHECK(ev_theory_window(5.70, q6, 0, &lo, &hi) == 0, "no window at 5.70");
    /* p0 at the window edges equals q6: compatibility p0 = q*. */
    ev_theory_window(5.9, q6, 0.5, &lo, &hi);
    CHECK_CLOSE(ev_theory_p0(lo, 5.9, 0.5), q6, 1e-10, "p0(xi-) = q*");
    CHECK_CLOSE(ev_theory_p0(hi, 5.9, 0.5), q6, 1e-10, "p0(xi+) = q*");
    /* Cell energy: rigid hexagon equals F, compatible cell equals W_floppy. */
    for (double xi = 0.5; xi < 2.0; xi += 0.17) {
        double A = ev_theory_area(xi);
        CHECK_CLOSE(ev_theory_cell_energy(q6 * sqrt(A), A, 5.8, 0.4), ev_theory_F(xi, 5.8, 0.4), 1e-11, "F");
        double p0 = ev_theory_p0(xi, 5.8, 0.4);
        CHECK_CLOSE(ev_theory_cell_energy(p0 * sqrt(A), A, 5.8, 0.4), ev_theory_W_floppy(xi, 5.8, 0.4), 1e-11, "W_floppy");
    }
    /* Landau coefficients are the Taylor coefficients of F about xi*. */
    double T = 0.07, g = 0.03, a[5];
    ev_theory_landau(T, g, a);
    double S0 = T + ev_theory_S0_star(q6, 0);
    CHECK_CLOSE(a[0], ev_theory_F(xs, S0, g), 1e-12, "F0");
    for (double X = -0.02; X <= 0.02; X += 0.005) {
        double series = a[0] + X * (a[1] + X * (a[2] + X * (a[3] + X * a[4])));
        CHECK(fabs(series - ev_theory_F(xs + X, S0, g)) < 50 * pow(fabs(X), 5) + 1e-13, "Taylor at X=%g: %g vs %g", X,
              series, ev_theory_F(xs + X, S0, g));
    }
    /* Exact window edges approach xi* +- amplitude T^(1/2) as T -> 0. */
    double Ts = 1e-6;
    ev_theory_window(ev_theory_S0_star(q6, 0) + Ts, q6, 0, &lo, &hi);
    CHECK_CLOSE((hi - lo) / 2 / sqrt(Ts), ev_theory_xi_amplitude(), 2e-3, "amplitude");
    CHECK_CLOSE(ev_theory_xi_amplitude(), 1.1674, 1e-4, "amplitude value");
    CHECK_CLOSE(ev_theory_chi(-0.1) / ev_theory_chi(0.1), 2.0, 1e-14, "chi ratio");
    CHECK_CLOSE(ev_theory_isotherm_coefficient(), 3.154, 1e-3, "isotherm coefficient");
    return ev_test_finish("test_theory");
}
