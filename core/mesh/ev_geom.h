/* ev_geom — 2D polygon geometry with analytic gradients.
 *
 * All functions take an unwrapped polygon xy[n][2] (see ev_cell_unwrap),
 * counter-clockwise for positive area. Gradients are written to g[n][2]
 * (overwritten, not accumulated): g[j] = d(quantity)/d(xy[j]). */
#ifndef EV_GEOM_H
#define EV_GEOM_H

/* Signed area by the shoelace formula. */
double ev_polygon_area(int n, const double *xy);
/* Signed area and its gradient: dA/dx_j = (y_{j+1} - y_{j-1})/2,
 * dA/dy_j = (x_{j-1} - x_{j+1})/2. */
double ev_polygon_area_grad(int n, const double *xy, double *g);

/* Perimeter (sum of side lengths). */
double ev_polygon_perimeter(int n, const double *xy);
/* Perimeter and its gradient: dP/dr_j = u_{j-1,j} - u_{j,j+1} (unit side vectors). */
double ev_polygon_perimeter_grad(int n, const double *xy, double *g);

/* Signed area and perimeter with both gradients in one pass over the sides
 * (the same quantities as ev_polygon_area_grad and ev_polygon_perimeter_grad,
 * side lengths by sqrt rather than hypot; for the relaxer's inner loop).
 * gA, gP [n][2] are overwritten; *A, *P receive area and perimeter. */
void ev_polygon_area_perimeter_grad(int n, const double *xy, double *A, double *P, double *gA, double *gP);

/* Area centroid of a polygon (requires nonzero area). */
void ev_polygon_centroid(int n, const double *xy, double c[2]);

#endif
