/* ev_objective — see ev_objective.h. */
#include "ev_objective.h"

#include <math.h>

double ev_minimize_force_norm(size_t n, size_t npair, const double *g)
{
    double m = 0.0;
    for (size_t i = 0; i < npair; i++) {
        double s = g[2 * i] * g[2 * i] + g[2 * i + 1] * g[2 * i + 1];
        if (s > m) m = s;
    }
    m = sqrt(m);
    for (size_t i = 2 * npair; i < n; i++)
        if (fabs(g[i]) > m) m = fabs(g[i]);
    return m;
}
