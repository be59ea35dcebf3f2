/* ev_ape — see ev_ape.h. */
#include "ev_ape.h"

#include "ev_error.h"

#include <math.h>
#include <stdlib.h>

/* Minimum image of one component; a single branch when |x| < 1.5 L (wrapped
 * positions), the general formula otherwise. */
static inline double min_image1(double x, double L)
{
    double h = 0.5 * L;
    if (x > h) {
        x -= L;
        if (x > h) x -= L * nearbyint(x / L);
    } else if (x < -h) {
        x += L;
        if (x < -h) x -= L * nearbyint(x / L);
    }
    return x;
}

void ev_ape_edge_vector1(const ev_tissue *t, const double *p, int e, double *d, double *len)
{
    int a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
    double dx = min_image1(p[2 * b] - p[2 * a], t->box[0]);
    double dy = min_image1(p[2 * b + 1] - p[2 * a + 1], t->box[1]);
    d[2 * e] = dx;
    d[2 * e + 1] = dy;
    len[e] = sqrt(dx * dx + dy * dy);
}

void ev_ape_edge_vectors(const ev_tissue *t, const double *p, double *d, double *len)
{
    const double Lx = t->box[0], Ly = t->box[1];
    const int *ev = t->edge_v;
    for (int e = 0; e < t->ne; e++) {
        int a = ev[2 * e], b = ev[2 * e + 1];
        double dx = min_image1(p[2 * b] - p[2 * a], Lx);
        double dy = min_image1(p[2 * b + 1] - p[2 * a + 1], Ly);
        d[2 * e] = dx;
        d[2 * e + 1] = dy;
        len[e] = sqrt(dx * dx + dy * dy);
    }
}

void ev_ape_cell_geometry(const ev_tissue *t, const double *d, const double *len, double *area,
                          double *perim)
{
    const int *restrict edge_c = t->edge_c;
    for (int c = 0; c < t->nc; c++) {
        const int *ce = t->cell_e + (size_t)c * EV_MAX_SIDES;
        int n = t->cell_n[c];
        double X = 0.0, Y = 0.0, A = 0.0, P = 0.0;
        for (int j = 0; j < n; j++) {
            int e = ce[j];
            /* +1 when c traverses e tail->head; computed without a branch,
             * since the orientation is a coin flip the predictor cannot learn */
            double sg = (double)(2 * (edge_c[2 * e] == c) - 1);
            double sx = sg * d[2 * e], sy = sg * d[2 * e + 1];
            A += X * sy - Y * sx;
            X += sx;
            Y += sy;
            P += len[e];
        }
        area[c] = 0.5 * A;
        perim[c] = P;
    }
}

double ev_ape_energy_geom(const ev_tissue *t, const ev_ape_params *par, const double *tension,
                          const double *len, const double *area, const double *perim)
{
    double E = 0.0;
    for (int c = 0; c < t->nc; c++) {
        double da = area[c] - 1.0, dp = perim[c] - par->P0;
        E += par->kA * da * da + dp * dp;
    }
    if (tension)
        for (int e = 0; e < t->ne; e++) E += tension[e] * len[e];
    return E;
}

void ev_ape_gradient_geom(const ev_tissue *t, const ev_ape_params *par, const double *tension,
                          const double *d, const double *len, const double *area,
                          const double *perim, double *grad)
{
    const double kA2 = 2.0 * par->kA, P0 = par->P0;
    for (int v = 0; v < 2 * t->nv; v++) grad[v] = 0.0;
    for (int e = 0; e < t->ne; e++) {
        int cl = t->edge_c[2 * e], cr = t->edge_c[2 * e + 1];
        int a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
        double T = 2.0 * (perim[cl] + perim[cr] - 2.0 * P0);
        if (tension) T += tension[e];
        double ca = 0.5 * kA2 * (area[cl] - area[cr]); /* (c_L - c_R)/2 */
        double dx = d[2 * e], dy = d[2 * e + 1], l = len[e];
        double s = l > 0.0 ? T / l : 0.0;
        double ux = s * dx, uy = s * dy;     /* T u */
        double rx = ca * dy, ry = -ca * dx;  /* (c_L - c_R)/2 rot(d) */
        grad[2 * a] += rx - ux;
        grad[2 * a + 1] += ry - uy;
        grad[2 * b] += rx + ux;
        grad[2 * b + 1] += ry + uy;
    }
}

ev_ape_work *ev_ape_work_alloc(int ne, int nc)
{
    ev_ape_work *w = calloc(1, sizeof *w);
    if (!w) goto fail;
    w->ne = ne;
    w->nc = nc;
    w->d = malloc(((size_t)ne * 2 + 1) * sizeof *w->d);
    w->len = malloc(((size_t)ne + 1) * sizeof *w->len);
    w->area = malloc(((size_t)nc + 1) * sizeof *w->area);
    w->perim = malloc(((size_t)nc + 1) * sizeof *w->perim);
    if (!w->d || !w->len || !w->area || !w->perim) goto fail;
    return w;
fail:
    ev_ape_work_free(w);
    ev_error_set(EV_ENOMEM, "out of memory for the APE workspace (%d edges, %d cells)", ne, nc);
    return NULL;
}

void ev_ape_work_free(ev_ape_work *w)
{
    if (!w) return;
    free(w->d);
    free(w->len);
    free(w->area);
    free(w->perim);
    free(w);
}

double ev_ape_energy(const ev_tissue *t, const double *p, const ev_ape_params *par,
                     const double *tension, ev_ape_work *w, double *grad)
{
    if (!t->edge_v || w->ne < t->ne || w->nc < t->nc) {
        ev_error_set(EV_EINVAL, "APE workspace does not fit the tissue (or edges not built)");
        return NAN;
    }
    ev_ape_edge_vectors(t, p, w->d, w->len);
    ev_ape_cell_geometry(t, w->d, w->len, w->area, w->perim);
    if (grad) ev_ape_gradient_geom(t, par, tension, w->d, w->len, w->area, w->perim, grad);
    return ev_ape_energy_geom(t, par, tension, w->len, w->area, w->perim);
}
