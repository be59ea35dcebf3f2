/* Finite-difference checks of every energy term's analytic gradient
 * (volume, surface, lateral, height penalty, apical-perimeter penalty, the
 * projected energy) with respect to apical and basal vertex positions, the
 * height h and the free-box scale (virial), in the symmetric closed-form,
 * symmetric SM I and asymmetric modes, on a disordered tissue whose cells
 * straddle the periodic boundary and with random apical/basal offsets. */
#include "rx_common.h"
#include "../ev_test.h"

#include <string.h>

typedef struct term {
    const char *name;
    ev_vae_params on, off; /* the term is W(on) - W(off) (W is linear in each modulus) */
} term;

static double maxrel;

static void record(double fd, double an, const char *what, const char *mode, const char *tname)
{
    double rel = fabs(fd - an) / fmax(1.0, fabs(an));
    if (rel > maxrel) maxrel = rel;
    CHECK(rel <= 1e-6, "%s %s %s: FD %.12g analytic %.12g (rel %.3g)", mode, tname, what, fd, an, rel);
}

/* Term energy and its gradients. */
static double term_eval(const term *tm, const ev_tissue *t, const double *pos, const double *bas, double h, double *gp,
                        double *gb, double *gh, double *vir)
{
    int nv2 = 2 * t->nv;
    double *gp2 = malloc(nv2 * sizeof *gp2), *gb2 = malloc(nv2 * sizeof *gb2);
    double gh2, vir2;
    double W1 = ev_vae_energy(&tm->on, t, pos, bas, h, gp, gb, gh, vir);
    double W0 = ev_vae_energy(&tm->off, t, pos, bas, h, gp2, gb2, &gh2, &vir2);
    for (int i = 0; i < nv2; i++) {
        gp[i] -= gp2[i];
        if (tm->on.asymmetric) gb[i] -= gb2[i];
    }
    *gh -= gh2;
    *vir -= vir2;
    free(gp2);
    free(gb2);
    return W1 - W0;
}

static double term_W(const term *tm, ev_tissue *t, const double *pos, const double *bas, double h)
{
    return ev_vae_energy(&tm->on, t, pos, bas, h, NULL, NULL, NULL, NULL) -
           ev_vae_energy(&tm->off, t, pos, bas, h, NULL, NULL, NULL, NULL);
}

