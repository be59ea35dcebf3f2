/* ev_relax — the relaxer's driver: one tissue state, its control value, its
 * relaxation, observables and quasistatic sweeps with bisection refinement
 * (the models: docs/relax3d.md; the tool epivae-relax3d is a thin layer over
 * this).
 *
 * Models: EV_MODEL_VAE, the 3D prism energy of ev_vae (in-plane vertex
 * positions, basal positions in asymmetric mode, the height h and, with
 * free_box, the isotropic box scale are the unknowns); EV_MODEL_PROJECTED,
 * the 2D-projected model of ev_projected (box of area N fixed, unit mean
 * cell area).
 *
 * Controls: EV_CONTROL_XI — the nominal aspect ratio xi = (box area/N)^(3/2);
 * in 3D the box, the positions (apical and basal) are rescaled isotropically
 * and affinely to it and h by the inverse area ratio (volume kept); in the
 * projected model it sets p0 by Eq. 5. EV_CONTROL_P0 (projected only) — p0
 * directly. EV_CONTROL_GAMMA — the lateral tension (at the fixed xi of the
 * parameters; projected: p0 follows Eq. 5).
 *
 * Unknowns seen by the minimizer (and by its max force): vertex positions as
 * 2-vectors; the height as x_h = h sqrt(nv) and the log box scale as
 * x_s = ln(lambda) sqrt(nv), so that their forces are dW/dh / sqrt(nv) and
 * dW/dln(lambda) / sqrt(nv) (a collective coordinate moved with the mean
 * vertex mobility; this keeps its stiffness comparable to a vertex's).
 *
 * Topology is fixed: no T1 transitions (with params cusps a side may end at
 * zero length, a vertex of degree 4: see "Collapsed sides" below). */
#ifndef EV_RELAX_H
#define EV_RELAX_H

#include "ev_minimize.h"
#include "ev_sweep.h"
#include "ev_tissue.h"
#include "ev_vae.h"

#include <signal.h>

enum ev_relax_model { EV_MODEL_VAE = 0, EV_MODEL_PROJECTED };
enum ev_relax_control { EV_CONTROL_XI = 0, EV_CONTROL_P0, EV_CONTROL_GAMMA };

typedef struct ev_relax_params {
    int model;           /* EV_MODEL_VAE or EV_MODEL_PROJECTED */
    ev_vae_params vae;   /* 3D energy; S0 and gamma also set p0 and W of the projected model */
    double kA;           /* projected area modulus */
    int free_box;        /* 3D: also minimize over the isotropic box scale (zero in-plane pressure) */
    double xi;           /* starting / fixed xi (gamma control); NAN = 1 */
    int method;          /* ev_minimize method */
    ev_minimize_opts mopts;
    double ftol;         /* convergence: max force <= ftol */
    long max_steps;      /* iteration cap per state */
    double threshold;    /* compatible when every cell matches p0: max_k |p_k - p0| <= threshold */
    double perturb;      /* random displacement amplitude (0 = none), see ev_relax_perturb */
    unsigned long seed;  /* its mt19937 seed */
    int perturb_once;    /* 1: perturb the first state only; 0: before every relaxation of a sweep */
    int predictor;       /* EV_PREDICT_SECANT: start each sweep state (from the third on) from the secant
                          * extrapolation of the two previous relaxed states; EV_PREDICT_NONE: from the
                          * previous state rescaled affinely. See ev_relax_sweep. */
    int cusps;           /* 1: a side that collapses is resolved as a vertex of degree 4 (ev_relax_minimize);
                          * 0: such a state is reported not converged */
    long critical_budget;/* newton: iterations after which a state not converged is tested for criticality
                          * (see "States at the transition" below); 0 = never */
} ev_relax_params;

/* Default critical budget of the newton minimizer (iterations). */
#define EV_RELAX_CRITICAL_BUDGET 200

enum ev_relax_predictor { EV_PREDICT_NONE = 0, EV_PREDICT_SECANT = 1 };

typedef struct ev_relax ev_relax;

/* NULL when the newton minimizer supports the model of p, else why not. */
const char *ev_relax_newton_unsupported(const ev_relax_params *p);

/* Copy input, rescale it (projected: unit mean area; 3D: to xi, h = 1/A) and
 * allocate the minimizer. NULL on failure (message set). */
ev_relax *ev_relax_alloc(const ev_tissue *input, const ev_relax_params *p);
void ev_relax_free(ev_relax *r); /* NULL is a no-op */

