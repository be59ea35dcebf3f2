/* ev_prism — see ev_prism.h. */
#include "ev_prism.h"

#include "ev_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static inline void cross(const double u[3], const double w[3], double o[3])
{
    o[0] = u[1] * w[2] - u[2] * w[1];
    o[1] = u[2] * w[0] - u[0] * w[2];
    o[2] = u[0] * w[1] - u[1] * w[0];
}

double ev_prism_polygon_area(int m, const double *r, double *g)
{
    double c[3] = {0, 0, 0};
    for (int i = 0; i < m; i++)
        for (int k = 0; k < 3; k++) c[k] += r[3 * i + k];
    for (int k = 0; k < 3; k++) c[k] /= m;
    if (g) memset(g, 0, (size_t)m * 3 * sizeof *g);
    double area = 0.0, gc[3] = {0, 0, 0}; /* gc: gradient through c, spread over all points */
    for (int mu = 0; mu < m; mu++) {
        int nu = (mu + 1 == m) ? 0 : mu + 1;
        double u[3], w[3], t[3];
        for (int k = 0; k < 3; k++) {
            u[k] = r[3 * mu + k] - c[k];
            w[k] = r[3 * nu + k] - c[k];
        }
        cross(u, w, t);
        double tn = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        area += 0.5 * tn;
        if (!g || tn == 0.0) continue;
        /* d|t| = du . (w x that) + dw . (that x u) */
        double th[3] = {t[0] / tn, t[1] / tn, t[2] / tn}, du[3], dw[3];
        cross(w, th, du);
        cross(th, u, dw);
        for (int k = 0; k < 3; k++) {
            g[3 * mu + k] += 0.5 * du[k];
            g[3 * nu + k] += 0.5 * dw[k];
            gc[k] -= 0.5 * (du[k] + dw[k]);
        }
    }
    if (g)
        for (int i = 0; i < m; i++)
            for (int k = 0; k < 3; k++) g[3 * i + k] += gc[k] / m;
    return area;
}

double ev_prism_face_volume(int m, const double *r, double *g)
{
    double c[3] = {0, 0, 0};
    for (int i = 0; i < m; i++)
        for (int k = 0; k < 3; k++) c[k] += r[3 * i + k];
    for (int k = 0; k < 3; k++) c[k] /= m;
    if (g) memset(g, 0, (size_t)m * 3 * sizeof *g);
    double vol = 0.0, sum_rr[3] = {0, 0, 0};
    for (int mu = 0; mu < m; mu++) {
        int nu = (mu + 1 == m) ? 0 : mu + 1;
        const double *ra = r + 3 * mu, *rb = r + 3 * nu;
        double rr[3];
        cross(ra, rb, rr);
        vol += (c[0] * rr[0] + c[1] * rr[1] + c[2] * rr[2]) / 6.0;
        if (!g) continue;
        double t1[3], t2[3];
        cross(rb, c, t1); /* d/d r_mu   of c.(r_mu x r_nu) */
        cross(c, ra, t2); /* d/d r_nu */
        for (int k = 0; k < 3; k++) {
            g[3 * mu + k] += t1[k] / 6.0;
            g[3 * nu + k] += t2[k] / 6.0;
            sum_rr[k] += rr[k];
        }
    }
    if (g)
        for (int i = 0; i < m; i++)
            for (int k = 0; k < 3; k++) g[3 * i + k] += sum_rr[k] / (6.0 * m);
    return vol;
}

/* Add s * gf (face gradient, points idx[0..m)) into the cell array G[2n][3]. */
static inline void scatter(int m, const int *idx, const double *gf, double s, double *G)
{
    for (int i = 0; i < m; i++)
        for (int k = 0; k < 3; k++) G[3 * idx[i] + k] += s * gf[3 * i + k];
}

