/* epivae-relax3d — relax 3D VAE prism monolayers or their 2D projection over
 * quasistatic sweeps of the aspect ratio xi, of p0, or of gamma. A thin layer
 * over ev_relax; models and usage in docs/relax3d.md, output in
 * docs/FORMAT-sweep.md. */
#include "epivae.h"

#include <getopt.h>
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
            "  -o, --output FILE|-     output sweep file (required)\n"
            "  --checkpoint FILE       write the finished states and what the sweep needs to go on to FILE (atomically),\n"
            "                          every --checkpoint-interval and on SIGTERM/SIGINT (then exit 143/130); removed\n"
            "                          once the output is written\n"
            "  --checkpoint-interval S seconds between two checkpoints (default " STR(CK_INTERVAL) "; 0 = after every state)\n"
            "  --resume FILE           go on from the checkpoint FILE of this same command: the output is the same,\n"
            "                          byte for byte, as that of the run never stopped\n"
            "  --progress | --quiet    force / silence progress on stderr (warnings are always printed)\n"
            "  --help, --version\n",
            prog);
}

enum {
    O_MODEL = 256, O_ASYM, O_GENERAL, O_S0, O_GAMMA, O_KV, O_KA, O_KH, O_H0, O_KP, O_L0, O_XI, O_XISW, O_P0SW,
    O_GSW, O_FREE, O_REFINE, O_THRESH, O_PERTURB, O_SEED, O_MIN, O_FTOL, O_MAXS, O_DT, O_DTMAX, O_PROGRESS,
    O_QUIET, O_HELP, O_VERSION, O_PONCE, O_DTS, O_PRED, O_CUSPS, O_CRIT, O_CKPT, O_CKINT, O_RESUME
};

#define CK_INTERVAL 60 /* seconds */

