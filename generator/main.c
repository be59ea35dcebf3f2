/* epivae-generate — hexagonal lattice -> OU tension-fluctuation melt ->
 * quench -> relax (SM II); writes an epivae-tissue file. Usage: --help;
 * documentation: docs/generator.md, docs/FORMAT-generator.md. */
#include "epivae.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char *prog = "epivae-generate";

enum { EV_EXIT_TARGET = 3 }; /* --target-d missed its tolerance (no output unless --keep-closest) */

static const char usage_text[] =
    "Usage: epivae-generate [OPTIONS] -o FILE|-\n"
    "       epivae-generate --resume CHECKPOINT [-o FILE|-] [--checkpoint FILE] [--progress|--quiet]\n"
    "\n"
    "Prepare a periodic 2D tissue (SM II of the paper): regular hexagonal lattice,\n"
    "melt by Ornstein-Uhlenbeck line-tension fluctuations, quench sigma linearly to 0,\n"
    "relax at sigma = 0; T1 transitions throughout. Writes an epivae-tissue HDF5 file.\n"
    "\n"
    "Protocol:\n"
    "  --preset NAME        hex | d0.493 (instantaneous quench) | d0.437 (r_q = 1/10)\n"
    "                       | d0.213 (r_q = 1/500); explicit options override it\n"
    "  --nx N, --ny M       lattice of N x M cells (32 x 32; M even)\n"
    "  --melt-time T        time at sigma (1000)\n"
    "  --quench-rate R|inf  sigma(t) = sigma (1 - R t) down to 0 (inf: instantaneous;\n"
    "                       default inf, or the preset's)\n"
    "  --relax-time T       time at sigma = 0 afterwards (1000)\n"
    "  --quench-seed S      reseed the generator when the quench starts (default: keep the stream)\n"
    "Model:\n"
    "  --kA K (100)  --P0 P (3.72)  --sigma S (0.5)  --tau T (1)  --dt DT (0.001)\n"
    "T1 transitions:\n"
    "  --t1-threshold L     edges shorter than L flip (0.01)\n"
    "  --t1-length F        new edge length = F x threshold, F > 1 (1.5)\n"
    "  --t1-tension RULE    new edge's tension: redraw (fresh N(0, sigma(t)^2); default)\n"
    "                       | zero | keep | negate\n"
    "  --t1-log             write every T1 to /t1_events: time, edge, its end vertices,\n"
    "                       the four cells, new length (default: counts only)\n"
    "Target disorder:\n"
    "  --target-d D         melt once, then vary quench rate and quench seed until\n"
    "                       |d - D| <= tolerance; if not reached: exit 3, no output\n"
    "  --keep-closest       with --target-d: if not reached, write the closest sample\n"
    "                       (target_reached = 0), warn, and exit 0\n"
    "  --d-tolerance TOL    (0.005)   --target-max-attempts N (30)\n"
    "  --max-quads N        with --target-d: accept only samples with at most N\n"
    "                       quadrilaterals (default: any number)\n"
    "  --min-side L         with --target-d: accept only samples whose shortest side\n"
    "                       is at least L (default 0: any)\n"
    "  --quench-quads-limit M  with --max-quads: do not relax an attempt that has more\n"
    "                       than M quadrilaterals at the end of its quench (faster;\n"
    "                       default: relax every attempt)\n"
    "Run control:\n"
    "  --seed S             seed of the random generator (1)\n"
    "  --rng KIND           xoshiro256ss-x8 (8 interleaved streams, SIMD; default) |\n"
    "                       xoshiro256ss (one stream; the default of 0.1.0, data/) | gsl-taus2\n"
    "                       (gsl_ran_gaussian_ziggurat, the GSL reference)\n"
    "  --history-interval T sample /history every T time units (1)\n"
    "  --checkpoint FILE    write the full state to FILE every --checkpoint-interval\n"
    "                       time units (50) and on SIGINT/SIGTERM (then exit 130/143)\n"
    "  --resume FILE        continue a checkpointed run; ends with the same output\n"
    "  -o, --output FILE|-  output file, - for standard output (required; refused\n"
    "                       when standard output is a terminal)\n"
    "  --progress, --quiet  force / silence progress and summary on stderr\n"
    "  -h, --help, --version\n"
    "Long options take --opt=value or --opt value and any unique prefix; -- ends the options.\n";

