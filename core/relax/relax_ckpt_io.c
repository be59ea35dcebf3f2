/* The checkpoint file of a sweep — see relax_ckpt.h; its layout is in
 * docs/relax3d.md ("Checkpoints"): the provenance, the rows under /sweep
 * (ev_sweep_write) and under /checkpoint the position in the sweep
 * (attributes), the relaxer's state and the minimizer's carry. */
#include "relax_ckpt.h"

#include "ev_error.h"
#include "ev_h5.h"
#include "ev_sweep_io.h"
#include "ev_version.h"

#include <hdf5.h>
#include <stdlib.h>
#include <string.h>

#define PRODUCER "libepivae " EV_VERSION

/* The integer attributes of /checkpoint: name and field of the position. */
#define POS_INTS(X)                                                                                           \
    X("phase", phase) X("next", next) X("base", base) X("good", good) X("restarted", restarted) X("done", done) \
    X("in_pair", in_pair) X("lo_row", lo_row) X("c_lo", c_lo)

static int write_group(hid_t f, const ev_relax_snap *sn)
{
    const hsize_t dv[2] = {(hsize_t)sn->nv, 2}, dr[1] = {(hsize_t)sn->rng_size}, dc[1] = {(hsize_t)sn->carry_size};
    int st = ev_h5_write_double(f, "checkpoint/position", 2, dv, sn->position);
    if (!st && sn->position_basal) st = ev_h5_write_double(f, "checkpoint/position_basal", 2, dv, sn->position_basal);
    if (!st) st = ev_h5_write_uint8(f, "checkpoint/rng_state", 1, dr, sn->rng);
    if (!st && sn->carry_size) st = ev_h5_write_double(f, "checkpoint/carry", 1, dc, sn->carry);
    if (st) return st;
    hid_t g = H5Gopen2(f, "checkpoint", H5P_DEFAULT);
    if (g < 0) return ev_error_set(EV_EIO, "cannot reopen /checkpoint");
    int64_t fp;
    memcpy(&fp, &sn->fingerprint, sizeof fp);
    st = ev_h5_attr_write_int(g, "fingerprint", fp);
#define WI(name, field) if (!st) st = ev_h5_attr_write_int(g, name, sn->pos.field);
    POS_INTS(WI)
#undef WI
    const struct {
        const char *name;
        double v;
    } d[] = {{"lo", sn->pos.lo},         {"hi", sn->pos.hi},        {"box_x", sn->box[0]}, {"box_y", sn->box[1]},
             {"height", sn->height},     {"cur_control", sn->cur_control}, {"gamma", sn->gamma},
             {"p0", sn->p0},             {"xi", sn->xi}};
    for (size_t i = 0; i < sizeof d / sizeof d[0] && !st; i++) st = ev_h5_attr_write_double(g, d[i].name, d[i].v);
    if (!st) st = ev_h5_attr_write_int(g, "nrelax", sn->nrelax);
    if (!st) st = ev_h5_attr_write_int(g, "carry_size", (int64_t)sn->carry_size);
    H5Gclose(g);
    return st;
}

int ev_relax_ckpt_write(const char *path, const ev_relax_snap *sn, const ev_sweep *out, int argc, char **argv)
{
    ev_h5out *o = NULL;
    int st = ev_h5out_open(path, &o);
    if (st) return ev_error_prefix(st, "checkpoint %s", path);
    o->sync = 1;
    st = ev_h5_write_provenance(o->file, EV_RELAX_CKPT_SCHEMA, EV_RELAX_CKPT_SCHEMA_VERSION, PRODUCER, argc, argv);
    if (!st) st = ev_h5_attr_write_string(o->file, "model", out->model);
    if (!st) st = ev_h5_attr_write_string(o->file, "control", out->control);
    if (!st) st = ev_sweep_write(o->file, out);
    if (!st) st = write_group(o->file, sn);
    if (st) {
        ev_h5out_abort(o);
        return ev_error_prefix(st, "checkpoint %s", path);
    }
    st = ev_h5out_commit(o);
    return st ? ev_error_prefix(st, "checkpoint %s", path) : EV_OK;
}

/* A float dataset of exactly m values into dst [m]. */
static int read_exact(hid_t f, const char *name, int rank, size_t m, double *dst)
{
    hsize_t dims[2];
    double *v = NULL;
    int st = ev_h5_read_double(f, name, rank, dims, &v);
    if (st) return st;
    size_t k = rank == 1 ? dims[0] : dims[0] * dims[1];
    if (k != m || (rank == 2 && dims[1] != 2)) st = ev_error_set(EV_EFORMAT, "%s has %zu values, expected %zu", name, k, m);
    else memcpy(dst, v, m * sizeof *dst);
    free(v);
    return st;
}