typedef struct report_ctx {
    ev_progress prog;
    const char *cname;
    double ftol;
    long max_steps;
    int cusps;          /* collapsed sides are resolved (rp.cusps and a model that supports it) */
    long stop_after;    /* test hook EPIVAE_STOP_AFTER=N: SIGTERM to itself after the N-th finished state */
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
    char extra[160];
    snprintf(extra, sizeof extra, "%s=%.6g <p>=%.8f it=%ld%s", c->cname, row->control, row->mean_p, row->iterations,
             row->refined ? " (refine)" : "");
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

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"model", required_argument, 0, O_MODEL},     {"asymmetric", no_argument, 0, O_ASYM},
        {"general-geometry", no_argument, 0, O_GENERAL}, {"S0", required_argument, 0, O_S0},
        {"gamma", required_argument, 0, O_GAMMA},     {"kV", required_argument, 0, O_KV},
        {"kA", required_argument, 0, O_KA},           {"kh", required_argument, 0, O_KH},
        {"h0", required_argument, 0, O_H0},           {"kP", required_argument, 0, O_KP},
        {"L0", required_argument, 0, O_L0},           {"xi", required_argument, 0, O_XI},
        {"xi-sweep", required_argument, 0, O_XISW},   {"p0-sweep", required_argument, 0, O_P0SW},
        {"gamma-sweep", required_argument, 0, O_GSW}, {"free-box", no_argument, 0, O_FREE},
        {"refine", required_argument, 0, O_REFINE},   {"threshold", required_argument, 0, O_THRESH},
        {"perturb", required_argument, 0, O_PERTURB}, {"seed", required_argument, 0, O_SEED},
        {"minimizer", required_argument, 0, O_MIN},   {"ftol", required_argument, 0, O_FTOL},
        {"max-steps", required_argument, 0, O_MAXS},  {"dt", required_argument, 0, O_DT},
        {"dt-max", required_argument, 0, O_DTMAX},    {"output", required_argument, 0, 'o'},
        {"progress", no_argument, 0, O_PROGRESS},     {"quiet", no_argument, 0, O_QUIET},
        {"perturb-once", no_argument, 0, O_PONCE},    {"dt-stiffness", required_argument, 0, O_DTS},
        {"predictor", required_argument, 0, O_PRED},  {"cusps", required_argument, 0, O_CUSPS},
        {"critical-budget", required_argument, 0, O_CRIT},
        {"checkpoint", required_argument, 0, O_CKPT}, {"checkpoint-interval", required_argument, 0, O_CKINT},
        {"resume", required_argument, 0, O_RESUME},
        {"help", no_argument, 0, O_HELP},             {"version", no_argument, 0, O_VERSION},
        {0, 0, 0, 0}};
    int perturb_once = 0, predictor = EV_PREDICT_NONE, cusps = 1;
    int model = EV_MODEL_VAE, asym = 0, general = 0, free_box = 0, progress = 0, quiet = 0;
    double S0 = NAN, gamma = 0.0, kV = 100.0, kA = 100.0, kh = 0.0, h0 = 1.0, kP = 0.0, L0 = NAN;
    double dt_stiff = NAN;
    double xi = NAN, refine = 0.0, threshold = 1e-6, perturb = 0.0, ftol = NAN, dt = NAN, dt_max = NAN;
    int have_kV = 0, have_kA = 0, have_kh = 0, have_h0 = 0, have_kP = 0, have_L0 = 0;
    long seed = 1, max_steps = -1, nsweep = 0, critical_budget = -1;
    double a = NAN, b = NAN;
    int control = -1, nsweeps = 0, method = -1; /* -1: auto */
    const char *output = NULL, *sweep_opt = NULL, *ck_path = NULL, *resume = NULL;
    double ck_interval = CK_INTERVAL;
    /* getopt permutes argv: keep the command line as given for provenance */
    /* static: reachable (not a leak) when an option error or --help exits early */
    static char **cmd;
    cmd = malloc(((size_t)argc + 1) * sizeof *cmd);
    if (!cmd) {
        fprintf(stderr, "%s: out of memory\n", prog);
        return EV_EXIT_INPUT;
    }
    memcpy(cmd, argv, ((size_t)argc + 1) * sizeof *cmd);
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":o:", opts, NULL)) != -1) {
        switch (c) {
        case O_MODEL:
            if (strcmp(optarg, "vae") == 0) model = EV_MODEL_VAE;
            else if (strcmp(optarg, "projected") == 0) model = EV_MODEL_PROJECTED;
            else ev_usage_error(prog, "--model must be vae or projected, got '%s'", optarg);
            break;
        case O_ASYM: asym = 1; break;
        case O_GENERAL: general = 1; break;
        case O_S0: S0 = ev_opt_double(prog, "--S0", optarg); break;
        case O_GAMMA: gamma = ev_opt_double(prog, "--gamma", optarg); break;
        case O_KV: kV = ev_opt_nonnegative(prog, "--kV", optarg); have_kV = 1; break;
        case O_KA: kA = ev_opt_nonnegative(prog, "--kA", optarg); have_kA = 1; break;
        case O_KH: kh = ev_opt_nonnegative(prog, "--kh", optarg); have_kh = 1; break;
        case O_H0: h0 = ev_opt_positive(prog, "--h0", optarg); have_h0 = 1; break;
        case O_KP: kP = ev_opt_nonnegative(prog, "--kP", optarg); have_kP = 1; break;
        case O_L0: L0 = ev_opt_positive(prog, "--L0", optarg); have_L0 = 1; break;
        case O_XI: xi = ev_opt_positive(prog, "--xi", optarg); break;
        case O_XISW: case O_P0SW: case O_GSW: {
            const char *name = c == O_XISW ? "--xi-sweep" : c == O_P0SW ? "--p0-sweep" : "--gamma-sweep";
            if (ev_parse_range(optarg, &a, &b, &nsweep))
                ev_usage_error(prog, "%s needs A:B:N with finite A, B and an integer N >= 1, got '%s'", name, optarg);
            if (nsweep > 100000000L) ev_usage_error(prog, "%s: N = %ld steps is too many", name, nsweep);
            control = c == O_XISW ? EV_CONTROL_XI : c == O_P0SW ? EV_CONTROL_P0 : EV_CONTROL_GAMMA;
            sweep_opt = name;
            nsweeps++;
            if (c == O_XISW && !(a > 0 && b > 0)) ev_usage_error(prog, "--xi-sweep: xi must be positive, got '%s'", optarg);
            break;
        }
        case O_FREE: free_box = 1; break;
        case O_REFINE: refine = ev_opt_positive(prog, "--refine", optarg); break;
        case O_THRESH: threshold = ev_opt_positive(prog, "--threshold", optarg); break;
        case O_PERTURB: perturb = ev_opt_nonnegative(prog, "--perturb", optarg); break;
        case O_DTS: dt_stiff = ev_opt_nonnegative(prog, "--dt-stiffness", optarg); break;
        case O_PONCE: perturb_once = 1; break;
        case O_CUSPS:
            if (strcmp(optarg, "resolve") == 0) cusps = 1;
            else if (strcmp(optarg, "off") == 0) cusps = 0;
            else ev_usage_error(prog, "--cusps must be resolve or off, got '%s'", optarg);
            break;
        case O_PRED:
            if (strcmp(optarg, "secant") == 0) predictor = EV_PREDICT_SECANT;
            else if (strcmp(optarg, "none") == 0) predictor = EV_PREDICT_NONE;
            else ev_usage_error(prog, "--predictor must be secant or none, got '%s'", optarg);
            break;
        case O_SEED: seed = ev_opt_long(prog, "--seed", optarg, 0, 4294967295L); break;
        case O_MIN:
            method = strcmp(optarg, "auto") == 0 ? -1 : ev_minimize_method_from_name(optarg);
            if (method < 0 && strcmp(optarg, "auto") != 0)
                ev_usage_error(prog, "--minimizer must be auto, fire, cg, bfgs, euler, lbfgs or newton, got '%s'", optarg);
            break;
        case O_CRIT: critical_budget = ev_opt_long(prog, "--critical-budget", optarg, 0, 1000000000000L); break;
        case O_FTOL: ftol = ev_opt_positive(prog, "--ftol", optarg); break;
        case O_MAXS: max_steps = ev_opt_long(prog, "--max-steps", optarg, 1, 1000000000000L); break;
        case O_DT: dt = ev_opt_positive(prog, "--dt", optarg); break;
        case O_DTMAX: dt_max = ev_opt_positive(prog, "--dt-max", optarg); break;
        case 'o': output = optarg; break;
        case O_CKPT: ck_path = optarg; break;
        case O_CKINT: ck_interval = ev_opt_nonnegative(prog, "--checkpoint-interval", optarg); break;
        case O_RESUME: resume = optarg; break;
        case O_PROGRESS: progress = 1; break;
        case O_QUIET: quiet = 1; break;
        case O_HELP: usage(stdout); return EV_EXIT_OK;
        case O_VERSION: printf("%s %s\n", prog, EV_VERSION); return EV_EXIT_OK;
        case ':': ev_usage_error(prog, "option '%s' needs a value", argv[optind - 1]);
        default: ev_usage_error(prog, "unknown option '%s'", argv[optind - 1]);
        }
    }
    if (optind >= argc) ev_usage_error(prog, "no INPUT tissue given (a file, or - for stdin)");
    if (optind + 1 < argc) ev_usage_error(prog, "one INPUT only, got also '%s'", argv[optind + 1]);
    const char *input = argv[optind];
    if (!output) ev_usage_error(prog, "no output given (-o FILE, or -o - for stdout)");
    if ((ck_path && strcmp(ck_path, "-") == 0) || (resume && strcmp(resume, "-") == 0))
        ev_usage_error(prog, "--checkpoint and --resume need a file, not -");
    /* control */
    if (nsweeps > 1) ev_usage_error(prog, "give one sweep only (--xi-sweep, --p0-sweep or --gamma-sweep)");
    if (nsweeps == 0) {
        if (!isfinite(xi)) ev_usage_error(prog, "no control: give --xi X or one of --xi-sweep, --p0-sweep, --gamma-sweep");
        control = EV_CONTROL_XI;
        a = b = xi;
        nsweep = 1;
        sweep_opt = "--xi";
    } else if (control == EV_CONTROL_XI && isfinite(xi)) {
        ev_usage_error(prog, "--xi and --xi-sweep exclude each other");
    } else if (control == EV_CONTROL_P0 && isfinite(xi)) {
        ev_usage_error(prog, "--xi has no meaning in a --p0-sweep");
    } else if (control == EV_CONTROL_GAMMA && !isfinite(xi)) {
        ev_usage_error(prog, "--gamma-sweep needs the fixed aspect ratio --xi X");
    }
    const int proj = model == EV_MODEL_PROJECTED;
    if (control == EV_CONTROL_P0 && !proj) ev_usage_error(prog, "--p0-sweep needs --model projected");
    if (proj && (asym || general || free_box || have_kV || have_kh || have_h0 || have_kP || have_L0))
        ev_usage_error(prog, "--asymmetric, --general-geometry, --free-box, --kV, --kh, --h0, --kP, --L0 apply to "
                             "--model vae only");
    if (!proj && have_kA) ev_usage_error(prog, "--kA applies to --model projected only");
    if (!isfinite(S0) && !(proj && control == EV_CONTROL_P0))
        ev_usage_error(prog, "--S0 is required (only a projected --p0-sweep does without it)");
    if (proj && control == EV_CONTROL_P0 && (isfinite(S0) || gamma != 0.0))
        ev_usage_error(prog, "a --p0-sweep takes p0 directly: --S0 and --gamma have no meaning there");
    if (kP > 0 && !have_L0) ev_usage_error(prog, "--kP needs the preferred apical perimeter --L0");
    if (!isfinite(ftol)) ftol = proj ? 1e-12 : 1e-10;

    ev_relax_params rp;
    memset(&rp, 0, sizeof rp);
    rp.model = model;
    rp.vae.S0 = S0;
    rp.vae.gamma = gamma;
    rp.vae.kV = kV;
    rp.vae.kh = kh;
    rp.vae.h0 = h0;
    rp.vae.kP = kP;
    rp.vae.L0 = kP > 0 ? L0 : 0.0;
    rp.vae.asymmetric = asym;
    rp.vae.general = general;
    rp.kA = kA;
    rp.free_box = free_box;
    rp.xi = control == EV_CONTROL_XI ? a : xi;
    const int auto_method = method < 0;
    if (auto_method) method = ev_relax_newton_unsupported(&rp) ? EV_MIN_FIRE : EV_MIN_NEWTON;
    if (max_steps < 0) max_steps = method == EV_MIN_NEWTON ? 2000 : 1000000; /* a Newton step costs ~100 gradients */
    if (critical_budget > 0 && method != EV_MIN_NEWTON) ev_usage_error(prog, "--critical-budget needs the newton minimizer");
    if (critical_budget < 0) critical_budget = method == EV_MIN_NEWTON ? EV_RELAX_CRITICAL_BUDGET : 0;
    rp.method = method;
    rp.critical_budget = critical_budget;
    ev_minimize_defaults(method, &rp.mopts);
    if (isfinite(dt)) rp.mopts.dt = dt;
    if (isfinite(dt_max)) rp.mopts.dt_max = dt_max;
    if (isfinite(dt_stiff)) rp.mopts.dt_stiffness = dt_stiff;
    if (rp.mopts.dt_max < rp.mopts.dt) rp.mopts.dt_max = rp.mopts.dt;
    rp.ftol = ftol;
    rp.max_steps = max_steps;
    rp.threshold = threshold;
    rp.perturb = perturb;
    rp.seed = (unsigned long)seed;
    rp.perturb_once = perturb_once;
    rp.predictor = predictor;
    rp.cusps = cusps;
    const char *no_newton = method == EV_MIN_NEWTON ? ev_relax_newton_unsupported(&rp) : NULL;
    if (no_newton) ev_usage_error(prog, "%s", no_newton);
    const char *cname = control == EV_CONTROL_XI ? "xi" : control == EV_CONTROL_P0 ? "p0" : "gamma";

    gsl_set_error_handler_off();
    ev_h5_init();
    defer_signal = ck_path != NULL;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    ev_tissue *t = NULL;
    if (ev_tissue_load(input, &t, NULL)) {
        ev_report_error(prog);
        return EV_EXIT_INPUT;
    }
    double *values = malloc((size_t)nsweep * sizeof *values);
    ev_relax *r = values ? ev_relax_alloc(t, &rp) : NULL;
    ev_sweep *sw = r ? ev_sweep_alloc(t->nc, t->nv, !proj && asym) : NULL;
    ev_h5out *out = NULL;
    int st = EV_OK, exit_code = EV_EXIT_OK;
    if (!sw) {
        ev_report_error(prog);
        exit_code = EV_EXIT_INPUT;
        goto done;
    }
    snprintf(sw->model, sizeof sw->model, "%s", proj ? "projected" : "vae");
    snprintf(sw->control, sizeof sw->control, "%s", cname);
    for (long i = 0; i < nsweep; i++) values[i] = nsweep == 1 ? a : a + (b - a) * (double)i / (double)(nsweep - 1);

    const int cusps_on = cusps && (model == EV_MODEL_PROJECTED || (!asym && !general && !free_box));
    report_ctx rc = {.cname = cname, .ftol = ftol, .max_steps = max_steps, .cusps = cusps_on};
    const char *hook = getenv("EPIVAE_STOP_AFTER");
    if (hook) rc.stop_after = atol(hook);
    ev_progress_init(&rc.prog, progress, quiet);
    double t0 = ev_wall_time();
    ev_relax_ckpt ck = {.path = ck_path, .resume = resume, .interval = ck_interval, .stop = &got_signal,
                        .argc = argc, .argv = cmd};
    st = ev_relax_sweep_ckpt(r, control, values, (int)nsweep, refine, sw, report, &rc, ck_path || resume ? &ck : NULL);
    defer_signal = 0;
    ev_progress_end(&rc.prog);
    if (st == EV_EINTR || got_signal) {
        fprintf(stderr, "%s: interrupted by signal %d%s%s\n", prog, (int)got_signal, st == EV_EINTR ? "; " : "",
                st == EV_EINTR ? ev_error_message() : "");
        exit_code = got_signal == SIGINT ? EV_EXIT_SIGINT : EV_EXIT_SIGTERM;
        goto done;
    }
    if (st) {
        ev_report_error(prog);
        exit_code = EV_EXIT_INPUT;
        goto done;
    }
    int ncount[4] = {0, 0, 0, 0}, nsaddle = 0;
    for (int i = 0; i < sw->n; i++) {
        ncount[sw->rows[i].status]++;
        nsaddle += sw->rows[i].saddle == 1;
        if (sw->rows[i].status == EV_STATUS_CRITICAL)
            fprintf(stderr, "%s: state at %s = %.10g is critical: at a crossing, not converged within %ld iterations "
                            "(max force %.3g), lowest curvature %.3g of max|diag H| (<= " STR(EV_RELAX_SOFT) ")\n",
                    prog, cname, sw->rows[i].control, sw->rows[i].iterations, sw->rows[i].max_force,
                    sw->rows[i].lowest_curvature);
    }
    if (!quiet)
        fprintf(stderr, "%s: %d states (%d by refinement): %d converged, %d with collapsed sides, %d critical, %d capped "
                        "(%s), %.2f s\n",
                prog, sw->n, sw->n - (int)nsweep, ncount[0], ncount[1], ncount[2], ncount[3],
                ev_minimize_method_name(method), ev_wall_time() - t0);

    int cargc = drop_checkpoint_options(argc, cmd);
    if ((st = ev_h5out_open(output, &out))) goto write_fail;
    hid_t f = out->file;
    if ((st = ev_h5_write_provenance(f, EV_SWEEP_SCHEMA, EV_SWEEP_SCHEMA_VERSION, "epivae-relax3d " EV_VERSION, cargc,
                                     cmd)))
        goto write_fail;