static void usage(FILE *f) { fputs(usage_text, f); }

/* ---- configuration ---- */

typedef struct config {
    const char *preset;
    int nx, ny;
    ev_integrate_params par;
    int has_quench_seed;
    unsigned long quench_seed;
    ev_target_params target; /* --target-d and its limits (target.d NAN: no search) */
    const char *out, *checkpoint, *resume;
    double ck_interval;
    int progress, quiet;
    int t1_log; /* --t1-log: write /t1_events */
    int keep_closest;        /* --target-d missed: write the closest sample (exit 0) */
    /* which options were given explicitly */
    int set_rate;
    char not_with_resume[64]; /* the first option given that a --resume does not take ("": none) */
} config;

enum {
    O_PRESET = 256, O_NX, O_NY, O_QRATE, O_MELT, O_RELAX, O_SIGMA, O_TAU, O_KA, O_P0, O_DT, O_T1TH, O_T1LEN,
    O_T1TEN, O_SEED, O_TARGET, O_DTOL, O_TMAX, O_MAXQ, O_QQLIM, O_MINSIDE, O_CK, O_CKINT, O_RESUME, O_HIST,
    O_QSEED, O_RNG, O_KEEP, O_T1LOG
};

static const ev_cli_opt opts[] = {
    {"preset", 1, O_PRESET},          {"nx", 1, O_NX},
    {"ny", 1, O_NY},                  {"quench-rate", 1, O_QRATE},
    {"melt-time", 1, O_MELT},         {"relax-time", 1, O_RELAX},
    {"sigma", 1, O_SIGMA},            {"tau", 1, O_TAU},
    {"kA", 1, O_KA},                  {"P0", 1, O_P0},
    {"dt", 1, O_DT},                  {"t1-threshold", 1, O_T1TH},
    {"t1-length", 1, O_T1LEN},        {"t1-tension", 1, O_T1TEN},
    {"seed", 1, O_SEED},              {"target-d", 1, O_TARGET},
    {"d-tolerance", 1, O_DTOL},       {"target-max-attempts", 1, O_TMAX},
    {"max-quads", 1, O_MAXQ},         {"quench-quads-limit", 1, O_QQLIM},
    {"min-side", 1, O_MINSIDE},       {"checkpoint", 1, O_CK},
    {"checkpoint-interval", 1, O_CKINT}, {"resume", 1, O_RESUME},
    {"history-interval", 1, O_HIST},  {"quench-seed", 1, O_QSEED},
    {"rng", 1, O_RNG},                {"keep-closest", 0, O_KEEP},
    {"t1-log", 0, O_T1LOG},           {NULL, 0, 0}};

static void apply_preset(config *c, const char *name)
{
    if (strcmp(name, "hex") == 0) c->par.quench_rate = INFINITY;
    else if (strcmp(name, "d0.493") == 0) c->par.quench_rate = INFINITY;
    else if (strcmp(name, "d0.437") == 0) c->par.quench_rate = 1.0 / 10.0;
    else if (strcmp(name, "d0.213") == 0) c->par.quench_rate = 1.0 / 500.0;
    else ev_usage_error(prog, "unknown preset '%s' (hex, d0.493, d0.437, d0.213)", name);
}

