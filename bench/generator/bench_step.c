/* Time per melt step of ev_integrate (sigma = 0.5, T1s on) for an nx x ny
 * lattice: warm up (melt) first, then time. Usage:
 *   bench_step NX NY WARMUP_STEPS TIMED_STEPS [t1_tension [rng]]
 * Prints: N, us/step, T1s/step during the timed part, and the OU share. */
#include "epivae.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

/* CPU time of this thread [s]: robust against other processes sharing the cores. */
static double cpu_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 5) {
        fprintf(stderr, "usage: %s NX NY WARMUP TIMED [zero|keep|redraw|negate [xoshiro256ss-x8|xoshiro256ss|gsl-taus2]]\n", argv[0]);
        return 2;
    }
    int nx = atoi(argv[1]), ny = atoi(argv[2]);
    long warm = atol(argv[3]), timed = atol(argv[4]);
    ev_tissue *t = ev_tissue_hex_lattice(nx, ny);
    ev_integrate_params p;
    ev_integrate_params_default(&p);
    if (argc > 5) p.t1_tension = ev_integrate_t1_tension_parse(argv[5]);
    if (argc > 6) p.rng = ev_ou_rng_parse(argv[6]);
    p.melt_time = 1e9;
    ev_integrate *g = t ? ev_integrate_alloc(t, &p) : NULL;
    if (!g) {
        fprintf(stderr, "%s\n", ev_error_message());
        return 1;
    }
    ev_integrate_run(g, warm, -1);
    int64_t t1 = g->t1_count;
    double w0 = ev_wall_time(), c0 = cpu_time();
    ev_integrate_run(g, timed, -1);
    double w1 = ev_wall_time(), c1 = cpu_time();
    /* OU alone, same number of steps, on a copy of the tensions */
    ev_ou *ou = ev_ou_copy(g->ou);
    double c2 = cpu_time();
    for (long i = 0; i < timed; i++) ev_ou_step(ou, p.dt, 0.5);
    double c3 = cpu_time();
    /* relax-phase step (sigma = 0: no random numbers) */
    ev_integrate *r = ev_integrate_copy(g);
    r->quench_start = r->step; /* sigma = 0 from now on */
    r->n_quench = 0;
    r->n_melt = r->step;
    r->n_relax = timed + 1;
    double c4 = cpu_time();
    ev_integrate_run(r, timed, -1);
    double c5 = cpu_time();
    printf("rng=%s N=%d wall_us_per_step=%.3f cpu_us_per_step=%.3f t1_per_step=%.3f ou_cpu_us_per_step=%.3f "
           "relax_cpu_us_per_step=%.3f d=%.4f\n",
           ev_ou_rng_kind_name(p.rng), t->nc, 1e6 * (w1 - w0) / timed, 1e6 * (c1 - c0) / timed, (double)(g->t1_count - t1) / timed,
           1e6 * (c3 - c2) / timed, 1e6 * (c5 - c4) / timed, ev_tissue_disorder(g->t));
    ev_integrate_free(r);
    ev_ou_free(ou);
    ev_integrate_free(g);
    ev_tissue_free(t);
    return 0;
}
