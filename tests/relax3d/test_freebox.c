/* Newton in the free box (isotropic box scale as an unknown,
 * ev_hessian_eval_box) reaches FIRE's states.
 *
 * An 8 x 8 hexagonal lattice perturbed by 0.05, xi = 0.93 at the start,
 * free box, kV = 100, ftol 1e-10, perturbation 1e-3 before every state (the
 * same seed: the same starts for both methods):
 *  1. a gamma sweep -0.2 .. 0.2 (9 states) at S0 = 5.85 (Fig. 3c's options);
 *  2. a gamma sweep -0.001 .. 0.001 (4 states) at S0 = S0*(q6) + 0.01, kV = 1e4
 *     (a susceptibility sweep);
 *  3. one state at S0 = 5.6, gamma = 0.1 with kh = 0.5, h0 = 1.2, kP = 0.4, L0 = 3.6.
 * Every state converges with both methods; energies agree to 1e-10 relative,
 * absolute below |W| = 1 (|W_newton - W_fire| <= 1e-10 max(1, |W_fire|)), box
 * sides to 1e-9 relative, except at gamma = 0 in the floppy regime, where
 * W = 0 on a manifold of states and of boxes (the box is not unique).
 * Newton with --free-box --asymmetric is refused. */
#include "rx_common.h"
#include "../ev_test.h"

#include <string.h>

static ev_sweep *sweep_with(const ev_tissue *t, ev_relax_params p, int method, const double *v, int n)
{
    p.method = method;
    ev_minimize_defaults(method, &p.mopts);
    if (method == EV_MIN_NEWTON) p.max_steps = 2000;
    ev_relax *r = ev_relax_alloc(t, &p);
    CHECK(r != NULL, "alloc (%s): %s", ev_minimize_method_name(method), ev_error_message());
    if (!r) return NULL;
    ev_sweep *s = ev_sweep_alloc(t->nc, t->nv, 0);
    int st = ev_relax_sweep(r, EV_CONTROL_GAMMA, v, n, 0.0, s, NULL, NULL);
    CHECK(st == EV_OK, "sweep (%s): %s", ev_minimize_method_name(method), ev_error_message());
    ev_relax_free(r);
    return s;
}

static void compare(const char *name, const ev_tissue *t, ev_relax_params p, double g0, double g1, int n)
{
    double v[16];
    for (int i = 0; i < n; i++) v[i] = n == 1 ? g0 : g0 + (g1 - g0) * i / (n - 1.0);
    ev_sweep *sf = sweep_with(t, p, EV_MIN_FIRE, v, n), *sn = sweep_with(t, p, EV_MIN_NEWTON, v, n);
    if (!sf || !sn) goto done;
    CHECK(sf->n == n && sn->n == n, "%s: %d and %d rows, expected %d", name, sf->n, sn->n, n);
    double dW = 0, dbox = 0;
    long itf = 0, itn = 0;
    for (int i = 0; i < n && i < sf->n && i < sn->n; i++) {
        const ev_sweep_row *a = &sf->rows[i], *b = &sn->rows[i];
        CHECK(a->converged && b->converged, "%s: gamma %g: converged fire %d newton %d (max force %.2g, %.2g)", name,
              v[i], a->converged, b->converged, a->max_force, b->max_force);
        double e = fabs(b->energy - a->energy) / fmax(1.0, fabs(a->energy));
        CHECK(e <= 1e-10, "%s: gamma %g: W fire %.15g newton %.15g (diff %.2g)", name, v[i], a->energy, b->energy, e);
        dW = fmax(dW, e);
        fprintf(stderr, "%s: gamma %g: W %.15g (fire) %.15g (newton), xi %.10f %.10f\n", name, v[i], a->energy,
                b->energy, a->xi, b->xi);
        if (v[i] == 0.0 && fabs(a->energy) < 1e-10) continue; /* the floppy manifold W = 0: no unique box */
        double d = fmax(fabs(b->box[0] / a->box[0] - 1), fabs(b->box[1] / a->box[1] - 1));
        CHECK(d <= 1e-9, "%s: gamma %g: box fire %.15g newton %.15g (rel %.2g)", name, v[i], a->box[0], b->box[0], d);
        dbox = fmax(dbox, d);
        itf += a->iterations;
        itn += b->iterations;
    }
    fprintf(stderr, "%s: %d states, max |dW|/max(1, |W|) %.2g, max |dbox|/box %.2g, iterations fire %ld newton %ld, "
                    "xi %.6f .. %.6f\n", name, n, dW, dbox, itf, itn, sf->rows[0].xi, sf->rows[sf->n - 1].xi);
done:
    ev_sweep_free(sf);
    ev_sweep_free(sn);
}

int main(void)
{
    ev_tissue *t = rx_disordered(8, 8, 0.05, 0.0, 0.31, 0.17, 3);
    CHECK(t && ev_tissue_validate(t) == EV_OK, "tissue invalid: %s", ev_error_message());
    ev_relax_params p = rx_params(EV_MODEL_VAE, 5.85, 0.0);
    p.free_box = 1;
    p.xi = 0.93;
    p.perturb = 1e-3;
    compare("S0 5.85, kV 100", t, p, -0.2, 0.2, 9);
    const double q6 = ev_theory_q6(), s06 = 3 * pow(2, -1.0 / 3) * pow(q6, 2.0 / 3);
    ev_relax_params pc = p;
    pc.vae.S0 = s06 + 0.01;
    pc.vae.kV = 1e4;
    pc.xi = q6 / 4;
    compare("S0*(q6) + 0.01, kV 1e4", t, pc, -0.001, 0.001, 4);
    ev_relax_params pk = p;
    pk.vae.S0 = 5.6;
    pk.vae.kh = 0.5;
    pk.vae.h0 = 1.2;
    pk.vae.kP = 0.4;
    pk.vae.L0 = 3.6;
    compare("S0 5.6, kh, kP", t, pk, 0.1, 0.1, 1);
    ev_relax_params pa = p;
    pa.vae.asymmetric = 1;
    pa.method = EV_MIN_NEWTON;
    ev_relax *r = ev_relax_alloc(t, &pa);
    CHECK(r == NULL && strstr(ev_error_message(), "--free-box"), "newton with free box and asymmetric prisms was not refused");
    ev_relax_free(r);
    ev_tissue_free(t);
    return ev_test_finish("test_freebox");
}
