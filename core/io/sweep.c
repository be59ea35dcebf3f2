/* ev_sweep — see ev_sweep.h. */
#include "ev_sweep.h"

#include "ev_error.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static void row_free(ev_sweep_row *r)
{
    free(r->cell_p);
    free(r->cell_area);
    free(r->cell_volume);
    free(r->position);
    free(r->position_basal);
    free(r->cell_p_basal);
    free(r->cell_q_apical);
    free(r->cell_q_basal);
}

ev_sweep *ev_sweep_alloc(int nc, int nv, int asymmetric)
{
    ev_sweep *s = calloc(1, sizeof *s);
    if (!s) {
        ev_error_set(EV_ENOMEM, "out of memory");
        return NULL;
    }
    s->nc = nc;
    s->nv = nv;
    s->asymmetric = asymmetric;
    return s;
}

void ev_sweep_free(ev_sweep *s)
{
    if (!s) return;
    for (int i = 0; i < s->n; i++) row_free(&s->rows[i]);
    free(s->rows);
    free(s);
}

double ev_sweep_max_dev(const double *cell_p, int nc, double p0)
{
    double m = 0.0;
    for (int k = 0; k < nc; k++) {
        double v = fabs(cell_p[k] - p0);
        if (!(v <= m)) m = v; /* NAN propagates */
    }
    return m;
}

ev_sweep_row *ev_sweep_append(ev_sweep *s)
{
    if (s->n == s->cap) {
        int cap = s->cap ? 2 * s->cap : 16;
        ev_sweep_row *r = realloc(s->rows, (size_t)cap * sizeof *r);
        if (!r) goto fail;
        s->rows = r;
        s->cap = cap;
    }
    ev_sweep_row *r = &s->rows[s->n];
    memset(r, 0, sizeof *r);
    r->start_control = NAN;
    r->lowest_curvature = NAN;
    r->saddle = -1;
    r->n_compatible = -1;
    r->decision = -1;
    size_t nc = (size_t)s->nc + 1, nv2 = (size_t)s->nv * 2 + 1;
    r->cell_p = calloc(nc, sizeof(double));
    r->cell_area = calloc(nc, sizeof(double));
    r->cell_volume = calloc(nc, sizeof(double));
    r->position = calloc(nv2, sizeof(double));
    int ok = r->cell_p && r->cell_area && r->cell_volume && r->position;
    if (s->asymmetric) {
        r->position_basal = calloc(nv2, sizeof(double));
        r->cell_p_basal = calloc(nc, sizeof(double));
        r->cell_q_apical = calloc(nc, sizeof(double));
        r->cell_q_basal = calloc(nc, sizeof(double));
        ok = ok && r->position_basal && r->cell_p_basal && r->cell_q_apical && r->cell_q_basal;
    }
    if (!ok) {
        row_free(r);
        goto fail;
    }
    s->n++;
    return r;
fail:
    ev_error_set(EV_ENOMEM, "out of memory storing sweep row %d", s->n);
    return NULL;
}

void ev_sweep_sort(ev_sweep *s, int direction)
{
    /* insertion sort: stable, and the rows are nearly sorted already */
    for (int i = 1; i < s->n; i++) {
        ev_sweep_row r = s->rows[i];
        int j = i - 1;
        while (j >= 0 && direction * s->rows[j].control > direction * r.control) {
            s->rows[j + 1] = s->rows[j];
            j--;
        }
        s->rows[j + 1] = r;
    }
}
