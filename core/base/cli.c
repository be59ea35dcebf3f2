/* ev_cli — see ev_cli.h. */
#include "ev_cli.h"

#include "ev_error.h"
#include "ev_version.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

int ev_parse_double(const char *s, double *v)
{
    if (!s || !*s) return -1;
    char *end;
    errno = 0;
    double x = strtod(s, &end);
    if (*end != '\0' || errno == ERANGE || !isfinite(x)) return -1;
    *v = x;
    return 0;
}

int ev_parse_long(const char *s, long *v)
{
    if (!s || !*s) return -1;
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (*end != '\0' || errno == ERANGE) return -1;
    *v = x;
    return 0;
}

int ev_parse_range(const char *s, double *a, double *b, long *n)
{
    char buf[256];
    if (!s || strlen(s) >= sizeof buf) return -1;
    strcpy(buf, s);
    char *c1 = strchr(buf, ':');
    char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2 || strchr(c2 + 1, ':')) return -1;
    *c1 = *c2 = '\0';
    if (ev_parse_double(buf, a) || ev_parse_double(c1 + 1, b) || ev_parse_long(c2 + 1, n) || *n < 1) return -1;
    return 0;
}

static const char *stored_file; /* ev_usage_error_stored */

void ev_usage_error_stored(const char *file) { stored_file = file; }

void ev_usage_error(const char *prog, const char *fmt, ...)
{
    va_list ap;
    if (stored_file) fprintf(stderr, "%s: %s: stored command line is invalid: ", prog, stored_file);
    else fprintf(stderr, "%s: ", prog);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    if (stored_file) {
        fputc('\n', stderr);
        exit(EV_EXIT_INPUT);
    }
    fprintf(stderr, "\nTry '%s --help'.\n", prog);
    exit(EV_EXIT_USAGE);
}

void ev_report_error(const char *prog)
{
    fprintf(stderr, "%s: %s\n", prog, ev_error_message());
}

double ev_opt_double(const char *prog, const char *opt, const char *s)
{
    double v;
    if (ev_parse_double(s, &v)) ev_usage_error(prog, "%s needs a finite number, got '%s'", opt, s ? s : "");
    return v;
}

double ev_opt_positive(const char *prog, const char *opt, const char *s)
{
    double v = ev_opt_double(prog, opt, s);
    if (!(v > 0)) ev_usage_error(prog, "%s must be positive, got '%s'", opt, s);
    return v;
}

double ev_opt_nonnegative(const char *prog, const char *opt, const char *s)
{
    double v = ev_opt_double(prog, opt, s);
    if (!(v >= 0)) ev_usage_error(prog, "%s must not be negative, got '%s'", opt, s);
    return v;
}

long ev_opt_long(const char *prog, const char *opt, const char *s, long min, long max)
{
    long v;
    if (ev_parse_long(s, &v)) ev_usage_error(prog, "%s needs an integer, got '%s'", opt, s ? s : "");
    if (v < min || v > max) ev_usage_error(prog, "%s must lie in [%ld, %ld], got %ld", opt, min, max, v);
    return v;
}

double ev_wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void ev_progress_init(ev_progress *p, int force, int quiet)
{
    p->enabled = !quiet && (force || isatty(STDERR_FILENO));
    p->start = ev_wall_time();
    p->last = -1.0;
    p->beyond = 0;
    p->at_total = 0;
}

/* a count: an integer as an integer (1873000, not 1.873e+06), anything else in 6 digits */
static void progress_count(char *b, size_t n, double x)
{
    if (x == floor(x) && fabs(x) < 1e15) snprintf(b, n, "%.0f", x);
    else snprintf(b, n, "%.6g", x);
}

static void progress_duration(char *b, size_t n, double s)
{
    if (s < 59.5) snprintf(b, n, "%.0fs", s);
    else if (s < 3600) snprintf(b, n, "%dm%02ds", (int)(s / 60), (int)fmod(s, 60));
    else snprintf(b, n, "%dh%02dm", (int)(s / 3600), (int)fmod(s / 60, 60));
}

