/* epivae-relax3d — relax 3D VAE prism monolayers or their 2D projection over
 * quasistatic sweeps of the aspect ratio xi, of p0, or of gamma. A thin layer
 * over ev_relax; models and usage in docs/relax3d.md, output in
 * docs/FORMAT-sweep.md. */
#include "epivae.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *prog = "epivae-relax3d";

#define STR_(x) #x
#define STR(x) STR_(x) /* a macro's value as a string literal */
#define CK_INTERVAL 60 /* seconds; defined before usage() so that STR(CK_INTERVAL) is its value */

static void usage(FILE *f)
{
    fprintf(f,
            "Usage: %s INPUT -o OUTPUT [options]\n"
            "Relax a tissue (INPUT: epivae-tissue file, or - for stdin) as 3D VAE prisms or in the\n"
            "2D-projected model, over a quasistatic sweep; write an epivae-sweep file (OUTPUT, - = stdout).\n"
            "\n"
            "Model:\n"
            "  --model vae|projected   3D prisms (default) or the kV -> infinity projection (Eq. 4-5)\n"
            "  --asymmetric            3D: basal vertices independent of apical ones\n"
            "  --general-geometry      3D symmetric: use the SM I triangulated geometry (default: exact prism closed form)\n"
            "  --S0 X                  preferred surface area (required unless --p0-sweep)\n"
            "  --gamma X               lateral tension (default 0)\n"
            "  --kV X                  3D volume modulus (default 100)\n"
            "  --kA X                  projected area modulus (default 100)\n"
            "  --kh X --h0 X           3D height penalty kh (h - h0)^2 per cell (default off; h0 default 1)\n"
            "  --kP X --L0 X           3D apical-perimeter penalty kP (P - L0)^2 per cell (default off)\n"
            "Control (exactly one sweep, or --xi alone for one state):\n"
            "  --xi X                  aspect ratio xi = (box area/N)^(3/2) (fixed xi for --gamma-sweep)\n"
            "  --xi-sweep A:B:N        N values of xi from A to B (up or down)\n"
            "  --p0-sweep A:B:N        projected model: N values of p0 from A to B\n"
            "  --gamma-sweep A:B:N     N values of gamma at the --xi given\n"
            "  --free-box              3D: also minimize over the isotropic box scale (zero in-plane pressure)\n"
            "  --refine TOL            bisect compatible/incompatible crossings to within TOL in the control\n"
            "  --threshold T           compatible when every cell matches p0: max_k |p_k - p0| <= T (default 1e-6)\n"
            "Start:\n"
            "  --perturb EPS           random displacement, uniform in [-EPS, EPS] sqrt(A) per coordinate, before\n"
            "                          every relaxation (a perfect lattice is a stationary point; default 0)\n"
            "  --perturb-once          perturb the first state only\n"
            "  --predictor none|secant start each sweep state from the previous state rescaled affinely (none,\n"
            "                          default) or from the secant extrapolation of the two previous relaxed\n"
            "                          states (secant; not with --free-box)\n"
            "  --seed S                seed of the perturbation (default 1)\n"
            "  --cusps resolve|off     a side that collapses to zero length: resolve it as a vertex of degree 4\n"
            "                          (relax the contracted tissue, test the subgradient condition; projected\n"
            "                          model and symmetric prisms in a fixed box; default) or stop there, not\n"
            "                          converged (off)\n"
            "Minimizer:\n"
            "  --minimizer M           auto (default: newton where it applies, else fire), fire, cg (GSL\n"
            "                          conjugate_pr), bfgs (GSL vector_bfgs2), euler (explicit), lbfgs (own\n"
            "                          L-BFGS), newton (damped Newton with the sparse analytic Hessian; not with\n"
            "                          --general-geometry)\n"
            "  --ftol F                converged when max force <= F (default 1e-12 projected, 1e-10 3D)\n"
            "  --max-steps N           iteration cap per state (default 1000000, newton 2000); a capped state is\n"
            "                          reported\n"
            "  --critical-budget N     newton: a state not converged after N iterations whose Hessian is soft is\n"
            "                          stopped there, and reported critical if it sits at a crossing (else\n"
            "                          relaxed on to --max-steps); default " STR(EV_RELAX_CRITICAL_BUDGET) ", 0 = off\n"
            "  --dt X                  FIRE initial step (0.02) / Euler step (1e-3)\n"
            "  --dt-max X              FIRE largest step (default 0.2)\n"
            "  --dt-stiffness C        FIRE: cap dt-max at C/sqrt(lambda_max), lambda_max estimated at the start\n"
            "                          of every relaxation (default 1.25; 0 = off)\n"
            "Other:\n"
            "  -o, --output FILE|-     output sweep file (required; - = stdout, refused when it is a terminal)\n"
            "  --checkpoint FILE       write the finished states and what the sweep needs to go on to FILE (atomically),\n"
            "                          every --checkpoint-interval and on SIGTERM/SIGINT (then exit 143/130); removed\n"
            "                          once the output is written\n"
            "  --checkpoint-interval S seconds between two checkpoints (default " STR(CK_INTERVAL) "; 0 = after every state)\n"
            "  --resume FILE           go on from the checkpoint FILE of this same command: the output is the same,\n"
            "                          byte for byte, as that of the run never stopped\n"
            "  --progress | --quiet    force / silence progress on stderr (warnings are always printed)\n"
            "  -h, --help, --version\n"
            "Long options take --opt=value or --opt value and any unique prefix; -- ends the options.\n",
            prog);
}


