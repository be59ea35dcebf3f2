/* How small a force a relaxation can resolve.
 *
 * Positions near |r| ~ 30 (a 32 x 32 box) are spaced by ulp ~ 3.6e-15, and
 * with kA = 100 that spacing alone puts the max vertex force of the best
 * state written in absolute coordinates at ~1e-12, the projected model's
 * default ftol. The closed-form energies therefore run on displacements from
 * the state at the start of a relaxation (ws->eref, ev_relax pack/unpack).
 *
 * 1. ev_prism_edges with eref and displacements u gives the minimum-image
 *    edge vectors of ref + u (to round-off of the edge, 1e-15), and lengths
 *    and inverse lengths consistent with them.
 * 2. On a disordered 32 x 32 tissue, damped Newton reaches max force
 *    <= 3e-13 (below the floor of absolute coordinates, ~1e-12: the test
 *    prints the force of the written, rounded state beside it) in a rigid
 *    (p0 = 3.7) and a floppy (p0 = 4.1) projected state, and 1e-12 in a rigid
 *    3D state; FIRE reaches 1e-12 in the floppy projected state. */
#include "rx_common.h"
#include "../ev_test.h"

static void check_edges(void)
{
    ev_tissue *t = rx_disordered(8, 6, 0.2, 0.0, 0.45, 0.3, 3);
    ev_tissue_build_edges(t);
    ev_prism_ws *ws = ev_prism_ws_alloc(t), *wa = ev_prism_ws_alloc(t);
    const int m = 2 * t->nv;
    double *u = malloc(sizeof(double) * m), *sum = malloc(sizeof(double) * m);
    double *eref = malloc(sizeof(double) * 2 * t->ne);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11);
    for (int i = 0; i < m; i++) {
        u[i] = 0.3 * (2 * gsl_rng_uniform(rng) - 1);
        sum[i] = t->pos[i] + u[i];
    }
    ev_prism_edges(t, t->pos, ws);
    for (int e = 0; e < t->ne; e++) {
        eref[2 * e] = ws->edge[4 * e];
        eref[2 * e + 1] = ws->edge[4 * e + 1];
    }
    ws->eref = eref;
    ev_prism_edges(t, u, ws);
    ev_prism_edges(t, sum, wa); /* absolute path */
    double err = 0.0, cons = 0.0;
    for (int e = 0; e < t->ne; e++) {
        const double *E = ws->edge + 4 * e, *F = wa->edge + 4 * e;
        err = fmax(err, fmax(fabs(E[0] - F[0]), fabs(E[1] - F[1])));
        cons = fmax(cons, fabs(E[2] - hypot(E[0], E[1])) + fabs(E[3] * E[2] - 1.0));
    }
    CHECK(err <= 1e-14, "displacement edges differ from the absolute ones by %.3g", err);
    CHECK(cons <= 1e-15, "edge lengths inconsistent by %.3g", cons);
    fprintf(stderr, "edges from displacements vs absolute: max diff %.3g\n", err);
    gsl_rng_free(rng);
    free(u);
    free(sum);
    free(eref);
    ev_prism_ws_free(ws);
    ev_prism_ws_free(wa);
    ev_tissue_free(t);
}

static void check_resolution(const char *name, const ev_tissue *start, ev_relax_params p, int method, int control,
                             double value, double ftol, long max_steps)
{
    p.method = method;
    ev_minimize_defaults(method, &p.mopts);
    p.ftol = ftol;
    p.max_steps = max_steps;
    ev_relax *r = ev_relax_alloc(start, &p);
    CHECK(r != NULL, "%s: alloc: %s", name, ev_error_message());
    if (!r) return;
    ev_relax_set_control(r, control, value);
    int conv = 0, stalled = 0;
    long iters = 0;
    double fm = NAN;
    int st = ev_relax_minimize(r, &conv, &fm, &iters, &stalled);
    CHECK(st == EV_OK, "%s: minimize: %s", name, ev_error_message());
    CHECK(conv && fm <= ftol, "%s: max force %.3g after %ld iterations, asked %.3g", name, fm, iters, ftol);
    /* the same state as written (positions rounded to double), absolute coordinates: reported only */
    const ev_tissue *w = ev_relax_tissue(r);
    double *g = calloc((size_t)2 * w->nv, sizeof *g), gh = 0.0, fw = 0.0;
    if (p.model == EV_MODEL_PROJECTED) {
        ev_projected_params q = {p.kA, value};
        ev_projected_energy(&q, w, w->pos, g);
    } else {
        ev_vae_energy(&p.vae, w, w->pos, NULL, w->height, g, NULL, &gh, NULL);
    }
    for (int i = 0; i < w->nv; i++) fw = fmax(fw, hypot(g[2 * i], g[2 * i + 1]));
    free(g);
    fprintf(stderr, "%s: max force %.3g in %ld iterations (the written positions: %.3g)\n", name, fm, iters, fw);
    ev_relax_free(r);
}

int main(void)
{
    check_edges();
    ev_tissue *t = rx_disordered(32, 32, 0.15, 0.0, 0.3, 0.7, 5);
    ev_relax_params pp = rx_params(EV_MODEL_PROJECTED, 5.9, 0.0);
    check_resolution("projected rigid p0 3.7 newton", t, pp, EV_MIN_NEWTON, EV_CONTROL_P0, 3.7, 3e-13, 300);
    check_resolution("projected floppy p0 4.1 newton", t, pp, EV_MIN_NEWTON, EV_CONTROL_P0, 4.1, 3e-13, 300);
    check_resolution("projected floppy p0 4.1 fire", t, pp, EV_MIN_FIRE, EV_CONTROL_P0, 4.1, 1e-12, 200000);
    ev_relax_params pv = rx_params(EV_MODEL_VAE, 5.6, 0.0);
    check_resolution("3D rigid S0 5.6 xi 1 newton", t, pv, EV_MIN_NEWTON, EV_CONTROL_XI, 1.0, 1e-12, 300);
    ev_tissue_free(t);
    return ev_test_finish("test_resolution");
}