/* Displace every coordinate (apical, and basal independently in asymmetric
 * mode) by a uniform random amount in [-eps, eps] * sqrt(box area/N), eps =
 * params perturb, drawn from the one mt19937 stream seeded with params seed
 * at alloc (so a sweep is reproducible). ev_relax_sweep calls it before every
 * relaxation (or before the first only, with perturb_once): a perfect lattice
 * is a stationary point also where it is unstable, and a state relaxed in the
 * rigid regime is perfect again. */
int ev_relax_perturb(ev_relax *r);

/* Apply a control value (see above). EV_EINVAL if it is out of domain. */
int ev_relax_set_control(ev_relax *r, int control, double value);

/* Relax the current state. converged, max_force, iterations receive the
 * outcome (a state stopped at max_steps, or stalled, has *converged = 0).
 * *stalled (may be NULL) = EV_MIN_STALLED when the method stopped making
 * progress, EV_MIN_MONITORED when it was stopped because an apical side
 * collapsed (shorter than EV_RELAX_COLLAPSED sqrt(A), A = box area / N, at two
 * checks EV_RELAX_COLLAPSE_EVERY iterations apart: a fixed-topology cusp,
 * where no force balance exists), else 0. */
#define EV_RELAX_COLLAPSED 1e-9
#define EV_RELAX_COLLAPSE_EVERY 50
int ev_relax_minimize(ev_relax *r, int *converged, double *max_force, long *iterations, int *stalled);

/* Collapsed sides (params cusps = 1; projected model and symmetric prisms in a
 * fixed box). With the topology fixed, a side the energy drives to zero length
 * ends at a cusp of the perimeter term: W = R(x) + T |x_b - x_a| near it, with
 * R smooth and T = sum over the side's two cells of dW/dP (the side's
 * tension), and no force balance exists in the ordinary sense. Such a point is
 * still a minimum of W when the subgradient condition holds: the net force on
 * the merged pair vanishes and the pull F = (g_a - g_b)/2 of the rest of the
 * energy (g = dR/dx) is no larger than T in every admissible opening
 * direction (a side may reopen only along its direction in the input tissue,
 * q . u0 > 0; the other half-plane would fold its cells). When the collapse
 * monitor stops a run, ev_relax_minimize contracts every side shorter than
 * EV_RELAX_CUSP_CONTRACT sqrt(A) (ev_tissue_contract; longer than the
 * monitor's EV_RELAX_COLLAPSED because Newton's step check can hold a
 * collapsing side at about that length), relaxes the contracted
 * tissue with the same method and tolerance within max_steps /
 * EV_RELAX_CUSP_BUDGET iterations (one that is slow there is critical, like
 * the states next to q*, not held by a cusp); when more sides collapse
 * there, or its budget ends with sides held short, those sides join the
 * contracted set and the contraction is made again from that state with a
 * fresh budget, up to EV_RELAX_CUSP_DEPTH rounds (a cascade is one set, not
 * nested contractions with shrinking budgets); it then
 * puts it back with those sides at zero length and evaluates the condition:
 * the max force of the state is then a bound on the largest vertex norm of
 * the least subgradient, max(f_c, f_c / 2 + max over the sides of max(0,
 * F_adm - T)), with f_c the contracted run's max force (a merged pair's net
 * force is at most f_c / 2; f_c is measured in that run's displacement
 * unknowns, while a gradient recomputed from absolute positions has a
 * round-off floor ~1e-12 at 32 x 32 cells) and F_adm the largest component of
 * F along an admissible direction. The state is converged when that is <=
 * ftol; the number of sides at zero length is reported
 * (ev_relax_collapsed_sides, the sweep's collapsed_sides). When a pull
 * exceeds its tension by more than ftol, every such side is reopened to length
 * EV_RELAX_CUSP_REOPEN sqrt(A) along its best admissible direction and the
 * full tissue is relaxed again (counted in the same depth). A merged group of
 * more than two vertices, a contraction that leaves a cell with fewer than 3
 * sides, or a contracted run that does not converge leaves the state as the
 * monitor stopped it (not converged). Iterations add up over all the runs. */
#define EV_RELAX_CUSP_DEPTH 4
#define EV_RELAX_CUSP_BUDGET 4
#define EV_RELAX_CUSP_CONTRACT 1e-6
#define EV_RELAX_CUSP_REOPEN 1e-4
int ev_relax_collapsed_sides(const ev_relax *r);