#define AS(name, v) if (!st) st = ev_h5_attr_write_string(f, name, v)
#define AD(name, v) if (!st) st = ev_h5_attr_write_double(f, name, v)
#define AI(name, v) if (!st) st = ev_h5_attr_write_int(f, name, v)
    AS("model", sw->model);
    AS("control", cname);
    AS("control_option", sweep_opt);
    AD("sweep_start", a);
    AD("sweep_stop", b);
    AI("sweep_steps", nsweep);
    if (!(proj && control == EV_CONTROL_P0)) {
        AD("S0", S0);
        AD("gamma", gamma);
    }
    if (control == EV_CONTROL_GAMMA) AD("xi", xi);
    if (proj) {
        AD("kA", kA);
    } else {
        AD("kV", kV);
        AD("kh", kh);
        AD("h0", h0);
        AD("kP", kP);
        AD("L0", kP > 0 ? L0 : NAN);
        AI("asymmetric", asym);
        AS("geometry", (asym || general) ? "general (SM I triangulation)" : "prism (closed form)");
        AI("free_box", free_box);
    }
    AD("perturb", perturb);
    AI("seed", seed);
    AI("perturb_once", perturb_once);
    AS("predictor", predictor == EV_PREDICT_SECANT && !free_box ? "secant" : "none");
    AS("cusps", cusps_on ? "resolve" : "off");
    AS("minimizer", ev_minimize_method_name(method));
    AS("minimizer_option", auto_method ? "auto" : ev_minimize_method_name(method));
    AI("critical_budget", critical_budget);
    AD("ftol", ftol);
    AI("max_steps", max_steps);
    if (method == EV_MIN_FIRE || method == EV_MIN_EULER) AD("dt", rp.mopts.dt);
    if (method == EV_MIN_FIRE) {
        AD("dt_max", rp.mopts.dt_max);
        AD("dt_stiffness", rp.mopts.dt_stiffness);
    }
    AD("refine", refine);
    AD("threshold", threshold);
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
    if (st) goto write_fail;
    if ((st = ev_sweep_write(f, sw))) goto write_fail;
    if ((st = write_group_tissue(f, "input", t))) goto write_fail;
    st = ev_h5out_commit(out);
    out = NULL;
    if (st) goto write_fail;
    if (ck_path) unlink(ck_path);
    goto done;
write_fail:
    ev_error_prefix(st, "%s", strcmp(output, "-") == 0 ? "<stdout>" : output);
    ev_report_error(prog);
    ev_h5out_abort(out);
    exit_code = EV_EXIT_INPUT;
done:
    ev_sweep_free(sw);
    ev_relax_free(r);
    ev_tissue_free(t);
    free(values);
    free(cmd);
    return exit_code;
}