typedef struct report_ctx {
    ev_progress prog;
    const char *cname;
    double ftol;
    long max_steps;
    int cusps;          /* collapsed sides are resolved (rp.cusps and a model that supports it) */
    long stop_after;    /* test hook EPIVAE_STOP_AFTER=N: SIGTERM to itself after the N-th finished state */
    int n_candidates;   /* progress: critical candidates so far (a state is reported so when first relaxed) */
} report_ctx;


static void report(void *vctx, const ev_sweep_row *row, int stalled, int done, int total)
{
    report_ctx *c = vctx;
    if (row->saddle == 1) {
        if (c->prog.enabled && c->prog.last >= 0) fputc('\n', stderr);
        fprintf(stderr, "%s: warning: state at %s = %.10g is a stationary point but not a minimum (its Hessian is "
                        "indefinite; saddle = 1): a perfect lattice needs --perturb\n",
                prog, c->cname, row->control);
    }
    if (!row->converged && row->status != EV_STATUS_CRITICAL) {
        if (c->prog.enabled && c->prog.last >= 0) fputc('\n', stderr);
        if (stalled == EV_MIN_MONITORED)
            fprintf(stderr, "%s: warning: state at %s = %.10g NOT converged: a side collapsed to zero length (below "
                            STR(EV_RELAX_COLLAPSED) " sqrt(A); fixed topology, no force balance%s) after %ld "
                            "iterations, max force %.3g > ftol %.3g (converged = 0)\n",
                    prog, c->cname, row->control, c->cusps ? "; not resolved as a vertex of degree 4" : "",
                    row->iterations, row->max_force, c->ftol);
        else if (stalled)
            fprintf(stderr, "%s: warning: state at %s = %.10g NOT converged: the minimizer stalled after %ld iterations "
                            "with max force %.3g > ftol %.3g (converged = 0)\n",
                    prog, c->cname, row->control, row->iterations, row->max_force, c->ftol);
        else
            fprintf(stderr, "%s: warning: state at %s = %.10g NOT converged: stopped at max-steps %ld with max force "
                            "%.3g > ftol %.3g (converged = 0)\n",
                    prog, c->cname, row->control, c->max_steps, row->max_force, c->ftol);
    }
    c->n_candidates += row->status == EV_STATUS_CRITICAL;
    char extra[200];
    snprintf(extra, sizeof extra, "%s=%.6g <p>=%.8f it=%ld%s, critical candidates %d", c->cname, row->control,
             row->mean_p, row->iterations, row->refined ? " (refine)" : "", c->n_candidates);
    ev_progress_update(&c->prog, "relax3d", done > total ? total : done, total, extra);
    if (c->stop_after > 0 && done == c->stop_after) raise(SIGTERM);
}

/* With --checkpoint the sweep stops itself and writes its checkpoint (ev_relax_ckpt stop), also at
 * a repeated SIGTERM (a batch system may send one to every process of a job); else, or at a second
 * SIGINT, the run ends here. */
static volatile sig_atomic_t got_signal, defer_signal;

static void on_signal(int sig)
{
    if (defer_signal && (!got_signal || sig == SIGTERM)) {
        if (!got_signal) got_signal = sig;
        return;
    }
    ev_h5out_unlink_pending();
    _exit(sig == SIGINT ? EV_EXIT_SIGINT : EV_EXIT_SIGTERM);
}

/* argv without the options of checkpoints (NAME VALUE or NAME=VALUE): the output's provenance is
 * that of the run as if never stopped. Returns the new argc. */
static int drop_checkpoint_options(int argc, char **argv)
{
    static const char *const names[] = {"--checkpoint", "--checkpoint-interval", "--resume"};
    int k = 0;
    for (int i = 0; i < argc; i++) {
        int drop = 0;
        for (size_t j = 0; j < sizeof names / sizeof names[0] && !drop; j++) {
            size_t l = strlen(names[j]);
            if (strcmp(argv[i], names[j]) == 0) drop = 2;
            else if (strncmp(argv[i], names[j], l) == 0 && argv[i][l] == '=') drop = 1;
        }
        if (drop == 2 && i + 1 < argc) i++;
        if (!drop) argv[k++] = argv[i];
    }
    argv[k] = NULL;
    return k;
}

