/* ev_t1: topology and geometry invariants after many T1s, refusal of a
 * T1 that would leave a cell with fewer than 3 sides, and T1 twice = the
 * original tiling with the edge's two vertex labels exchanged. */
#include "epivae.h"
#include "../ev_test.h"
#include "gen_test_util.h"

#include <gsl/gsl_rng.h>
#include <stdlib.h>
#include <string.h>

static double area_sum(const ev_tissue *t)
{
    double s = 0;
    for (int c = 0; c < t->nc; c++) s += ev_cell_area(t, c, t->pos);
    return s;
}

/* Cell c of t and cell c of u hold the same cyclic vertex sequence, with
 * vertex labels of u mapped through perm. */
static int same_cycle(const ev_tissue *t, const ev_tissue *u, int c, const int *perm)
{
    int n = t->cell_n[c];
    if (u->cell_n[c] != n) return 0;
    const int *a = t->cell_v + (size_t)c * EV_MAX_SIDES, *b = u->cell_v + (size_t)c * EV_MAX_SIDES;
    for (int s = 0; s < n; s++) {
        int ok = 1;
        for (int j = 0; j < n && ok; j++) ok = a[j] == perm[b[(j + s) % n]];
        if (ok) return 1;
    }
    return 0;
}

static int same_tissue(const ev_tissue *t, const ev_tissue *u)
{
    if (t->ne != u->ne || t->nv != u->nv) return 0;
    if (memcmp(t->cell_n, u->cell_n, t->nc * sizeof(int)) ||
        memcmp(t->cell_v, u->cell_v, (size_t)t->nc * EV_MAX_SIDES * sizeof(int)) ||
        memcmp(t->cell_e, u->cell_e, (size_t)t->nc * EV_MAX_SIDES * sizeof(int)) ||
        memcmp(t->edge_v, u->edge_v, 2 * t->ne * sizeof(int)) || memcmp(t->edge_c, u->edge_c, 2 * t->ne * sizeof(int)) ||
        memcmp(t->vert_e, u->vert_e, (size_t)t->nv * EV_MAX_DEGREE * sizeof(int)) ||
        memcmp(t->pos, u->pos, 2 * t->nv * sizeof(double)))
        return 0;
    return 1;
}

