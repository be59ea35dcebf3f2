/* ev_error — see ev_error.h. */
#include "ev_error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const char *const ev_status_text[EV_NSTATUS] = {
    [EV_OK] = "success",
    [EV_ENOMEM] = "out of memory",
    [EV_EIO] = "input/output error",
    [EV_EFORMAT] = "malformed file",
    [EV_ESCHEMA] = "wrong or missing schema",
    [EV_ETOPOLOGY] = "inconsistent tissue topology",
    [EV_EINVAL] = "invalid argument",
    [EV_ENOCONV] = "did not converge",
    [EV_EINTR] = "interrupted",
    [EV_EREFUSED] = "operation refused",
};

static _Thread_local char ev_msg[1024];
static _Thread_local int ev_last_status;

const char *ev_strerror(int status)
{
    if (status < 0 || status >= EV_NSTATUS) return "unknown error";
    return ev_status_text[status];
}

int ev_error_set(int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(ev_msg, sizeof ev_msg, fmt, ap);
    va_end(ap);
    ev_last_status = status;
    return status;
}

int ev_error_prefix(int status, const char *fmt, ...)
{
    char prefix[512], old[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(prefix, sizeof prefix, fmt, ap);
    va_end(ap);
    memcpy(old, ev_msg, sizeof old);
    if (old[0] == '\0')
        snprintf(old, sizeof old, "%s", ev_strerror(status));
    snprintf(ev_msg, sizeof ev_msg, "%s: %s", prefix, old);
    ev_last_status = status;
    return status;
}

const char *ev_error_message(void)
{
    if (ev_msg[0] == '\0') return ev_strerror(ev_last_status);
    return ev_msg;
}

void ev_error_clear(void)
{
    ev_msg[0] = '\0';
    ev_last_status = EV_OK;
}
