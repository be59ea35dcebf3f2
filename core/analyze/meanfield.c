/* ev_meanfield — see ev_meanfield.h. */
#include "ev_meanfield.h"

#include "ev_error.h"
#include "ev_fit.h"
#include "ev_theory.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double S0, xm, xme, xp, xpe;
} window_point;

typedef struct {
    double S0, gamma, xi;
} eq_point;

struct ev_meanfield {
    double q, xi_star, S0_star;
    window_point *win;
    size_t nwin, capwin;
    eq_point *eq;
    size_t neq, capeq;
};

ev_meanfield *ev_meanfield_alloc(double q)
{
    if (!(q > 0) || !isfinite(q)) {
        ev_error_set(EV_EINVAL, "mean field: the reference q must be > 0, got %g", q);
        return NULL;
    }
    ev_meanfield *m = calloc(1, sizeof *m);
    if (!m) {
        ev_error_set(EV_ENOMEM, "out of memory");
        return NULL;
    }
    m->q = q;
    m->xi_star = ev_theory_xi_star(q);
    m->S0_star = ev_theory_S0_star(q, 0.0);
    return m;
}

void ev_meanfield_free(ev_meanfield *m)
{
    if (!m) return;
    free(m->win);
    free(m->eq);
    free(m);
}

size_t ev_meanfield_n_windows(const ev_meanfield *m) { return m->nwin; }
size_t ev_meanfield_n_equilibria(const ev_meanfield *m) { return m->neq; }

/* grow *p (elements of size sz) so that one more fits */
static int grow(void **p, size_t *cap, size_t n, size_t sz, size_t first)
{
    if (n < *cap) return EV_OK;
    size_t c = *cap ? 2 * *cap : first;
    void *np = realloc(*p, c * sz);
    if (!np) return ev_error_set(EV_ENOMEM, "out of memory");
    *p = np;
    *cap = c;
    return EV_OK;
}

int ev_meanfield_add_window(ev_meanfield *m, double S0, double xi_minus, double xi_minus_err, double xi_plus,
                            double xi_plus_err)
{
    if (!(S0 > m->S0_star) || !isfinite(S0) || !isfinite(xi_minus) || !isfinite(xi_plus))
        return ev_error_set(EV_EINVAL, "mean field: a window needs S0 > S0* = %g and finite edges", m->S0_star);
    int st = grow((void **)&m->win, &m->capwin, m->nwin, sizeof *m->win, 16);
    if (st) return st;
    m->win[m->nwin++] = (window_point){S0, xi_minus, xi_minus_err, xi_plus, xi_plus_err};
    return EV_OK;
}

int ev_meanfield_add_equilibrium(ev_meanfield *m, double S0, double gamma, double xi)
{
    if (!isfinite(S0) || !isfinite(gamma) || !isfinite(xi))
        return ev_error_set(EV_EINVAL, "mean field: an equilibrium point needs finite S0, gamma, xi");
    int st = grow((void **)&m->eq, &m->capeq, m->neq, sizeof *m->eq, 64);
    if (st) return st;
    m->eq[m->neq++] = (eq_point){S0, gamma, xi};
    return EV_OK;
}

int ev_meanfield_add(ev_meanfield *m, const ev_sweep_analysis_data *d, const ev_sweep_analysis_result *r)
{
    int st;
    if (!isfinite(d->S0)) return EV_OK;
    /* (1) a window of a xi sweep at gamma = 0 */
    if (strcmp(d->control_name, "xi") == 0 && d->free_box != 1 && !(isfinite(d->gamma) && fabs(d->gamma) > 1e-12) &&
        isfinite(r->xi_minus_est) && isfinite(r->xi_plus_est) && d->S0 > m->S0_star &&
        (st = ev_meanfield_add_window(m, d->S0, r->xi_minus_est, r->xi_minus_err, r->xi_plus_est, r->xi_plus_err)))
        return st;
    /* (2) equilibrium states against gamma: control "gamma" rows, or one
     * free-box file per gamma (its last converged row) */
    int by_rows = strcmp(d->control_name, "gamma") == 0;
    if (!by_rows && !(d->free_box == 1 && isfinite(d->gamma))) return EV_OK;
    for (int k = d->n - 1; k >= 0; k--) {
        if (!d->converged[k]) continue;
        if ((st = ev_meanfield_add_equilibrium(m, d->S0, by_rows ? d->control[k] : d->gamma, d->xi[k]))) return st;
        if (!by_rows) break;
    }
    return EV_OK;
}

