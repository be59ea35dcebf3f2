/* Sweep analysis on synthetic sweeps with known answers: q_min and q* of the
 * hexagonal lattice (with refined rows and an unconverged step), a
 * disordered-like sweep with q* = 3.855 and q_min = mean qk, the xi window of
 * Eq. 7, energies beside F and W_floppy, and reader errors. */
#include "epivae.h"
#include "../ev_test.h"
#include "fixtures.h"

#include <unistd.h>

static char dir[] = "/tmp/ev_test_sweep_XXXXXX";

static ev_sweep_analysis_data *load(const char *path)
{
    hid_t f;
    ev_sweep_analysis_data *d = NULL;
    if (ev_h5_open_read(path, &f)) return NULL;
    if (ev_h5_check_schema(f, EV_SWEEP_SCHEMA, NULL) || ev_sweep_analysis_read(f, &d)) d = NULL;
    H5Fclose(f);
    return d;
}

int main(void)
{
    CHECK(mkdtemp(dir) != NULL, "mkdtemp");
    char path[512];
    const double q6 = ev_theory_q6();
    enum { NC = 16 };
    double qk[NC];

    /* 1. hexagonal p0 sweep 3.6:4.2:61, then 20 bisection rows around q6
     * appended out of order, and one unconverged row just above q6 whose
     * cells are still off p0 (it must not count as incompatible). */
    {
        for (int k = 0; k < NC; k++) qk[k] = q6;
        enum { NG = 61, NR = 20, N = NG + NR + 1 };
        double p0[N], xi[N];
        int conv[N], ref[N];
        for (int i = 0; i < NG; i++) {
            p0[i] = 3.6 + 0.01 * i;
            ref[i] = 0;
        }
        double lo = 3.72, hi = 3.73;
        for (int i = NG; i < NG + NR; i++) {
            double mid = 0.5 * (lo + hi);
            p0[i] = mid;
            ref[i] = 1;
            if (mid < q6) lo = mid;
            else hi = mid;
        }
        p0[N - 1] = q6 + 1e-7;
        ref[N - 1] = 1;
        for (int i = 0; i < N; i++) {
            xi[i] = 1.0;
            conv[i] = 1;
        }
        conv[N - 1] = 0;
        /* the unconverged row is written as incompatible on purpose */
        fx_sweep s = {N, NC, p0, xi, p0, conv, ref, qk, "p0", "projected", NAN, NAN, -1, 0, NULL};
        snprintf(path, sizeof path, "%s/hex_p0.h5", dir);
        CHECK(fx_write_sweep(path, &s) == EV_OK, "write: %s", ev_error_message());
        ev_sweep_analysis_data *d = load(path);
        CHECK(d != NULL, "read hex sweep: %s", ev_error_message());
        /* make the unconverged row's cells lag behind p0 */
        if (d)
            for (int k = 0; k < NC; k++) d->cell_p[(size_t)(N - 1) * NC + k] = q6 + 0.01;
        /* collapsed sides (0.4.0): counted in converged rows only; files without the dataset give none */
        CHECK(d && d->collapsed_sides == NULL, "a file without /sweep/collapsed_sides has none");
        { /* a file's /sweep/collapsed_sides is a count per state (2 sides in one state: read, not refused) */
            char cpath[600];
            snprintf(cpath, sizeof cpath, "%s/hex_p0_collapsed.h5", dir);
            CHECK(fx_write_sweep(cpath, &s) == EV_OK, "write: %s", ev_error_message());
            int32_t cs[N];
            for (int i = 0; i < N; i++) cs[i] = i == 3 ? 2 : (i == 5 ? 1 : 0);
            hid_t fh = H5Fopen(cpath, H5F_ACC_RDWR, H5P_DEFAULT);
            hsize_t cn[1] = {N};
            CHECK(fh >= 0 && ev_h5_write_int32(fh, "sweep/collapsed_sides", 1, cn, cs) == EV_OK, "add collapsed_sides");
            if (fh >= 0) H5Fclose(fh);
            ev_sweep_analysis_data *dc = load(cpath);
            CHECK(dc && dc->collapsed_sides && dc->collapsed_sides[3] == 2 && dc->collapsed_sides[5] == 1,
                  "collapsed_sides counts read back: %s", dc ? "wrong values" : ev_error_message());
            ev_sweep_analysis_data_free(dc);
            cs[4] = -1;
            fh = H5Fopen(cpath, H5F_ACC_RDWR, H5P_DEFAULT);
            if (fh >= 0) {
                H5Ldelete(fh, "sweep/collapsed_sides", H5P_DEFAULT);
                CHECK(ev_h5_write_int32(fh, "sweep/collapsed_sides", 1, cn, cs) == EV_OK, "rewrite collapsed_sides");
                H5Fclose(fh);
            }
            dc = load(cpath);
            CHECK(dc == NULL && strstr(ev_error_message(), "expected a count"), "a negative count is refused: %s",
                  ev_error_message());
            ev_sweep_analysis_data_free(dc);
        }
        if (d && (d->collapsed_sides = calloc(N, sizeof *d->collapsed_sides))) {
            d->collapsed_sides[2] = 1;
            d->collapsed_sides[N - 1] = 2;
        }
        ev_sweep_analysis_result *r = NULL;
        CHECK(d && ev_sweep_analysis_run(d, EV_SWEEP_ANALYSIS_THRESHOLD, NAN, -1, NAN, 10, &r) == EV_OK, "run: %s",
              ev_error_message());
        if (r) {
            CHECK_CLOSE(r->q_min, q6, 1e-6, "hex q_min = q6");
            CHECK_CLOSE(r->q_star, q6, 1e-4, "hex q* = q6");
            CHECK(r->q_star_lower < q6 && r->q_star >= q6 - EV_SWEEP_ANALYSIS_THRESHOLD, "q* bracket [%.12g, %.12g] holds q6",
                  r->q_star_lower, r->q_star);
            /* steps within the threshold of p0 match: q* sits at most one
             * threshold below q6, the bracket is a few thresholds wide */
            CHECK(r->q_star <= q6 && r->q_star >= q6 - 1e-6, "q* - q6 = %g", r->q_star - q6);
            CHECK(r->q_star_err < 1e-5, "bisection bracket %g", r->q_star_err);
            CHECK_CLOSE(r->q_star_extrap, q6, 1e-9, "extrapolated q*");
            CHECK(r->n_unconverged == 1 && r->cls[N - 1] == -1, "the unconverged row is not classified");
            CHECK(r->n_refined == NR + 1, "refined rows counted: %d", r->n_refined);
            CHECK(r->n_collapsed == 1, "converged rows with collapsed sides: %d", r->n_collapsed);
            CHECK_CLOSE(r->q_star_thr_lo, r->q_star, 1e-6, "q* insensitive to threshold/10");
            CHECK_CLOSE(r->q_star_thr_hi, r->q_star, 1e-5, "q* insensitive to threshold*10");
            CHECK_CLOSE(r->xi_star, q6 / 4, 1e-4, "xi* = q*/4");
            CHECK_CLOSE(r->S0_star, 3 * pow(2.0, -1.0 / 3) * pow(q6, 2.0 / 3), 1e-4, "S0* from q*");
            CHECK(r->step == N - 1 && isnan(r->step_area_mean) == 0, "default step is the last row");
        }
        ev_sweep_analysis_result_free(r);
        ev_sweep_analysis_data_free(d);
    }

    /* 2. disordered-like: qk spread over [3.70, 3.855]; p0 3.6:4.2:601 */
    {
        for (int k = 0; k < NC; k++) qk[k] = 3.70 + 0.155 * k / (NC - 1);
        double mean_q = 0;
        for (int k = 0; k < NC; k++) mean_q += qk[k] / NC;
        enum { N = 601 };
        double p0[N], xi[N];
        for (int i = 0; i < N; i++) {
            p0[i] = 3.6 + 0.001 * i;
            xi[i] = 1;
        }
        fx_sweep s = {N, NC, p0, xi, p0, NULL, NULL, qk, "p0", "projected", NAN, NAN, -1, FX_NO_CELL_AREA, NULL};
        snprintf(path, sizeof path, "%s/dis_p0.h5", dir);
        CHECK(fx_write_sweep(path, &s) == EV_OK, "write: %s", ev_error_message());
        ev_sweep_analysis_data *d = load(path);
        ev_sweep_analysis_result *r = NULL;
        CHECK(d && ev_sweep_analysis_run(d, 1e-6, NAN, 3, NAN, 10, &r) == EV_OK, "run: %s", ev_error_message());
        if (r) {
            CHECK_CLOSE(r->q_min, mean_q, 1e-12, "q_min = mean qk");
            CHECK(r->q_star_lower < 3.855 && r->q_star >= 3.855 - 1e-6, "q* bracket [%g, %g] holds 3.855",
                  r->q_star_lower, r->q_star);
            CHECK_CLOSE(r->q_star, 3.855, 1.0001e-3, "q* on the 0.001 grid");
            CHECK_CLOSE(r->q_star_extrap, 3.855, 1e-9, "extrapolated q*");
            CHECK(r->q_min < r->q_star, "q_min < q*");
            CHECK(r->step == 3 && isnan(r->step_area_mean) && r->h_area == NULL, "no cell_area: no area histogram");
            CHECK(r->n_isolated == 0, "no isolated matches");
        }
        ev_sweep_analysis_result_free(r);
        ev_sweep_analysis_data_free(d);
    }

    /* 3. xi sweep of the hexagonal lattice at S0 = 5.85, gamma = 0: window at
     * Eq. 7 with q = q6; energies equal F (rigid) and W_floppy (compatible). */
    {
        for (int k = 0; k < NC; k++) qk[k] = q6;
        enum { N = 1201 };
        double xi[N];
        for (int i = 0; i < N; i++) xi[i] = 0.4 + 0.001 * i;
        const double S0 = 5.85;
        fx_sweep s = {N, NC, xi, xi, NULL, NULL, NULL, qk, "xi", "projected", S0, 0.0, 0, 0, NULL};
        snprintf(path, sizeof path, "%s/hex_xi.h5", dir);
        CHECK(fx_write_sweep(path, &s) == EV_OK, "write: %s", ev_error_message());
        ev_sweep_analysis_data *d = load(path);
        ev_sweep_analysis_result *r = NULL;
        CHECK(d && ev_sweep_analysis_run(d, 1e-6, q6, -1, 0.93, 10, &r) == EV_OK, "run: %s", ev_error_message());
        double tm, tp;
        ev_theory_window(S0, q6, 0.0, &tm, &tp);
        if (r) {
            CHECK(r->has_window && r->n_windows == 1, "one window");
            CHECK(r->xi_minus_out < tm + 1e-6 && r->xi_minus >= tm - 1e-6, "xi- bracket [%g, %g] holds %g",
                  r->xi_minus_out, r->xi_minus, tm);
            CHECK(r->xi_plus <= tp + 1e-6 && r->xi_plus_out > tp - 1e-6, "xi+ bracket [%g, %g] holds %g", r->xi_plus,
                  r->xi_plus_out, tp);
            CHECK_CLOSE(r->xi_minus_est, tm, 1e-5, "xi- by extrapolation");
            CHECK_CLOSE(r->xi_plus_est, tp, 1e-5, "xi+ by extrapolation");
            CHECK_CLOSE(r->th_xi_minus, tm, 1e-12, "theory window from q_ref");
            CHECK_CLOSE(r->th6_xi_plus, tp, 1e-12, "theory window from q6");
            CHECK(r->floppy_max_dev < 1e-12, "W/nc = W_floppy on the compatible branch (%g)", r->floppy_max_dev);
            CHECK(r->rigid_max_dev < 1e-12, "W/nc = F on the rigid branch (%g)", r->rigid_max_dev);
            CHECK(fabs(d->xi[r->step] - 0.93) < 0.0006, "--xi picks the nearest row");
            CHECK(r->h_area && gsl_histogram_sum(r->h_area) == NC, "area histogram of the step");
            fprintf(stderr, "hex xi sweep S0=5.85: xi- est %.9f (Eq.7 %.9f), xi+ est %.9f (Eq.7 %.9f)\n",
                    r->xi_minus_est, tm, r->xi_plus_est, tp);
        }
        ev_sweep_analysis_result_free(r);
        ev_sweep_analysis_data_free(d);
    }

    /* 4. reader errors name the dataset; optional datasets may be absent */
    {
        double c[3] = {1, 2, 3};
        for (int k = 0; k < NC; k++) qk[k] = q6;
        fx_sweep s = {3, NC, c, c, c, NULL, NULL, qk, "p0", NULL, NAN, NAN, -1, FX_NO_CELL_P, NULL};
        snprintf(path, sizeof path, "%s/missing.h5", dir);
        CHECK(fx_write_sweep(path, &s) == EV_OK, "write: %s", ev_error_message());
        ev_sweep_analysis_data *d = load(path);
        CHECK(d == NULL && strstr(ev_error_message(), "/sweep/cell_p"), "missing cell_p named: %s", ev_error_message());
        ev_sweep_analysis_data_free(d);
        ev_tissue *t = ev_tissue_hex_lattice(4, 4);
        fx_sweep s2 = {3, NC, c, c, c, NULL, NULL, qk, "p0", NULL, NAN, NAN, -1, 0, t};
        snprintf(path, sizeof path, "%s/badinput.h5", dir);
        CHECK(fx_write_sweep(path, &s2) == EV_OK, "write: %s", ev_error_message());
        d = load(path);
        CHECK(d != NULL && d->input && d->input->nc == NC, "input tissue read: %s", ev_error_message());
        CHECK(d && !d->cell_area == 0 && !d->box && !d->height && d->free_box == -1 && isnan(d->S0),
              "optional datasets and attributes absent");
        ev_sweep_analysis_data_free(d);
        ev_tissue_free(t);
        t = ev_tissue_hex_lattice(4, 2);
        s2.input = t;
        CHECK(fx_write_sweep(path, &s2) == EV_OK, "write: %s", ev_error_message());
        d = load(path);
        CHECK(d == NULL && strstr(ev_error_message(), "/input has 8 cells"), "cell count mismatch: %s",
              ev_error_message());
        ev_sweep_analysis_data_free(d);
        ev_tissue_free(t);
    }
    ev_sweep_analysis_data_free(NULL);
    ev_sweep_analysis_result_free(NULL);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd)) fprintf(stderr, "could not remove %s\n", dir);
    return ev_test_finish("test_sweep_analysis");
}
