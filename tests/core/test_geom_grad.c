/* Finite-difference checks of polygon area and perimeter gradients on a
 * disordered tissue whose cells straddle the periodic boundary. */
#include "epivae.h"
#include "../ev_test.h"

#include <gsl/gsl_rng.h>
#include <stdlib.h>

int main(void)
{
    ev_tissue *t = ev_tissue_hex_lattice(6, 4);
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 7);
    for (int v = 0; v < t->nv; v++)
        for (int k = 0; k < 2; k++) t->pos[2 * v + k] += 0.08 * (gsl_rng_uniform(r) - 0.5);
    ev_tissue_translate(t, 0.5 * t->box[0], 0.33 * t->box[1]);
    CHECK(ev_tissue_validate(t) == EV_OK, "perturbed lattice invalid: %s", ev_error_message());
    double maxrel = 0;
    for (int c = 0; c < t->nc; c++) {
        double xy[2 * EV_MAX_SIDES], ga[2 * EV_MAX_SIDES], gp[2 * EV_MAX_SIDES];
        int n = ev_cell_unwrap(t, c, t->pos, xy);
        ev_polygon_area_grad(n, xy, ga);
        ev_polygon_perimeter_grad(n, xy, gp);
        for (int i = 0; i < 2 * n; i++) {
            const double h = 1e-6;
            double s = xy[i];
            xy[i] = s + h;
            double ap = ev_polygon_area(n, xy), pp = ev_polygon_perimeter(n, xy);
            xy[i] = s - h;
            double am = ev_polygon_area(n, xy), pm = ev_polygon_perimeter(n, xy);
            xy[i] = s;
            double fa = (ap - am) / (2 * h), fp = (pp - pm) / (2 * h);
            double ra = fabs(fa - ga[i]) / fmax(1.0, fabs(ga[i]));
            double rp = fabs(fp - gp[i]) / fmax(1.0, fabs(gp[i]));
            if (ra > maxrel) maxrel = ra;
            if (rp > maxrel) maxrel = rp;
        }
    }
    CHECK(maxrel <= 1e-6, "max relative gradient error %g", maxrel);
    fprintf(stderr, "max relative FD error (area, perimeter): %.3g\n", maxrel);
    gsl_rng_free(r);
    ev_tissue_free(t);
    return ev_test_finish("test_geom_grad");
}