/* One option into c (ev_cli_handler). */
static void on_option(void *ctx, int id, const char *a, const char *val)
{
    config *c = ctx;
    if (id != O_CK && id != O_RESUME && !c->not_with_resume[0])
        snprintf(c->not_with_resume, sizeof c->not_with_resume, "%s", a);
    switch (id) {
    case O_PRESET: c->preset = val; break;
    case O_NX: c->nx = (int)ev_opt_long(prog, a, val, 2, 4096); break;
    case O_NY:
        c->ny = (int)ev_opt_long(prog, a, val, 2, 4096);
        if (c->ny % 2) ev_usage_error(prog, "--ny must be even, got %d", c->ny);
        break;
    case O_QRATE:
        c->set_rate = 1;
        c->par.quench_rate = !strcmp(val, "inf") ? INFINITY : ev_opt_positive(prog, a, val);
        break;
    case O_MELT: c->par.melt_time = ev_opt_nonnegative(prog, a, val); break;
    case O_RELAX: c->par.relax_time = ev_opt_nonnegative(prog, a, val); break;
    case O_SIGMA: c->par.sigma0 = ev_opt_nonnegative(prog, a, val); break;
    case O_TAU: c->par.tau = ev_opt_positive(prog, a, val); break;
    case O_KA: c->par.kA = ev_opt_nonnegative(prog, a, val); break;
    case O_P0: c->par.P0 = ev_opt_double(prog, a, val); break;
    case O_DT: c->par.dt = ev_opt_positive(prog, a, val); break;
    case O_T1TH: c->par.t1_threshold = ev_opt_positive(prog, a, val); break;
    case O_T1LEN: c->par.t1_length = ev_opt_positive(prog, a, val); break;
    case O_T1TEN:
        c->par.t1_tension = ev_integrate_t1_tension_parse(val);
        if (c->par.t1_tension < 0) ev_usage_error(prog, "--t1-tension must be zero, keep, redraw or negate, got '%s'", val);
        break;
    case O_SEED: c->par.seed = (unsigned long)ev_opt_long(prog, a, val, 0, 4294967295L); break;
    case O_QSEED:
        c->has_quench_seed = 1;
        c->quench_seed = (unsigned long)ev_opt_long(prog, a, val, 0, 4294967295L);
        break;
    case O_TARGET:
        c->target.d = ev_opt_double(prog, a, val);
        if (!(c->target.d >= 0 && c->target.d <= 1)) ev_usage_error(prog, "--target-d must lie in [0, 1], got '%s'", val);
        break;
    case O_DTOL: c->target.tolerance = ev_opt_positive(prog, a, val); break;
    case O_TMAX: c->target.max_attempts = ev_opt_long(prog, a, val, 1, 10000); break;
    case O_MAXQ: c->target.max_quads = ev_opt_long(prog, a, val, 0, 1000000000L); break;
    case O_QQLIM: c->target.quench_quads_limit = ev_opt_long(prog, a, val, 0, 1000000000L); break;
    case O_MINSIDE: c->target.min_side = ev_opt_positive(prog, a, val); break;
    case O_KEEP: c->keep_closest = 1; break;
    case O_T1LOG: c->t1_log = 1; break;
    case O_CK: c->checkpoint = val; break;
    case O_CKINT: c->ck_interval = ev_opt_positive(prog, a, val); break;
    case O_HIST: c->par.history_interval = ev_opt_positive(prog, a, val); break;
    case O_RESUME: c->resume = val; break;
    case O_RNG:
        c->par.rng = ev_ou_rng_parse(val);
        if (c->par.rng < 0) ev_usage_error(prog, "--rng must be xoshiro256ss-x8, xoshiro256ss or gsl-taus2, got '%s'", val);
        break;
    }
}

static void config_default(config *c)
{
    memset(c, 0, sizeof *c);
    ev_integrate_params_default(&c->par);
    c->preset = "none";
    c->nx = c->ny = 32;
    ev_target_params_default(&c->target);
    c->ck_interval = 50.0;
}

/* Parse a command line into c (defaults first) with cli; no operands. */
static void parse(ev_cli *cli, int argc, char **argv, config *c)
{
    config_default(c);
    int first = ev_cli_parse(cli, argc, argv, opts, on_option, c);
    if (first < argc) ev_usage_error(prog, "unexpected argument '%s' (the generator reads no file)", argv[first]);
    c->out = cli->output;
    c->progress = cli->progress;
    c->quiet = cli->quiet;
}

/* A run's parsed command line completed: the preset under the explicit
 * options, and the combinations that make no run refused. */