void ev_progress_update(ev_progress *p, const char *label, double done, double total, const char *extra)
{
    if (!p->enabled) return;
    double now = ev_wall_time();
    if (done >= total) {
        if (p->at_total) p->beyond++;
        p->at_total = 1;
    } else { /* a new round (the generator's next attempt at a target d) */
        p->at_total = 0;
        p->beyond = 0;
    }
    if (p->last >= 0 && now - p->last < 0.2 && done < total) return;
    p->last = now;
    double pct = total > 0 ? 100.0 * done / total : 0.0, elapsed = now - p->start;
    char d[32], t[32], rate[48] = "", eta[48] = "", more[40] = "";
    progress_count(d, sizeof d, done);
    progress_count(t, sizeof t, total);
    if (done > 0 && elapsed > 0) {
        double r = (done + (double)p->beyond) / elapsed;
        snprintf(rate, sizeof rate, r >= 100 ? ", %.0f/s" : ", %.3g/s", r);
        if (done < total) {
            char e[24];
            progress_duration(e, sizeof e, (total - done) * elapsed / done);
            snprintf(eta, sizeof eta, ", ETA %s", e);
        }
    }
    if (p->beyond) snprintf(more, sizeof more, " +%ld more", p->beyond);
    fprintf(stderr, "\r%s %s/%s (%5.1f%%)%s %.1fs%s%s %s   ", label, d, t, pct, more, elapsed, rate, eta,
            extra ? extra : "");
    fflush(stderr);
}

void ev_progress_end(ev_progress *p)
{
    if (p->enabled && p->last >= 0) fputc('\n', stderr);
}

/* ---- one option grammar ---- */

enum { ID_HELP = 0x10000, ID_VERSION, ID_PROGRESS, ID_QUIET };

int ev_cli_parse(ev_cli *cli, int argc, char **argv, const ev_cli_opt *opts, ev_cli_handler handle, void *ctx)
{
    static const ev_cli_opt common[] = {{"help", 0, ID_HELP},         {"version", 0, ID_VERSION},
                                        {"output", 1, 'o'},           {"progress", 0, ID_PROGRESS},
                                        {"quiet", 0, ID_QUIET},       {NULL, 0, 0}};
    size_t n = 0;
    while (opts && opts[n].name) n++;
    size_t ncommon = sizeof common / sizeof common[0] - 1;
    struct option *lo = calloc(n + ncommon + 1, sizeof *lo);
    cli->argv = malloc(((size_t)argc + 1) * sizeof *cli->argv);
    if (!lo || !cli->argv) {
        free(lo);
        ev_usage_error(cli->prog, "out of memory");
    }
    memcpy(cli->argv, argv, (size_t)argc * sizeof *argv);
    cli->argv[argc] = NULL;
    cli->argc = argc;
    cli->output = NULL;
    cli->progress = cli->quiet = 0;
    for (size_t i = 0; i < n + ncommon; i++) {
        const ev_cli_opt *o = i < n ? &opts[i] : &common[i - n];
        lo[i] = (struct option){o->name, o->has_arg ? required_argument : no_argument, NULL, o->id};
    }
    int c, idx;
    opterr = 0;
    optind = 0; /* glibc: full reinitialization, so a second command line parses afresh */
    while ((c = getopt_long(argc, argv, ":ho:", lo, (idx = -1, &idx))) != -1) {
        char name[128];
        if (idx >= 0) snprintf(name, sizeof name, "--%s", lo[idx].name);
        else if (c != ':' && c != '?') snprintf(name, sizeof name, "-%c", c);
        else if (optopt > 0 && optopt < 128) snprintf(name, sizeof name, "-%c", optopt);
        else snprintf(name, sizeof name, "%s", argv[optind - 1]);
        switch (c) {
        case 'h':
        case ID_HELP:
            free(lo);
            cli->usage(stdout);
            exit(EV_EXIT_OK);
        case ID_VERSION:
            free(lo);
            ev_cli_print_version(cli->prog);
            exit(EV_EXIT_OK);
        case 'o': cli->output = optarg; break;
        case ID_PROGRESS: cli->progress = 1; break;
        case ID_QUIET: cli->quiet = 1; break;
        case ':': {
            free(lo);
            ev_usage_error(cli->prog, "option '%s' needs a value", name);
        }
        case '?': {
            free(lo);
            ev_usage_error(cli->prog, "unknown or ambiguous option '%s'", name);
        }
        default: handle(ctx, c, name, optarg); break;
        }
    }
    free(lo);
    return optind;
}

