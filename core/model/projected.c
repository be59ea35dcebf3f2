/* ev_projected — see ev_projected.h. */
#include "ev_projected.h"

#include "ev_geom.h"
#include "ev_prism.h"
#include "ev_theory.h"

#include <string.h>

double ev_projected_energy(const ev_projected_params *p, const ev_tissue *t, const double *pos, double *g_pos)
{
    double xy[2 * EV_MAX_SIDES], gA[2 * EV_MAX_SIDES], gP[2 * EV_MAX_SIDES];
    double w = 0.0;
    if (g_pos) memset(g_pos, 0, (size_t)t->nv * 2 * sizeof *g_pos);
    for (int c = 0; c < t->nc; c++) {
        double b[2 * EV_MAX_SIDES];
        int n = ev_prism_unwrap(t, c, pos, NULL, xy, b, NULL);
        double A, P;
        if (g_pos) {
            ev_polygon_area_perimeter_grad(n, xy, &A, &P, gA, gP);
        } else {
            A = ev_polygon_area(n, xy);
            P = ev_polygon_perimeter(n, xy);
        }
        double dA = A - 1.0, dP = P - p->p0;
        w += p->kA * dA * dA + dP * dP;
        if (!g_pos) continue;
        double cA = 2.0 * p->kA * dA, cP = 2.0 * dP;
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        for (int j = 0; j < n; j++) {
            int v = cv[j];
            g_pos[2 * v] += cA * gA[2 * j] + cP * gP[2 * j];
            g_pos[2 * v + 1] += cA * gA[2 * j + 1] + cP * gP[2 * j + 1];
        }
    }
    return w;
}

double ev_projected_energy_ws(const ev_projected_params *p, const ev_tissue *t, const double *pos, double *g_pos,
                              ev_prism_ws *ws)
{
    if (!ws) return ev_projected_energy(p, t, pos, g_pos);
    if (g_pos) memset(g_pos, 0, (size_t)t->nv * 2 * sizeof *g_pos);
    ev_prism_edges(t, pos, ws);
    double w = 0.0, xy[2 * EV_MAX_SIDES];
    for (int c = 0; c < t->nc; c++) {
        double P;
        int n = ev_prism_cell_from_edges(t, c, ws, xy, &P);
        double A = ev_polygon_area(n, xy);
        double dA = A - 1.0, dP = P - p->p0;
        w += p->kA * dA * dA + dP * dP;
        if (!g_pos) continue;
        ws->cP[c] = 2.0 * dP;
        const double hA = p->kA * dA; /* (2 kA dA) / 2 */
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        for (int j = 0; j < n; j++) {
            int nx = (j + 1 == n) ? 0 : j + 1, pv = (j == 0) ? n - 1 : j - 1, v = cv[j];
            g_pos[2 * v] += hA * (xy[2 * nx + 1] - xy[2 * pv + 1]);
            g_pos[2 * v + 1] += hA * (xy[2 * pv] - xy[2 * nx]);
        }
    }
    if (g_pos) ev_prism_scatter_perimeter(t, ws, g_pos);
    return w;
}

double ev_projected_W(double w, int ncells, double xi, double S0, double gamma)
{
    return (w + ncells * ev_theory_w0(xi, S0, gamma)) / ev_theory_area(xi);
}