/* ---- the window exponent ---- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The half width's T -> 0 limit (n >= 2 points in any order; sX NULL:
 * unweighted): the fit with the leading correction to scaling, a T^beta
 * (1 + b T), and the local exponents between neighbouring T with their
 * extrapolation; T range of the points. Fits that cannot be made (too few
 * points, equal T) leave their keys out. */
static int write_half_width_limit(size_t n, const double *T, const double *X, const double *sX,
                                  ev_atable_section *s)
{
    double *buf = malloc(7 * n * sizeof *buf);
    if (!buf) return ev_error_set(EV_ENOMEM, "out of memory");
    /* rows (T, X, sX) sorted by T, copied into the columns Ts, Xs, sXs; the
     * rows' space then holds the local exponents lb, le */
    double *rows = buf, *Ts = buf + 3 * n, *Xs = Ts + n, *sXs = Xs + n, *xm = sXs + n;
    double *lb = rows, *le = rows + n;
    for (size_t i = 0; i < n; i++) {
        rows[3 * i] = T[i];
        rows[3 * i + 1] = X[i];
        rows[3 * i + 2] = sX ? sX[i] : NAN;
    }
    qsort(rows, n, 3 * sizeof *rows, cmp_double);
    for (size_t i = 0; i < n; i++) {
        Ts[i] = rows[3 * i];
        Xs[i] = rows[3 * i + 1];
        sXs[i] = rows[3 * i + 2];
    }
    int st;
    ev_fit_corrected c;
    ev_fit_local l;
    if ((st = ev_atable_num(s, "window_T_min", Ts[0])) || (st = ev_atable_num(s, "window_T_max", Ts[n - 1])))
        goto done;
    if (ev_fit_power_law_corrected(n, Ts, Xs, sX ? sXs : NULL, &c) == EV_OK &&
        ((st = ev_atable_num(s, "Xi_half_corr_a", c.a)) || (st = ev_atable_num(s, "Xi_half_corr_a_err", c.a_err)) ||
         (st = ev_atable_num(s, "Xi_half_corr_beta", c.beta)) ||
         (st = ev_atable_num(s, "Xi_half_corr_beta_err", c.beta_err)) ||
         (st = ev_atable_num(s, "Xi_half_corr_b", c.b)) || (st = ev_atable_num(s, "Xi_half_corr_b_err", c.b_err)) ||
         (st = ev_atable_num(s, "Xi_half_corr_chisq", c.chisq)) || (st = ev_atable_int(s, "Xi_half_corr_dof", c.dof))))
        goto done;
    if (ev_fit_local_exponent(n, Ts, Xs, sX ? sXs : NULL, xm, lb, le, &l) == EV_OK) {
        if ((st = ev_atable_num(s, "Xi_half_local_beta0", l.beta0)) ||
            (st = ev_atable_num(s, "Xi_half_local_beta0_err", l.beta0_err)) ||
            (st = ev_atable_num(s, "Xi_half_local_slope", l.slope)) ||
            (st = ev_atable_num(s, "Xi_half_local_slope_err", l.slope_err)) ||
            (st = ev_atable_num(s, "Xi_half_local_a0", l.a0)))
            goto done;
        const char *ln[] = {"T_lo", "T_hi", "T_mean", "beta_local", "beta_local_err"};
        const double *lc[] = {Ts, Ts + 1, xm, lb, le};
        if ((st = ev_atable_table(s, "window_local", 5, ln, n - 1, lc))) goto done;
    }
    st = EV_OK;
done:
    free(buf);
    return st;
}