static void finish_run(config *c)
{
    if (strcmp(c->preset, "none")) {
        double rate = c->par.quench_rate;
        apply_preset(c, c->preset);
        if (c->set_rate) c->par.quench_rate = rate;
    }
    if (c->resume) ev_usage_error(prog, "--resume takes only -o, --checkpoint, --progress, --quiet besides it");
    if (!c->out) ev_usage_error(prog, "no output given (-o FILE, or -o - for standard output)");
    if (ev_integrate_params_check(&c->par)) ev_usage_error(prog, "%s", ev_error_message());
    if (!isnan(c->target.d) && !strcmp(c->preset, "hex")) ev_usage_error(prog, "--target-d needs a disordered protocol, not --preset hex");
    if (isnan(c->target.d) && c->target.max_quads >= 0) ev_usage_error(prog, "--max-quads needs --target-d");
    if (c->target.quench_quads_limit >= 0 && c->target.quench_quads_limit < c->target.max_quads)
        ev_usage_error(prog, "--quench-quads-limit (%ld) must not be below --max-quads (%ld)", c->target.quench_quads_limit, c->target.max_quads);
    if (c->target.quench_quads_limit >= 0 && c->target.max_quads < 0) ev_usage_error(prog, "--quench-quads-limit needs --max-quads");
    if (isnan(c->target.d) && c->target.min_side > 0) ev_usage_error(prog, "--min-side needs --target-d");
    if (isnan(c->target.d) && c->keep_closest) ev_usage_error(prog, "--keep-closest needs --target-d");
    if (!isnan(c->target.d) && c->checkpoint) ev_usage_error(prog, "--target-d cannot be combined with --checkpoint");
    if (!strcmp(c->preset, "hex") && c->checkpoint) ev_usage_error(prog, "--preset hex has nothing to checkpoint");
}

/* The effective command: every option that decides the output file, the
 * defaults and the preset's values included, so that it reproduces it. */
static void effective_command(const config *c, ev_cmd *e)
{
    const ev_integrate_params *p = &c->par;
    ev_cmd_word(e, prog);
    if (strcmp(c->preset, "none")) ev_cmd_str(e, "--preset", c->preset);
    ev_cmd_long(e, "--nx", c->nx);
    ev_cmd_long(e, "--ny", c->ny);
    ev_cmd_double(e, "--melt-time", p->melt_time);
    /* a --target-d search starts from the given rate, else from its own guess */
    if (isnan(c->target.d) || c->set_rate) ev_cmd_double(e, "--quench-rate", p->quench_rate);
    ev_cmd_double(e, "--relax-time", p->relax_time);
    if (c->has_quench_seed) ev_cmd_long(e, "--quench-seed", (long)c->quench_seed);
    ev_cmd_double(e, "--kA", p->kA);
    ev_cmd_double(e, "--P0", p->P0);
    ev_cmd_double(e, "--sigma", p->sigma0);
    ev_cmd_double(e, "--tau", p->tau);
    ev_cmd_double(e, "--dt", p->dt);
    ev_cmd_double(e, "--t1-threshold", p->t1_threshold);
    ev_cmd_double(e, "--t1-length", p->t1_length);
    ev_cmd_str(e, "--t1-tension", ev_integrate_t1_tension_name(p->t1_tension));
    ev_cmd_long(e, "--seed", (long)p->seed);
    ev_cmd_str(e, "--rng", ev_ou_rng_kind_name(p->rng));
    ev_cmd_double(e, "--history-interval", p->history_interval);
    if (c->t1_log) ev_cmd_word(e, "--t1-log");
    if (!isnan(c->target.d)) {
        ev_cmd_double(e, "--target-d", c->target.d);
        ev_cmd_double(e, "--d-tolerance", c->target.tolerance);
        ev_cmd_long(e, "--target-max-attempts", c->target.max_attempts);
        if (c->target.max_quads >= 0) ev_cmd_long(e, "--max-quads", c->target.max_quads);
        if (c->target.quench_quads_limit >= 0) ev_cmd_long(e, "--quench-quads-limit", c->target.quench_quads_limit);
        if (c->target.min_side > 0) ev_cmd_double(e, "--min-side", c->target.min_side);
        if (c->keep_closest) ev_cmd_word(e, "--keep-closest");
    }
    ev_cmd_str(e, "-o", c->out);
}

/* ---- signals ---- */

static volatile sig_atomic_t got_signal;
static void on_signal(int s) { got_signal = s; }

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* ---- output ---- */

static int check_output_dir(const char *path)
{
    if (!strcmp(path, "-")) return EV_OK;
    const char *slash = strrchr(path, '/');
    char dir[4096];
    if (!slash) strcpy(dir, ".");
    else if ((size_t)(slash - path) >= sizeof dir) return ev_error_set(EV_EINVAL, "output path too long");
    else {
        memcpy(dir, path, (size_t)(slash - path));
        dir[slash - path] = '\0';
        if (!dir[0]) strcpy(dir, "/");
    }
    if (slash && slash[1] == '\0') return ev_error_set(EV_EINVAL, "output path '%s' names a folder", path);
    if (access(dir, W_OK) != 0) return ev_error_set(EV_EIO, "cannot write output '%s': folder '%s' is not writable", path, dir);
    return EV_OK;
}

