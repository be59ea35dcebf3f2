/* ev_cli — what the three thin tools share: one option grammar (getopt_long
 * with the common options handled here), strict number parsing, the
 * argument-error contract of every tool ("prog: message" on stderr, exit 2),
 * the version string, the effective command line, and progress on stderr. */
#ifndef EV_CLI_H
#define EV_CLI_H

#include <stdio.h>

/* Exit codes of every tool. */
enum { EV_EXIT_OK = 0, EV_EXIT_INPUT = 1, EV_EXIT_USAGE = 2, EV_EXIT_SIGINT = 130, EV_EXIT_SIGTERM = 143 };

/* Parse a finite double / an integer; the whole string must be consumed.
 * Return 0 on success, -1 otherwise (nothing printed). */
int ev_parse_double(const char *s, double *v);
int ev_parse_long(const char *s, long *v);
/* "A:B:N" with finite A, B and integer N >= 1 (N == 1 requires A == B is not
 * enforced; the sweep is A alone). */
int ev_parse_range(const char *s, double *a, double *b, long *n);

/* Print "prog: <message>" and "Try 'prog --help'." on stderr; exit(2). */
void ev_usage_error(const char *prog, const char *fmt, ...) __attribute__((format(printf, 2, 3), noreturn));

/* While file != NULL, ev_usage_error reports a command line stored in file
 * (a checkpoint) instead: "prog: FILE: stored command line is invalid:
 * <message>", exit 1 (bad input, not a usage error). NULL restores exit 2. */
void ev_usage_error_stored(const char *file);

/* Print "prog: <ev_error_message()>" on stderr. */
void ev_report_error(const char *prog);

/* Option-value helpers that call ev_usage_error on failure. */
double ev_opt_double(const char *prog, const char *opt, const char *s);
double ev_opt_positive(const char *prog, const char *opt, const char *s);
double ev_opt_nonnegative(const char *prog, const char *opt, const char *s);
long ev_opt_long(const char *prog, const char *opt, const char *s, long min, long max);

/* Progress on stderr: shown when stderr is a terminal, or forced; quiet
 * silences. Updates at most ~5 times a second. */
typedef struct ev_progress {
    int enabled;
    double last;   /* wall time of the last print [s] */
    double start;  /* wall time at init [s] */
    long beyond;   /* updates at done = total after the first (a sweep's bisection, refinements) */
    int at_total;  /* an update at done = total was seen */
} ev_progress;

void ev_progress_init(ev_progress *p, int force, int quiet);
/* Print "\r<label> <done>/<total> (<pct>%) <elapsed>, <rate>/s, ETA <time> <extra>" when due;
 * integral counts as integers; further updates at done = total are counted ("+N more"). */
void ev_progress_update(ev_progress *p, const char *label, double done, double total, const char *extra);
/* Finish the progress line (newline) if anything was printed. */
void ev_progress_end(ev_progress *p);

/* ---- one option grammar ----
 * Long options: --name=value, --name value, any unique prefix of a name;
 * -oFILE, -o FILE, --output=FILE, --output FILE; "--" ends the options;
 * operands may stand anywhere before it (getopt_long permutes argv). */

/* One tool option: long name without "--", whether it takes a value, and
 * the id (>= 256) handed to the tool's handler. A table ends with name NULL. */
typedef struct ev_cli_opt {
    const char *name;
    int has_arg; /* 0 or 1 */
    int id;
} ev_cli_opt;

/* The options every tool shares, filled by ev_cli_parse. */
typedef struct ev_cli {
    const char *prog;            /* "epivae-xxx": messages, --version */
    void (*usage)(FILE *f);      /* prints the tool's --help text */
    const char *output;          /* -o/--output FILE, NULL when not given (points into argv) */
    int progress, quiet;         /* --progress, --quiet */
    int argc;                    /* the command line as given (before getopt permutes argv): */
    char **argv;                 /* argc + 1 pointers into argv's strings, malloc'ed; ev_cli_free */
} ev_cli;

/* Handler of a tool option: opt is "--name" (for messages; valid only during
 * the call), arg its value (NULL for an option without one; points into
 * argv). Errors: ev_usage_error. */
typedef void (*ev_cli_handler)(void *ctx, int id, const char *opt, const char *arg);

/* Parse argv[1..argc) with the tool options opts plus the common ones:
 * -h/--help (cli->usage(stdout), exit 0), --version (ev_cli_print_version,
 * exit 0), -o/--output, --progress, --quiet. Calls handle(ctx, ...) for every
 * tool option in command-line order. Keeps a copy of the command line as
 * given in cli->argc/argv. Returns the index in argv of the first operand
 * (argc when there is none). An unknown or ambiguous option, a missing
 * value, or out of memory: ev_usage_error (exit 2). Parsing again (a stored
 * command line) is allowed: call ev_cli_free in between. */
int ev_cli_parse(ev_cli *cli, int argc, char **argv, const ev_cli_opt *opts, ev_cli_handler handle, void *ctx);
/* Free cli->argv (the strings belong to the caller); NULL-safe. */
void ev_cli_free(ev_cli *cli);

/* Refuse to write a binary file to a terminal: when cli->output is "-" and
 * standard output is a terminal, ev_usage_error (exit 2). */
void ev_cli_check_output(const ev_cli *cli);

/* The build: git describe of the source tree at build time (meson vcs_tag),
 * or the version when the tree was not a git checkout. */
const char *ev_build_describe(void);
/* "prog VERSION (DESCRIBE)", or "prog VERSION" when DESCRIBE is the version:
 * the --version line and the files' producer attribute. Truncated to size. */
void ev_cli_producer(const char *prog, char *buf, size_t size);
/* Print ev_cli_producer's line on stdout. */
void ev_cli_print_version(const char *prog);

/* ---- the effective command ----
 * A command line built from the values that decided a tool's output, every
 * default included, so that running it again gives the same datasets. */
typedef struct ev_cmd {
    int argc;
    char **argv; /* argc strings + NULL, each malloc'ed */
    int cap;
    int failed;  /* an allocation failed: ev_cmd_check reports it */
} ev_cmd;

void ev_cmd_init(ev_cmd *c);
/* Append one word / "opt value" / "opt X" with X the shortest %g (15 to 17
 * digits) that reads back as the double (inf, -inf as such) / "opt %ld". Out of memory sets c->failed (checked once by ev_cmd_check). */
void ev_cmd_word(ev_cmd *c, const char *w);
void ev_cmd_str(ev_cmd *c, const char *opt, const char *v);
void ev_cmd_double(ev_cmd *c, const char *opt, double v);
/* That shortest %g of v (or inf, -inf) into buf. */
enum { EV_CMD_DOUBLE_LEN = 40 };
void ev_cmd_format_double(char buf[EV_CMD_DOUBLE_LEN], double v);
void ev_cmd_long(ev_cmd *c, const char *opt, long v);
/* EV_OK, or EV_ENOMEM (ev_error_set) when an append failed. */
int ev_cmd_check(const ev_cmd *c);
void ev_cmd_free(ev_cmd *c);

/* Wall-clock seconds (monotonic). */
double ev_wall_time(void);

#endif