static int write_group_tissue(hid_t file, const char *name, const ev_tissue *t)
{
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    H5Pset_obj_track_times(gcpl, 0);
    hid_t g = H5Gcreate2(file, name, H5P_DEFAULT, gcpl, H5P_DEFAULT);
    H5Pclose(gcpl);
    if (g < 0) return ev_error_set(EV_EIO, "cannot create group /%s", name);
    int st = ev_tissue_write(g, t);
    H5Gclose(g);
    return st;
}

enum {
    O_MODEL = 256, O_ASYM, O_GENERAL, O_S0, O_GAMMA, O_KV, O_KA, O_KH, O_H0, O_KP, O_L0, O_XI, O_XISW, O_P0SW,
    O_GSW, O_FREE, O_REFINE, O_THRESH, O_PERTURB, O_SEED, O_MIN, O_FTOL, O_MAXS, O_DT, O_DTMAX, O_PONCE, O_DTS,
    O_PRED, O_CUSPS, O_CRIT, O_CKPT, O_CKINT, O_RESUME
};

static const ev_cli_opt opts[] = {
    {"model", 1, O_MODEL},         {"asymmetric", 0, O_ASYM},      {"general-geometry", 0, O_GENERAL},
    {"S0", 1, O_S0},               {"gamma", 1, O_GAMMA},          {"kV", 1, O_KV},
    {"kA", 1, O_KA},               {"kh", 1, O_KH},                {"h0", 1, O_H0},
    {"kP", 1, O_KP},               {"L0", 1, O_L0},                {"xi", 1, O_XI},
    {"xi-sweep", 1, O_XISW},       {"p0-sweep", 1, O_P0SW},        {"gamma-sweep", 1, O_GSW},
    {"free-box", 0, O_FREE},       {"refine", 1, O_REFINE},        {"threshold", 1, O_THRESH},
    {"perturb", 1, O_PERTURB},     {"seed", 1, O_SEED},            {"minimizer", 1, O_MIN},
    {"ftol", 1, O_FTOL},           {"max-steps", 1, O_MAXS},       {"dt", 1, O_DT},
    {"dt-max", 1, O_DTMAX},        {"perturb-once", 0, O_PONCE},   {"dt-stiffness", 1, O_DTS},
    {"predictor", 1, O_PRED},      {"cusps", 1, O_CUSPS},          {"critical-budget", 1, O_CRIT},
    {"checkpoint", 1, O_CKPT},     {"checkpoint-interval", 1, O_CKINT}, {"resume", 1, O_RESUME},
    {NULL, 0, 0}};

/* The options as given (NAN / -1: not given). */
typedef struct args {
    const char *input, *sweep_opt;
    int model, asym, general, free_box, perturb_once, predictor, cusps;
    double S0, gamma, kV, kA, kh, h0, kP, L0, dt_stiff;
    double xi, refine, threshold, perturb, ftol, dt, dt_max;
    int have_kV, have_kA, have_kh, have_h0, have_kP, have_L0;
    long seed, max_steps, nsweep, critical_budget;
    double a, b; /* sweep from a to b in nsweep values */
    int control, nsweeps, method; /* method -1: auto */
    int method_auto;              /* --minimizer auto (or none) was given */
    const char *ck_path, *resume; /* --checkpoint, --resume (NULL: not given) */
    double ck_interval;           /* --checkpoint-interval [s] */
} args;

