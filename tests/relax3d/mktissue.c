/* Test helper: write a regular hexagonal lattice of nx x ny unit-area cells,
 * optionally with every vertex displaced uniformly in [-eps, eps] (seeded)
 * and the whole tissue translated by (tx, ty) box fractions.
 * Usage: mktissue NX NY OUT [EPS SEED [TX TY]] */
#include "epivae.h"

#include <gsl/gsl_rng.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: mktissue NX NY OUT [EPS SEED [TX TY]]\n");
        return 2;
    }
    ev_h5_init();
    ev_tissue *t = ev_tissue_hex_lattice(atoi(argv[1]), atoi(argv[2]));
    if (!t) {
        fprintf(stderr, "mktissue: %s\n", ev_error_message());
        return 1;
    }
    if (argc >= 6) {
        gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
        gsl_rng_set(r, strtoul(argv[5], NULL, 10));
        double eps = atof(argv[4]);
        for (int i = 0; i < 2 * t->nv; i++) t->pos[i] += eps * (2 * gsl_rng_uniform(r) - 1);
        gsl_rng_free(r);
    }
    if (argc >= 8) ev_tissue_translate(t, atof(argv[6]) * t->box[0], atof(argv[7]) * t->box[1]);
    ev_h5out *out;
    int st = ev_h5out_open(argv[3], &out);
    if (!st) st = ev_tissue_write_file(out->file, t, "mktissue", argc, argv);
    if (!st) st = ev_h5out_commit(out);
    else ev_h5out_abort(out);
    if (st) fprintf(stderr, "mktissue: %s\n", ev_error_message());
    ev_tissue_free(t);
    return st ? 1 : 0;
}
