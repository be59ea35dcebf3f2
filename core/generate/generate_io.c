/* ev_generate_io — see ev_generate_io.h. */
#include "ev_generate_io.h"

#include "ev_h5.h"
#include "ev_ou.h"

int ev_generate_write_params(hid_t f, const ev_generate_desc *d)
{
    const ev_integrate_params *p = d->par;
    const ev_target_params *t = d->target;
    int st = ev_h5_attr_write_string(f, "preset", d->preset);
    if (!st) st = ev_h5_attr_write_int(f, "nx", d->nx);
    if (!st) st = ev_h5_attr_write_int(f, "ny", d->ny);
    if (!st) st = ev_h5_attr_write_double(f, "kA", p->kA);
    if (!st) st = ev_h5_attr_write_double(f, "P0", p->P0);
    if (!st) st = ev_h5_attr_write_double(f, "tau", p->tau);
    if (!st) st = ev_h5_attr_write_double(f, "sigma", p->sigma0);
    if (!st) st = ev_h5_attr_write_double(f, "dt", p->dt);
    if (!st) st = ev_h5_attr_write_double(f, "melt_time", p->melt_time);
    if (!st) st = ev_h5_attr_write_double(f, "quench_rate", p->quench_rate);
    if (!st) st = ev_h5_attr_write_double(f, "relax_time", p->relax_time);
    if (!st) st = ev_h5_attr_write_double(f, "t1_threshold", p->t1_threshold);
    if (!st) st = ev_h5_attr_write_double(f, "t1_length", p->t1_length);
    if (!st) st = ev_h5_attr_write_double(f, "t1_new_edge_length", p->t1_length * p->t1_threshold);
    if (!st) st = ev_h5_attr_write_string(f, "t1_tension", ev_integrate_t1_tension_name(p->t1_tension));
    if (!st) st = ev_h5_attr_write_int(f, "seed", (int64_t)p->seed);
    if (!st) st = ev_h5_attr_write_int(f, "quench_seed", d->has_quench_seed ? (int64_t)d->quench_seed : -1);
    if (!st) st = ev_h5_attr_write_double(f, "history_interval", p->history_interval);
    if (!st) st = ev_h5_attr_write_double(f, "target_d", t->d);
    if (!st) st = ev_h5_attr_write_double(f, "d_tolerance", t->tolerance);
    if (!st) st = ev_h5_attr_write_int(f, "target_max_attempts", t->max_attempts);
    if (!st) st = ev_h5_attr_write_int(f, "target_max_quads", t->max_quads);
    if (!st) st = ev_h5_attr_write_int(f, "target_quench_quads_limit", t->quench_quads_limit);
    if (!st) st = ev_h5_attr_write_double(f, "target_min_side", t->min_side);
    if (!st) st = ev_h5_attr_write_string(f, "rng", ev_ou_rng_kind_name(p->rng));
    return st;
}

int ev_target_write_log(hid_t f, const ev_target_log *tl)
{
    hsize_t n = tl->n;
    int st = ev_h5_write_double(f, "target/quench_rate", 1, &n, tl->rate);
    if (!st) st = ev_h5_write_int64(f, "target/quench_seed", 1, &n, tl->seed);
    if (!st) st = ev_h5_write_double(f, "target/d", 1, &n, tl->d);
    if (!st) st = ev_h5_write_int64(f, "target/quadrilaterals", 1, &n, tl->quads);
    if (!st) st = ev_h5_write_int64(f, "target/quadrilaterals_quench", 1, &n, tl->quads_quench);
    if (!st) st = ev_h5_write_double(f, "target/min_side", 1, &n, tl->min_side);
    if (!st) st = ev_h5_attr_write_int(f, "target_attempts", (int64_t)tl->n);
    if (!st) st = ev_h5_attr_write_int(f, "target_reached", tl->reached);
    return st;
}