static void on_option(void *ctx, int c, const char *opt, const char *arg)
{
    args *g = ctx;
    switch (c) {
    case O_MODEL:
        if (strcmp(arg, "vae") == 0) g->model = EV_MODEL_VAE;
        else if (strcmp(arg, "projected") == 0) g->model = EV_MODEL_PROJECTED;
        else ev_usage_error(prog, "--model must be vae or projected, got '%s'", arg);
        break;
    case O_ASYM: g->asym = 1; break;
    case O_GENERAL: g->general = 1; break;
    case O_S0: g->S0 = ev_opt_double(prog, opt, arg); break;
    case O_GAMMA: g->gamma = ev_opt_double(prog, opt, arg); break;
    case O_KV: g->kV = ev_opt_nonnegative(prog, opt, arg); g->have_kV = 1; break;
    case O_KA: g->kA = ev_opt_nonnegative(prog, opt, arg); g->have_kA = 1; break;
    case O_KH: g->kh = ev_opt_nonnegative(prog, opt, arg); g->have_kh = 1; break;
    case O_H0: g->h0 = ev_opt_positive(prog, opt, arg); g->have_h0 = 1; break;
    case O_KP: g->kP = ev_opt_nonnegative(prog, opt, arg); g->have_kP = 1; break;
    case O_L0: g->L0 = ev_opt_positive(prog, opt, arg); g->have_L0 = 1; break;
    case O_XI: g->xi = ev_opt_positive(prog, opt, arg); break;
    case O_XISW: case O_P0SW: case O_GSW:
        if (ev_parse_range(arg, &g->a, &g->b, &g->nsweep))
            ev_usage_error(prog, "%s needs A:B:N with finite A, B and an integer N >= 1, got '%s'", opt, arg);
        if (g->nsweep > 100000000L) ev_usage_error(prog, "%s: N = %ld steps is too many", opt, g->nsweep);
        g->control = c == O_XISW ? EV_CONTROL_XI : c == O_P0SW ? EV_CONTROL_P0 : EV_CONTROL_GAMMA;
        g->sweep_opt = c == O_XISW ? "--xi-sweep" : c == O_P0SW ? "--p0-sweep" : "--gamma-sweep";
        g->nsweeps++;
        if (c == O_XISW && !(g->a > 0 && g->b > 0)) ev_usage_error(prog, "--xi-sweep: xi must be positive, got '%s'", arg);
        break;
    case O_FREE: g->free_box = 1; break;
    case O_REFINE: g->refine = ev_opt_positive(prog, opt, arg); break;
    case O_THRESH: g->threshold = ev_opt_positive(prog, opt, arg); break;
    case O_PERTURB: g->perturb = ev_opt_nonnegative(prog, opt, arg); break;
    case O_DTS: g->dt_stiff = ev_opt_nonnegative(prog, opt, arg); break;
    case O_PONCE: g->perturb_once = 1; break;
    case O_CUSPS:
        if (strcmp(arg, "resolve") == 0) g->cusps = 1;
        else if (strcmp(arg, "off") == 0) g->cusps = 0;
        else ev_usage_error(prog, "--cusps must be resolve or off, got '%s'", arg);
        break;
    case O_PRED:
        if (strcmp(arg, "secant") == 0) g->predictor = EV_PREDICT_SECANT;
        else if (strcmp(arg, "none") == 0) g->predictor = EV_PREDICT_NONE;
        else ev_usage_error(prog, "--predictor must be secant or none, got '%s'", arg);
        break;
    case O_SEED: g->seed = ev_opt_long(prog, opt, arg, 0, 4294967295L); break;
    case O_MIN:
        g->method = strcmp(arg, "auto") == 0 ? -1 : ev_minimize_method_from_name(arg);
        if (g->method < 0 && strcmp(arg, "auto") != 0)
            ev_usage_error(prog, "--minimizer must be auto, fire, cg, bfgs, euler, lbfgs or newton, got '%s'", arg);
        break;
    case O_CRIT: g->critical_budget = ev_opt_long(prog, opt, arg, 0, 1000000000000L); break;
    case O_FTOL: g->ftol = ev_opt_positive(prog, opt, arg); break;
    case O_MAXS: g->max_steps = ev_opt_long(prog, opt, arg, 1, 1000000000000L); break;
    case O_DT: g->dt = ev_opt_positive(prog, opt, arg); break;
    case O_DTMAX: g->dt_max = ev_opt_positive(prog, opt, arg); break;
    case O_CKPT: g->ck_path = arg; break;
    case O_CKINT: g->ck_interval = ev_opt_nonnegative(prog, opt, arg); break;
    case O_RESUME: g->resume = arg; break;
    }
}

static void args_default(args *g)
{
    *g = (args){.predictor = EV_PREDICT_NONE, .cusps = 1, .model = EV_MODEL_VAE, .S0 = NAN, .gamma = 0.0,
                .kV = 100.0, .kA = 100.0, .kh = 0.0, .h0 = 1.0, .kP = 0.0, .L0 = NAN, .dt_stiff = NAN,
                .xi = NAN, .refine = 0.0, .threshold = 1e-6, .perturb = 0.0, .ftol = NAN, .dt = NAN,
                .dt_max = NAN, .seed = 1, .max_steps = -1, .critical_budget = -1, .a = NAN, .b = NAN,
                .control = -1, .method = -1, .ck_interval = CK_INTERVAL};
}

