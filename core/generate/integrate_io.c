/* ev_integrate_io — see ev_integrate_io.h. */
#include "ev_integrate_io.h"

#include "ev_error.h"
#include "ev_h5.h"
#include "ev_tissue_io.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The generator's datasets beside the tissue: units and descriptions (docs/FORMAT-generator.md).
 * The 2D APE model's time, tensions and energy are in its own dimensionless units ("1"). */
static const ev_h5_desc generator_desc[] = {
    {"history/time", "1", "time t of the sample (before the step's update)"},
    {"history/sigma", "1", "OU fluctuation amplitude sigma(t)"},
    {"history/energy", "1", "APE energy E at time t, including the line-tension term sum_j dgamma_j l_j"},
    {"history/d", "1", "disorder d = 1 - f6 at time t"},
    {"history/t1_count", "", "cumulative T1 count up to t"},
    {"target/quench_rate", "1", "--target-d attempt: quench rate r_q (inf = instantaneous)"},
    {"target/quench_seed", "", "--target-d attempt: generator seed at the quench (-1: stream continued from the melt)"},
    {"target/d", "1", "--target-d attempt: d = 1 - f6 of its sample (NaN: not relaxed)"},
    {"target/quadrilaterals", "", "--target-d attempt: four-sided cells of its sample (-1: not relaxed)"},
    {"target/quadrilaterals_quench", "", "--target-d attempt: four-sided cells at the end of its quench"},
    {"target/min_side", "V0^(1/3)", "--target-d attempt: its sample's shortest side (NaN: not relaxed)"},
    {"t1_events/time", "1", "--t1-log: time of the step at which the T1 happened, one row per T1 in order"},
    {"t1_events/edge", "", "--t1-log: the edge that flipped, in the run's edge numbering (it keeps its index)"},
    {"t1_events/vertices", "", "--t1-log: [n,2] the edge's end points (vertex indices, kept by the T1)"},
    {"t1_events/cells", "",
     "--t1-log: [n,4] the cells that lost their contact (left, right of the old edge), then those that gained it "
     "(left, right of the new edge)"},
    {"t1_events/length", "V0^(1/3)", "--t1-log: length of the new edge"},
    {"checkpoint/argv", "", "the run's command line, NUL-separated"},
    {"checkpoint/edge_v", "", "running edge numbering: tail and head vertex of each edge [ne,2]"},
    {"checkpoint/edge_c", "", "running edge numbering: left and right cell of each edge [ne,2]"},
    {"checkpoint/cell_e", "", "edge of each cell side [nc,32], -1 padded"},
    {"checkpoint/vert_e", "", "edges at each vertex [nv,16], -1 padded"},
    {"checkpoint/vert_deg", "", "degree of each vertex"},
    {"checkpoint/tension", "1", "OU line tension dgamma_e of each edge"},
    {"checkpoint/rng_state", "", "the random generator's state bytes"},
};

int ev_integrate_describe(hid_t loc)
{
    return ev_h5_describe_table(loc, generator_desc, sizeof generator_desc / sizeof generator_desc[0]);
}

int ev_integrate_write_history(hid_t loc, const ev_integrate *g)
{
    hsize_t n = g->nhist;
    int st = ev_h5_write_double(loc, "history/time", 1, &n, g->h_time);
    if (!st) st = ev_h5_write_double(loc, "history/sigma", 1, &n, g->h_sigma);
    if (!st) st = ev_h5_write_double(loc, "history/energy", 1, &n, g->h_energy);
    if (!st) st = ev_h5_write_double(loc, "history/d", 1, &n, g->h_d);
    if (!st) st = ev_h5_write_int64(loc, "history/t1_count", 1, &n, g->h_t1);
    return st;
}

int ev_integrate_write_t1_log(hid_t loc, const ev_integrate *g)
{
    size_t n = g->n_t1log;
    double *tl = malloc((2 * n + 1) * sizeof *tl);
    int32_t *ec = malloc((7 * n + 1) * sizeof *ec);
    int st = (!tl || !ec) ? ev_error_set(EV_ENOMEM, "out of memory writing the T1 log") : EV_OK;
    for (size_t i = 0; i < n && !st; i++) {
        const ev_integrate_t1 *r = &g->t1log[i];
        tl[i] = r->time;
        tl[n + i] = r->ev.length;
        ec[i] = r->ev.edge;
        for (int k = 0; k < 4; k++) ec[n + 4 * i + (size_t)k] = r->ev.cells[k];
        for (int k = 0; k < 2; k++) ec[5 * n + 2 * i + (size_t)k] = r->ev.vertices[k];
    }
    hsize_t d1[1] = {n}, d2[2] = {n, 2}, d4[2] = {n, 4};
    if (!st) st = ev_h5_write_double(loc, "t1_events/time", 1, d1, tl);
    if (!st) st = ev_h5_write_int32(loc, "t1_events/edge", 1, d1, ec);
    if (!st) st = ev_h5_write_int32(loc, "t1_events/vertices", 2, d2, ec + 5 * n);
    if (!st) st = ev_h5_write_int32(loc, "t1_events/cells", 2, d4, ec + n);
    if (!st) st = ev_h5_write_double(loc, "t1_events/length", 1, d1, tl + n);
    free(tl);
    free(ec);
    return st;
}