/* States at the transition (params critical_budget > 0, newton). A state at
 * the rigidity transition is critical: the lowest curvature of the energy
 * goes to zero (or below: sides shrinking in a cascade make the Hessian
 * indefinite), and no fixed-topology minimizer converges it in any useful
 * number of iterations. ev_relax_sweep gives every state at most
 * critical_budget iterations first. A state not converged then is a
 * critical candidate when its Hessian is soft: the upper bound u of its
 * lowest eigenvalue (translations excluded; EV_RELAX_SOFT_ITERS steps of
 * inverse iteration, ev_newton_lowest_mode) is at most EV_RELAX_SOFT times
 * max|diag H| (u <= 0 included); a stiff state is relaxed on to max_steps.
 * So is a state whose run a collapsed side stopped and whose contracted
 * tissue (see "Collapsed sides") ended unconverged with a soft Hessian: a
 * state of the transition with a side at zero length, not a cusp that fails.
 * In the projected model a candidate's compatibility is then decided
 * (ev_relax_decide, below): a candidate that reaches a compatible state
 * there is that converged state, the others carry decision 0.
 * After the sweep (and its refinement) a candidate is reported critical
 * (status EV_STATUS_CRITICAL, its u / max|diag H| in the row's
 * lowest_curvature) only when it sits at a crossing. A crossing is either
 * a change of the tissue's compatibility: the nearest states on either side
 * of it in sweep order that are not candidates differ in compatibility
 * (ev_relax_compatible), or a change of the set of compatible cells: the
 * candidate is partially compatible (0 < n_compatible < nc) and those two
 * neighbours differ in n_compatible (a first or last state is never at a
 * crossing). Every other candidate is restored and relaxed
 * on to max_steps, and is then converged or capped. So a critical state has
 * three pieces of evidence, each of which can fail: not converged within the
 * budget, a soft or negative lowest curvature, a crossing next to it. */
/* Capped states (newton). After the critical candidates are settled, every
 * state still capped is tried again: from the nearest converged state before
 * it in sweep order, with the control changed in 2, then 4 (2^EV_RELAX_RETRY_DEPTH) equal steps, each relaxed to max_steps from a fresh
 * Hessian; the first run whose last state converges replaces the row
 * (start_control names where it started, iterations add up). A state that
 * none converges stays capped: a defect, reported. */
#define EV_RELAX_RETRY_DEPTH 2
#define EV_RELAX_SOFT 1e-6
#define EV_RELAX_SOFT_ITERS 30

/* Compatibility decided (projected model, newton). Compatible means that a
 * configuration with A_k = 1 and P_k = p0 for every cell exists: a zero of
 * the 2N residuals F of ev_hessian_eval_gauss_newton in the 2 nv vertex
 * coordinates (an underdetermined system), which is then the global minimum
 * w = 0. ev_relax_decide solves F = 0 from the current state by
 * Gauss-Newton steps with ev_newton's Levenberg-Marquardt damping (the
 * Gauss-Newton matrix 2 J^T J is positive semidefinite; its damping picks
 * the short steps in the directions that leave F unchanged) for at most
 * EV_RELAX_DECIDE_ITERS iterations, with collapsed sides not resolved.
 * Where a zero exists near the start the steps converge quadratically;
 * where none does (an incompatible tissue, or a partially compatible band
 * state) they stall, because the residuals cannot all vanish. So the cost
 * of the decision is bounded where full relaxation's diverges.
 * *decided = 1 when the run ends converged (max force <= ftol) at a
 * compatible state (ev_relax_compatible): the state is left there, a
 * converged minimum (*converged = 1, *max_force, *iterations of the run);
 * else *decided = 0, the state is put back as it was (*iterations still
 * counts the run). The minimizer's carry (ev_minimize_carry_save) is put
 * back in both cases, so the relaxations that follow take the steps they
 * would have taken without the decision. EV_EINVAL for another model or
 * method, EV_EINTR when stopped (ev_relax_ckpt stop). */
#define EV_RELAX_DECIDE_ITERS 50
int ev_relax_decide(ev_relax *r, int *decided, int *converged, double *max_force, long *iterations);

/* The outcome codes of a state: enum ev_sweep_status (ev_sweep.h). */