void ev_cli_free(ev_cli *cli)
{
    if (!cli) return;
    free(cli->argv);
    cli->argv = NULL;
    cli->argc = 0;
}

void ev_cli_check_output(const ev_cli *cli)
{
    if (cli->output && strcmp(cli->output, "-") == 0 && isatty(STDOUT_FILENO))
        ev_usage_error(cli->prog, "refusing to write HDF5 to a terminal (-o -): redirect or pipe standard output");
}

void ev_cli_producer(const char *prog, char *buf, size_t size)
{
    const char *d = ev_build_describe();
    if (strcmp(d, EV_VERSION) == 0 || !*d) snprintf(buf, size, "%s %s", prog, EV_VERSION);
    else snprintf(buf, size, "%s %s (%s)", prog, EV_VERSION, d);
}

void ev_cli_print_version(const char *prog)
{
    char buf[256];
    ev_cli_producer(prog, buf, sizeof buf);
    printf("%s\n", buf);
}

/* ---- the effective command ---- */

void ev_cmd_init(ev_cmd *c) { memset(c, 0, sizeof *c); }

void ev_cmd_word(ev_cmd *c, const char *w)
{
    if (c->failed) return;
    if (c->argc + 2 > c->cap) {
        int cap = c->cap ? 2 * c->cap : 32;
        char **a = realloc(c->argv, (size_t)cap * sizeof *a);
        if (!a) {
            c->failed = 1;
            return;
        }
        c->argv = a;
        c->cap = cap;
    }
    size_t l = strlen(w) + 1;
    char *s = malloc(l);
    if (!s) {
        c->failed = 1;
        return;
    }
    memcpy(s, w, l);
    c->argv[c->argc++] = s;
    c->argv[c->argc] = NULL;
}

void ev_cmd_str(ev_cmd *c, const char *opt, const char *v)
{
    ev_cmd_word(c, opt);
    ev_cmd_word(c, v);
}

void ev_cmd_format_double(char buf[EV_CMD_DOUBLE_LEN], double v)
{
    if (isinf(v)) snprintf(buf, EV_CMD_DOUBLE_LEN, "%s", v > 0 ? "inf" : "-inf");
    else /* the shortest %g that reads back as v */
        for (int prec = 15; prec <= 17; prec++) {
            snprintf(buf, EV_CMD_DOUBLE_LEN, "%.*g", prec, v);
            if (strtod(buf, NULL) == v) break;
        }
}

void ev_cmd_double(ev_cmd *c, const char *opt, double v)
{
    char b[EV_CMD_DOUBLE_LEN];
    ev_cmd_format_double(b, v);
    ev_cmd_str(c, opt, b);
}

void ev_cmd_long(ev_cmd *c, const char *opt, long v)
{
    char b[32];
    snprintf(b, sizeof b, "%ld", v);
    ev_cmd_str(c, opt, b);
}

int ev_cmd_check(const ev_cmd *c)
{
    return c->failed ? ev_error_set(EV_ENOMEM, "out of memory") : EV_OK;
}

void ev_cmd_free(ev_cmd *c)
{
    for (int i = 0; i < c->argc; i++) free(c->argv[i]);
    free(c->argv);
    ev_cmd_init(c);
}