/* Read the T1 log of a checkpoint (present when the run logs T1s); indices checked against t. */
static int read_t1_log(hid_t loc, ev_integrate *g)
{
    if (!ev_h5_exists(loc, "t1_events/time")) return EV_OK;
    hsize_t dims[2];
    double *tm = NULL, *len = NULL;
    int64_t *ed = NULL, *ce = NULL, *ve = NULL;
    int st = ev_h5_read_double(loc, "t1_events/time", 1, dims, &tm);
    size_t n = st ? 0 : (size_t)dims[0];
    if (!st && !(st = ev_h5_read_double(loc, "t1_events/length", 1, dims, &len)) && dims[0] != n)
        st = ev_error_set(EV_EFORMAT, "t1_events/length has %llu rows, t1_events/time %zu", (unsigned long long)dims[0], n);
    if (!st && !(st = ev_h5_read_int64(loc, "t1_events/edge", 1, dims, &ed)) && dims[0] != n)
        st = ev_error_set(EV_EFORMAT, "t1_events/edge has %llu rows, t1_events/time %zu", (unsigned long long)dims[0], n);
    if (!st && !(st = ev_h5_read_int64(loc, "t1_events/cells", 2, dims, &ce)) && (dims[0] != n || dims[1] != 4))
        st = ev_error_set(EV_EFORMAT, "t1_events/cells is not [%zu,4]", n);
    if (!st && !(st = ev_h5_read_int64(loc, "t1_events/vertices", 2, dims, &ve)) && (dims[0] != n || dims[1] != 2))
        st = ev_error_set(EV_EFORMAT, "t1_events/vertices is not [%zu,2]", n);
    if (!st && !(g->t1log = malloc((n + 1) * sizeof *g->t1log))) st = ev_error_set(EV_ENOMEM, "out of memory");
    for (size_t i = 0; i < n && !st; i++) {
        ev_integrate_t1 *r = &g->t1log[i];
        if (ed[i] < 0 || ed[i] >= g->t->ne) st = ev_error_set(EV_EFORMAT, "t1_events/edge row %zu out of range", i);
        for (int k = 0; k < 4 && !st; k++)
            if (ce[4 * i + (size_t)k] < 0 || ce[4 * i + (size_t)k] >= g->t->nc)
                st = ev_error_set(EV_EFORMAT, "t1_events/cells row %zu out of range", i);
        for (int k = 0; k < 2 && !st; k++)
            if (ve[2 * i + (size_t)k] < 0 || ve[2 * i + (size_t)k] >= g->t->nv)
                st = ev_error_set(EV_EFORMAT, "t1_events/vertices row %zu out of range", i);
        if (st) break;
        r->time = tm[i];
        r->ev.edge = (int)ed[i];
        for (int k = 0; k < 4; k++) r->ev.cells[k] = (int)ce[4 * i + (size_t)k];
        for (int k = 0; k < 2; k++) r->ev.vertices[k] = (int)ve[2 * i + (size_t)k];
        r->ev.length = len[i];
    }
    if (!st) {
        g->n_t1log = g->t1log_cap = n;
        g->log_t1 = 1;
    }
    free(tm);
    free(len);
    free(ed);
    free(ce);
    free(ve);
    return st;
}

/* ---- checkpoints ---- */