/* The combinations of options that make no run: usage errors. */
static void check_args(args *g, const ev_cli *cli, int first, int argc, char **argv)
{
    if (first >= argc) ev_usage_error(prog, "no INPUT tissue given (a file, or - for stdin)");
    if (first + 1 < argc) ev_usage_error(prog, "one INPUT only, got also '%s'", argv[first + 1]);
    g->input = argv[first];
    if (!cli->output) ev_usage_error(prog, "no output given (-o FILE, or -o - for stdout)");
    ev_cli_check_output(cli);
    if ((g->ck_path && strcmp(g->ck_path, "-") == 0) || (g->resume && strcmp(g->resume, "-") == 0))
        ev_usage_error(prog, "--checkpoint and --resume need a file, not -");
    if (g->nsweeps > 1) ev_usage_error(prog, "give one sweep only (--xi-sweep, --p0-sweep or --gamma-sweep)");
    if (g->nsweeps == 0) {
        if (!isfinite(g->xi))
            ev_usage_error(prog, "no control: give --xi X or one of --xi-sweep, --p0-sweep, --gamma-sweep");
        g->control = EV_CONTROL_XI;
        g->a = g->b = g->xi;
        g->nsweep = 1;
        g->sweep_opt = "--xi";
    } else if (g->control == EV_CONTROL_XI && isfinite(g->xi)) {
        ev_usage_error(prog, "--xi and --xi-sweep exclude each other");
    } else if (g->control == EV_CONTROL_P0 && isfinite(g->xi)) {
        ev_usage_error(prog, "--xi has no meaning in a --p0-sweep");
    } else if (g->control == EV_CONTROL_GAMMA && !isfinite(g->xi)) {
        ev_usage_error(prog, "--gamma-sweep needs the fixed aspect ratio --xi X");
    }
    const int proj = g->model == EV_MODEL_PROJECTED;
    if (g->control == EV_CONTROL_P0 && !proj) ev_usage_error(prog, "--p0-sweep needs --model projected");
    if (proj && (g->asym || g->general || g->free_box || g->have_kV || g->have_kh || g->have_h0 || g->have_kP ||
                 g->have_L0))
        ev_usage_error(prog, "--asymmetric, --general-geometry, --free-box, --kV, --kh, --h0, --kP, --L0 apply to "
                             "--model vae only");
    if (!proj && g->have_kA) ev_usage_error(prog, "--kA applies to --model projected only");
    if (!isfinite(g->S0) && !(proj && g->control == EV_CONTROL_P0))
        ev_usage_error(prog, "--S0 is required (only a projected --p0-sweep does without it)");
    if (proj && g->control == EV_CONTROL_P0 && (isfinite(g->S0) || g->gamma != 0.0))
        ev_usage_error(prog, "a --p0-sweep takes p0 directly: --S0 and --gamma have no meaning there");
    if (g->kP > 0 && !g->have_L0) ev_usage_error(prog, "--kP needs the preferred apical perimeter --L0");
}

/* The options mapped to the relaxer's parameters, the defaults that depend
 * on the model and the method filled in (g->method, max_steps, ftol,
 * critical_budget are resolved in place). */
static void map_params(args *g, ev_relax_params *rp)
{
    const int proj = g->model == EV_MODEL_PROJECTED;
    if (!isfinite(g->ftol)) g->ftol = proj ? 1e-12 : 1e-10;
    memset(rp, 0, sizeof *rp);
    rp->model = g->model;
    rp->vae.S0 = g->S0;
    rp->vae.gamma = g->gamma;
    rp->vae.kV = g->kV;
    rp->vae.kh = g->kh;
    rp->vae.h0 = g->h0;
    rp->vae.kP = g->kP;
    rp->vae.L0 = g->kP > 0 ? g->L0 : 0.0;
    rp->vae.asymmetric = g->asym;
    rp->vae.general = g->general;
    rp->kA = g->kA;
    rp->free_box = g->free_box;
    rp->xi = g->control == EV_CONTROL_XI ? g->a : g->xi;
    int method = g->method;
    if (method < 0) method = ev_relax_newton_unsupported(rp) ? EV_MIN_FIRE : EV_MIN_NEWTON;
    g->method = method;
    if (g->max_steps < 0) g->max_steps = method == EV_MIN_NEWTON ? 2000 : 1000000; /* a Newton step costs ~100 gradients */
    if (g->critical_budget > 0 && method != EV_MIN_NEWTON)
        ev_usage_error(prog, "--critical-budget needs the newton minimizer");
    if (g->critical_budget < 0) g->critical_budget = method == EV_MIN_NEWTON ? EV_RELAX_CRITICAL_BUDGET : 0;
    rp->method = method;
    rp->critical_budget = g->critical_budget;
    ev_minimize_defaults(method, &rp->mopts);
    if (isfinite(g->dt)) rp->mopts.dt = g->dt;
    if (isfinite(g->dt_max)) rp->mopts.dt_max = g->dt_max;
    if (isfinite(g->dt_stiff)) rp->mopts.dt_stiffness = g->dt_stiff;
    if (rp->mopts.dt_max < rp->mopts.dt) rp->mopts.dt_max = rp->mopts.dt;
    rp->ftol = g->ftol;
    rp->max_steps = g->max_steps;
    rp->threshold = g->threshold;
    rp->perturb = g->perturb;
    rp->seed = (unsigned long)g->seed;
    rp->perturb_once = g->perturb_once;
    rp->predictor = g->predictor;
    rp->cusps = g->cusps;
    const char *no_newton = method == EV_MIN_NEWTON ? ev_relax_newton_unsupported(rp) : NULL;
    if (no_newton) ev_usage_error(prog, "%s", no_newton);
}

