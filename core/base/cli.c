/* ev_cli — see ev_cli.h. */
#include "ev_cli.h"

#include "ev_error.h"

#include <errno.h>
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

void ev_usage_error(const char *prog, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "%s: ", prog);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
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
}

void ev_progress_update(ev_progress *p, const char *label, double done, double total, const char *extra)
{
    if (!p->enabled) return;
    double now = ev_wall_time();
    if (p->last >= 0 && now - p->last < 0.2 && done < total) return;
    p->last = now;
    double pct = total > 0 ? 100.0 * done / total : 0.0;
    fprintf(stderr, "\r%s %.6g/%.6g (%5.1f%%) %.1fs %s   ", label, done, total, pct, now - p->start, extra ? extra : "");
    fflush(stderr);
}

void ev_progress_end(ev_progress *p)
{
    if (p->enabled && p->last >= 0) fputc('\n', stderr);
}