int ev_integrate_write_checkpoint(hid_t loc, const ev_integrate *g)
{
    const ev_tissue *t = g->t;
    const ev_integrate_params *p = &g->par;
    int st = ev_tissue_write(loc, t);
    int32_t *buf = NULL;
    size_t nbuf = (size_t)t->ne * 2;
    if ((size_t)t->nv * EV_MAX_DEGREE > nbuf) nbuf = (size_t)t->nv * EV_MAX_DEGREE;
    if ((size_t)t->nc * EV_MAX_SIDES > nbuf) nbuf = (size_t)t->nc * EV_MAX_SIDES;
    if (!st && !(buf = malloc((nbuf + 1) * sizeof *buf))) st = ev_error_set(EV_ENOMEM, "out of memory");
    hsize_t dims[2];
    if (!st) {
        for (size_t i = 0; i < (size_t)t->ne * 2; i++) buf[i] = t->edge_v[i];
        dims[0] = (hsize_t)t->ne;
        dims[1] = 2;
        st = ev_h5_write_int32(loc, "checkpoint/edge_v", 2, dims, buf);
    }
    if (!st) {
        for (size_t i = 0; i < (size_t)t->ne * 2; i++) buf[i] = t->edge_c[i];
        st = ev_h5_write_int32(loc, "checkpoint/edge_c", 2, dims, buf);
    }
    if (!st) {
        /* rows padded with -1 beyond each cell's sides (deterministic bytes) */
        for (int c2 = 0; c2 < t->nc; c2++)
            for (int j = 0; j < EV_MAX_SIDES; j++)
                buf[(size_t)c2 * EV_MAX_SIDES + j] = j < t->cell_n[c2] ? t->cell_e[(size_t)c2 * EV_MAX_SIDES + j] : -1;
        dims[0] = (hsize_t)t->nc;
        dims[1] = EV_MAX_SIDES;
        st = ev_h5_write_int32(loc, "checkpoint/cell_e", 2, dims, buf);
    }
    if (!st) {
        for (int v = 0; v < t->nv; v++)
            for (int k = 0; k < EV_MAX_DEGREE; k++)
                buf[(size_t)v * EV_MAX_DEGREE + k] = k < t->vert_deg[v] ? t->vert_e[(size_t)v * EV_MAX_DEGREE + k] : -1;
        dims[0] = (hsize_t)t->nv;
        dims[1] = EV_MAX_DEGREE;
        st = ev_h5_write_int32(loc, "checkpoint/vert_e", 2, dims, buf);
    }
    if (!st) {
        for (int v = 0; v < t->nv; v++) buf[v] = t->vert_deg[v];
        dims[0] = (hsize_t)t->nv;
        st = ev_h5_write_int32(loc, "checkpoint/vert_deg", 1, dims, buf);
    }
    if (!st) {
        dims[0] = (hsize_t)t->ne;
        st = ev_h5_write_double(loc, "checkpoint/tension", 1, dims, g->ou->x);
    }
    size_t rsize = 0;
    const void *rstate = ev_ou_rng_state(g->ou, &rsize);
    if (!st) {
        dims[0] = rsize;
        st = ev_h5_write_uint8(loc, "checkpoint/rng_state", 1, dims, rstate);
    }
    if (!st) st = ev_integrate_write_history(loc, g);
    if (!st && g->log_t1) st = ev_integrate_write_t1_log(loc, g);
    if (!st) st = ev_integrate_describe(loc);
    free(buf);
    if (st) return st;
    hid_t c = H5Gopen2(loc, "checkpoint", H5P_DEFAULT);
    if (c < 0) return ev_error_set(EV_EIO, "cannot open group checkpoint");
    st = ev_h5_attr_write_string(c, "rng_name", ev_ou_rng_name(g->ou));
    if (!st) st = ev_h5_attr_write_string(c, "rng", ev_ou_rng_kind_name(p->rng));
    if (!st) st = ev_h5_attr_write_int(c, "step", g->step);
    if (!st) st = ev_h5_attr_write_int(c, "t1_count", g->t1_count);
    if (!st) st = ev_h5_attr_write_int(c, "t1_refused", g->t1_refused);
    if (!st) st = ev_h5_attr_write_int(c, "n_quench", g->n_quench);
    if (!st) st = ev_h5_attr_write_double(c, "kA", p->kA);
    if (!st) st = ev_h5_attr_write_double(c, "P0", p->P0);
    if (!st) st = ev_h5_attr_write_double(c, "tau", p->tau);
    if (!st) st = ev_h5_attr_write_double(c, "sigma", p->sigma0);
    if (!st) st = ev_h5_attr_write_double(c, "dt", p->dt);
    if (!st) st = ev_h5_attr_write_double(c, "melt_time", p->melt_time);
    if (!st) st = ev_h5_attr_write_double(c, "quench_rate", p->quench_rate);
    if (!st) st = ev_h5_attr_write_double(c, "relax_time", p->relax_time);
    if (!st) st = ev_h5_attr_write_double(c, "t1_threshold", p->t1_threshold);
    if (!st) st = ev_h5_attr_write_double(c, "t1_length", p->t1_length);
    if (!st) st = ev_h5_attr_write_string(c, "t1_tension", ev_integrate_t1_tension_name(p->t1_tension));
    if (!st) st = ev_h5_attr_write_int(c, "seed", (int64_t)p->seed);
    if (!st) st = ev_h5_attr_write_double(c, "history_interval", p->history_interval);
    H5Gclose(c);
    return st;
}