/* The effective command: every option that decides the datasets, defaults
 * included, so that it reproduces the file. */
static void effective_command(const args *g, const ev_relax_params *rp, const char *output, ev_cmd *e)
{
    const int proj = g->model == EV_MODEL_PROJECTED;
    ev_cmd_word(e, prog);
    ev_cmd_word(e, g->input);
    ev_cmd_str(e, "--model", proj ? "projected" : "vae");
    if (!(proj && g->control == EV_CONTROL_P0)) {
        ev_cmd_double(e, "--S0", g->S0);
        ev_cmd_double(e, "--gamma", g->gamma);
    }
    if (proj) {
        ev_cmd_double(e, "--kA", g->kA);
    } else {
        ev_cmd_double(e, "--kV", g->kV);
        ev_cmd_double(e, "--kh", g->kh);
        ev_cmd_double(e, "--h0", g->h0);
        ev_cmd_double(e, "--kP", g->kP);
        if (g->kP > 0) ev_cmd_double(e, "--L0", g->L0);
        if (g->asym) ev_cmd_word(e, "--asymmetric");
        if (g->general) ev_cmd_word(e, "--general-geometry");
        if (g->free_box) ev_cmd_word(e, "--free-box");
    }
    if (g->nsweeps == 0) {
        ev_cmd_double(e, "--xi", g->xi);
    } else {
        char r[3 * EV_CMD_DOUBLE_LEN], ra[EV_CMD_DOUBLE_LEN], rb[EV_CMD_DOUBLE_LEN];
        ev_cmd_format_double(ra, g->a);
        ev_cmd_format_double(rb, g->b);
        snprintf(r, sizeof r, "%s:%s:%ld", ra, rb, g->nsweep);
        ev_cmd_str(e, g->sweep_opt, r);
        if (g->control == EV_CONTROL_GAMMA) ev_cmd_double(e, "--xi", g->xi);
    }
    if (g->refine > 0) ev_cmd_double(e, "--refine", g->refine);
    ev_cmd_double(e, "--threshold", g->threshold);
    ev_cmd_double(e, "--perturb", g->perturb);
    if (g->perturb_once) ev_cmd_word(e, "--perturb-once");
    ev_cmd_long(e, "--seed", g->seed);
    ev_cmd_str(e, "--predictor", g->predictor == EV_PREDICT_SECANT ? "secant" : "none");
    ev_cmd_str(e, "--cusps", g->cusps ? "resolve" : "off");
    ev_cmd_str(e, "--minimizer", ev_minimize_method_name(g->method));
    ev_cmd_double(e, "--ftol", g->ftol);
    ev_cmd_long(e, "--max-steps", g->max_steps);
    if (g->method == EV_MIN_NEWTON) ev_cmd_long(e, "--critical-budget", g->critical_budget);
    if (g->method == EV_MIN_FIRE || g->method == EV_MIN_EULER) ev_cmd_double(e, "--dt", rp->mopts.dt);
    if (g->method == EV_MIN_FIRE) {
        ev_cmd_double(e, "--dt-max", rp->mopts.dt_max);
        ev_cmd_double(e, "--dt-stiffness", rp->mopts.dt_stiffness);
    }
    ev_cmd_str(e, "-o", output);
}

