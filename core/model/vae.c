/* ev_vae — see ev_vae.h. */
#include "ev_vae.h"

#include "ev_geom.h"
#include "ev_prism.h"

#include <math.h>
#include <string.h>

static inline int use_general(const ev_vae_params *p) { return p->asymmetric || p->general; }

/* Closed-form symmetric prisms over the edge workspace. */
/* One symmetric prism of in-plane area A, perimeter P and height h: returns
 * its energy kV (V-1)^2 + (S-S0)^2 - gamma/2 A_l [+ kP (P-L0)^2]; when grad,
 * sets cA = dW/dA and cP = dW/dP and adds dW/dh to *gh and the virial term
 * 2A cA + P cP to *vir. */
static double prism_cell(const ev_vae_params *p, double A, double P, double h, int grad, double *cA, double *cP,
                         double *gh, double *vir)
{
    double V = A * h, S = 2.0 * A + P * h, L = P * h;
    double dV = V - 1.0, dS = S - p->S0, dP = P - p->L0;
    double W = p->kV * dV * dV + dS * dS - 0.5 * p->gamma * L + (p->kP != 0.0 ? p->kP * dP * dP : 0.0);
    if (!grad) return W;
    double cV = 2.0 * p->kV * dV, cS = 2.0 * dS;
    *cA = cV * h + 2.0 * cS;
    *cP = cS * h - 0.5 * p->gamma * h + (p->kP != 0.0 ? 2.0 * p->kP * dP : 0.0);
    *gh += cV * A + cS * P - 0.5 * p->gamma * P;
    *vir += *cA * 2.0 * A + *cP * P;
    return W;
}

/* Common tail of both energy paths: the optional height penalty
 * sum_k kh (h - h0)^2 and the outputs dW/dh and the virial. */
static double finish_energy(const ev_vae_params *p, const ev_tissue *t, double h, double W, double gh, double vir,
                            double *g_h, double *virial)
{
    if (p->kh != 0.0) {
        double dh = h - p->h0;
        W += t->nc * p->kh * dh * dh;
        gh += 2.0 * t->nc * p->kh * dh;
    }
    if (g_h) *g_h = gh;
    if (virial) *virial = vir;
    return W;
}

static double energy_edges(const ev_vae_params *p, const ev_tissue *t, const double *pos, double h, double *g_pos,
                           double *g_h, double *virial, ev_prism_ws *ws)
{
    const int grad = g_pos || g_h || virial;
    if (g_pos) memset(g_pos, 0, (size_t)t->nv * 2 * sizeof *g_pos);
    ev_prism_edges(t, pos, ws);
    double W = 0.0, gh = 0.0, vir = 0.0, a[2 * EV_MAX_SIDES];
    for (int c = 0; c < t->nc; c++) {
        double P;
        int n = ev_prism_cell_from_edges(t, c, ws, a, &P);
        double A = ev_polygon_area(n, a);
        double cA, cP;
        W += prism_cell(p, A, P, h, grad, &cA, &cP, &gh, &vir);
        if (!grad) continue;
        ws->cP[c] = cP;
        if (g_pos) {
            const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
            const double hA = 0.5 * cA;
            for (int j = 0; j < n; j++) {
                int nx = (j + 1 == n) ? 0 : j + 1, pv = (j == 0) ? n - 1 : j - 1, v = cv[j];
                g_pos[2 * v] += hA * (a[2 * nx + 1] - a[2 * pv + 1]);
                g_pos[2 * v + 1] += hA * (a[2 * pv] - a[2 * nx]);
            }
        }
    }
    if (g_pos) ev_prism_scatter_perimeter(t, ws, g_pos);
    return finish_energy(p, t, h, W, gh, vir, g_h, virial);
}

double ev_vae_energy_ws(const ev_vae_params *p, const ev_tissue *t, const double *pos, const double *basal, double h,
                        double *g_pos, double *g_basal, double *g_h, double *virial, ev_prism_ws *ws)
{
    if (ws && !use_general(p)) return energy_edges(p, t, pos, h, g_pos, g_h, virial, ws);
    return ev_vae_energy(p, t, pos, basal, h, g_pos, g_basal, g_h, virial);
}