/* Read an int dataset of exact shape into an int array. */
static int read_ints(hid_t loc, const char *name, int rank, const hsize_t *want, int *dst)
{
    hsize_t dims[2] = {0, 0};
    int64_t *v = NULL;
    int st = ev_h5_read_int64(loc, name, rank, dims, &v);
    if (st) return st;
    size_t n = 1;
    for (int i = 0; i < rank; i++) {
        if (dims[i] != want[i]) {
            free(v);
            return ev_error_set(EV_EFORMAT, "dataset %s has the wrong shape", name);
        }
        n *= want[i];
    }
    for (size_t i = 0; i < n; i++) {
        if (v[i] < -1 || v[i] > INT32_MAX) {
            free(v);
            return ev_error_set(EV_EFORMAT, "dataset %s holds an out-of-range index", name);
        }
        dst[i] = (int)v[i];
    }
    free(v);
    return EV_OK;
}

static int read_hist_d(hid_t loc, const char *name, size_t *n, double **out)
{
    hsize_t dims[1];
    int st = ev_h5_read_double(loc, name, 1, dims, out);
    if (st) return st;
    if (*n != (size_t)-1 && dims[0] != *n) return ev_error_set(EV_EFORMAT, "history datasets differ in length");
    *n = dims[0];
    return EV_OK;
}