/* Warnings for critical states and the one-line summary on stderr. */
static void summarize(const args *g, const ev_sweep *sw, const char *cname, int quiet, double seconds, int ncount[4],
                      int *nsaddle)
{
    for (int i = 0; i < 4; i++) ncount[i] = 0;
    *nsaddle = 0;
    for (int i = 0; i < sw->n; i++) {
        ncount[sw->rows[i].status]++;
        *nsaddle += sw->rows[i].saddle == 1;
        if (sw->rows[i].status == EV_STATUS_CRITICAL) {
            const ev_sweep_row *w = &sw->rows[i];
            fprintf(stderr, "%s: state at %s = %.10g is critical: at a crossing, not converged within %ld iterations "
                            "(max force %.3g), lowest curvature %.3g of max|diag H| (<= " STR(EV_RELAX_SOFT) "), "
                            "%d of %d cells compatible%s",
                    prog, cname, w->control, w->iterations, w->max_force, w->lowest_curvature, w->n_compatible, sw->nc,
                    w->decision == 0 ? ", decided incompatible" : "");
            if (g->model == EV_MODEL_PROJECTED)
                /* w only decreases and |<p> - p0| <= (sum_k (p_k - p0)^2 / N)^(1/2) <= (w / N)^(1/2) */
                fprintf(stderr, "; <p> %.8f, relaxed within p0 +- %.2g", w->mean_p, sqrt(fmax(w->w, 0.0) / sw->nc));
            fputc('\n', stderr);
        }
    }
    if (!quiet)
        fprintf(stderr, "%s: %d states (%d by refinement): %d converged, %d with collapsed sides, %d critical, %d capped "
                        "(%s), %.2f s\n",
                prog, sw->n, sw->n - (int)g->nsweep, ncount[0], ncount[1], ncount[2], ncount[3],
                ev_minimize_method_name(g->method), seconds);
}

/* The run's parameters as root attributes (docs/FORMAT-sweep.md). */
static int write_attributes(hid_t f, const args *g, const ev_relax_params *rp, const ev_sweep *sw, const ev_tissue *t,
                            const char *cname, int cusps_on, const int ncount[4], int nsaddle)
{
    const int proj = g->model == EV_MODEL_PROJECTED;
    int st = EV_OK;
#define AS(name, v) if (!st) st = ev_h5_attr_write_string(f, name, v)
#define AD(name, v) if (!st) st = ev_h5_attr_write_double(f, name, v)
#define AI(name, v) if (!st) st = ev_h5_attr_write_int(f, name, v)
    AS("model", sw->model);
    AS("control", cname);
    AS("control_option", g->sweep_opt);
    AD("sweep_start", g->a);
    AD("sweep_stop", g->b);
    AI("sweep_steps", g->nsweep);
    if (!(proj && g->control == EV_CONTROL_P0)) {
        AD("S0", g->S0);
        AD("gamma", g->gamma);
    }
    if (g->control == EV_CONTROL_GAMMA) AD("xi", g->xi);
    if (proj) {
        AD("kA", g->kA);
    } else {
        AD("kV", g->kV);
        AD("kh", g->kh);
        AD("h0", g->h0);
        AD("kP", g->kP);
        AD("L0", g->kP > 0 ? g->L0 : NAN);
        AI("asymmetric", g->asym);
        AS("geometry", (g->asym || g->general) ? "general (SM I triangulation)" : "prism (closed form)");
        AI("free_box", g->free_box);
    }
    AD("perturb", g->perturb);
    AI("seed", g->seed);
    AI("perturb_once", g->perturb_once);
    AS("predictor", g->predictor == EV_PREDICT_SECANT && !g->free_box ? "secant" : "none");
    AS("cusps", cusps_on ? "resolve" : "off");
    AS("minimizer", ev_minimize_method_name(g->method));
    AS("minimizer_option", g->method_auto ? "auto" : ev_minimize_method_name(g->method));
    AI("critical_budget", g->critical_budget);
    AD("ftol", g->ftol);
    AI("max_steps", g->max_steps);
    if (g->method == EV_MIN_FIRE || g->method == EV_MIN_EULER) AD("dt", rp->mopts.dt);
    if (g->method == EV_MIN_FIRE) {
        AD("dt_max", rp->mopts.dt_max);
        AD("dt_stiffness", rp->mopts.dt_stiffness);
    }
    AD("refine", g->refine);
    AD("threshold", g->threshold);
    AS("compatibility", EV_SWEEP_COMPATIBILITY);
    AS("topology", cusps_on ? "fixed (no T1 transitions; a side may end at zero length, a vertex of degree 4)"
                            : "fixed (no T1 transitions)");
    AI("t1_transitions", 0);
    AI("n_cells", t->nc);
    AI("n_vertices", t->nv);
    AI("n_not_converged", ncount[2] + ncount[3]);
    AI("n_critical", ncount[2]);
    AI("n_capped", ncount[3]);
    AI("n_saddle", nsaddle);
#undef AS
#undef AD
#undef AI
    return st;
}