/* Write the result; command is the effective command, argc/argv the command
 * line as given; g may be NULL for the bare lattice t. */
static int write_result(const config *c, const ev_cmd *command, int argc, char **argv, const ev_tissue *t,
                        const ev_integrate *g, const ev_target_log *tl)
{
    char producer[256];
    ev_cli_producer(prog, producer, sizeof producer);
    int st;
    ev_tissue *w = ev_tissue_copy(t);
    if (!w) return EV_ENOMEM;
    ev_tissue_wrap(w);
    if ((st = ev_tissue_validate(w))) {
        ev_tissue_free(w);
        return ev_error_prefix(st, "generated tissue fails validation");
    }
    ev_h5out *out = NULL;
    if ((st = ev_h5out_open(c->out, &out))) {
        ev_tissue_free(w);
        return st;
    }
    hid_t f = out->file;
    st = ev_tissue_write_file(f, w, producer, command->argc, command->argv);
    if (!st) st = ev_h5_write_command(f, "command_line", argc, argv);
    ev_generate_desc desc = {.preset = c->preset, .nx = c->nx, .ny = c->ny, .par = &c->par,
                             .has_quench_seed = c->has_quench_seed, .quench_seed = c->quench_seed,
                             .target = &c->target};
    if (!st) st = ev_generate_write_params(f, &desc);
    if (!st) st = ev_h5_attr_write_double(f, "d", ev_tissue_disorder(w));
    if (!st) st = ev_h5_attr_write_int(f, "n_cells", w->nc);
    if (!st && g) {
        st = ev_h5_attr_write_int(f, "t1_count", g->t1_count);
        if (!st) st = ev_h5_attr_write_int(f, "t1_refused", g->t1_refused);
        if (!st) st = ev_h5_attr_write_int(f, "steps", g->step);
        if (!st) st = ev_h5_attr_write_double(f, "final_time", ev_integrate_time(g));
        if (!st) st = ev_integrate_write_history(f, g);
        if (!st && g->log_t1) st = ev_integrate_write_t1_log(f, g);
    }
    if (!st && tl) st = ev_target_write_log(f, tl);
    if (!st) st = ev_integrate_describe(f);
    ev_tissue_free(w);
    if (st) {
        ev_h5out_abort(out);
        return st;
    }
    return ev_h5out_commit(out);
}

/* ---- checkpoints ---- */

#define CK_SCHEMA "epivae-generate-checkpoint"

static int write_checkpoint(const char *path, const ev_integrate *g, int argc, char **argv)
{
    char producer[256];
    ev_cli_producer(prog, producer, sizeof producer);
    ev_h5out *out = NULL;
    int st = ev_h5out_open(path, &out);
    if (st) return st;
    st = ev_h5_write_provenance(out->file, CK_SCHEMA, 1, producer, argc, argv);
    /* the run's own command line, NUL-separated, for the resumed output */
    size_t n = 0;
    for (int i = 0; i < argc; i++) n += strlen(argv[i]) + 1;
    uint8_t *buf = malloc(n + 1);
    if (!buf) st = ev_error_set(EV_ENOMEM, "out of memory");
    if (!st) {
        size_t k = 0;
        for (int i = 0; i < argc; i++) {
            size_t l = strlen(argv[i]) + 1;
            memcpy(buf + k, argv[i], l);
            k += l;
        }
        hsize_t dims = n;
        st = ev_h5_write_uint8(out->file, "checkpoint/argv", 1, &dims, buf);
    }
    free(buf);
    if (!st) st = ev_integrate_write_checkpoint(out->file, g);
    if (st) {
        ev_h5out_abort(out);
        return ev_error_prefix(st, "checkpoint %s", path);
    }
    st = ev_h5out_commit(out);
    return st ? ev_error_prefix(st, "checkpoint %s", path) : EV_OK;
}

