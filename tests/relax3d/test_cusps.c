/* Collapsed sides resolved as vertices of degree 4 (ev_relax.h, "Collapsed
 * sides"; ev_tissue_contract):
 *  1. ev_tissue_contract on a hexagonal lattice: counts, validity, the vertex
 *     map, and a refused contraction (a cell left with 2 sides).
 *  2. A collapsed side whose pull exceeds its tension is reopened: a
 *     hexagonal lattice relaxes back to the regular one (check_reopen).
 *  3. On the disordered tissue given as argv[1] (test_cusps.sh makes an 8x8
 *     one whose sweeps collapse sides), sweeps in the projected model (p0) and
 *     with symmetric prisms (xi), Newton: with cusps resolved there are states
 *     that converge with sides at zero length, and every such state is a
 *     minimum of the fixed-topology energy to first order: opening any
 *     collapsed side by eps along 24 admissible directions (q . u0 > 0, u0 the
 *     side's direction in the input tissue), with everything else held, does
 *     not lower W by more than 1e-7 eps (the energy's first-order change is
 *     eps (T - F . q) >= 0 at the cusp; the bound leaves room for the second
 *     order at eps = 1e-6 and for round-off). The same sweeps with cusps off
 *     report those states not converged. */
#include "../ev_test.h"
#include "rx_common.h"

#include <string.h>

static void check_contract(void)
{
    ev_tissue *t = ev_tissue_hex_lattice(4, 4);
    CHECK(t && ev_tissue_build_edges(t) == EV_OK, "hex lattice");
    if (!t) return;
    int *vmap = malloc((size_t)t->nv * sizeof *vmap), e0 = 5;
    ev_tissue *c = ev_tissue_contract(t, 1, &e0, vmap);
    CHECK(c != NULL, "contract one edge: %s", ev_error_message());
    if (c) {
        CHECK(c->nv == t->nv - 1 && c->ne == t->ne - 1 && c->nc == t->nc, "counts %d %d %d", c->nv, c->ne, c->nc);
        CHECK(ev_tissue_validate(c) == EV_OK, "contracted lattice invalid: %s", ev_error_message());
        int a = t->edge_v[2 * e0], b = t->edge_v[2 * e0 + 1], sides = 0, sides0 = 0;
        CHECK(vmap[a] == vmap[b], "the two ends map to %d and %d", vmap[a], vmap[b]);
        for (int k = 0; k < t->nc; k++) {
            sides += c->cell_n[k];
            sides0 += t->cell_n[k];
        }
        CHECK(sides == sides0 - 2, "sides %d, before %d", sides, sides0);
        int deg4 = 0;
        for (int v = 0; v < c->nv; v++) deg4 += c->vert_deg[v] == 4;
        CHECK(deg4 == 1, "%d vertices of degree 4", deg4);
        ev_tissue_free(c);
    }
    /* four sides of one hexagon: it would keep 2 */
    int four[4] = {t->cell_e[0], t->cell_e[1], t->cell_e[2], t->cell_e[3]};
    c = ev_tissue_contract(t, 4, four, vmap);
    CHECK(c == NULL && strstr(ev_error_message(), "sides"), "a 2-sided cell was not refused");
    ev_error_clear();
    ev_tissue_free(c);
    free(vmap);
    ev_tissue_free(t);
}

/* The reopening: a hexagonal lattice with one side collapsed by hand (its end
 * vertices put on one point), projected model at p0 = 3.5 (rigid): the
 * monitor stops the first run, the contracted lattice relaxes, the pull on
 * the merged pair exceeds the side's tension, the side is reopened and the
 * whole lattice relaxes to the regular hexagonal state: side sqrt(2 / (3
 * sqrt 3)) (a unit-area regular hexagon), w = N (q6 - p0)^2. */
