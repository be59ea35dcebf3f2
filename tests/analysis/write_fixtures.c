/* Writes the inputs of test_analyze_cli.sh into a folder (argv[1]):
 *   hex.h5            8x8 hexagonal tissue
 *   hex_p0.h5         hexagonal p0 sweep 3.6:4.2:61 + 20 bisection rows
 *   hex_xi_N.h5       hexagonal xi sweeps at S0 = S0* + T, T in {0.002 .. 0.04}
 *   gamma_m.h5, gamma_p.h5, gamma_0.h5
 *                     free-box equilibria against gamma (control "gamma") at
 *                     T = -0.01, +0.01 and 0 (exact, fixtures.h)
 *   wrong_schema.h5, no_schema.h5, missing.h5 (sweep without /sweep/cell_p),
 *   notes.txt (not HDF5) */
#include "epivae.h"
#include "fixtures.h"

#include <stdio.h>

static int fail(const char *what)
{
    fprintf(stderr, "write_fixtures: %s: %s\n", what, ev_error_message());
    return 1;
}

int main(int argc, char **argv)
{
    if (argc != 2) return 2;
    char p[1024];
    const char *dir = argv[1];
    const double q6 = ev_theory_q6(), S0s = ev_theory_S0_star(q6, 0), xs = ev_theory_xi_star(q6);
    char *av[] = {"write_fixtures"};

    ev_tissue *t = ev_tissue_hex_lattice(8, 8);
    ev_h5out *o;
    snprintf(p, sizeof p, "%s/hex.h5", dir);
    if (ev_h5out_open(p, &o) || ev_tissue_write_file(o->file, t, "fixture", 1, av) || ev_h5out_commit(o)) return fail(p);
    snprintf(p, sizeof p, "%s/wrong_schema.h5", dir);
    if (ev_h5out_open(p, &o) || ev_h5_write_provenance(o->file, "epivae-other", 1, "fixture", 1, av) ||
        ev_tissue_write(o->file, t) || ev_h5out_commit(o))
        return fail(p);
    snprintf(p, sizeof p, "%s/no_schema.h5", dir);
    if (ev_h5out_open(p, &o) || ev_tissue_write(o->file, t) || ev_h5out_commit(o)) return fail(p);
    snprintf(p, sizeof p, "%s/notes.txt", dir);
    FILE *f = fopen(p, "w");
    if (!f) return 1;
    fputs("not an HDF5 file\n", f);
    fclose(f);

    enum { NC = 4 };
    double qk[NC];
    for (int k = 0; k < NC; k++) qk[k] = q6;
    {
        enum { NG = 61, NR = 20, N = NG + NR };
        double p0[N], xi[N];
        int ref[N];
        for (int i = 0; i < NG; i++) {
            p0[i] = 3.6 + 0.01 * i;
            ref[i] = 0;
            xi[i] = 1;
        }
        double lo = 3.72, hi = 3.73;
        for (int i = NG; i < N; i++) {
            double mid = 0.5 * (lo + hi);
            p0[i] = mid;
            ref[i] = 1;
            xi[i] = 1;
            if (mid < q6) lo = mid;
            else hi = mid;
        }
        fx_sweep s = {N, NC, p0, xi, p0, NULL, ref, qk, "p0", "projected", NAN, NAN, 0, 0, NULL};
        snprintf(p, sizeof p, "%s/hex_p0.h5", dir);
        if (fx_write_sweep(p, &s)) return fail(p);
        s.omit = FX_NO_CELL_P;
        snprintf(p, sizeof p, "%s/missing.h5", dir);
        if (fx_write_sweep(p, &s)) return fail(p);
    }
    {
        /* xi sweeps: 2e-4 grid over xi* +- 0.35 */
        enum { N = 3501 };
        static double xi[N];
        for (int i = 0; i < N; i++) xi[i] = xs - 0.35 + 2e-4 * i;
        const double Ts[] = {0.002, 0.005, 0.01, 0.02, 0.04};
        for (int j = 0; j < 5; j++) {
            fx_sweep s = {N, NC, xi, xi, NULL, NULL, NULL, qk, "xi", "projected", S0s + Ts[j], 0.0, 0, 0, NULL};
            snprintf(p, sizeof p, "%s/hex_xi_%d.h5", dir, j);
            if (fx_write_sweep(p, &s)) return fail(p);
        }
    }
    {
        const double Ts[] = {-0.01, 0.01, 0.0};
        const char *names[] = {"gamma_m", "gamma_p", "gamma_0"};
        for (int j = 0; j < 3; j++) {
            enum { N = 8 };
            double g[N], xi[N];
            double gmax = Ts[j] != 0 ? 0.1 * pow(fabs(Ts[j]), 1.5) : 5e-5;
            for (int i = 0; i < N; i++) {
                g[i] = gmax * (i < 4 ? -(4 - i) : (i - 3)) / 4.0;
                xi[i] = fx_hex_equilibrium(S0s + Ts[j], g[i], 0.3, 2.5);
            }
            /* rows at different gamma: p0 and w0 of each row's own gamma are
             * not expressible with one attribute; p0 from gamma = 0 is fine
             * for the mean-field reading, which uses control and xi only */
            fx_sweep s = {N, NC, g, xi, NULL, NULL, NULL, qk, "gamma", "projected", S0s + Ts[j], NAN, 1, 0, NULL};
            snprintf(p, sizeof p, "%s/%s.h5", dir, names[j]);
            if (fx_write_sweep(p, &s)) return fail(p);
        }
    }
    ev_tissue_free(t);
    return 0;
}