/* Newton, after a converged state: 1 when its Hessian + the damping floor is
 * not positive definite (a stationary point that is not a minimum, e.g. a
 * perfect lattice relaxed without a perturbation where it is unstable), 0
 * when it is a minimum, -1 when not checked (other methods, collapsed sides).
 * One factorization. */
int ev_relax_saddle_check(ev_relax *r);

/* Fill row from the current state (the outcome fields are left alone). */
int ev_relax_observe(ev_relax *r, int control, double value, ev_sweep_row *row);

/* Put the state of a row back (box, positions, height). */
int ev_relax_restore(ev_relax *r, const ev_sweep_row *row);

/* The current state (box, positions, height). */
const ev_tissue *ev_relax_tissue(const ev_relax *r);

/* Energy of the current state: W (3D) or w (projected). */
double ev_relax_energy(ev_relax *r);

/* 1 if every one of the nc cells matches p0: ev_sweep_max_dev(row->cell_p,
 * nc, row->p0) <= threshold (the paper's compatibility; the analyzer's q* uses the same
 * test). */
int ev_relax_compatible(const ev_relax_params *p, const ev_sweep_row *row, int nc);

/* Called after every relaxed state: row just stored, stalled flag, and how
 * many states are done (refinement states count beyond total). A critical
 * candidate is reported with status EV_STATUS_CRITICAL when relaxed; its
 * final status is in the sweep rows when ev_relax_sweep returns (candidates
 * away from a crossing are relaxed on and reported again, done > total). */
typedef void (*ev_relax_report)(void *ctx, const ev_sweep_row *row, int stalled, int done, int total);

/* Quasistatic sweep over values[n] (each state starts from the previous
 * relaxed one; after a state stopped with a collapsed side, which has no
 * force balance, the next starts from the last state that did not end so, if
 * any, without the secant predictor), rows appended to out. With refine_tol > 0 each pair of
 * neighbours classified differently (ev_relax_compatible) is bisected,
 * continuing from the neighbour earlier in sweep order, until the crossing is
 * bracketed within refine_tol; those rows have refined = 1. Finally the rows
 * are sorted into sweep order. */
int ev_relax_sweep(ev_relax *r, int control, const double *values, int n, double refine_tol, ev_sweep *out,
                   ev_relax_report report, void *ctx);

/* Checkpoints of a sweep. A checkpoint file (schema EV_RELAX_CKPT_SCHEMA,
 * docs/relax3d.md) holds the rows finished so far and what the sweep needs
 * to go on exactly: where it is (the next value, the bisection under way,
 * the candidates settled), the state the next relaxation starts from, the
 * perturbation stream and what the minimizer carries from one state to the
 * next (ev_minimize_carry_size). It is written atomically: a temporary file
 * beside path, fsync, rename (ev_h5out sync). */
#define EV_RELAX_CKPT_SCHEMA "epivae-relax3d-checkpoint"
#define EV_RELAX_CKPT_SCHEMA_VERSION 1
typedef struct ev_relax_ckpt {
    const char *path;   /* write checkpoints to this file; NULL: none */
    const char *resume; /* NULL, or a checkpoint to go on from: of the same run (the same parameters,
                         * relaxer state at the start, control, values and refine_tol; else EV_EINVAL) */
    double interval;    /* seconds of wall time from one write to the next, written after the first
                         * state finished that late (0: after every finished state) */
    volatile sig_atomic_t *stop; /* NULL, or a flag (a signal handler sets it): once nonzero, the
                         * relaxation under way stops at its next monitor check (every
                         * EV_RELAX_COLLAPSE_EVERY iterations) or the sweep after the state it is
                         * finishing; the checkpoint of the last finished state is written and
                         * EV_EINTR returned. Nothing is written before the first state finished. */
    int argc;           /* the command line of the run, for the checkpoint's provenance */
    char **argv;
} ev_relax_ckpt;

/* ev_relax_sweep with checkpoints (ck NULL: exactly ev_relax_sweep). With
 * ck->resume, out must be empty: it receives the checkpoint's rows, r the
 * state saved, and the sweep goes on from there; the rows then end the same,
 * bit for bit, as those of the sweep never stopped (report is called for
 * the states still to do only). EV_EINTR when stopped (above), an I/O error
 * of a checkpoint (message names the file), or as ev_relax_sweep. */
int ev_relax_sweep_ckpt(ev_relax *r, int control, const double *values, int n, double refine_tol, ev_sweep *out,
                        ev_relax_report report, void *ctx, const ev_relax_ckpt *ck);

#endif