static void check_terms(ev_tissue *t, int asym, int general, const char *mode)
{
    ev_vae_params base = {.S0 = 5.8, .gamma = 0.0, .kV = 0.0, .kh = 0.0, .h0 = 0.9, .kP = 0.0, .L0 = 3.9,
                          .asymmetric = asym, .general = general};
    term terms[5];
    for (int k = 0; k < 5; k++) terms[k].on = terms[k].off = base;
    terms[0].name = "volume";
    terms[0].on.kV = 100.0;
    terms[1].name = "surface";
    terms[1].off.S0 = 0.0; /* (S - S0)^2 - S^2 = -2 S0 S + S0^2: the S0-dependent part of the surface term */
    terms[2].name = "lateral";
    terms[2].on.gamma = 0.7;
    terms[3].name = "height";
    terms[3].on.kh = 3.0;
    terms[4].name = "apical-perimeter";
    terms[4].on.kP = 1.5;
    /* the full surface term too: W(kV=0,gamma=0,...) is pure (S - S0)^2 */
    term full = {.name = "surface(full)", .on = base};
    full.off = base;
    full.off.S0 = NAN; /* marker: off-energy 0 */
    int nv2 = 2 * t->nv;
    const double h = 1.1;
    double *gp = malloc(nv2 * sizeof *gp), *gb = malloc(nv2 * sizeof *gb);
    double *pos = malloc(nv2 * sizeof *pos), *bas = malloc(nv2 * sizeof *bas);
    memcpy(pos, t->pos, nv2 * sizeof *pos);
    memcpy(bas, asym ? t->pos_basal : t->pos, nv2 * sizeof *bas);
    for (int k = 0; k < 6; k++) {
        term tm = k < 5 ? terms[k] : full;
        double gh, vir;
        if (k == 5) {
            ev_vae_energy(&tm.on, t, pos, bas, h, gp, gb, &gh, &vir);
            tm.off.kV = 0; /* unused */
        } else {
            term_eval(&tm, t, pos, bas, h, gp, gb, &gh, &vir);
        }
#define WW(P, B, H) (k == 5 ? ev_vae_energy(&tm.on, t, P, B, H, NULL, NULL, NULL, NULL) : term_W(&tm, t, P, B, H))
        const double eps = 1e-6;
        for (int i = 0; i < nv2; i++) {
            double s = pos[i];
            pos[i] = s + eps;
            double wp = WW(pos, bas, h);
            pos[i] = s - eps;
            double wm = WW(pos, bas, h);
            pos[i] = s;
            record((wp - wm) / (2 * eps), gp[i], "d/d apical", mode, tm.name);
            if (!asym) continue;
            s = bas[i];
            bas[i] = s + eps;
            wp = WW(pos, bas, h);
            bas[i] = s - eps;
            wm = WW(pos, bas, h);
            bas[i] = s;
            record((wp - wm) / (2 * eps), gb[i], "d/d basal", mode, tm.name);
        }
        double wp = WW(pos, bas, h + eps), wm = WW(pos, bas, h - eps);
        record((wp - wm) / (2 * eps), gh, "d/dh", mode, tm.name);
        /* free box: r -> lambda r, box -> lambda box */
        double box0[2] = {t->box[0], t->box[1]};
        double *ps = malloc(nv2 * sizeof *ps), *bs = malloc(nv2 * sizeof *bs), wpm[2];
        for (int sgn = 0; sgn < 2; sgn++) {
            double lam = exp(sgn ? -eps : eps);
            for (int i = 0; i < nv2; i++) {
                ps[i] = lam * pos[i];
                bs[i] = lam * bas[i];
            }
            t->box[0] = lam * box0[0];
            t->box[1] = lam * box0[1];
            wpm[sgn] = WW(ps, bs, h);
        }
        t->box[0] = box0[0];
        t->box[1] = box0[1];
        record((wpm[0] - wpm[1]) / (2 * eps), vir, "d/dln(box scale)", mode, tm.name);
        free(ps);
        free(bs);
#undef WW
    }
    free(gp);
    free(gb);
    free(pos);
    free(bas);
}

static void check_projected(ev_tissue *t)
{
    ev_projected_params pp = {.kA = 100.0, .p0 = 3.9};
    int nv2 = 2 * t->nv;
    double *g = malloc(nv2 * sizeof *g), *pos = malloc(nv2 * sizeof *pos);
    /* unit mean area */
    ev_tissue *u = ev_tissue_copy(t);
    double lam = sqrt(u->nc / (u->box[0] * u->box[1]));
    for (int i = 0; i < nv2; i++) pos[i] = lam * u->pos[i];
    u->box[0] *= lam;
    u->box[1] *= lam;
    ev_projected_energy(&pp, u, pos, g);
    const double eps = 1e-6;
    for (int i = 0; i < nv2; i++) {
        double s = pos[i];
        pos[i] = s + eps;
        double wp = ev_projected_energy(&pp, u, pos, NULL);
        pos[i] = s - eps;
        double wm = ev_projected_energy(&pp, u, pos, NULL);
        pos[i] = s;
        record((wp - wm) / (2 * eps), g[i], "d/d position", "projected", "w");
    }
    ev_tissue_free(u);
    free(g);
    free(pos);
}

/* The edge-workspace paths equal the per-cell paths (whose gradients are
 * checked above) to round-off, and their own gradients pass FD too. */