/* Load a checkpoint: the integrator and the original argv (malloc'ed). */
static int read_checkpoint(const char *path, ev_integrate **g, int *argc, char ***argv, char **argbuf)
{
    hid_t f;
    *g = NULL;
    *argv = NULL;
    *argbuf = NULL;
    int st = ev_h5_open_read(path, &f);
    if (st) return ev_error_prefix(st, "%s", path);
    if ((st = ev_h5_check_schema(f, CK_SCHEMA, NULL))) goto done;
    hsize_t dims[1];
    int64_t *v = NULL;
    if ((st = ev_h5_read_int64(f, "checkpoint/argv", 1, dims, &v))) goto done;
    size_t n = dims[0];
    char *b = malloc(n + 1);
    if (!b) {
        free(v);
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    int cnt = 0;
    for (size_t i = 0; i < n; i++) {
        b[i] = (char)v[i];
        if (!b[i]) cnt++;
    }
    free(v);
    b[n] = '\0';
    if (n == 0 || b[n - 1] != '\0' || cnt < 1) {
        free(b);
        st = ev_error_set(EV_EFORMAT, "checkpoint/argv is malformed");
        goto done;
    }
    char **av = calloc((size_t)cnt + 1, sizeof *av);
    if (!av) {
        free(b);
        st = ev_error_set(EV_ENOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0, k = 0; k < (size_t)cnt; k++) {
        av[k] = b + i;
        i += strlen(b + i) + 1;
    }
    *argc = cnt;
    *argv = av;
    *argbuf = b;
    st = ev_integrate_read_checkpoint(f, g);
done:
    H5Fclose(f);
    if (st) {
        free(*argv);
        free(*argbuf);
        *argv = NULL;
        *argbuf = NULL;
        return ev_error_prefix(st, "%s", path);
    }
    return EV_OK;
}

/* ---- running ---- */

static const char *phase_name(const ev_integrate *g)
{
    if (g->step < g->quench_start) return "melt";
    if (g->step < g->quench_start + g->n_quench) return "quench";
    return "relax";
}

/* Run g up to step `until` (< 0: the end), with progress, checkpoints and
 * signal handling. Returns EV_OK, EV_EINTR (signal; checkpoint written if
 * requested) or an error. */
static int run(ev_integrate *g, const config *c, ev_progress *pr, int argc, char **argv, int64_t until,
               const char *label)
{
    int64_t total = ev_integrate_total_steps(g);
    int64_t end = (until >= 0 && until < total) ? until : total;
    int64_t ck_every = c->checkpoint ? llround(c->ck_interval / g->par.dt) : 0;
    if (ck_every < 1) ck_every = 1;
    const int64_t chunk = 1000;
    while (g->step < end) {
        int64_t stop = g->step + chunk;
        if (stop > end) stop = end;
        if (c->checkpoint) {
            int64_t next_ck = (g->step / ck_every + 1) * ck_every;
            if (next_ck < stop) stop = next_ck;
        }
        int st = ev_integrate_run(g, stop - g->step, stop);
        if (st) return st;
        if (c->checkpoint && g->step % ck_every == 0 && g->step < total) {
            if ((st = write_checkpoint(c->checkpoint, g, argc, argv))) return st;
        }
        if (got_signal) {
            if (c->checkpoint && (st = write_checkpoint(c->checkpoint, g, argc, argv))) return st;
            return EV_EINTR;
        }
        char extra[160];
        snprintf(extra, sizeof extra, "%s%s t=%.0f d=%.3f T1=%lld", label, phase_name(g), ev_integrate_time(g),
                 ev_tissue_disorder(g->t), (long long)g->t1_count);
        ev_progress_update(pr, "step", (double)g->step, (double)total, extra);
    }
    return EV_OK;
}

static int exit_for_signal(void)
{
    fprintf(stderr, "%s: interrupted by signal %d\n", prog, (int)got_signal);
    return got_signal == SIGTERM ? EV_EXIT_SIGTERM : EV_EXIT_SIGINT;
}

static void summary(const config *c, const ev_tissue *t, const ev_integrate *g, double wall)
{
    if (c->quiet) return;
    if (g)
        fprintf(stderr, "%s: %d cells, d = %.4f, %lld T1s (%lld refused), t = %g, wall %.1f s\n", prog, t->nc,
                ev_tissue_disorder(t), (long long)g->t1_count, (long long)g->t1_refused, ev_integrate_time(g), wall);
    else
        fprintf(stderr, "%s: %d cells, d = %.4f (hexagonal lattice), wall %.1f s\n", prog, t->nc,
                ev_tissue_disorder(t), wall);
}

/* What the search's callbacks need of the run. */
typedef struct search_ctx {
    const config *c;
    ev_progress *pr;
    int argc;
    char **argv;
} search_ctx;

static int search_run(void *vctx, ev_integrate *g, int64_t until, const char *label)
{
    search_ctx *x = vctx;
    return run(g, x->c, x->pr, x->argc, x->argv, until, label);
}

/* One line on stderr per attempt (not with --quiet). */
static void search_report(void *vctx, const ev_target_log *tl, size_t k, double D)
{
    search_ctx *x = vctx;
    if (x->c->quiet) return;
    const char *nl = x->pr->enabled ? "\n" : "";
    if (isnan(tl->d[k]))
        fprintf(stderr, "%s%s: target d = %.4f: try %zu quench rate %.6g: %lld quadrilaterals after the quench, not relaxed\n",
                nl, prog, D, k + 1, tl->rate[k], (long long)tl->quads_quench[k]);
    else
        fprintf(stderr, "%s%s: target d = %.4f: try %zu quench rate %.6g -> d = %.4f, quadrilaterals: %lld (%lld after the quench), shortest side %.4g\n",
                nl, prog, D, k + 1, tl->rate[k], tl->d[k], (long long)tl->quads[k], (long long)tl->quads_quench[k],
                tl->min_side[k]);
}

/* A resume: the checkpoint's command line defines the run, c (parsed from
 * the resume's own command line) gives -o, --checkpoint, --progress, --quiet.
 * Parses the stored command line into cli and c, loads *g. Returns
 * EV_EXIT_OK or the exit code of a bad checkpoint. */
static int load_resume(ev_cli *cli, config *c, ev_integrate **g, char ***run_argv, char **argbuf)
{
    if (c->not_with_resume[0])
        ev_usage_error(prog, "%s cannot be combined with --resume (the checkpoint holds every parameter)",
                       c->not_with_resume);
    const config rc = *c;
    int run_argc = 0;
    if (read_checkpoint(rc.resume, g, &run_argc, run_argv, argbuf)) {
        ev_report_error(prog);
        return EV_EXIT_INPUT;
    }
    ev_cli_free(cli);
    ev_usage_error_stored(rc.resume);
    parse(cli, run_argc, *run_argv, c);
    finish_run(c);
    ev_usage_error_stored(NULL);
    if (rc.out) c->out = rc.out;
    if (rc.checkpoint) c->checkpoint = rc.checkpoint;
    c->progress = rc.progress;
    c->quiet = rc.quiet;
    if (!isnan(c->target.d)) {
        fprintf(stderr, "%s: %s: checkpoint of a --target-d run cannot be resumed\n", prog, rc.resume);
        return EV_EXIT_INPUT;
    }
    return EV_EXIT_OK;
}

/* The --target-d search from g and its outcome: the sample written (exit 0),
 * or a miss without --keep-closest (exit 3, no file). */
static int run_target(const config *c, const ev_cli *cli, const ev_cmd *eff, ev_integrate *g, ev_progress *pr,
                      double w0)
{
    static ev_target_log tl;
    ev_integrate *best = NULL;
    search_ctx sx = {c, pr, cli->argc, cli->argv};
    ev_target_params tp = c->target;
    tp.first_rate = c->set_rate ? c->par.quench_rate : NAN;
    tp.has_quench_seed = c->has_quench_seed;
    tp.quench_seed = c->quench_seed;
    int st = ev_target_search(g, &tp, search_run, search_report, &sx, &tl, &best);
    ev_progress_end(pr);
    if (st == EV_EINTR) return exit_for_signal();
    if (st) {
        ev_report_error(prog);
        return EV_EXIT_INPUT;
    }
    int code = EV_EXIT_OK;
    if (!tl.reached) {
        char quads[64] = "", side[64] = "";
        if (c->target.max_quads >= 0)
            snprintf(quads, sizeof quads, " with at most %ld quadrilaterals", c->target.max_quads);
        if (c->target.min_side > 0)
            snprintf(side, sizeof side, "%s sides >= %g", quads[0] ? " and" : " with", c->target.min_side);
        fprintf(stderr, "%s: %starget d = %.4f%s%s not reached within %ld attempts; %s (d = %.4f, %d quadrilaterals, shortest side %.4g)%s\n",
                prog, c->keep_closest ? "warning: " : "", c->target.d, quads, side, c->target.max_attempts,
                c->keep_closest ? "wrote the closest sample" : "no output written; the closest sample had",
                ev_tissue_disorder(best->t), ev_tissue_count_sided(best->t, 4), ev_tissue_min_side(best->t),
                c->keep_closest ? " (target_reached = 0)" : "; --keep-closest writes it");
        if (!c->keep_closest) code = EV_EXIT_TARGET;
    }
    if (code == EV_EXIT_OK) {
        /* the root attributes describe the sample written */
        config cw = *c;
        cw.par.quench_rate = best->par.quench_rate;
        cw.has_quench_seed = tl.seed[tl.best] >= 0;
        cw.quench_seed = (unsigned long)(tl.seed[tl.best] >= 0 ? tl.seed[tl.best] : 0);
        if (write_result(&cw, eff, cli->argc, cli->argv, best->t, best, &tl)) {
            ev_report_error(prog);
            code = EV_EXIT_INPUT;
        } else {
            summary(c, best->t, best, ev_wall_time() - w0);
        }
    }
    ev_integrate_free(best);
    return code;
}

/* The plain protocol from g: melt, (reseed), quench, relax; write. */
static int run_plain(const config *c, const ev_cli *cli, const ev_cmd *eff, ev_integrate *g, ev_progress *pr,
                     double w0)
{
    int st = EV_OK;
    if (c->has_quench_seed && g->step <= g->quench_start) {
        st = run(g, c, pr, cli->argc, cli->argv, g->quench_start, "");
        if (!st) ev_ou_seed(g->ou, c->quench_seed);
    }
    if (!st) st = run(g, c, pr, cli->argc, cli->argv, -1, "");
    ev_progress_end(pr);
    if (st == EV_EINTR) return exit_for_signal();
    if (st || ev_integrate_finish(g) || write_result(c, eff, cli->argc, cli->argv, g->t, g, NULL)) {
        ev_report_error(prog);
        return EV_EXIT_INPUT;
    }
    summary(c, g->t, g, ev_wall_time() - w0);
    return EV_EXIT_OK;
}

int main(int argc, char **argv)
{
    gsl_set_error_handler_off();
    ev_h5_init();
    /* static: reachable (not a leak) when an option error or --help exits early */
    static ev_cli cli = {.prog = "epivae-generate", .usage = usage};
    config c;
    char **run_argv = NULL; /* a resume: the checkpoint's command line */
    char *argbuf = NULL;
    ev_integrate *g = NULL;
    ev_tissue *lattice = NULL;
    ev_cmd eff;
    ev_cmd_init(&eff);
    int code = EV_EXIT_OK;

    parse(&cli, argc, argv, &c);
    if (c.resume) code = load_resume(&cli, &c, &g, &run_argv, &argbuf);
    else finish_run(&c);
    if (code != EV_EXIT_OK) goto done;
    /* cli.argv, the command line as given: checkpoints store it, files keep it as command_line */
    cli.output = c.out;
    ev_cli_check_output(&cli);
    effective_command(&c, &eff);
    if (ev_cmd_check(&eff) || check_output_dir(c.out)) goto fail;
    install_signals();
    double w0 = ev_wall_time();
    ev_progress pr;
    ev_progress_init(&pr, c.progress, c.quiet);

    if (!strcmp(c.preset, "hex")) {
        if (!(lattice = ev_tissue_hex_lattice(c.nx, c.ny))) goto fail;
        if (write_result(&c, &eff, cli.argc, cli.argv, lattice, NULL, NULL)) goto fail;
        summary(&c, lattice, NULL, ev_wall_time() - w0);
        goto done;
    }
    if (!g) {
        if (!(lattice = ev_tissue_hex_lattice(c.nx, c.ny))) goto fail;
        if (!(g = ev_integrate_alloc(lattice, &c.par))) goto fail;
        g->log_t1 = c.t1_log;
    }
    code = !isnan(c.target.d) ? run_target(&c, &cli, &eff, g, &pr, w0) : run_plain(&c, &cli, &eff, g, &pr, w0);
    goto done;
fail:
    ev_report_error(prog);
    code = EV_EXIT_INPUT;
done:
    ev_integrate_free(g);
    ev_tissue_free(lattice);
    ev_cmd_free(&eff);
    ev_cli_free(&cli);
    free(run_argv);
    free(argbuf);
    return code;
}
