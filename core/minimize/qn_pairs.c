/* Quasi-Newton pairs and the two-loop recursion — see qn_pairs.h. */
#include "qn_pairs.h"

#include "ev_error.h"

#include <math.h>
#include <stdlib.h>

int ev_qn_init(ev_qn *q, size_t n, int memory)
{
    q->n = n;
    q->memory = memory;
    q->count = q->head = 0;
    q->s = malloc((size_t)memory * n * sizeof *q->s);
    q->y = malloc((size_t)memory * n * sizeof *q->y);
    q->rho = malloc((size_t)memory * sizeof *q->rho);
    q->alpha = malloc((size_t)memory * sizeof *q->alpha);
    return q->s && q->y && q->rho && q->alpha ? EV_OK : EV_ENOMEM;
}

void ev_qn_release(ev_qn *q)
{
    free(q->s);
    free(q->y);
    free(q->rho);
    free(q->alpha);
}

static double dot(size_t n, const double *a, const double *b)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++) s += a[i] * b[i];
    return s;
}

void ev_qn_store(ev_qn *q, const double *x0, const double *x1, const double *g0, const double *g1, double min_ratio)
{
    const size_t n = q->n;
    double ys = 0.0, yy = 0.0;
    for (size_t i = 0; i < n; i++) {
        double si = x1[i] - x0[i], yi = g1[i] - g0[i];
        ys += yi * si;
        yy += yi * yi;
    }
    if (!(ys > min_ratio * yy) || !(yy > 0) || !isfinite(ys) || !isfinite(yy)) return;
    int j;
    if (q->count < q->memory) {
        j = (q->head + q->count) % q->memory;
        q->count++;
    } else { /* overwrite the oldest */
        j = q->head;
        q->head = (q->head + 1) % q->memory;
    }
    double *s = q->s + (size_t)j * n, *y = q->y + (size_t)j * n;
    for (size_t i = 0; i < n; i++) {
        s[i] = x1[i] - x0[i];
        y[i] = g1[i] - g0[i];
    }
    q->rho[j] = 1.0 / ys;
}

int ev_qn_direction(ev_qn *q, const double *g, double *d, int (*h0)(double *d, void *ctx), void *ctx)
{
    const size_t n = q->n;
    for (size_t i = 0; i < n; i++) d[i] = -g[i];
    for (int k = q->count - 1; k >= 0; k--) { /* newest to oldest */
        int j = (q->head + k) % q->memory;
        const double *s = q->s + (size_t)j * n, *y = q->y + (size_t)j * n;
        double a = q->rho[j] * dot(n, s, d);
        q->alpha[j] = a;
        for (size_t i = 0; i < n; i++) d[i] -= a * y[i];
    }
    int st = h0(d, ctx);
    if (st) return st;
    for (int k = 0; k < q->count; k++) { /* oldest to newest */
        int j = (q->head + k) % q->memory;
        const double *s = q->s + (size_t)j * n, *y = q->y + (size_t)j * n;
        double b = q->rho[j] * dot(n, y, d);
        for (size_t i = 0; i < n; i++) d[i] += (q->alpha[j] - b) * s[i];
    }
    return EV_OK;
}
