/* ev_cli — what the three thin tools share: strict number parsing, the
 * argument-error contract of every tool ("prog: message" on stderr, exit 2),
 * and progress reporting on stderr. */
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
} ev_progress;

void ev_progress_init(ev_progress *p, int force, int quiet);
/* Print "\r<label> <done>/<total> (<pct>%) <extra>" when due. */
void ev_progress_update(ev_progress *p, const char *label, double done, double total, const char *extra);
/* Finish the progress line (newline) if anything was printed. */
void ev_progress_end(ev_progress *p);

/* Wall-clock seconds (monotonic). */
double ev_wall_time(void);

#endif
