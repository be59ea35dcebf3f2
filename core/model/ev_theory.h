/* ev_theory — the closed-form results of the paper (main text Eq. 2-7, SM III).
 * Implemented once; tests compare the numerics against these.
 *
 * Symbols: xi = 3D aspect ratio sqrt(A)/h (= A^(3/2) at V = 1), A = xi^(2/3) the
 * in-plane cell area, S0 preferred surface area, gamma lateral adhesion
 * tension, q the compatibility threshold q* (q6 for hexagons), T = S0 - S0*. */
#ifndef EV_THEORY_H
#define EV_THEORY_H

/* q6 = 2^(3/2) 3^(1/4): perimeter of the unit-area regular hexagon. */
double ev_theory_q6(void);

/* q_n = (4 n tan(pi/n))^(1/2): perimeter of the unit-area regular n-gon, the
 * least perimeter of any unit-area n-gon (q4 = 4, q5 = 3.8119, q6 above); NAN
 * for n < 3. A cell can match p0 only where p0 >= q_n. */
double ev_theory_qn(int n);

/* In-plane area A = xi^(2/3) of a unit-volume prism of aspect ratio xi. */
double ev_theory_area(double xi);

/* Preferred renormalized perimeter p0 = A^(1/2)(S0 - 2A + gamma/4) (Eq. 5). */
double ev_theory_p0(double xi, double S0, double gamma);
/* Energy offset w0 = gamma A (16A - 8 S0 - gamma)/16 (Eq. 4). */
double ev_theory_w0(double xi, double S0, double gamma);

/* 3D energy of one unit-volume prism of in-plane area A and perimeter P:
 * W_k = A^-2 [P - A(S0 - 2A)]^2 - gamma P/(2A)  (= ((p-p0)^2 + w0)/A). */
double ev_theory_cell_energy(double P, double A, double S0, double gamma);

/* Energy per cell of the all-regular-hexagon tissue, F(xi) (SM III):
 * (q6/xi^(1/3) + 2 xi^(2/3) - S0)^2 - sqrt(2) 3^(1/4) gamma / xi^(1/3). */
double ev_theory_F(double xi, double S0, double gamma);
/* Energy per cell of a floppy (compatible) state, W_floppy = w0/A. */
double ev_theory_W_floppy(double xi, double S0, double gamma);

/* Phase boundary S0(xi) = (q + 2 xi)/xi^(1/3) - gamma/4 (Eq. 7). */
double ev_theory_boundary_S0(double xi, double q, double gamma);
/* Critical point: xi* = q/4, S0* = 3 2^(-1/3) q^(2/3) - gamma/4. */
double ev_theory_xi_star(double q);
double ev_theory_S0_star(double q, double gamma);

/* Compatible window of Eq. 7: the two roots xi- <= xi+ of S0(xi) = S0.
 * Returns 1 and sets both when S0 > S0*(q, gamma), 0 (both NAN) otherwise. */
int ev_theory_window(double S0, double q, double gamma, double *xi_minus, double *xi_plus);

/* Landau expansion of F about xi* for hexagons (a3 corrected, see theory.c), F ~ F0 + a1 X + a2 X^2 + a3 X^3 + a4 X^4
 * with X = xi - xi*, T = S0 - S0*; a[0] = F0, a[1..4]. */
void ev_theory_landau(double T, double gamma, double a[5]);

/* Mean-field constants: |Xi| amplitude 3^(2/3) 2^(-5/6); susceptibilities
 * chi-(T<0) = -3^(1/4)/(4 sqrt2 |T|), chi+(T>0) = -3^(1/4)/(8 sqrt2 T);
 * critical isotherm gamma = -c Xi^3 with c = 2^(25/6) 3^(-19/12). */
double ev_theory_xi_amplitude(void);
double ev_theory_chi(double T);
double ev_theory_isotherm_coefficient(void);

#endif
