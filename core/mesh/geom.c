/* ev_geom — see ev_geom.h. */
#include "ev_geom.h"

#include <math.h>

double ev_polygon_area(int n, const double *xy)
{
    double s = 0.0;
    for (int j = 0; j < n; j++) {
        int k = (j + 1 == n) ? 0 : j + 1;
        s += xy[2 * j] * xy[2 * k + 1] - xy[2 * k] * xy[2 * j + 1];
    }
    return 0.5 * s;
}

double ev_polygon_area_grad(int n, const double *xy, double *g)
{
    for (int j = 0; j < n; j++) {
        int next = (j + 1 == n) ? 0 : j + 1;
        int prev = (j == 0) ? n - 1 : j - 1;
        g[2 * j] = 0.5 * (xy[2 * next + 1] - xy[2 * prev + 1]);
        g[2 * j + 1] = 0.5 * (xy[2 * prev] - xy[2 * next]);
    }
    return ev_polygon_area(n, xy);
}

double ev_polygon_perimeter(int n, const double *xy)
{
    double s = 0.0;
    for (int j = 0; j < n; j++) {
        int k = (j + 1 == n) ? 0 : j + 1;
        s += hypot(xy[2 * k] - xy[2 * j], xy[2 * k + 1] - xy[2 * j + 1]);
    }
    return s;
}

double ev_polygon_perimeter_grad(int n, const double *xy, double *g)
{
    double s = 0.0;
    for (int j = 0; j < n; j++) g[2 * j] = g[2 * j + 1] = 0.0;
    for (int j = 0; j < n; j++) {
        int k = (j + 1 == n) ? 0 : j + 1;
        double dx = xy[2 * k] - xy[2 * j], dy = xy[2 * k + 1] - xy[2 * j + 1];
        double l = hypot(dx, dy);
        s += l;
        if (l > 0.0) {
            dx /= l;
            dy /= l;
            g[2 * k] += dx;
            g[2 * k + 1] += dy;
            g[2 * j] -= dx;
            g[2 * j + 1] -= dy;
        }
    }
    return s;
}

void ev_polygon_area_perimeter_grad(int n, const double *xy, double *A, double *P, double *gA, double *gP)
{
    double a = 0.0, per = 0.0;
    for (int j = 0; j < n; j++) gP[2 * j] = gP[2 * j + 1] = 0.0;
    for (int j = 0; j < n; j++) {
        int k = (j + 1 == n) ? 0 : j + 1;
        int i = (j == 0) ? n - 1 : j - 1;
        double xj = xy[2 * j], yj = xy[2 * j + 1], xk = xy[2 * k], yk = xy[2 * k + 1];
        a += xj * yk - xk * yj;
        gA[2 * j] = 0.5 * (yk - xy[2 * i + 1]);
        gA[2 * j + 1] = 0.5 * (xy[2 * i] - xk);
        double dx = xk - xj, dy = yk - yj, l = sqrt(dx * dx + dy * dy);
        per += l;
        if (l > 0.0) {
            dx /= l;
            dy /= l;
            gP[2 * k] += dx;
            gP[2 * k + 1] += dy;
            gP[2 * j] -= dx;
            gP[2 * j + 1] -= dy;
        }
    }
    *A = 0.5 * a;
    *P = per;
}

void ev_polygon_centroid(int n, const double *xy, double c[2])
{
    double a = 0.0, cx = 0.0, cy = 0.0;
    for (int j = 0; j < n; j++) {
        int k = (j + 1 == n) ? 0 : j + 1;
        double cr = xy[2 * j] * xy[2 * k + 1] - xy[2 * k] * xy[2 * j + 1];
        a += cr;
        cx += (xy[2 * j] + xy[2 * k]) * cr;
        cy += (xy[2 * j + 1] + xy[2 * k + 1]) * cr;
    }
    c[0] = cx / (3.0 * a);
    c[1] = cy / (3.0 * a);
}
