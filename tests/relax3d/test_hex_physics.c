/* Closed-form physics on the regular hexagonal lattice (6 x 6 cells):
 *  1. projected p0 sweep 3.5 -> 4.2 with perturbation: <p> = max(p0, q6)
 *     within 1e-8 at every step;
 *  2. 3D, gamma = 0: S0 = 5.75 is compatible exactly for xi in
 *     [0.7445, 1.1570] (crossings located by --refine within 0.01 of Eq. 7);
 *     S0 = 5.70 is never compatible;
 *  3. energy per cell = F(xi) on the rigid branch and W_floppy on the floppy
 *     branch: projected to 1e-9 relative; 3D with an error that shrinks as 1/kV
 *     (kV = 100, 1000), the rigid branch also against its exact finite-kV value;
 *  4. free box at gamma = 0, S0 < S0*: the measured aspect ratio is xi* = q6/4.
 * Every state must be converged. */
#include "rx_common.h"
#include "../ev_test.h"

#include <string.h>

static int all_converged(const ev_sweep *s, const char *what)
{
    int bad = 0;
    for (int i = 0; i < s->n; i++) bad += !s->rows[i].converged;
    CHECK(bad == 0, "%s: %d states not converged", what, bad);
    return bad == 0;
}

static ev_sweep *run(const ev_tissue *t, ev_relax_params p, int control, double a, double b, int n, double refine)
{
    ev_relax *r = ev_relax_alloc(t, &p);
    ev_sweep *s = ev_sweep_alloc(t->nc, t->nv, p.model == EV_MODEL_VAE && p.vae.asymmetric);
    double *v = malloc(n * sizeof *v);
    for (int i = 0; i < n; i++) v[i] = n == 1 ? a : a + (b - a) * i / (n - 1.0);
    int st = ev_relax_sweep(r, control, v, n, refine, s, NULL, NULL);
    CHECK(st == EV_OK, "sweep failed: %s", ev_error_message());
    free(v);
    ev_relax_free(r);
    return s;
}

/* Exact rigid-branch energy per cell of regular hexagons of area A at finite
 * kV: min over h of kV (A h - 1)^2 + (2A + q6 sqrt(A) h - S0)^2 - gamma q6 sqrt(A) h / 2. */
static double rigid_finite_kV(double xi, double S0, double gamma, double kV)
{
    double A = ev_theory_area(xi), P = ev_theory_q6() * sqrt(A);
    /* quadratic a h^2 + b h + c */
    double qa = kV * A * A + P * P, qb = -2 * kV * A + 2 * (2 * A - S0) * P - 0.5 * gamma * P;
    double qc = kV + (2 * A - S0) * (2 * A - S0);
    double h = -qb / (2 * qa);
    return qa * h * h + qb * h + qc;
}