static void check_ws(ev_tissue *t)
{
    ev_prism_ws *ws = ev_prism_ws_alloc(t);
    CHECK(ws != NULL, "workspace: %s", ev_error_message());
    int nv2 = 2 * t->nv;
    double *g0 = malloc(nv2 * sizeof *g0), *g1 = malloc(nv2 * sizeof *g1);
    ev_vae_params p = {.S0 = 5.8, .gamma = 0.7, .kV = 100, .kh = 3, .h0 = 0.9, .kP = 1.5, .L0 = 3.9};
    double gh0, gh1, v0, v1;
    double W0 = ev_vae_energy(&p, t, t->pos, NULL, 1.1, g0, NULL, &gh0, &v0);
    double W1 = ev_vae_energy_ws(&p, t, t->pos, NULL, 1.1, g1, NULL, &gh1, &v1, ws);
    double dg = 0, gm = 0;
    for (int i = 0; i < nv2; i++) {
        dg = fmax(dg, fabs(g1[i] - g0[i]));
        gm = fmax(gm, fabs(g0[i]));
    }
    CHECK(fabs(W1 - W0) <= 1e-13 * fabs(W0), "edge path W %.15g vs cell path %.15g", W1, W0);
    CHECK(dg <= 1e-12 * gm, "edge path gradient differs by %.3g", dg);
    CHECK(fabs(gh1 - gh0) <= 1e-12 * fabs(gh0) && fabs(v1 - v0) <= 1e-12 * fabs(v0), "edge path dW/dh or virial");
    ev_projected_params pp = {.kA = 100.0, .p0 = 3.9};
    double w0 = ev_projected_energy(&pp, t, t->pos, g0), w1 = ev_projected_energy_ws(&pp, t, t->pos, g1, ws);
    dg = gm = 0;
    for (int i = 0; i < nv2; i++) {
        dg = fmax(dg, fabs(g1[i] - g0[i]));
        gm = fmax(gm, fabs(g0[i]));
    }
    CHECK(fabs(w1 - w0) <= 1e-13 * fabs(w0), "projected edge path w %.15g vs %.15g", w1, w0);
    CHECK(dg <= 1e-12 * gm, "projected edge path gradient differs by %.3g", dg);
    /* FD of the edge path directly */
    const double eps = 1e-6;
    ev_vae_energy_ws(&p, t, t->pos, NULL, 1.1, g1, NULL, NULL, NULL, ws);
    for (int i = 0; i < nv2; i++) {
        double s = t->pos[i];
        t->pos[i] = s + eps;
        double wp = ev_vae_energy_ws(&p, t, t->pos, NULL, 1.1, NULL, NULL, NULL, NULL, ws);
        t->pos[i] = s - eps;
        double wm = ev_vae_energy_ws(&p, t, t->pos, NULL, 1.1, NULL, NULL, NULL, NULL, ws);
        t->pos[i] = s;
        record((wp - wm) / (2 * eps), g1[i], "d/d apical", "symmetric/edge-workspace", "W");
    }
    ev_prism_ws_free(ws);
    free(g0);
    free(g1);
}

int main(void)
{
    /* symmetric: disordered apical = basal */
    ev_tissue *t = rx_disordered(6, 4, 0.08, 0.0, 0.5, 0.33, 11);
    CHECK(ev_tissue_validate(t) == EV_OK, "tissue invalid: %s", ev_error_message());
    check_terms(t, 0, 0, "symmetric/closed-form");
    check_terms(t, 0, 1, "symmetric/SM-I");
    check_projected(t);
    check_ws(t);
    ev_tissue_free(t);
    /* asymmetric: random apical/basal offsets */
    t = rx_disordered(6, 4, 0.08, 0.06, 0.47, 0.71, 12);
    CHECK(ev_tissue_validate(t) == EV_OK, "asymmetric tissue invalid: %s", ev_error_message());
    check_terms(t, 1, 1, "asymmetric");
    ev_tissue_free(t);
    fprintf(stderr, "max relative FD error over all terms and modes: %.3g\n", maxrel);
    return ev_test_finish("test_vae_grad");
}
