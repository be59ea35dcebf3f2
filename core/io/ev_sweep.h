/* ev_sweep — a quasistatic sweep in memory: one row per relaxed state, the
 * outcome codes of a state and the compatibility measure. Written and read
 * by ev_sweep_io (the /sweep datasets of docs/FORMAT-sweep.md); no HDF5 here.
 *
 * Ownership: an ev_sweep owns its rows and their arrays. */
#ifndef EV_SWEEP_H
#define EV_SWEEP_H

/* The outcome of a state (the sweep file's /sweep/status). */
enum ev_sweep_status {
    EV_STATUS_CONVERGED = 0,  /* max force <= ftol */
    EV_STATUS_COLLAPSED = 1,  /* converged with sides of zero length (subgradient test, ev_relax.h) */
    EV_STATUS_CRITICAL = 2,   /* at a crossing, soft, not converged within the critical budget */
    EV_STATUS_CAPPED = 3      /* not converged: at max_steps, stalled, or a collapse not resolved */
};
#define EV_SWEEP_STATUS_CODES "0 converged, 1 converged with collapsed sides, 2 critical, 3 capped"

/* The status of a state that was not stopped as critical: capped unless
 * converged, then with collapsed sides or not (also what files before 0.5.0,
 * which lack /sweep/status, are read as). */
static inline int ev_sweep_status_of(int converged, int collapsed_sides)
{
    return !converged ? EV_STATUS_CAPPED : collapsed_sides ? EV_STATUS_COLLAPSED : EV_STATUS_CONVERGED;
}

/* The compatibility criterion of the relaxer and the analyzer (the sweep
 * file's attribute compatibility). */
#define EV_SWEEP_COMPATIBILITY "max_k |p_k - p0| <= threshold"

typedef struct ev_sweep_row {
    double control;     /* the swept value */
    double xi;          /* nominal aspect ratio (box area/N)^(3/2) (projected: the xi that set p0; NAN for p0 sweeps) */
    double p0;          /* preferred renormalized perimeter at this state (Eq. 5, or the swept p0) */
    double energy;      /* total 3D energy W (projected: (w + N w0)/A; NAN without xi) */
    double w;           /* projected energy w (3D runs: A W - N w0) */
    double mean_p;      /* <P_k / sqrt(box area/N)> */
    double box[2];      /* Lx, Ly */
    double height;      /* h (projected: xi^(-2/3); NAN without xi) */
    double max_force;   /* largest force at the end (ev_minimize_force_norm) */
    double xi_measured; /* sqrt(box area/N)/h */
    int converged;      /* 1: max_force <= ftol within max-steps */
    int refined;        /* 1: added by --refine bisection */
    double start_control; /* control value of the relaxed state this one started from (NAN: the input tissue) */
    long iterations;    /* minimizer iterations of this step */
    int collapsed_sides;/* sides of zero length in the state (resolved cusps, ev_relax.h); 0 otherwise */
    int status;         /* enum ev_sweep_status: 0 converged, 1 with collapsed sides, 2 critical, 3 capped */
    double lowest_curvature; /* critical candidates: upper bound of the lowest Hessian eigenvalue / max|diag H|
                              * (translations excluded); NAN where not evaluated */
    int saddle;         /* newton, converged: 1 a stationary point that is not a minimum, 0 a minimum; -1 not checked */
    int n_compatible;   /* cells with |p_k - p0| <= threshold (the relaxer's); -1 unknown (files before 0.6.0) */
    int decision;       /* the compatibility solve (ev_relax_decide) from this state: 1 it reached a compatible
                         * state (the row holds it), 0 it did not (the state is decided incompatible), -1 not made */
    double *cell_p;     /* [nc] P_k / sqrt(box area/N) (apical) */
    double *cell_area;  /* [nc] apical in-plane area A_k */
    double *cell_volume;/* [nc] V_k (projected: NAN, V = 1 by construction) */
    double *position;   /* [nv][2] apical positions */
    double *position_basal; /* [nv][2] or NULL */
    double *cell_p_basal;   /* [nc] basal P_k / sqrt(box area/N), asymmetric only */
    double *cell_q_apical;  /* [nc] apical P/sqrt(A) with the cell's own apical area, asymmetric only */
    double *cell_q_basal;   /* [nc] basal P/sqrt(A), asymmetric only */
} ev_sweep_row;

typedef struct ev_sweep {
    int nc, nv;
    int asymmetric;     /* rows carry basal arrays */
    int n, cap;         /* rows in use, allocated */
    ev_sweep_row *rows;
    char model[32];     /* "vae" or "projected" (reader: root attribute model) */
    char control[32];   /* "xi", "p0", "gamma" (reader: root attribute control) */
} ev_sweep;

ev_sweep *ev_sweep_alloc(int nc, int nv, int asymmetric);
void ev_sweep_free(ev_sweep *s); /* NULL is a no-op */

/* Append a row with its arrays allocated (zeroed); NULL on failure. The
 * pointer is valid until the next append. */
ev_sweep_row *ev_sweep_append(ev_sweep *s);

/* max_k |cell_p[k] - p0| over cell_p [nc] (NAN if any is NAN): the
 * compatibility measure of the relaxer and the analyzer (a state is
 * compatible when it is <= the threshold, EV_SWEEP_COMPATIBILITY). */
double ev_sweep_max_dev(const double *cell_p, int nc, double p0);

/* Stable sort of the rows by direction * control (direction +1 or -1), so
 * that bisection rows fall between their neighbours in sweep order. */
void ev_sweep_sort(ev_sweep *s, int direction);

#endif