int main(void)
{
    gsl_set_error_handler_off();
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 11);

    /* 1. Random T1s on a disordered tissue: each one followed by the full
     *    validator (derived arrays compared with the cells), counts and the
     *    area sum. The new edge is given the old edge's length, so the
     *    polygons stay simple. */
    ev_integrate *g = gen_test_melt(8, 8, 20000, 0.5, 3);
    ev_tissue *t = g->t;
    const int ne = t->ne, nv = t->nv;
    const double box_area = t->box[0] * t->box[1];
    int done = 0, refused_small = 0, refused_checked = 0;
    for (int k = 0; k < 3000; k++) {
        int e = (int)gsl_rng_uniform_int(r, (unsigned long)t->ne);
        double d[2];
        double l = ev_edge_vector(t, e, t->pos, d);
        int L = t->edge_c[2 * e], R = t->edge_c[2 * e + 1];
        int small = t->cell_n[L] <= 3 || t->cell_n[R] <= 3;
        ev_tissue *before = small ? ev_tissue_copy(t) : NULL;
        /* only short-ish edges: a T1 of a long edge makes concave cells */
        if (l > 0.3 && !small) continue;
        int st = ev_t1_apply(t, e, l);
        if (small) {
            refused_small++;
            CHECK(st == EV_EREFUSED, "T1 making a %d-gon accepted (status %d)", (t->cell_n[L] < t->cell_n[R] ? t->cell_n[L] : t->cell_n[R]), st);
            CHECK(same_tissue(before, t), "refused T1 changed the tissue");
            CHECK(ev_t1_allowed(t, e) == 0, "ev_t1_allowed disagrees with ev_t1_apply");
            refused_checked++;
            ev_tissue_free(before);
            continue;
        }
        if (st != EV_OK) continue;
        done++;
        CHECK(t->ne == ne && t->nv == nv, "counts changed: ne %d nv %d", t->ne, t->nv);
        int vst = ev_tissue_validate(t);
        CHECK(vst == EV_OK, "validator after T1 %d (edge %d): %s", done, e, ev_error_message());
        CHECK(fabs(area_sum(t) - box_area) < 1e-9 * box_area, "area sum %.15g vs box %.15g", area_sum(t), box_area);
        CHECK(fabs(ev_edge_vector(t, e, t->pos, d) - l) < 1e-12, "new edge length %g, asked %g", ev_edge_vector(t, e, t->pos, d), l);
        if (vst) break;
    }
    fprintf(stderr, "random T1s: %d performed, %d refusals checked\n", done, refused_checked);
    CHECK(done >= 200, "only %d random T1s performed", done);

    /* 2. Refusal, constructed: T1s on a 3-sided cell's edges until refused. */
    {
        ev_tissue *h = ev_tissue_hex_lattice(6, 4);
        /* Make cell 0 smaller: T1 on edges of cell 0 removes one side each
         * from the two cells sharing it; repeat on cell 0's sides. */
        int c = 0, guard = 0, refused = 0;
        while (guard++ < 50) {
            int e = h->cell_e[(size_t)c * EV_MAX_SIDES];
            double d[2];
            double l = ev_edge_vector(h, e, h->pos, d);
            int before_n = h->cell_n[c];
            ev_tissue *cp = ev_tissue_copy(h);
            int st = ev_t1_apply(h, e, l);
            if (before_n == 3) {
                CHECK(st == EV_EREFUSED, "T1 on a side of a triangle accepted");
                CHECK(same_tissue(cp, h), "refused T1 changed the tissue");
                refused = 1;
                ev_tissue_free(cp);
                break;
            }
            ev_tissue_free(cp);
            if (st == EV_OK) CHECK(h->cell_n[c] == before_n - 1, "cell lost %d sides", before_n - h->cell_n[c]);
            else break;
        }
        CHECK(refused, "never reached a triangle (cell 0 has %d sides)", h->cell_n[0]);
        CHECK(refused_small + refused > 0, "no refusal exercised");
        ev_tissue_free(h);
    }

    /* 3. T1 twice on one edge = the original, labels a and b exchanged. */
    int reversed = 0;
    for (int k = 0; k < 200; k++) {
        int e = (int)gsl_rng_uniform_int(r, (unsigned long)t->ne);
        if (!ev_t1_allowed(t, e)) continue;
        ev_tissue *orig = ev_tissue_copy(t);
        double d[2];
        double l = ev_edge_vector(t, e, t->pos, d);
        int a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
        CHECK(ev_t1_apply(t, e, 0.015) == EV_OK, "first T1 failed: %s", ev_error_message());
        CHECK(ev_tissue_validate(t) == EV_OK || l > 0.3, "after first T1: %s", ev_error_message());
        int st = ev_t1_apply(t, e, l);
        CHECK(st == EV_OK, "reverse T1 refused: %s", ev_error_message());
        int *perm = malloc(t->nv * sizeof *perm);
        for (int v = 0; v < t->nv; v++) perm[v] = v;
        perm[a] = b;
        perm[b] = a;
        int ok = 1;
        for (int c = 0; c < t->nc; c++) ok &= same_cycle(orig, t, c, perm);
        CHECK(ok, "T1 twice did not restore the cells (edge %d)", e);
        double dp = 0;
        for (int v = 0; v < t->nv; v++) {
            double dd[2] = {t->pos[2 * perm[v]] - orig->pos[2 * v], t->pos[2 * perm[v] + 1] - orig->pos[2 * v + 1]};
            ev_min_image(t->box, dd);
            dp = fmax(dp, hypot(dd[0], dd[1]));
        }
        CHECK(dp < 1e-12, "T1 twice moved a vertex by %g", dp);
        CHECK(ev_tissue_validate(t) == EV_OK, "after T1 twice: %s", ev_error_message());
        free(perm);
        ev_tissue_free(orig);
        if (++reversed >= 50) break;
    }
    CHECK(reversed >= 50, "only %d reversals tried", reversed);

    /* 4. The integrator: every step with T1s keeps the tissue valid (rule
     *    'keep', which flips short edges back and forth: the stress case). */
    ev_integrate *m = gen_test_melt(8, 8, 0, 0.5, 5);
    m->par.t1_tension = EV_T1_TENSION_KEEP;
    int64_t last = 0;
    int checked = 0;
    for (int s = 0; s < 20000; s++) {
        ev_integrate_iterate(m);
        if (m->t1_count != last) {
            last = m->t1_count;
            int vst = ev_tissue_validate(m->t);
            CHECK(vst == EV_OK, "integrator step %d: %s", s, ev_error_message());
            if (vst) break;
            checked++;
        }
    }
    fprintf(stderr, "integrator: %lld T1s, %d steps validated\n", (long long)m->t1_count, checked);
    CHECK(m->t1_count > 1000, "too few T1s in the melt: %lld", (long long)m->t1_count);
    ev_integrate_free(m);
    ev_integrate_free(g);
    gsl_rng_free(r);
    return ev_test_finish("test_t1");
}