static int read_group(hid_t f, ev_relax_snap *sn)
{
    const size_t nv2 = (size_t)sn->nv * 2;
    int st = read_exact(f, "checkpoint/position", 2, nv2, sn->position);
    if (!st && (ev_h5_exists(f, "checkpoint/position_basal") != (sn->position_basal != NULL)))
        st = ev_error_set(EV_EFORMAT, "checkpoint/position_basal %s", sn->position_basal ? "is missing" : "is not expected");
    if (!st && sn->position_basal) st = read_exact(f, "checkpoint/position_basal", 2, nv2, sn->position_basal);
    if (!st && sn->carry_size) st = read_exact(f, "checkpoint/carry", 1, sn->carry_size, sn->carry);
    if (st) return st;
    hsize_t dims[1];
    int64_t *rs = NULL;
    if ((st = ev_h5_read_int64(f, "checkpoint/rng_state", 1, dims, &rs))) return st;
    if (dims[0] != sn->rng_size) st = ev_error_set(EV_EFORMAT, "checkpoint/rng_state has %llu bytes, expected %zu",
                                                   (unsigned long long)dims[0], sn->rng_size);
    for (size_t i = 0; i < sn->rng_size && !st; i++) {
        if (rs[i] < 0 || rs[i] > 255) st = ev_error_set(EV_EFORMAT, "checkpoint/rng_state holds a value that is not a byte");
        else sn->rng[i] = (unsigned char)rs[i];
    }
    free(rs);
    if (st) return st;
    hid_t g = H5Gopen2(f, "checkpoint", H5P_DEFAULT);
    if (g < 0) return ev_error_set(EV_EFORMAT, "no /checkpoint group");
    int64_t v = 0;
    st = ev_h5_attr_read_int(g, "fingerprint", &v);
    memcpy(&sn->fingerprint, &v, sizeof v);
#define RI(name, lvalue)                                                                                     \
    if (!st && !(st = ev_h5_attr_read_int(g, name, &v))) {                                                   \
        if (v < -1 || v > 2147483647) st = ev_error_set(EV_EFORMAT, "checkpoint attribute %s out of range", name); \
        else lvalue = (int)v;                                                                                \
    }
#define RPOS(name, field) RI(name, sn->pos.field)
    POS_INTS(RPOS)
    RI("nrelax", sn->nrelax)
#undef RPOS
#undef RI
    if (!st && !(st = ev_h5_attr_read_int(g, "carry_size", &v)) && (size_t)v != sn->carry_size)
        st = ev_error_set(EV_EFORMAT, "checkpoint carry of %lld values, expected %zu (another minimizer?)", (long long)v,
                          sn->carry_size);
    struct {
        const char *name;
        double *v;
    } d[] = {{"lo", &sn->pos.lo},         {"hi", &sn->pos.hi},        {"box_x", &sn->box[0]}, {"box_y", &sn->box[1]},
             {"height", &sn->height},     {"cur_control", &sn->cur_control}, {"gamma", &sn->gamma},
             {"p0", &sn->p0},             {"xi", &sn->xi}};
    for (size_t i = 0; i < sizeof d / sizeof d[0] && !st; i++) st = ev_h5_attr_read_double(g, d[i].name, d[i].v);
    H5Gclose(g);
    return st;
}

/* Move the rows of rs into the empty out (same shape). */
static int take_rows(ev_sweep *out, ev_sweep *rs)
{
    if (rs->nc != out->nc || rs->nv != out->nv || rs->asymmetric != out->asymmetric)
        return ev_error_set(EV_EFORMAT, "the checkpoint's rows are of %d cells, %d vertices%s; the run has %d, %d%s",
                            rs->nc, rs->nv, rs->asymmetric ? " (asymmetric)" : "", out->nc, out->nv,
                            out->asymmetric ? " (asymmetric)" : "");
    ev_sweep_row *rows = out->rows;
    int cap = out->cap;
    out->rows = rs->rows;
    out->n = rs->n;
    out->cap = rs->cap;
    rs->rows = rows;
    rs->n = 0;
    rs->cap = cap;
    return EV_OK;
}

int ev_relax_ckpt_read(const char *path, ev_relax_snap *sn, ev_sweep *out)
{
    hid_t f;
    int st = ev_h5_open_read(path, &f);
    if (st) return ev_error_prefix(st, "%s", path);
    int version = 0;
    ev_sweep *rs = NULL;
    if (!(st = ev_h5_check_schema(f, EV_RELAX_CKPT_SCHEMA, &version)) && version != EV_RELAX_CKPT_SCHEMA_VERSION)
        st = ev_error_set(EV_ESCHEMA, "checkpoint schema version %d, this build reads %d", version,
                          EV_RELAX_CKPT_SCHEMA_VERSION);
    if (!st) st = ev_sweep_read(f, &rs);
    if (!st) st = read_group(f, sn);
    if (!st) st = take_rows(out, rs);
    ev_sweep_free(rs);
    H5Fclose(f);
    if (st) return ev_error_prefix(st, "%s", path);
    sn->taken = 1;
    return EV_OK;
}