static int write_window(const ev_meanfield *m, ev_atable_section *s)
{
    size_t n = m->nwin;
    double *buf = malloc(10 * n * sizeof *buf);
    if (!buf) return ev_error_set(EV_ENOMEM, "out of memory");
    double *S0v = buf, *T = buf + n, *Xm = buf + 2 * n, *Xme = buf + 3 * n, *Xp = buf + 4 * n, *Xpe = buf + 5 * n,
           *xm = buf + 6 * n, *xp = buf + 7 * n, *Xh = buf + 8 * n, *Xhe = buf + 9 * n;
    int weighted = 1;
    for (size_t i = 0; i < n; i++) {
        const window_point *w = &m->win[i];
        S0v[i] = w->S0;
        T[i] = w->S0 - m->S0_star;
        xm[i] = w->xm;
        xp[i] = w->xp;
        Xm[i] = m->xi_star - w->xm;
        Xp[i] = w->xp - m->xi_star;
        Xme[i] = w->xme;
        Xpe[i] = w->xpe;
        Xh[i] = 0.5 * (w->xp - w->xm);
        Xhe[i] = 0.5 * hypot(w->xme, w->xpe);
        if (!(Xme[i] > 0 && Xpe[i] > 0)) weighted = 0;
    }
    ev_fit_result fm, fp, fh;
    int s1 = ev_fit_power_law(n, T, Xm, weighted ? Xme : NULL, &fm);
    int s2 = ev_fit_power_law(n, T, Xp, weighted ? Xpe : NULL, &fp);
    int s3 = ev_fit_power_law(n, T, Xh, weighted ? Xhe : NULL, &fh);
    int st = EV_OK;
#define PUT(call)                         \
    do {                                  \
        if ((st = (call))) goto done;     \
    } while (0)
    PUT(ev_atable_int(s, "window_n", (int64_t)n));
    PUT(ev_atable_int(s, "window_weighted", weighted));
    PUT(ev_atable_num(s, "window_theory_a", ev_theory_xi_amplitude()));
    PUT(ev_atable_num(s, "window_theory_beta", 0.5));
    const struct {
        int ok;
        const char *name;
        const ev_fit_result *f;
    } fits[] = {{!s1, "Xi_minus", &fm}, {!s2, "Xi_plus", &fp}, {!s3, "Xi_half", &fh}};
    /* the half width (xi+ - xi-)/2 cancels the O(T) asymmetry of the two
     * branches (the cubic a3): its fit is the cleanest */
    for (int j = 0; j < 3; j++) {
        if (!fits[j].ok) continue;
        char key[64];
        snprintf(key, sizeof key, "%s_a", fits[j].name);
        PUT(ev_atable_num(s, key, fits[j].f->a));
        snprintf(key, sizeof key, "%s_a_err", fits[j].name);
        PUT(ev_atable_num(s, key, fits[j].f->a_err));
        snprintf(key, sizeof key, "%s_beta", fits[j].name);
        PUT(ev_atable_num(s, key, fits[j].f->b));
        snprintf(key, sizeof key, "%s_beta_err", fits[j].name);
        PUT(ev_atable_num(s, key, fits[j].f->b_err));
    }
    const char *wn[] = {"S0", "T", "xi_minus", "xi_plus", "Xi_minus", "Xi_minus_err", "Xi_plus", "Xi_plus_err",
                        "Xi_half", "Xi_half_err"};
    const double *wc[] = {S0v, T, xm, xp, Xm, Xme, Xp, Xpe, Xh, Xhe};
    PUT(ev_atable_table(s, "window", 10, wn, n, wc));
    PUT(write_half_width_limit(n, T, Xh, weighted ? Xhe : NULL, s));
done:
    free(buf);
    return st;
#undef PUT
}

/* ---- susceptibility and critical isotherm ---- */

static int cmp_eq(const void *a, const void *b)
{
    const eq_point *x = a, *y = b;
    if (x->S0 != y->S0) return x->S0 < y->S0 ? -1 : 1;
    return (x->gamma > y->gamma) - (x->gamma < y->gamma);
}

enum { NCHI = 9 }; /* columns of the susceptibility table */

/* Groups of equal S0 (1e-9): one susceptibility row per group of >= 2
 * points; a group at |T| < 1e-6 gives the isotherm instead (its row keeps
 * NAN chi). */
