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

/* The 2n points P[2n][3] of the prism (layout in ev_prism.h). */
static void cell_points(int n, const double *a, const double *b, double h, double *P)
{
    for (int j = 0; j < n; j++) {
        P[3 * j] = a[2 * j];
        P[3 * j + 1] = a[2 * j + 1];
        P[3 * j + 2] = h;
        P[3 * (n + j)] = b[2 * j];
        P[3 * (n + j) + 1] = b[2 * j + 1];
        P[3 * (n + j) + 2] = 0.0;
    }
}

/* Face f of the prism with n sides and points P (0 apical, 1 basal, 2 + j the
 * lateral quad B_j B_j+1 A_j+1 A_j), outward oriented: its points idx[m] and
 * their coordinates r[m][3]. Returns m. */
static int cell_face(int n, const double *P, int f, int *idx, double *r)
{
    int m = n;
    if (f < 2)
        for (int i = 0; i < n; i++) idx[i] = f == 0 ? i : n + (n - 1 - i);
    else {
        const int j = f - 2, k = (j + 1 == n) ? 0 : j + 1;
        m = 4;
        idx[0] = n + j;
        idx[1] = n + k;
        idx[2] = k;
        idx[3] = j;
    }
    for (int i = 0; i < m; i++) memcpy(r + 3 * i, P + 3 * idx[i], 3 * sizeof *r);
    return m;
}

void ev_prism_cell_eval(int n, const double *a, const double *b, double h, int want_grad, ev_prism_cell *pc)
{
    double P[2 * EV_MAX_SIDES * 3];
    cell_points(n, a, b, h, P);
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
    for (int f = 0; f < n + 2; f++) {
        const int m = cell_face(n, P, f, idx, r);
        double A = ev_prism_polygon_area(m, r, pga);
        double V = ev_prism_face_volume(m, r, pgv);
        if (f == 0) pc->A_ap = A;
        else if (f == 1) pc->A_bas = A;
        else pc->A_lat += A;
        pc->S += A;
        pc->V += V;
        if (want_grad) {
            scatter(m, idx, ga, 1.0, pc->gS);
            if (f >= 2) scatter(m, idx, ga, 1.0, pc->gL);
            scatter(m, idx, gv, 1.0, pc->gV);
        }
    }
}

/* The cross-product matrix [v]x (row-major 3x3): [v]x w = v x w, times s. */
static inline void skew(const double v[3], double s, double S[9])
{
    S[0] = 0.0;
    S[1] = -s * v[2];
    S[2] = s * v[1];
    S[3] = s * v[2];
    S[4] = 0.0;
    S[5] = -s * v[0];
    S[6] = -s * v[1];
    S[7] = s * v[0];
    S[8] = 0.0;
}

/* E[3P.., 3Q..] += M (3x3 row-major), E with leading dimension ld. */
static inline void add_block(double *E, int ld, int P, int Q, const double M[9])
{
    for (int k = 0; k < 3; k++)
        for (int l = 0; l < 3; l++) E[(size_t)(3 * P + k) * ld + 3 * Q + l] += M[3 * k + l];
}

/* sA d2A + sV d2V of the face r[m][3] (area and volume term as
 * ev_prism_polygon_area and ev_prism_face_volume) added into the cell matrix
 * H (leading dimension ld) at the points idx[m]. The fan's triangles are
 * differentiated in the m points and the centre c (extended point m), which
 * is then eliminated by the chain rule of c = (1/m) sum r. */