static void check_reopen(void)
{
    ev_tissue *t = ev_tissue_hex_lattice(6, 6);
    ev_tissue_build_edges(t);
    const int e = 7, a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
    t->pos[2 * b] = t->pos[2 * a];
    t->pos[2 * b + 1] = t->pos[2 * a + 1];
    ev_relax_params p = rx_params(EV_MODEL_PROJECTED, 5.9, 0.0);
    p.method = EV_MIN_NEWTON;
    ev_minimize_defaults(EV_MIN_NEWTON, &p.mopts);
    p.max_steps = 2000;
    p.cusps = 1;
    ev_relax *r = ev_relax_alloc(t, &p);
    CHECK(r && ev_relax_set_control(r, EV_CONTROL_P0, 3.5) == EV_OK, "reopen: alloc %s", ev_error_message());
    if (r) {
        int conv = 0, why = 0;
        double fm, d[2];
        long it;
        CHECK(ev_relax_minimize(r, &conv, &fm, &it, &why) == EV_OK, "reopen: %s", ev_error_message());
        const ev_tissue *s = ev_relax_tissue(r);
        const double side = sqrt(2.0 / (3.0 * sqrt(3.0))), q6 = pow(2.0, 1.5) * pow(3.0, 0.25);
        const double w = ev_relax_energy(r), w6 = s->nc * (q6 - 3.5) * (q6 - 3.5);
        CHECK(conv && why == 0 && fm <= p.ftol && ev_relax_collapsed_sides(r) == 0,
              "reopen: converged %d, stalled %d, max force %.3g, collapsed %d", conv, why, fm,
              ev_relax_collapsed_sides(r));
        CHECK_CLOSE(ev_edge_vector(s, e, s->pos, d), side, 1e-8, "reopen: the side's length");
        CHECK(fabs(w - w6) <= 1e-10 * w6, "reopen: w %.15g, hexagonal lattice %.15g", w, w6);
        CHECK(it > 100, "reopen: %ld iterations (the monitor stops the first run after 100)", it);
        fprintf(stderr, "reopen: %ld iterations, side %.10f (regular %.10f), w %.12g (%.12g)\n", it,
                ev_edge_vector(s, e, s->pos, d), side, w, w6);
    }
    ev_relax_free(r);
    ev_tissue_free(t);
}

static double energy(const ev_relax_params *p, double p0, const ev_tissue *t, const double *pos)
{
    if (p->model == EV_MODEL_PROJECTED) {
        ev_projected_params pp = {p->kA, p0};
        return ev_projected_energy(&pp, t, pos, NULL);
    }
    return ev_vae_energy(&p->vae, t, pos, NULL, t->height, NULL, NULL, NULL, NULL);
}

/* Sweep t over values[n]; returns the number of states converged with
 * collapsed sides (cusps on) and checks each of them; *nconv all converged. */
