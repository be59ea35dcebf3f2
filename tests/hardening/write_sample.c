/* Write a small valid tissue (perturbed hexagonal lattice, boundary-straddling
 * cells) through the core writer: the seed file for the damaged-input corpus.
 * usage: write_sample OUT.h5 [nx ny] */
#include "epivae.h"

#include <gsl/gsl_rng.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    if (argc < 2) return 2;
    int nx = argc > 3 ? atoi(argv[2]) : 8, ny = argc > 3 ? atoi(argv[3]) : 8;
    ev_tissue *t = ev_tissue_hex_lattice(nx, ny);
    if (!t) return 1;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 11);
    for (int v = 0; v < t->nv; v++)
        for (int k = 0; k < 2; k++) t->pos[2 * v + k] += 0.05 * (gsl_rng_uniform(r) - 0.5);
    ev_tissue_translate(t, 0.3, 0.2);
    gsl_rng_free(r);
    ev_h5out *o;
    int st = ev_h5out_open(argv[1], &o);
    if (!st) st = ev_tissue_write_file(o->file, t, "write_sample " EV_VERSION, argc, argv);
    if (st) {
        ev_h5out_abort(o);
        ev_report_error("write_sample");
        return 1;
    }
    st = ev_h5out_commit(o);
    ev_tissue_free(t);
    return st ? 1 : 0;
}