static void face_hess(int m, const double *r, const int *idx, double sA, double sV, double *H, int ld)
{
    enum { LE = 3 * (EV_MAX_SIDES + 1) };
    double E[LE * LE];
    const int le = 3 * (m + 1);
    for (int i = 0; i < le; i++) memset(E + (size_t)i * le, 0, (size_t)le * sizeof *E);
    double c[3] = {0, 0, 0};
    for (int i = 0; i < m; i++)
        for (int k = 0; k < 3; k++) c[k] += r[3 * i + k];
    for (int k = 0; k < 3; k++) c[k] /= m;
    for (int mu = 0; mu < m; mu++) {
        const int nu = (mu + 1 == m) ? 0 : mu + 1, pt[3] = {mu, nu, m};
        const double *ra = r + 3 * mu, *rb = r + 3 * nu;
        double M[9];
        /* volume (sV/6) c . (ra x rb): trilinear, blocks d2/dra drb = -[c]x,
         * d2/dra dc = [rb]x, d2/drb dc = -[ra]x (and their transposes) */
        const double sv = sV / 6.0;
        skew(c, -sv, M);
        add_block(E, le, mu, nu, M);
        skew(c, sv, M);
        add_block(E, le, nu, mu, M);
        skew(rb, sv, M);
        add_block(E, le, mu, m, M);
        skew(rb, -sv, M);
        add_block(E, le, m, mu, M);
        skew(ra, -sv, M);
        add_block(E, le, nu, m, M);
        skew(ra, sv, M);
        add_block(E, le, m, nu, M);
        /* area (sA/2) |t|, t = u x w, u = ra - c, w = rb - c: with dt = J (du, dw),
         * J = [-[w]x, [u]x], d2|t| = J^T (I - th th^T) J / |t| + [0, -[th]x; [th]x, 0] */
        double u[3], w[3], t[3];
        for (int k = 0; k < 3; k++) {
            u[k] = ra[k] - c[k];
            w[k] = rb[k] - c[k];
        }
        cross(u, w, t);
        const double tn = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
        if (tn == 0.0 || sA == 0.0) continue; /* a degenerate triangle: no area gradient either */
        const double th[3] = {t[0] / tn, t[1] / tn, t[2] / tn};
        double J[18], Q[18], T6[36]; /* J, Q = (I - th th^T) J: [3][6]; T6 = d2(sA |t| / 2)/d(u, w)2 [6][6] */
        skew(w, -1.0, M);
        for (int k = 0; k < 3; k++)
            for (int l = 0; l < 3; l++) J[6 * k + l] = M[3 * k + l];
        skew(u, 1.0, M);
        for (int k = 0; k < 3; k++)
            for (int l = 0; l < 3; l++) J[6 * k + 3 + l] = M[3 * k + l];
        for (int l = 0; l < 6; l++) {
            const double p = th[0] * J[l] + th[1] * J[6 + l] + th[2] * J[12 + l];
            for (int k = 0; k < 3; k++) Q[6 * k + l] = J[6 * k + l] - th[k] * p;
        }
        const double s = 0.5 * sA;
        for (int i = 0; i < 6; i++)
            for (int l = 0; l < 6; l++)
                T6[6 * i + l] = s * (J[i] * Q[l] + J[6 + i] * Q[6 + l] + J[12 + i] * Q[12 + l]) / tn;
        skew(th, s, M);
        for (int k = 0; k < 3; k++)
            for (int l = 0; l < 3; l++) {
                T6[6 * k + 3 + l] -= M[3 * k + l];
                T6[6 * (3 + k) + l] += M[3 * k + l];
            }
        /* (u, w) = (ra - c, rb - c): point p of (ra, rb, c) enters u with cu[p], w with cw[p] */
        static const double cu[3] = {1, 0, -1}, cw[3] = {0, 1, -1};
        for (int p = 0; p < 3; p++)
            for (int q = 0; q < 3; q++) {
                const double f[4] = {cu[p] * cu[q], cu[p] * cw[q], cw[p] * cu[q], cw[p] * cw[q]};
                if (f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0 && f[3] == 0.0) continue;
                for (int k = 0; k < 3; k++)
                    for (int l = 0; l < 3; l++)
                        M[3 * k + l] = f[0] * T6[6 * k + l] + f[1] * T6[6 * k + 3 + l] + f[2] * T6[6 * (3 + k) + l] +
                                       f[3] * T6[6 * (3 + k) + 3 + l];
                add_block(E, le, pt[p], pt[q], M);
            }
    }
    /* eliminate c: H_ij += E_ij + (E_ic + E_cj) / m + E_cc / m^2 */
    const double im = 1.0 / m;
    const int cc = 3 * m;
    for (int i = 0; i < 3 * m; i++) {
        const double *Ei = E + (size_t)i * le, *Ec = E + (size_t)(cc + i % 3) * le;
        double *Hi = H + (size_t)(3 * idx[i / 3] + i % 3) * ld;
        for (int j = 0; j < 3 * m; j++)
            Hi[3 * idx[j / 3] + j % 3] += Ei[j] + im * (Ei[cc + j % 3] + Ec[j]) + im * im * Ec[cc + j % 3];
    }
}

void ev_prism_cell_hess(int n, const double *a, const double *b, double h, double cV, double cS, double cL, double *H)
{
    double P[2 * EV_MAX_SIDES * 3], r[EV_MAX_SIDES * 3];
    int idx[EV_MAX_SIDES];
    const int ld = 6 * n;
    memset(H, 0, (size_t)ld * ld * sizeof *H);
    cell_points(n, a, b, h, P);
    for (int f = 0; f < n + 2; f++) {
        const int m = cell_face(n, P, f, idx, r);
        face_hess(m, r, idx, f < 2 ? cS : cS + cL, cV, H, ld);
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
