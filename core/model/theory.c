/* ev_theory — see ev_theory.h. */
#include "ev_theory.h"

#include <gsl/gsl_poly.h>
#include <math.h>

double ev_theory_q6(void) { return pow(2.0, 1.5) * pow(3.0, 0.25); }

double ev_theory_qn(int n) { return n < 3 ? NAN : sqrt(4.0 * n * tan(acos(-1.0) / n)); }

double ev_theory_area(double xi) { return pow(xi, 2.0 / 3.0); }

double ev_theory_p0(double xi, double S0, double gamma)
{
    double A = ev_theory_area(xi);
    return sqrt(A) * (S0 - 2.0 * A + 0.25 * gamma);
}

double ev_theory_w0(double xi, double S0, double gamma)
{
    double A = ev_theory_area(xi);
    return gamma * A * (16.0 * A - 8.0 * S0 - gamma) / 16.0;
}

double ev_theory_cell_energy(double P, double A, double S0, double gamma)
{
    double d = P - A * (S0 - 2.0 * A);
    return d * d / (A * A) - gamma * P / (2.0 * A);
}

double ev_theory_F(double xi, double S0, double gamma)
{
    double c = cbrt(xi);
    double s = ev_theory_q6() / c + 2.0 * c * c - S0;
    return s * s - sqrt(2.0) * pow(3.0, 0.25) * gamma / c;
}

double ev_theory_W_floppy(double xi, double S0, double gamma)
{
    return ev_theory_w0(xi, S0, gamma) / ev_theory_area(xi);
}

double ev_theory_boundary_S0(double xi, double q, double gamma)
{
    return (q + 2.0 * xi) / cbrt(xi) - 0.25 * gamma;
}

double ev_theory_xi_star(double q) { return 0.25 * q; }

double ev_theory_S0_star(double q, double gamma)
{
    return 3.0 * pow(2.0, -1.0 / 3.0) * pow(q, 2.0 / 3.0) - 0.25 * gamma;
}

int ev_theory_window(double S0, double q, double gamma, double *xi_minus, double *xi_plus)
{
    *xi_minus = *xi_plus = NAN;
    if (!(S0 > ev_theory_S0_star(q, gamma))) return 0;
    /* With u = xi^(1/3): 2u^3 - s u + q = 0, s = S0 + gamma/4. */
    double s = S0 + 0.25 * gamma, u[3];
    int n = gsl_poly_solve_cubic(0.0, -0.5 * s, 0.5 * q, &u[0], &u[1], &u[2]);
    double lo = NAN, hi = NAN;
    for (int i = 0; i < n; i++) {
        if (!(u[i] > 0)) continue;
        if (isnan(lo) || u[i] < lo) lo = u[i];
        if (isnan(hi) || u[i] > hi) hi = u[i];
    }
    if (isnan(lo) || lo == hi) return 0;
    *xi_minus = lo * lo * lo;
    *xi_plus = hi * hi * hi;
    return 1;
}

void ev_theory_landau(double T, double g, double a[5])
{
    const double c23 = pow(2.0, 2.0 / 3.0), c16 = pow(2.0, 1.0 / 6.0), t16 = pow(3.0, 1.0 / 6.0);
    a[0] = T * T - c23 * t16 * g; /* (S0* - S0)^2 - 2^(2/3) 3^(1/6) gamma */
    a[1] = 2.0 * c16 / (3.0 * pow(3.0, 1.0 / 12.0)) * g;
    a[2] = -4.0 * c23 / (9.0 * cbrt(3.0)) * (3.0 * T + g);
    /* SM III prints 3^(7/3) here; the Taylor coefficient of F (and the SM's own
     * equation of state, whose Xi^2 term is 3 a3) has 3^(7/12). */
    a[3] = 8.0 * c16 / (81.0 * pow(3.0, 7.0 / 12.0)) * (24.0 * T + 7.0 * g);
    a[4] = -4.0 / 729.0 * (-54.0 * cbrt(6.0) + 126.0 * c23 * t16 * T + 35.0 * c23 * t16 * g);
}

double ev_theory_xi_amplitude(void) { return pow(3.0, 2.0 / 3.0) * pow(2.0, -5.0 / 6.0); }

double ev_theory_chi(double T)
{
    double c = pow(3.0, 0.25) / sqrt(2.0);
    return T < 0 ? -c / (4.0 * fabs(T)) : -c / (8.0 * T);
}

double ev_theory_isotherm_coefficient(void) { return pow(2.0, 25.0 / 6.0) * pow(3.0, -19.0 / 12.0); }
