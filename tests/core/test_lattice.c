/* Hexagonal lattice closed forms and the topology validator. */
#include "epivae.h"
#include "../ev_test.h"

#include <stdlib.h>
#include <string.h>

int main(void)
{
    const double q6 = pow(2.0, 1.5) * pow(3.0, 0.25);
    ev_tissue *t = ev_tissue_hex_lattice(8, 6);
    CHECK(t != NULL, "lattice: %s", ev_error_message());
    CHECK(t->nc == 48 && t->nv == 96 && t->ne == 144, "counts nc=%d nv=%d ne=%d", t->nc, t->nv, t->ne);
    CHECK_CLOSE(t->box[0] * t->box[1], 48.0, 1e-12, "box area");
    CHECK(ev_tissue_validate(t) == EV_OK, "validate: %s", ev_error_message());
    for (int c = 0; c < t->nc; c++) {
        CHECK_CLOSE(ev_cell_area(t, c, t->pos), 1.0, 1e-13, "hexagon area");
        CHECK_CLOSE(ev_cell_perimeter(t, c, t->pos), q6, 1e-13, "hexagon perimeter");
    }
    CHECK(ev_tissue_disorder(t) == 0.0, "d = %g", ev_tissue_disorder(t));
    for (int v = 0; v < t->nv; v++) CHECK(t->vert_deg[v] == 3, "vertex %d degree %d", v, t->vert_deg[v]);

    /* Translation across the boundary leaves every geometric quantity alone. */
    ev_tissue *u = ev_tissue_copy(t);
    ev_tissue_translate(u, 0.37 * u->box[0], -0.81 * u->box[1]);
    CHECK(ev_tissue_validate(u) == EV_OK, "translated: %s", ev_error_message());
    for (int c = 0; c < t->nc; c++) CHECK_CLOSE(ev_cell_area(u, c, u->pos), 1.0, 1e-12, "translated area");
    ev_tissue_free(u);

    /* The validator refuses what it must. */
    struct { const char *what; int kind; } bad[] = {
        {"clockwise cell", 0}, {"vertex out of range", 1}, {"repeated vertex", 2}, {"two-sided cell", 3},
        {"nan coordinate", 4}, {"negative box", 5}, {"edge in one cell", 6}, {"overlap (area sum)", 7},
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        u = ev_tissue_copy(t);
        int *cv = u->cell_v + 5 * EV_MAX_SIDES;
        switch (bad[k].kind) {
        case 0: for (int j = 0; j < 3; j++) { int x = cv[j]; cv[j] = cv[5 - j]; cv[5 - j] = x; } break;
        case 1: cv[2] = u->nv + 3; break;
        case 2: cv[2] = cv[4]; break;
        case 3: u->cell_n[5] = 2; break;
        case 4: u->pos[7] = NAN; break;
        case 5: u->box[0] = -1; break;
        case 6: u->cell_v[6 * EV_MAX_SIDES + 1] = u->cell_v[9 * EV_MAX_SIDES + 1]; break;
        case 7: u->box[0] *= 0.5; break; /* cells tile the box twice */
        }
        int st = ev_tissue_validate(u);
        CHECK(st != EV_OK, "validator accepted a tissue with %s", bad[k].what);
        ev_tissue_free(u);
    }
    CHECK(ev_tissue_hex_lattice(4, 3) == NULL, "odd ny accepted");
    ev_tissue_free(t);
    return ev_test_finish("test_lattice");
}
