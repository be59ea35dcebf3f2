/* The checkpoint of a sweep in memory and its file (relax_sweep.c,
 * relax_ckpt_io.c; the public side is ev_relax_sweep_ckpt in ev_relax.h).
 * Not a public header. */
#ifndef EV_RELAX_CKPT_H
#define EV_RELAX_CKPT_H

#include "ev_relax.h"

#include <stddef.h>
#include <stdint.h>

/* Phases of a sweep, in order. */
enum { EV_CKPT_MAIN = 0, EV_CKPT_REFINE, EV_CKPT_SETTLE, EV_CKPT_DONE };

/* Where a sweep is between two states. */
typedef struct ev_sweep_pos {
    int phase;         /* EV_CKPT_* */
    int next;          /* main: the next value; refine: the pair of rows (next, next + 1) under way;
                        * settle: the next row to look at */
    int base;          /* rows of out before the sweep */
    int good;          /* main: the last row that did not end with a collapsed side (-1: none) */
    int restarted;     /* main: the state was put back to row good after a collapsed one */
    int done;          /* states reported so far */
    int in_pair;       /* refine: a bisection of pair next is under way, with: */
    int lo_row, c_lo;  /*   the row on the earlier side and its compatibility */
    double lo, hi;     /*   the bracket */
} ev_sweep_pos;

/* The state of a sweep after a finished state: its position and the relaxer's
 * state (ev_relax fields of the same names), owned arrays. The rows are the
 * sweep's own (out): after a finished state a sweep only appends rows or
 * changes one once a relaxation has succeeded, so at any stop they are still
 * those of the last finished state. */
typedef struct ev_relax_snap {
    uint64_t fingerprint;   /* of the run (relax_sweep.c) */
    ev_sweep_pos pos;
    int nv;
    double box[2], height;  /* r->t */
    double *position;       /* [nv][2] */
    double *position_basal; /* [nv][2] or NULL */
    double cur_control, gamma, p0, xi; /* r->cur_control, r->p.vae.gamma, r->p0, r->xi */
    int nrelax;
    size_t rng_size;
    unsigned char *rng;     /* [rng_size] gsl_rng_state bytes (mt19937) */
    size_t carry_size;
    double *carry;          /* [carry_size] ev_minimize_carry_save */
    int taken;              /* 1 once it holds a finished state */
} ev_relax_snap;

/* Write snap and the rows of out to path atomically (fsync before the
 * rename), with the provenance of the command line argc, argv. Messages
 * name the file. */
int ev_relax_ckpt_write(const char *path, const ev_relax_snap *snap, const ev_sweep *out, int argc, char **argv);

/* Read a checkpoint into snap, whose arrays are allocated for its relaxer
 * (nv, position_basal, rng_size, carry_size set: a checkpoint of another
 * shape is refused), and its rows into the empty out (same nc, nv,
 * asymmetric). Messages name the file. */
int ev_relax_ckpt_read(const char *path, ev_relax_snap *snap, ev_sweep *out);

#endif