void ev_prism_cell_eval(int n, const double *a, const double *b, double h, int want_grad, ev_prism_cell *pc)
{
    double P[2 * EV_MAX_SIDES * 3];
    for (int j = 0; j < n; j++) {
        P[3 * j] = a[2 * j];
        P[3 * j + 1] = a[2 * j + 1];
        P[3 * j + 2] = h;
        P[3 * (n + j)] = b[2 * j];
        P[3 * (n + j) + 1] = b[2 * j + 1];
        P[3 * (n + j) + 2] = 0.0;
    }
    pc->n = n;
    pc->V = pc->S = pc->A_ap = pc->A_bas = pc->A_lat = 0.0;
    if (want_grad) {
        size_t sz = (size_t)6 * n * sizeof(double);
        memset(pc->gV, 0, sz);
        memset(pc->gS, 0, sz);
        memset(pc->gL, 0, sz);
    }
    double r[EV_MAX_SIDES * 3], ga[EV_MAX_SIDES * 3], gv[EV_MAX_SIDES * 3];
    int idx[EV_MAX_SIDES];
    double *pga = want_grad ? ga : NULL, *pgv = want_grad ? gv : NULL;
    /* apical and basal faces */
    for (int side = 0; side < 2; side++) {
        for (int i = 0; i < n; i++) idx[i] = side == 0 ? i : n + (n - 1 - i);
        for (int i = 0; i < n; i++) memcpy(r + 3 * i, P + 3 * idx[i], 3 * sizeof *r);
        double A = ev_prism_polygon_area(n, r, pga);
        double V = ev_prism_face_volume(n, r, pgv);
        if (side == 0) pc->A_ap = A;
        else pc->A_bas = A;
        pc->S += A;
        pc->V += V;
        if (want_grad) {
            scatter(n, idx, ga, 1.0, pc->gS);
            scatter(n, idx, gv, 1.0, pc->gV);
        }
    }
    /* lateral quads B_j B_j+1 A_j+1 A_j */
    for (int j = 0; j < n; j++) {
        int k = (j + 1 == n) ? 0 : j + 1;
        idx[0] = n + j;
        idx[1] = n + k;
        idx[2] = k;
        idx[3] = j;
        for (int i = 0; i < 4; i++) memcpy(r + 3 * i, P + 3 * idx[i], 3 * sizeof *r);
        double A = ev_prism_polygon_area(4, r, pga);
        double V = ev_prism_face_volume(4, r, pgv);
        pc->A_lat += A;
        pc->S += A;
        pc->V += V;
        if (want_grad) {
            scatter(4, idx, ga, 1.0, pc->gS);
            scatter(4, idx, ga, 1.0, pc->gL);
            scatter(4, idx, gv, 1.0, pc->gV);
        }
    }
}

/* Minimum image of one coordinate difference; the rounding is only done for
 * the few differences that need it (edges across the boundary). Same result
 * as ev_min_image. */
static inline double min_image1(double d, double L)
{
    return (d > 0.5 * L || d < -0.5 * L) ? d - L * __builtin_nearbyint(d / L) : d;
}

int ev_prism_unwrap(const ev_tissue *t, int c, const double *pos, const double *basal, double *a, double *b,
                    double origin[2])
{
    const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
    const int n = t->cell_n[c];
    const double Lx = t->box[0], Ly = t->box[1];
    /* a by minimum-image steps along the cell, from a_0 = 0 */
    const double ox = pos[2 * cv[0]], oy = pos[2 * cv[0] + 1];
    if (origin) {
        origin[0] = ox;
        origin[1] = oy;
    }
    a[0] = a[1] = 0.0;
    for (int j = 1; j < n; j++) {
        const double *p1 = pos + 2 * cv[j], *p0 = pos + 2 * cv[j - 1];
        a[2 * j] = a[2 * j - 2] + min_image1(p1[0] - p0[0], Lx);
        a[2 * j + 1] = a[2 * j - 1] + min_image1(p1[1] - p0[1], Ly);
    }
    for (int j = 0; j < n; j++) {
        if (basal) {
            int v = cv[j];
            double d[2] = {basal[2 * v] - pos[2 * v], basal[2 * v + 1] - pos[2 * v + 1]};
            ev_min_image(t->box, d);
            b[2 * j] = a[2 * j] + d[0];
            b[2 * j + 1] = a[2 * j + 1] + d[1];
        } else {
            b[2 * j] = a[2 * j];
            b[2 * j + 1] = a[2 * j + 1];
        }
    }
    return n;
}