int ev_integrate_read_checkpoint(hid_t loc, ev_integrate **out)
{
    *out = NULL;
    ev_tissue *t = NULL;
    ev_integrate *g = NULL;
    int st;
    if (!ev_h5_exists(loc, "checkpoint/tension")) return ev_error_set(EV_EFORMAT, "not a checkpoint (no /checkpoint/tension)");
    if ((st = ev_tissue_read(loc, &t))) return st;
    ev_integrate_params p;
    ev_integrate_params_default(&p);
    hid_t c = H5Gopen2(loc, "checkpoint", H5P_DEFAULT);
    if (c < 0) {
        ev_tissue_free(t);
        return ev_error_set(EV_EFORMAT, "cannot open group checkpoint");
    }
    int64_t step = 0, t1c = 0, t1r = 0, nq = 0, seed = 0;
    char tname[32], rname[64], kname[32];
    st = ev_h5_attr_read_int(c, "step", &step);
    if (!st) st = ev_h5_attr_read_int(c, "t1_count", &t1c);
    if (!st) st = ev_h5_attr_read_int(c, "t1_refused", &t1r);
    if (!st) st = ev_h5_attr_read_int(c, "n_quench", &nq);
    if (!st) st = ev_h5_attr_read_double(c, "kA", &p.kA);
    if (!st) st = ev_h5_attr_read_double(c, "P0", &p.P0);
    if (!st) st = ev_h5_attr_read_double(c, "tau", &p.tau);
    if (!st) st = ev_h5_attr_read_double(c, "sigma", &p.sigma0);
    if (!st) st = ev_h5_attr_read_double(c, "dt", &p.dt);
    if (!st) st = ev_h5_attr_read_double(c, "melt_time", &p.melt_time);
    if (!st) st = ev_h5_attr_read_double(c, "quench_rate", &p.quench_rate);
    if (!st) st = ev_h5_attr_read_double(c, "relax_time", &p.relax_time);
    if (!st) st = ev_h5_attr_read_double(c, "t1_threshold", &p.t1_threshold);
    if (!st) st = ev_h5_attr_read_double(c, "t1_length", &p.t1_length);
    if (!st) st = ev_h5_attr_read_string(c, "t1_tension", tname, sizeof tname);
    if (!st) st = ev_h5_attr_read_int(c, "seed", &seed);
    if (!st) st = ev_h5_attr_read_double(c, "history_interval", &p.history_interval);
    if (!st) st = ev_h5_attr_read_string(c, "rng_name", rname, sizeof rname);
    if (!st) st = ev_h5_attr_read_string(c, "rng", kname, sizeof kname);
    H5Gclose(c);
    if (st) goto fail;
    p.t1_tension = ev_integrate_t1_tension_parse(tname);
    p.rng = ev_ou_rng_parse(kname);
    if (p.rng < 0) {
        st = ev_error_set(EV_EFORMAT, "unknown generator '%s'", kname);
        goto fail;
    }
    p.seed = (unsigned long)seed;
    if (p.t1_tension < 0) {
        st = ev_error_set(EV_EFORMAT, "unknown t1_tension '%s'", tname);
        goto fail;
    }
    if ((st = ev_integrate_params_check(&p))) goto fail;
    if (!(g = ev_integrate_alloc(t, &p))) {
        st = EV_EFORMAT;
        goto fail;
    }
    ev_tissue_free(t);
    t = g->t;
    /* Restore the running edge numbering. */
    hsize_t w2[2] = {(hsize_t)t->ne, 2}, wc[2] = {(hsize_t)t->nc, EV_MAX_SIDES},
            wv[2] = {(hsize_t)t->nv, EV_MAX_DEGREE}, w1[1] = {(hsize_t)t->nv};
    if ((st = read_ints(loc, "checkpoint/edge_v", 2, w2, t->edge_v)) ||
        (st = read_ints(loc, "checkpoint/edge_c", 2, w2, t->edge_c)) ||
        (st = read_ints(loc, "checkpoint/cell_e", 2, wc, t->cell_e)) ||
        (st = read_ints(loc, "checkpoint/vert_e", 2, wv, t->vert_e)) ||
        (st = read_ints(loc, "checkpoint/vert_deg", 1, w1, t->vert_deg)))
        goto fail_g;
    for (size_t i = 0; i < (size_t)t->ne * 2; i++)
        if (t->edge_v[i] < 0 || t->edge_v[i] >= t->nv || t->edge_c[i] < 0 || t->edge_c[i] >= t->nc) {
            st = ev_error_set(EV_EFORMAT, "checkpoint edge arrays hold out-of-range indices");
            goto fail_g;
        }
    for (int v = 0; v < t->nv; v++)
        if (t->vert_deg[v] < 0 || t->vert_deg[v] > EV_MAX_DEGREE) {
            st = ev_error_set(EV_EFORMAT, "checkpoint vertex degrees out of range");
            goto fail_g;
        }
    if ((st = ev_tissue_validate(t)) || (st = ev_ape_work_bind(g->w, t))) goto fail_g;
    hsize_t dims[1];
    double *ten = NULL;
    if ((st = ev_h5_read_double(loc, "checkpoint/tension", 1, dims, &ten))) goto fail_g;
    if (dims[0] != (hsize_t)t->ne) {
        free(ten);
        st = ev_error_set(EV_EFORMAT, "checkpoint has %llu tensions for %d edges", (unsigned long long)dims[0], t->ne);
        goto fail_g;
    }
    for (int e = 0; e < t->ne; e++)
        if (!isfinite(ten[e])) {
            free(ten);
            st = ev_error_set(EV_EFORMAT, "checkpoint tension %d is not finite", e);
            goto fail_g;
        }
    memcpy(g->ou->x, ten, (size_t)t->ne * sizeof *ten);
    free(ten);
    int64_t *rs = NULL;
    if ((st = ev_h5_read_int64(loc, "checkpoint/rng_state", 1, dims, &rs))) goto fail_g;
    unsigned char *bytes = malloc(dims[0] + 1);
    if (!bytes) {
        free(rs);
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto fail_g;
    }
    for (hsize_t i = 0; i < dims[0]; i++) bytes[i] = (unsigned char)rs[i];
    free(rs);
    st = ev_ou_rng_restore(g->ou, rname, bytes, dims[0]);
    free(bytes);
    if (st) goto fail_g;
    g->step = step;
    g->t1_count = t1c;
    g->t1_refused = t1r;
    g->n_quench = nq;
    if (step < 0 || nq < 0 || step > ev_integrate_total_steps(g)) {
        st = ev_error_set(EV_EFORMAT, "checkpoint step counters out of range");
        goto fail_g;
    }
    /* history */
    size_t nh = (size_t)-1;
    if ((st = read_hist_d(loc, "history/time", &nh, &g->h_time)) || (st = read_hist_d(loc, "history/sigma", &nh, &g->h_sigma)) ||
        (st = read_hist_d(loc, "history/energy", &nh, &g->h_energy)) || (st = read_hist_d(loc, "history/d", &nh, &g->h_d)))
        goto fail_g;
    int64_t *h1 = NULL;
    if ((st = ev_h5_read_int64(loc, "history/t1_count", 1, dims, &h1))) goto fail_g;
    g->h_t1 = h1;
    if (dims[0] != nh) {
        st = ev_error_set(EV_EFORMAT, "history datasets differ in length");
        goto fail_g;
    }
    g->nhist = g->hist_cap = nh;
    if ((st = read_t1_log(loc, g))) goto fail_g;
    *out = g;
    return EV_OK;
fail_g:
    ev_integrate_free(g);
    return st;
fail:
    ev_tissue_free(t);
    return st;
}