static int write_equilibria(const ev_meanfield *m, ev_atable_section *s, int *any)
{
    size_t npts = m->neq;
    eq_point *pts = malloc(npts * sizeof *pts);
    double *g = malloc(2 * npts * sizeof *g);
    double *cs = malloc(npts * NCHI * sizeof *cs); /* at most npts/2 groups */
    double *tc = malloc(npts * NCHI * sizeof *tc);
    int st = EV_OK;
    if (!pts || !g || !cs || !tc) {
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    memcpy(pts, m->eq, npts * sizeof *pts);
    qsort(pts, npts, sizeof *pts, cmp_eq);
    double *xv = g + npts;
    double amp_m = 0, amp_p = 0;
    int n_m = 0, n_p = 0;
    size_t ng = 0;
    for (size_t a = 0; a < npts;) {
        size_t b = a;
        while (b < npts && fabs(pts[b].S0 - pts[a].S0) < 1e-9) b++;
        size_t k = b - a;
        for (size_t j = 0; j < k; j++) {
            g[j] = pts[a + j].gamma;
            xv[j] = pts[a + j].xi;
        }
        double Tg = pts[a].S0 - m->S0_star;
        if (k >= 2) {
            double *row = cs + ng * NCHI;
            for (int j = 0; j < NCHI; j++) row[j] = NAN;
            row[0] = pts[a].S0;
            row[1] = Tg;
            row[2] = (double)k;
            if (fabs(Tg) < 1e-6) {
                for (size_t j = 0; j < k; j++) xv[j] -= m->xi_star;
                ev_fit_isotherm iso;
                if (ev_fit_critical_isotherm(k, g, xv, &iso) == EV_OK) {
                    *any = 1;
                    if ((st = ev_atable_num(s, "isotherm_S0", pts[a].S0)) ||
                        (st = ev_atable_int(s, "isotherm_n", (int64_t)k)) ||
                        (st = ev_atable_num(s, "isotherm_c", iso.c)) ||
                        (st = ev_atable_num(s, "isotherm_c_err", iso.c_err)) ||
                        (st = ev_atable_num(s, "isotherm_delta", iso.delta)) ||
                        (st = ev_atable_num(s, "isotherm_delta_err", iso.delta_err)) ||
                        (st = ev_atable_num(s, "isotherm_theory_c", ev_theory_isotherm_coefficient())) ||
                        (st = ev_atable_num(s, "isotherm_theory_delta", 3.0)))
                        goto done;
                }
            } else {
                ev_fit_chi ch;
                if (ev_fit_susceptibility(k, g, xv, Tg, &ch) == EV_OK) {
                    *any = 1;
                    row[3] = ch.chi;
                    row[4] = ch.chi_err;
                    row[5] = ch.chi_pos;
                    row[6] = ch.chi_neg;
                    row[7] = ch.amplitude;
                    row[8] = ev_theory_chi(Tg);
                    if (Tg < 0) {
                        amp_m += ch.amplitude;
                        n_m++;
                    } else {
                        amp_p += ch.amplitude;
                        n_p++;
                    }
                }
            }
            ng++;
        }
        a = b;
    }
    if (ng) {
        const double *cols[NCHI];
        for (int j = 0; j < NCHI; j++) {
            for (size_t r = 0; r < ng; r++) tc[(size_t)j * ng + r] = cs[r * NCHI + j];
            cols[j] = tc + (size_t)j * ng;
        }
        const char *cn[] = {"S0", "T", "n", "chi", "chi_err", "chi_gamma_pos", "chi_gamma_neg", "chi_T", "theory_chi"};
        if ((st = ev_atable_table(s, "susceptibility", NCHI, cn, ng, cols))) goto done;
    }
    if (n_m && (st = ev_atable_num(s, "chi_minus_amplitude", amp_m / n_m))) goto done;
    if (n_p && (st = ev_atable_num(s, "chi_plus_amplitude", amp_p / n_p))) goto done;
    if (n_m && n_p &&
        ((st = ev_atable_num(s, "chi_ratio", (amp_m / n_m) / (amp_p / n_p))) ||
         (st = ev_atable_num(s, "chi_ratio_theory", 2.0))))
        goto done;
    if ((n_m || n_p) &&
        ((st = ev_atable_num(s, "chi_minus_amplitude_theory", -pow(3.0, 0.25) / (4 * sqrt(2.0)))) ||
         (st = ev_atable_num(s, "chi_plus_amplitude_theory", -pow(3.0, 0.25) / (8 * sqrt(2.0))))))
        goto done;
done:
    free(pts);
    free(g);
    free(cs);
    free(tc);
    return st;
}

int ev_meanfield_write(const ev_meanfield *m, ev_atable_section *s, int *any)
{
    *any = 0;
    int st;
    if ((st = ev_atable_num(s, "q", m->q)) || (st = ev_atable_num(s, "xi_star", m->xi_star)) ||
        (st = ev_atable_num(s, "S0_star", m->S0_star)))
        return st;
    if (m->nwin >= 2) {
        *any = 1;
        if ((st = write_window(m, s))) return st;
    }
    if (m->neq >= 2 && (st = write_equilibria(m, s, any))) return st;
    return EV_OK;
}