ev_prism_ws *ev_prism_ws_alloc(const ev_tissue *t)
{
    if (!t->edge_v) {
        ev_error_set(EV_EINVAL, "edge workspace needs the tissue's edges");
        return NULL;
    }
    ev_prism_ws *ws = calloc(1, sizeof *ws);
    if (!ws) goto fail;
    ws->ne = t->ne;
    ws->nc = t->nc;
    ws->edge = calloc((size_t)t->ne * 4 + 1, sizeof *ws->edge);
    ws->cP = calloc((size_t)t->nc + 1, sizeof *ws->cP);
    if (!ws->edge || !ws->cP) goto fail;
    return ws;
fail:
    ev_prism_ws_free(ws);
    ev_error_set(EV_ENOMEM, "out of memory");
    return NULL;
}

void ev_prism_ws_free(ev_prism_ws *ws)
{
    if (!ws) return;
    free(ws->edge);
    free(ws->cP);
    free(ws);
}

void ev_prism_edges(const ev_tissue *t, const double *pos, ev_prism_ws *ws)
{
    const double Lx = t->box[0], Ly = t->box[1];
    const double *eref = ws->eref;
    for (int e = 0; e < t->ne; e++) {
        const double *pa = pos + 2 * t->edge_v[2 * e], *pb = pos + 2 * t->edge_v[2 * e + 1];
        double dx, dy;
        if (eref) {
            dx = eref[2 * e] + (pb[0] - pa[0]);
            dy = eref[2 * e + 1] + (pb[1] - pa[1]);
        } else {
            dx = min_image1(pb[0] - pa[0], Lx);
            dy = min_image1(pb[1] - pa[1], Ly);
        }
        double l = sqrt(dx * dx + dy * dy);
        double *E = ws->edge + 4 * (size_t)e;
        E[0] = dx;
        E[1] = dy;
        E[2] = l;
        E[3] = l > 0.0 ? 1.0 / l : 0.0;
    }
}

int ev_prism_cell_from_edges(const ev_tissue *t, int c, const ev_prism_ws *ws, double *xy, double *P)
{
    const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES, *ce = t->cell_e + (size_t)c * EV_MAX_SIDES;
    const int n = t->cell_n[c];
    double per = 0.0, x = 0.0, y = 0.0;
    for (int j = 0; j < n; j++) {
        xy[2 * j] = x;
        xy[2 * j + 1] = y;
        const double *E = ws->edge + 4 * (size_t)ce[j];
        if (t->edge_v[2 * ce[j]] == cv[j]) {
            x += E[0];
            y += E[1];
        } else {
            x -= E[0];
            y -= E[1];
        }
        per += E[2];
    }
    *P = per;
    return n;
}

void ev_prism_scatter_perimeter(const ev_tissue *t, const ev_prism_ws *ws, double *g)
{
    for (int e = 0; e < t->ne; e++) {
        const double *E = ws->edge + 4 * (size_t)e;
        double s = (ws->cP[t->edge_c[2 * e]] + ws->cP[t->edge_c[2 * e + 1]]) * E[3];
        double fx = s * E[0], fy = s * E[1];
        int a = t->edge_v[2 * e], b = t->edge_v[2 * e + 1];
        g[2 * b] += fx;
        g[2 * b + 1] += fy;
        g[2 * a] -= fx;
        g[2 * a + 1] -= fy;
    }
}