static int sweep_and_check(const ev_tissue *input, int model, int cusps, const double *values, int n, int *nconv)
{
    ev_relax_params p = rx_params(model, 5.9, 0.0);
    p.method = EV_MIN_NEWTON;
    ev_minimize_defaults(EV_MIN_NEWTON, &p.mopts);
    p.max_steps = 2000;
    p.cusps = cusps;
    const int control = model == EV_MODEL_PROJECTED ? EV_CONTROL_P0 : EV_CONTROL_XI;
    ev_relax *r = ev_relax_alloc(input, &p);
    ev_sweep *sw = ev_sweep_alloc(input->nc, input->nv, 0);
    CHECK(r && sw, "alloc: %s", ev_error_message());
    if (!r || !sw) return 0;
    int st = ev_relax_sweep(r, control, values, n, 0.0, sw, NULL, NULL);
    CHECK(st == EV_OK, "sweep: %s", ev_error_message());
    int ncusp = 0;
    *nconv = 0;
    ev_tissue *t = ev_tissue_copy(ev_relax_tissue(r));
    double *pos = malloc((size_t)t->nv * 2 * sizeof *pos);
    for (int i = 0; i < sw->n; i++) {
        const ev_sweep_row *row = &sw->rows[i];
        *nconv += row->converged;
        if (!row->converged || row->collapsed_sides == 0) continue;
        ncusp++;
        CHECK(row->max_force <= p.ftol, "row %d: max force %.3g", i, row->max_force);
        /* the state of the row */
        t->box[0] = row->box[0];
        t->box[1] = row->box[1];
        t->height = row->height;
        memcpy(t->pos, row->position, (size_t)t->nv * 2 * sizeof *pos);
        const double p0 = row->p0, W0 = energy(&p, p0, t, t->pos);
        const double sA = sqrt(t->box[0] * t->box[1] / t->nc);
        int nzero = 0;
        for (int e = 0; e < t->ne; e++) {
            double d[2], u0[2];
            if (ev_edge_vector(t, e, t->pos, d) >= 1e-6 * sA) continue;
            nzero++;
            double l0 = ev_edge_vector(input, e, input->pos, u0);
            u0[0] /= l0;
            u0[1] /= l0;
            const int a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
            double worst = INFINITY;
            for (int k = 0; k < 24; k++) {
                /* angles within the open half-plane around u0 */
                const double pi = acos(-1.0);
                double th = -0.5 * pi + pi * (k + 0.5) / 24, c = cos(th), s = sin(th);
                double q[2] = {c * u0[0] - s * u0[1], s * u0[0] + c * u0[1]};
                for (double eps = 1e-6 * sA; eps <= 1.01e-5 * sA; eps *= 10) {
                    memcpy(pos, t->pos, (size_t)t->nv * 2 * sizeof *pos);
                    for (int j = 0; j < 2; j++) {
                        pos[2 * a + j] -= 0.5 * eps * q[j];
                        pos[2 * b + j] += 0.5 * eps * q[j];
                    }
                    worst = fmin(worst, (energy(&p, p0, t, pos) - W0) / eps);
                }
            }
            CHECK(worst >= -1e-7, "row %d (control %.6g), side %d: opening it lowers W by %.3g eps", i, row->control,
                  e, -worst);
            fprintf(stderr, "  %s control %.6g side %d: least dW/d(opening) %.3g\n",
                    model == EV_MODEL_PROJECTED ? "projected" : "3D", row->control, e, worst);
        }
        CHECK(nzero == row->collapsed_sides, "row %d: %d sides at zero length, %d reported", i, nzero,
              row->collapsed_sides);
    }
    free(pos);
    ev_tissue_free(t);
    ev_sweep_free(sw);
    ev_relax_free(r);
    return ncusp;
}

int main(int argc, char **argv)
{
    check_contract();
    check_reopen();
    if (argc < 2) {
        fprintf(stderr, "usage: test_cusps TISSUE.h5\n");
        return 1;
    }
    ev_h5_init();
    ev_tissue *t = NULL;
    CHECK(ev_tissue_load(argv[1], &t, NULL) == EV_OK, "load %s: %s", argv[1], ev_error_message());
    if (!t) return ev_test_finish("test_cusps");
    double p0s[11], xis[25];
    for (int i = 0; i < 11; i++) p0s[i] = 3.80 + 0.01 * i;
    for (int i = 0; i < 25; i++) xis[i] = 0.5 + 0.0625 * i;
    for (int model = 0; model < 2; model++) {
        const int proj = model == 1;
        const double *v = proj ? p0s : xis;
        const int n = proj ? 11 : 25;
        int conv_on, conv_off;
        int ncusp = sweep_and_check(t, proj ? EV_MODEL_PROJECTED : EV_MODEL_VAE, 1, v, n, &conv_on);
        int ncusp_off = sweep_and_check(t, proj ? EV_MODEL_PROJECTED : EV_MODEL_VAE, 0, v, n, &conv_off);
        fprintf(stderr, "%s: cusps resolved: %d of %d converged, %d with collapsed sides; off: %d converged\n",
                proj ? "projected" : "3D", conv_on, n, ncusp, conv_off);
        CHECK(ncusp > 0, "%s: no state converged with a collapsed side (the fixture no longer collapses)",
              proj ? "projected" : "3D");
        CHECK(ncusp_off == 0, "%s: cusps off reported %d states with collapsed sides", proj ? "projected" : "3D",
              ncusp_off);
        CHECK(conv_on > conv_off, "%s: %d converged with cusps resolved, %d without", proj ? "projected" : "3D",
              conv_on, conv_off);
    }
    ev_tissue_free(t);
    return ev_test_finish("test_cusps");
}