int main(void)
{
    const double q6 = ev_theory_q6();
    ev_tissue *hex = ev_tissue_hex_lattice(6, 6);

    /* 1. projected p0 sweep */
    {
        ev_relax_params p = rx_params(EV_MODEL_PROJECTED, NAN, 0);
        p.perturb = 0.05;
        ev_sweep *s = run(hex, p, EV_CONTROL_P0, 3.5, 4.2, 15, 0);
        all_converged(s, "projected p0 sweep");
        double worst = 0;
        for (int i = 0; i < s->n; i++) worst = fmax(worst, fabs(s->rows[i].mean_p - fmax(s->rows[i].p0, q6)));
        CHECK(worst <= 1e-8, "projected hex: max |<p> - max(p0, q6)| = %.3g", worst);
        fprintf(stderr, "1. projected hex p0 sweep: max |<p> - max(p0,q6)| = %.3g\n", worst);
        ev_sweep_free(s);
    }

    /* 2. compatibility window in 3D */
    {
        double xm, xp;
        ev_theory_window(5.75, q6, 0, &xm, &xp);
        CHECK(fabs(xm - 0.7445) < 5e-4 && fabs(xp - 1.1570) < 5e-4, "theory window [%g, %g]", xm, xp);
        ev_relax_params p = rx_params(EV_MODEL_VAE, 5.75, 0);
        p.perturb = 0.02;
        ev_sweep *s = run(hex, p, EV_CONTROL_XI, 0.6, 1.3, 8, 0.004);
        all_converged(s, "3D S0=5.75");
        /* sweep order, crossings */
        double lo = NAN, hi = NAN;
        for (int i = 0; i + 1 < s->n; i++) {
            CHECK(s->rows[i + 1].control >= s->rows[i].control, "rows not in control order");
            int c0 = ev_relax_compatible(&p, &s->rows[i], hex->nc), c1 = ev_relax_compatible(&p, &s->rows[i + 1], hex->nc);
            if (!c0 && c1) lo = 0.5 * (s->rows[i].control + s->rows[i + 1].control);
            if (c0 && !c1) hi = 0.5 * (s->rows[i].control + s->rows[i + 1].control);
        }
        int nref = 0;
        for (int i = 0; i < s->n; i++) nref += s->rows[i].refined;
        CHECK(nref > 0, "no refinement rows");
        CHECK(fabs(lo - 0.7445) <= 0.01, "3D S0=5.75: lower crossing at xi = %.5f, theory 0.7445", lo);
        CHECK(fabs(hi - 1.1570) <= 0.01, "3D S0=5.75: upper crossing at xi = %.5f, theory 1.1570", hi);
        fprintf(stderr, "2. 3D hex S0=5.75: compatible window [%.4f, %.4f] (theory [%.4f, %.4f]), %d rows (%d refined)\n",
                lo, hi, xm, xp, s->n, nref);
        ev_sweep_free(s);
        p.vae.S0 = 5.70;
        s = run(hex, p, EV_CONTROL_XI, 0.6, 1.3, 8, 0);
        all_converged(s, "3D S0=5.70");
        int ncomp = 0;
        double dmin = INFINITY;
        for (int i = 0; i < s->n; i++) {
            ncomp += ev_relax_compatible(&p, &s->rows[i], hex->nc);
            dmin = fmin(dmin, fabs(s->rows[i].mean_p - s->rows[i].p0));
        }
        CHECK(ncomp == 0, "3D S0=5.70: %d compatible states, expected none", ncomp);
        fprintf(stderr, "2. 3D hex S0=5.70: %d compatible states, min |<p>-p0| = %.3g\n", ncomp, dmin);
        ev_sweep_free(s);
    }

    /* 3. energies: projected */
    const double gammas[2] = {0.0, 0.2};
    for (int g = 0; g < 2; g++) {
        ev_relax_params p = rx_params(EV_MODEL_PROJECTED, 5.75, gammas[g]);
        p.perturb = 0.02;
        ev_sweep *s = run(hex, p, EV_CONTROL_XI, 0.5, 1.6, 12, 0);
        all_converged(s, "projected xi sweep");
        double worst = 0;
        int nr = 0, nf = 0;
        for (int i = 0; i < s->n; i++) {
            const ev_sweep_row *r = &s->rows[i];
            int comp = ev_relax_compatible(&p, r, hex->nc);
            double th = comp ? ev_theory_W_floppy(r->xi, 5.75, gammas[g]) : ev_theory_F(r->xi, 5.75, gammas[g]);
            comp ? nf++ : nr++;
            double e = fabs(r->energy / hex->nc - th) / (fabs(th) + 1e-3);
            worst = fmax(worst, e);
        }
        CHECK(worst <= 1e-9, "projected gamma=%g: energy per cell vs F / W_floppy: worst rel %.3g", gammas[g], worst);
        CHECK(nr > 0 && nf > 0, "projected gamma=%g: %d rigid, %d floppy states", gammas[g], nr, nf);
        fprintf(stderr, "3. projected gamma=%g: W/N vs F|W_floppy worst rel %.3g (%d rigid, %d floppy)\n", gammas[g],
                worst, nr, nf);
        ev_sweep_free(s);
    }
    /* 3. energies: 3D, kV = 100 and 1000 */
    {
        double err_rigid[2] = {0, 0}, worst_exact = 0, worst_floppy = 0;
        const double kVs[2] = {100, 1000};
        for (int k = 0; k < 2; k++) {
            ev_relax_params p = rx_params(EV_MODEL_VAE, 5.75, 0.2);
            p.vae.kV = kVs[k];
            p.perturb = 0.02;
            ev_sweep *s = run(hex, p, EV_CONTROL_XI, 0.5, 1.6, 12, 0);
            all_converged(s, "3D xi sweep");
            for (int i = 0; i < s->n; i++) {
                const ev_sweep_row *r = &s->rows[i];
                double e = r->energy / hex->nc;
                if (ev_relax_compatible(&p, r, hex->nc)) {
                    double th = ev_theory_W_floppy(r->xi, 5.75, 0.2);
                    worst_floppy = fmax(worst_floppy, fabs(e - th) / fabs(th));
                } else {
                    double th = ev_theory_F(r->xi, 5.75, 0.2);
                    err_rigid[k] = fmax(err_rigid[k], fabs(e - th) / fabs(th));
                    double ex = rigid_finite_kV(r->xi, 5.75, 0.2, kVs[k]);
                    worst_exact = fmax(worst_exact, fabs(e - ex) / fabs(ex));
                }
            }
            ev_sweep_free(s);
        }
        double ratio = err_rigid[1] / err_rigid[0];
        CHECK(ratio > 0.08 && ratio < 0.15, "3D rigid branch: error vs F does not shrink as 1/kV: %.3g (kV=100), %.3g "
                                            "(kV=1000), ratio %.3g", err_rigid[0], err_rigid[1], ratio);
        CHECK(worst_exact <= 1e-8, "3D rigid branch vs exact finite-kV energy: worst rel %.3g", worst_exact);
        CHECK(worst_floppy <= 1e-9, "3D floppy branch vs W_floppy: worst rel %.3g", worst_floppy);
        fprintf(stderr, "3. 3D: rigid |W/N - F|/F = %.3g (kV=100), %.3g (kV=1000), ratio %.3f; vs exact finite kV %.3g; "
                        "floppy vs W_floppy %.3g\n", err_rigid[0], err_rigid[1], ratio, worst_exact, worst_floppy);
    }

    /* 4. free box: xi_measured = xi* = q6/4 */
    {
        ev_relax_params p = rx_params(EV_MODEL_VAE, 5.6, 0);
        p.free_box = 1;
        p.perturb = 0.02;
        ev_sweep *s = run(hex, p, EV_CONTROL_XI, 0.7, 0.7, 1, 0);
        all_converged(s, "free box");
        double xm = s->rows[0].xi_measured;
        CHECK(fabs(xm - q6 / 4) <= 1e-8, "free box: xi_measured %.12f, xi* %.12f", xm, q6 / 4);
        fprintf(stderr, "4. free box, S0=5.6, gamma=0: xi_measured = %.12f (xi* = %.12f)\n", xm, q6 / 4);
        ev_sweep_free(s);
    }
    ev_tissue_free(hex);
    return ev_test_finish("test_hex_physics");
}