double ev_vae_energy(const ev_vae_params *p, const ev_tissue *t, const double *pos, const double *basal, double h,
                     double *g_pos, double *g_basal, double *g_h, double *virial)
{
    const int asym = p->asymmetric;
    const int grad = g_pos || g_basal || g_h || virial;
    if (g_pos) memset(g_pos, 0, (size_t)t->nv * 2 * sizeof *g_pos);
    if (g_basal && asym) memset(g_basal, 0, (size_t)t->nv * 2 * sizeof *g_basal);
    double W = 0.0, gh = 0.0, vir = 0.0;
    double a[2 * EV_MAX_SIDES], b[2 * EV_MAX_SIDES], gA[2 * EV_MAX_SIDES], gP[2 * EV_MAX_SIDES];
    ev_prism_cell pc;
    for (int c = 0; c < t->nc; c++) {
        const int *cv = t->cell_v + (size_t)c * EV_MAX_SIDES;
        int n;
        if (!use_general(p)) {
            /* closed-form right prism */
            n = ev_prism_unwrap(t, c, pos, NULL, a, b, NULL);
            double A, P;
            if (grad) {
                ev_polygon_area_perimeter_grad(n, a, &A, &P, gA, gP);
            } else {
                A = ev_polygon_area(n, a);
                P = ev_polygon_perimeter(n, a);
            }
            double cA, cP;
            W += prism_cell(p, A, P, h, grad, &cA, &cP, &gh, &vir);
            if (!grad) continue;
            if (g_pos)
                for (int j = 0; j < n; j++) {
                    int v = cv[j];
                    g_pos[2 * v] += cA * gA[2 * j] + cP * gP[2 * j];
                    g_pos[2 * v + 1] += cA * gA[2 * j + 1] + cP * gP[2 * j + 1];
                }
            continue;
        }
        /* SM I geometry */
        n = ev_prism_unwrap(t, c, pos, asym ? basal : NULL, a, b, NULL);
        ev_prism_cell_eval(n, a, b, h, grad, &pc);
        double P = (grad && p->kP != 0.0) ? ev_polygon_perimeter_grad(n, a, gP) : ev_polygon_perimeter(n, a);
        double dV = pc.V - 1.0, dS = pc.S - p->S0, dP = P - p->L0;
        W += p->kV * dV * dV + dS * dS - 0.5 * p->gamma * pc.A_lat + (p->kP != 0.0 ? p->kP * dP * dP : 0.0);
        if (!grad) continue;
        double cV = 2.0 * p->kV * dV, cS = 2.0 * dS, cL = -0.5 * p->gamma, cP = 2.0 * p->kP * dP;
        for (int i = 0; i < 2 * n; i++) {
            double G[3];
            for (int k = 0; k < 3; k++) G[k] = cV * pc.gV[3 * i + k] + cS * pc.gS[3 * i + k] + cL * pc.gL[3 * i + k];
            int j = i < n ? i : i - n;
            if (i < n && p->kP != 0.0) {
                G[0] += cP * gP[2 * j];
                G[1] += cP * gP[2 * j + 1];
            }
            const double *r = i < n ? a + 2 * j : b + 2 * j;
            vir += G[0] * r[0] + G[1] * r[1];
            int v = cv[j];
            if (i < n) {
                gh += G[2];
                if (g_pos) {
                    g_pos[2 * v] += G[0];
                    g_pos[2 * v + 1] += G[1];
                }
            } else if (asym) {
                if (g_basal) {
                    g_basal[2 * v] += G[0];
                    g_basal[2 * v + 1] += G[1];
                }
            } else if (g_pos) {
                g_pos[2 * v] += G[0];
                g_pos[2 * v + 1] += G[1];
            }
        }
    }
    return finish_energy(p, t, h, W, gh, vir, g_h, virial);
}

void ev_vae_cells(const ev_vae_params *p, const ev_tissue *t, const double *pos, const double *basal, double h,
                  double *A_ap, double *P_ap, double *A_bas, double *P_bas, double *V, double *S, double *A_lat)
{
    double a[2 * EV_MAX_SIDES], b[2 * EV_MAX_SIDES];
    ev_prism_cell pc;
    const double *bp = p->asymmetric ? basal : NULL;
    for (int c = 0; c < t->nc; c++) {
        int n = ev_prism_unwrap(t, c, pos, bp, a, b, NULL);
        double Aa = ev_polygon_area(n, a), Pa = ev_polygon_perimeter(n, a);
        double Ab = ev_polygon_area(n, b), Pb = ev_polygon_perimeter(n, b);
        if (A_ap) A_ap[c] = Aa;
        if (P_ap) P_ap[c] = Pa;
        if (A_bas) A_bas[c] = Ab;
        if (P_bas) P_bas[c] = Pb;
        if (!(V || S || A_lat)) continue;
        if (use_general(p)) {
            ev_prism_cell_eval(n, a, b, h, 0, &pc);
        } else {
            pc.V = Aa * h;
            pc.S = 2.0 * Aa + Pa * h;
            pc.A_lat = Pa * h;
        }
        if (V) V[c] = pc.V;
        if (S) S[c] = pc.S;
        if (A_lat) A_lat[c] = pc.A_lat;
    }
}
