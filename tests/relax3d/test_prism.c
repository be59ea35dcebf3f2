/* SM I geometry against closed forms and invariants:
 *  - symmetric prisms: V = A h, S = 2A + P h, lateral = P h to round-off;
 *  - asymmetric prisms tile the slab: sum_k V_k = Lx Ly h, and every lateral
 *    face is counted identically by its two cells;
 *  - invariance of W, its gradient and the per-cell geometry under translation
 *    of the whole tissue, in-plane and across the periodic boundary. */
#include "rx_common.h"
#include "../ev_test.h"

#include <string.h>

static void closed_form(void)
{
    ev_tissue *t = rx_disordered(8, 8, 0.07, 0.0, 0.31, 0.77, 5);
    double a[2 * EV_MAX_SIDES], b[2 * EV_MAX_SIDES];
    ev_prism_cell pc;
    double worst = 0.0;
    const double hs[3] = {0.3, 1.0, 2.7};
    for (int k = 0; k < 3; k++)
        for (int c = 0; c < t->nc; c++) {
            int n = ev_prism_unwrap(t, c, t->pos, NULL, a, b, NULL);
            ev_prism_cell_eval(n, a, b, hs[k], 1, &pc);
            double A = ev_polygon_area(n, a), P = ev_polygon_perimeter(n, a), h = hs[k];
            double e1 = fabs(pc.V - A * h) / (A * h), e2 = fabs(pc.S - (2 * A + P * h)) / (2 * A + P * h);
            double e3 = fabs(pc.A_lat - P * h) / (P * h), e4 = fabs(pc.A_ap - A) / A, e5 = fabs(pc.A_bas - A) / A;
            double e = fmax(fmax(e1, e2), fmax(e3, fmax(e4, e5)));
            if (e > worst) worst = e;
        }
    CHECK(worst < 1e-13, "SM I geometry vs closed form on symmetric prisms: worst relative deviation %.3g", worst);
    fprintf(stderr, "symmetric prisms, SM I vs closed form: worst relative deviation %.3g\n", worst);
    /* the same through the energy: general and closed-form W agree */
    ev_vae_params p = {.S0 = 5.8, .gamma = 0.4, .kV = 100, .kh = 1, .h0 = 1, .kP = 0.5, .L0 = 3.8};
    double W0 = ev_vae_energy(&p, t, t->pos, NULL, 1.1, NULL, NULL, NULL, NULL);
    p.general = 1;
    double W1 = ev_vae_energy(&p, t, t->pos, NULL, 1.1, NULL, NULL, NULL, NULL);
    CHECK(fabs(W1 - W0) <= 1e-12 * fabs(W0), "W general %.15g vs closed form %.15g", W1, W0);
    ev_tissue_free(t);
}

static void tiling(void)
{
    ev_tissue *t = rx_disordered(6, 6, 0.08, 0.07, 0.5, 0.5, 9);
    ev_vae_params p = {.S0 = 5.8, .kV = 100, .asymmetric = 1};
    const double h = 0.8;
    double *V = malloc(t->nc * sizeof *V), *L = malloc(t->nc * sizeof *L);
    ev_vae_cells(&p, t, t->pos, t->pos_basal, h, NULL, NULL, NULL, NULL, V, NULL, L);
    double sum = 0;
    for (int c = 0; c < t->nc; c++) sum += V[c];
    double slab = t->box[0] * t->box[1] * h;
    CHECK(fabs(sum - slab) <= 1e-12 * slab, "asymmetric cells: sum V = %.15g, slab volume %.15g", sum, slab);
    /* each lateral face seen from both cells: same area */
    double a[2 * EV_MAX_SIDES], b[2 * EV_MAX_SIDES], worst = 0;
    for (int e = 0; e < t->ne; e++) {
        double area[2];
        for (int s = 0; s < 2; s++) {
            int c = t->edge_c[2 * e + s];
            int n = ev_prism_unwrap(t, c, t->pos, t->pos_basal, a, b, NULL);
            int j = 0;
            while (t->cell_e[c * EV_MAX_SIDES + j] != e) j++;
            int k = (j + 1) % n;
            double r[12] = {b[2 * j], b[2 * j + 1], 0, b[2 * k], b[2 * k + 1], 0,
                            a[2 * k], a[2 * k + 1], h, a[2 * j], a[2 * j + 1], h};
            area[s] = ev_prism_polygon_area(4, r, NULL);
        }
        double d = fabs(area[0] - area[1]) / area[0];
        if (d > worst) worst = d;
    }
    CHECK(worst < 1e-13, "a lateral face has different areas in its two cells (rel %.3g)", worst);
    free(V);
    free(L);
    ev_tissue_free(t);
}

static void translation(int asym, int general)
{
    ev_tissue *t = rx_disordered(6, 4, 0.08, asym ? 0.06 : 0.0, 0.1, 0.2, 21);
    ev_vae_params p = {.S0 = 5.8, .gamma = 0.3, .kV = 100, .kh = 1, .h0 = 1, .kP = 0.5, .L0 = 3.8,
                       .asymmetric = asym, .general = general};
    int nv2 = 2 * t->nv;
    double *g0 = malloc(nv2 * sizeof *g0), *g1 = malloc(nv2 * sizeof *g1);
    double *b0 = malloc(nv2 * sizeof *b0), *b1 = malloc(nv2 * sizeof *b1);
    double gh0, gh1, v0, v1;
    double W0 = ev_vae_energy(&p, t, t->pos, t->pos_basal, 1.2, g0, b0, &gh0, &v0);
    ev_projected_params pp = {100, 3.9};
    double w0 = ev_projected_energy(&pp, t, t->pos, NULL);
    const double shifts[3][2] = {{0.013, -0.021}, {0.5, 0.0}, {0.37, 0.81}}; /* box fractions */
    for (int s = 0; s < 3; s++) {
        ev_tissue *u = ev_tissue_copy(t);
        ev_tissue_translate(u, shifts[s][0] * u->box[0], shifts[s][1] * u->box[1]);
        double W1 = ev_vae_energy(&p, u, u->pos, u->pos_basal, 1.2, g1, b1, &gh1, &v1);
        double w1 = ev_projected_energy(&pp, u, u->pos, NULL);
        double dg = 0, gmax = 0;
        for (int i = 0; i < nv2; i++) {
            dg = fmax(dg, fabs(g1[i] - g0[i]));
            gmax = fmax(gmax, fabs(g0[i]));
            if (asym) dg = fmax(dg, fabs(b1[i] - b0[i]));
        }
        CHECK(fabs(W1 - W0) <= 1e-12 * fabs(W0), "asym %d general %d shift %d: W %.15g vs %.15g", asym, general, s,
              W1, W0);
        CHECK(fabs(w1 - w0) <= 1e-12 * fabs(w0), "projected shift %d: w %.15g vs %.15g", s, w1, w0);
        CHECK(dg <= 1e-11 * gmax, "asym %d general %d shift %d: gradient changed by %.3g", asym, general, s, dg);
        CHECK(fabs(gh1 - gh0) <= 1e-11 * fmax(1, fabs(gh0)), "dW/dh changed: %.15g vs %.15g", gh1, gh0);
        CHECK(fabs(v1 - v0) <= 1e-11 * fmax(1, fabs(v0)), "virial changed: %.15g vs %.15g", v1, v0);
        ev_tissue_free(u);
    }
    free(g0);
    free(g1);
    free(b0);
    free(b1);
    ev_tissue_free(t);
}

int main(void)
{
    closed_form();
    tiling();
    translation(0, 0);
    translation(0, 1);
    translation(1, 1);
    return ev_test_finish("test_prism");
}
