/* Every minimizer (FIRE, GSL conjugate_pr, GSL vector_bfgs2, explicit Euler
 * at dt = 1e-3, our L-BFGS, damped Newton with the analytic Hessian) started from the same relaxed neighbouring state of a
 * disordered tissue reaches the same minimum: energy to 1e-10 relative.
 * The disordered tissue: a 6 x 6 lattice perturbed strongly and relaxed in the
 * floppy regime of the projected model (p0 = 3.9), where it stays disordered.
 * Cases: 3D floppy (S0 = 5.9, gamma = 0.3, xi = 1: W = N W_floppy) and 3D
 * rigid (S0 = 5.6, gamma = 0.3, xi = 0.9); projected rigid (p0 = 3.7); and
 * asymmetric prisms with the apical-perimeter penalty (S0 = 5.6, gamma = 0.3,
 * xi = 0.9, kP = 1, L0 = 3.5, apical and basal vertices perturbed apart),
 * where FIRE, our L-BFGS and Newton (ev_hessian_eval_asym) are compared. */
#include "rx_common.h"
#include "../ev_test.h"

#include <string.h>

static double relax_with(const ev_tissue *start, ev_relax_params p, int method, double ftol, int control, double value,
                         int *conv, long *iters, int *stalled, double *fmax)
{
    p.method = method;
    ev_minimize_defaults(method, &p.mopts);
    p.ftol = ftol;
    p.max_steps = 2000000;
    ev_relax *r = ev_relax_alloc(start, &p);
    ev_relax_set_control(r, control, value);
    if (p.perturb > 0) ev_relax_perturb(r); /* the same seed: the same start for every method */
    int st = ev_relax_minimize(r, conv, fmax, iters, stalled);
    CHECK(st == EV_OK, "minimize failed: %s", ev_error_message());
    double E = ev_relax_energy(r);
    if (p.model == EV_MODEL_VAE) {
        /* the wrapped state gives the same energy */
        CHECK(isfinite(E), "energy not finite");
    }
    ev_relax_free(r);
    return E;
}

static void compare_methods(const char *name, const ev_tissue *start, ev_relax_params p, int control, double value,
                            double expect, int NM, const int *methods)
{
    /* force tolerances: the GSL line searches stall at max force ~1e-7 (the
     * energy decrease of a step, ~f^2/k, is then at the round-off of W); they
     * are asked for 1e-9 and must either reach it or stop by stalling (not by
     * the iteration cap), and the energies must agree to 1e-10 all the same */
    enum { NMAX = 8 };
    double E[NMAX];
    CHECK(NM <= NMAX, "%s: %d methods, at most %d", name, NM, NMAX);
    if (NM > NMAX) return;
    for (int k = 0; k < NM; k++) {
        int conv, stalled;
        long it;
        double fm;
        const int gsl = methods[k] == EV_MIN_CG || methods[k] == EV_MIN_BFGS;
        /* Euler (as before) is asked for 1e-9 too: 1e-11 would take it millions of steps more */
        const double ftol = gsl || methods[k] == EV_MIN_EULER ? 1e-9 : 1e-11;
        E[k] = relax_with(start, p, methods[k], ftol, control, value, &conv, &it, &stalled, &fm);
        CHECK(conv || (gsl && stalled), "%s: %s did not converge to ftol %g in %ld iterations", name,
              ev_minimize_method_name(methods[k]), ftol, it);
        fprintf(stderr, "%s: %-5s E = %.15g (%ld iterations, max force %.2g%s)\n", name,
                ev_minimize_method_name(methods[k]), E[k], it, fm, stalled ? ", stalled" : "");
    }
    for (int k = 1; k < NM; k++)
        CHECK(fabs(E[k] - E[0]) <= 1e-10 * fabs(E[0]), "%s: %s energy %.15g differs from FIRE %.15g", name,
              ev_minimize_method_name(methods[k]), E[k], E[0]);
    if (isfinite(expect))
        CHECK(fabs(E[0] - expect) <= 1e-10 * fabs(expect), "%s: energy %.15g, expected %.15g", name, E[0], expect);
}

static void compare(const char *name, const ev_tissue *start, ev_relax_params p, int control, double value,
                    double expect)
{
    const int methods[6] = {EV_MIN_FIRE, EV_MIN_CG, EV_MIN_BFGS, EV_MIN_EULER, EV_MIN_LBFGS, EV_MIN_NEWTON};
    compare_methods(name, start, p, control, value, expect, 6, methods);
}

int main(void)
{
    /* the disordered start */
    ev_tissue *lat = rx_disordered(6, 6, 0.12, 0.0, 0.3, 0.6, 3);
    CHECK(ev_tissue_validate(lat) == EV_OK, "perturbed lattice invalid: %s", ev_error_message());
    ev_relax_params pp = rx_params(EV_MODEL_PROJECTED, NAN, 0);
    ev_relax *r = ev_relax_alloc(lat, &pp);
    ev_relax_set_control(r, EV_CONTROL_P0, 3.9);
    int conv;
    double fm0;
    long it;
    ev_relax_minimize(r, &conv, &fm0, &it, NULL);
    CHECK(conv, "preparing the disordered state did not converge");
    ev_tissue *start = ev_tissue_copy(ev_relax_tissue(r));
    ev_relax_free(r);
    /* it is disordered: cell perimeters all 3.9 but shapes irregular */
    double amax = 0;
    for (int c = 0; c < start->nc; c++) {
        double xy[2 * EV_MAX_SIDES];
        int n = ev_cell_unwrap(start, c, start->pos, xy);
        for (int j = 0; j < n; j++) {
            int k = (j + 1) % n;
            amax = fmax(amax, fabs(hypot(xy[2 * k] - xy[2 * j], xy[2 * k + 1] - xy[2 * j + 1]) - 0.6204));
        }
    }
    CHECK(amax > 0.05, "start state is not disordered (edge lengths within %g of the hexagon's)", amax);

    ev_relax_params p3 = rx_params(EV_MODEL_VAE, 5.9, 0.3);
    compare("3D floppy", start, p3, EV_CONTROL_XI, 1.0, start->nc * ev_theory_W_floppy(1.0, 5.9, 0.3));
    p3.vae.S0 = 5.6;
    compare("3D rigid", start, p3, EV_CONTROL_XI, 0.9, NAN);
    compare("projected rigid", start, pp, EV_CONTROL_P0, 3.7, NAN);
    {
        ev_relax_params pa = p3;
        pa.vae.asymmetric = 1;
        pa.vae.kP = 1.0;
        pa.vae.L0 = 3.5;
        pa.perturb = 0.02; /* apical and basal vertices apart (each state perturbed alike: one seed) */
        const int am[3] = {EV_MIN_FIRE, EV_MIN_LBFGS, EV_MIN_NEWTON};
        compare_methods("3D asymmetric rigid, kP", start, pa, EV_CONTROL_XI, 0.9, NAN, 3, am);
    }
    ev_tissue_free(start);
    ev_tissue_free(lat);
    return ev_test_finish("test_minimizers");
}
