/* ev_error — status codes, their message table, and the one error reporter.
 *
 * Every fallible function in libepivae returns an int status (EV_OK == 0) or
 * NULL, and on failure records a one-line, human-readable message with
 * ev_error_set(). Tools print "prog: <message>" from ev_error_message().
 * The message buffer is per thread; a later error overwrites an earlier one. */
#ifndef EV_ERROR_H
#define EV_ERROR_H

enum ev_status {
    EV_OK = 0,
    EV_ENOMEM,     /* allocation failed */
    EV_EIO,        /* reading or writing a file failed */
    EV_EFORMAT,    /* a file is not HDF5, or lacks/mistypes a dataset */
    EV_ESCHEMA,    /* wrong or missing schema attribute */
    EV_ETOPOLOGY,  /* tissue topology or geometry is inconsistent */
    EV_EINVAL,     /* an argument is out of its domain */
    EV_ENOCONV,    /* an iterative method hit its cap without converging */
    EV_EINTR,      /* interrupted by a signal (checkpoint written) */
    EV_EREFUSED,   /* an operation was refused (e.g. a T1 making a 2-gon) */
    EV_NSTATUS
};

/* Static text for a status code ("out of memory", ...). Never NULL. */
const char *ev_strerror(int status);

/* Record a printf-style message for the current error and return status. */
int ev_error_set(int status, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Prefix the current message with "prefix: " (e.g. a file name). Returns status. */
int ev_error_prefix(int status, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* The last recorded message, or ev_strerror of the last status if none. */
const char *ev_error_message(void);

/* Forget the last message. */
void ev_error_clear(void);

#endif
