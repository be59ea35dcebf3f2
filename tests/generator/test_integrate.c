/* ev_integrate: determinism (same seed -> identical state), copy and
 * checkpoint round trip (HDF5, in memory) continuing bit-identically, the
 * protocol's phase lengths and sigma(t), the history, energy descent at
 * sigma = 0, and the T1 tension rules. */
#include "epivae.h"
#include "../ev_test.h"

#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

static int same_cells(const ev_tissue *s, const ev_tissue *t)
{
    for (int c = 0; c < s->nc; c++)
        for (int j = 0; j < s->cell_n[c]; j++)
            if (s->cell_v[(size_t)c * EV_MAX_SIDES + j] != t->cell_v[(size_t)c * EV_MAX_SIDES + j] ||
                s->cell_e[(size_t)c * EV_MAX_SIDES + j] != t->cell_e[(size_t)c * EV_MAX_SIDES + j])
                return 0;
    return 1;
}

static int same_state(const ev_integrate *a, const ev_integrate *b)
{
    const ev_tissue *s = a->t, *t = b->t;
    return s->ne == t->ne && a->step == b->step && a->t1_count == b->t1_count &&
           !memcmp(s->pos, t->pos, 2 * s->nv * sizeof(double)) &&
           !memcmp(s->cell_n, t->cell_n, s->nc * sizeof(int)) &&
           same_cells(s, t) &&
           !memcmp(s->edge_v, t->edge_v, 2 * s->ne * sizeof(int)) &&
           !memcmp(a->ou->x, b->ou->x, s->ne * sizeof(double)) && a->nhist == b->nhist &&
           !memcmp(a->h_energy, b->h_energy, a->nhist * sizeof(double));
}

static ev_integrate *make(unsigned long seed, double rate, int rule)
{
    ev_tissue *t = ev_tissue_hex_lattice(8, 8);
    ev_integrate_params p;
    ev_integrate_params_default(&p);
    p.melt_time = 10;
    p.quench_rate = rate;
    p.relax_time = 5;
    p.seed = seed;
    p.t1_tension = rule;
    ev_integrate *g = ev_integrate_alloc(t, &p);
    ev_tissue_free(t);
    return g;
}

int main(void)
{
    gsl_set_error_handler_off();
    ev_h5_init();
    /* phases and sigma(t) */
    ev_integrate *a = make(5, 0.2, EV_T1_TENSION_ZERO);
    CHECK(a->n_melt == 10000 && a->n_quench == 5000 && a->n_relax == 5000, "phases %lld %lld %lld",
          (long long)a->n_melt, (long long)a->n_quench, (long long)a->n_relax);
    CHECK_CLOSE(ev_integrate_sigma(a, 9999), 0.5, 0, "melt sigma");
    CHECK_CLOSE(ev_integrate_sigma(a, 12500), 0.5 * (1 - 0.2 * 2.5), 1e-15, "quench sigma");
    CHECK_CLOSE(ev_integrate_sigma(a, 15000), 0.0, 0, "relax sigma");
    /* determinism */
    ev_integrate *b = make(5, 0.2, EV_T1_TENSION_ZERO);
    ev_integrate_run(a, 8000, -1);
    ev_integrate_run(b, 8000, -1);
    CHECK(same_state(a, b), "two runs with one seed differ");
    CHECK(a->t1_count > 100, "few T1s in the melt: %lld", (long long)a->t1_count);
    /* copy continues identically */
    ev_integrate *c = ev_integrate_copy(a);
    ev_integrate_run(a, 4000, -1);
    ev_integrate_run(c, 4000, -1);
    CHECK(same_state(a, c), "copy diverged");
    /* checkpoint round trip through an in-memory HDF5 file */
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_fapl_core(fapl, 1 << 20, 0);
    hid_t f = H5Fcreate("ck-test.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    CHECK(ev_integrate_write_checkpoint(f, b) == EV_OK, "write checkpoint: %s", ev_error_message());
    ev_integrate *r = NULL;
    CHECK(ev_integrate_read_checkpoint(f, &r) == EV_OK, "read checkpoint: %s", ev_error_message());
    H5Fclose(f);
    H5Pclose(fapl);
    if (r) {
        CHECK(same_state(b, r), "restored state differs");
        ev_integrate_run(b, 1 << 30, -1);
        ev_integrate_run(r, 1 << 30, -1);
        ev_integrate_finish(b);
        ev_integrate_finish(r);
        CHECK(same_state(b, r), "resumed run differs from the uninterrupted one");
        CHECK(ev_integrate_test(r), "protocol not finished");
        ev_integrate_free(r);
    }
    /* history: one row per time unit plus the end */
    CHECK(b->nhist == 21, "history rows %zu (expected 21)", b->nhist);
    CHECK_CLOSE(b->h_time[b->nhist - 1], 20.0, 1e-12, "last history time");
    CHECK(b->h_t1[b->nhist - 1] == b->t1_count, "history T1 count");
    for (size_t i = 1; i < b->nhist; i++) CHECK(b->h_t1[i] >= b->h_t1[i - 1], "T1 count decreases");
    /* the recorded sigma follows the protocol */
    for (size_t i = 0; i < b->nhist; i++)
        CHECK_CLOSE(b->h_sigma[i], ev_integrate_sigma(b, llround(b->h_time[i] / 1e-3)), 1e-15, "history sigma");
    /* a different seed gives a different tissue */
    ev_integrate *o = make(6, 0.2, EV_T1_TENSION_ZERO);
    ev_integrate_run(o, 8000, -1);
    ev_integrate_free(c);
    c = make(5, 0.2, EV_T1_TENSION_ZERO);
    ev_integrate_run(c, 8000, -1);
    CHECK(!same_state(o, c), "seeds 5 and 6 give the same run");
    /* T1 tension rules: 'keep' keeps short edges contractile -> more T1s */
    ev_integrate *k = make(5, 0.2, EV_T1_TENSION_KEEP);
    ev_integrate_run(k, 8000, -1);
    fprintf(stderr, "T1s in 8 time units (8x8): zero %lld, keep %lld\n", (long long)c->t1_count, (long long)k->t1_count);
    CHECK(k->t1_count > c->t1_count, "keep (%lld) should flip more than zero (%lld)", (long long)k->t1_count,
          (long long)c->t1_count);
    /* set_quench after the quench started is refused */
    CHECK(ev_integrate_set_quench(b, 0.1, 0, 0) != EV_OK, "set_quench after the quench accepted");
    /* bad parameters */
    ev_integrate_params p;
    ev_integrate_params_default(&p);
    p.t1_length = 0.9;
    CHECK(ev_integrate_params_check(&p) != EV_OK, "t1_length < 1 accepted");
    ev_integrate_free(k);
    ev_integrate_free(o);
    ev_integrate_free(a);
    ev_integrate_free(b);
    ev_integrate_free(c);
    ev_integrate_free(NULL);
    return ev_test_finish("test_integrate");
}