/* The sweep file: provenance, attributes, the states, the input tissue. */
static int write_output(const char *output, const ev_cli *cli, const ev_cmd *eff, const args *g,
                        const ev_relax_params *rp, const ev_sweep *sw, const ev_tissue *t, const char *cname,
                        int cusps_on, const int ncount[4], int nsaddle)
{
    char producer[256];
    ev_cli_producer(prog, producer, sizeof producer);
    ev_h5out *out = NULL;
    int st = ev_h5out_open(output, &out);
    if (st) return st;
    hid_t f = out->file;
    st = ev_h5_write_provenance(f, EV_SWEEP_SCHEMA, EV_SWEEP_SCHEMA_VERSION, producer, eff->argc, eff->argv);
    if (!st) st = ev_h5_write_command(f, "command_line", cli->argc, cli->argv);
    if (!st) st = write_attributes(f, g, rp, sw, t, cname, cusps_on, ncount, nsaddle);
    if (!st) st = ev_sweep_write(f, sw);
    if (!st) st = write_group_tissue(f, "input", t);
    if (st) {
        ev_h5out_abort(out);
        return st;
    }
    return ev_h5out_commit(out);
}

int main(int argc, char **argv)
{
    /* static: reachable (not a leak) when an option error or --help exits early */
    static ev_cli cli = {.prog = "epivae-relax3d", .usage = usage};
    args g;
    args_default(&g);
    int first = ev_cli_parse(&cli, argc, argv, opts, on_option, &g);
    g.method_auto = g.method < 0;
    check_args(&g, &cli, first, argc, argv);
    ev_relax_params rp;
    map_params(&g, &rp);
    const int proj = g.model == EV_MODEL_PROJECTED;
    const char *cname = g.control == EV_CONTROL_XI ? "xi" : g.control == EV_CONTROL_P0 ? "p0" : "gamma";
    ev_cmd eff;
    ev_cmd_init(&eff);
    effective_command(&g, &rp, cli.output, &eff);

    gsl_set_error_handler_off();
    ev_h5_init();
    defer_signal = g.ck_path != NULL;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    ev_tissue *t = NULL;
    double *values = NULL;
    ev_relax *r = NULL;
    ev_sweep *sw = NULL;
    int exit_code = EV_EXIT_OK;
    if (ev_cmd_check(&eff) || ev_tissue_load(g.input, &t, NULL)) goto fail;
    values = malloc((size_t)g.nsweep * sizeof *values);
    r = values ? ev_relax_alloc(t, &rp) : NULL;
    sw = r ? ev_sweep_alloc(t->nc, t->nv, !proj && g.asym) : NULL;
    if (!sw) goto fail;
    snprintf(sw->model, sizeof sw->model, "%s", proj ? "projected" : "vae");
    snprintf(sw->control, sizeof sw->control, "%s", cname);
    for (long i = 0; i < g.nsweep; i++)
        values[i] = g.nsweep == 1 ? g.a : g.a + (g.b - g.a) * (double)i / (double)(g.nsweep - 1);

    const int cusps_on = g.cusps && (proj || (!g.asym && !g.general && !g.free_box));
    report_ctx rc = {.cname = cname, .ftol = g.ftol, .max_steps = g.max_steps, .cusps = cusps_on};
    const char *hook = getenv("EPIVAE_STOP_AFTER");
    if (hook) rc.stop_after = atol(hook);
    ev_progress_init(&rc.prog, cli.progress, cli.quiet);
    double t0 = ev_wall_time();
    ev_relax_ckpt ck = {.path = g.ck_path, .resume = g.resume, .interval = g.ck_interval, .stop = &got_signal,
                        .argc = cli.argc, .argv = cli.argv};
    int st = ev_relax_sweep_ckpt(r, g.control, values, (int)g.nsweep, g.refine, sw, report, &rc,
                                 g.ck_path || g.resume ? &ck : NULL);
    defer_signal = 0;
    ev_progress_end(&rc.prog);
    if (st == EV_EINTR || got_signal) {
        fprintf(stderr, "%s: interrupted by signal %d%s%s\n", prog, (int)got_signal, st == EV_EINTR ? "; " : "",
                st == EV_EINTR ? ev_error_message() : "");
        exit_code = got_signal == SIGINT ? EV_EXIT_SIGINT : EV_EXIT_SIGTERM;
        goto done;
    }
    if (st) goto fail;
    int ncount[4], nsaddle;
    summarize(&g, sw, cname, cli.quiet, ev_wall_time() - t0, ncount, &nsaddle);
    cli.argc = drop_checkpoint_options(cli.argc, cli.argv); /* provenance of the run as if never stopped */
    if ((st = write_output(cli.output, &cli, &eff, &g, &rp, sw, t, cname, cusps_on, ncount, nsaddle))) {
        ev_error_prefix(st, "%s", strcmp(cli.output, "-") == 0 ? "<stdout>" : cli.output);
        goto fail;
    }
    if (g.ck_path) unlink(g.ck_path);
    goto done;
fail:
    ev_report_error(prog);
    exit_code = EV_EXIT_INPUT;
done:
    ev_sweep_free(sw);
    ev_relax_free(r);
    ev_tissue_free(t);
    free(values);
    ev_cmd_free(&eff);
    ev_cli_free(&cli);
    return exit_code;
}
