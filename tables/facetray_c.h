/* facetray runtime C API (docs/runtime.md): open a table file, query SRP / drag wrenches. Pure C99 header.
 * All functions return 0 on success and nonzero on error; facetray_last_error() then says why (thread-local).
 * Queries on one table may run concurrently from many threads; facetray_set_* must not race with queries. */
#ifndef FACETRAY_C_H
#define FACETRAY_C_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct facetray_table facetray_table;

/* Opens a table file; NULL on error (see facetray_last_error). */
facetray_table* facetray_open(const char* path);
void facetray_close(facetray_table* table); /* NULL is allowed */

/* dir: body frame, toward the Sun (SRP) / along the velocity relative to the air (drag); need not be unit.
 * force in m^2 (multiply by P or q), torque in m^3 about the current centre of mass (default: the table's
 * reference point). A zero or non-finite dir returns nonzero and leaves the outputs NaN. */
int facetray_srp(const facetray_table* table, const double dir[3], double force[3], double torque[3]);
int facetray_drag(const facetray_table* table, const double dir[3], double force[3], double torque[3]);
int facetray_lit_area(const facetray_table* table, const double dir[3], double* area);
/* Any stored channel by name (e.g. "error.srp_force"). */
int facetray_channel(const facetray_table* table, const char* name, const double dir[3], double* value);

/* n directions, (n,3) row-major; force, torque (n,3) row-major. Nonzero if any dir was zero or non-finite
 * (those rows are NaN, the others are filled). */
int facetray_srp_batch(const facetray_table* table, const double* dirs, size_t n, double* force, double* torque);
int facetray_drag_batch(const facetray_table* table, const double* dirs, size_t n, double* force, double* torque);

/* facetray_srp and facetray_drag at the same dir in one query, for about the cost of one (the direction is
 * converted and the table read once); the same numbers as the two calls. Nonzero (outputs NaN) as for them. */
int facetray_srp_drag(const facetray_table* table, const double dir[3], double srp_force[3], double srp_torque[3],
                      double drag_force[3], double drag_torque[3]);
/* facetray_srp_drag for n directions; every output (n,3) row-major. Nonzero as facetray_srp_batch. */
int facetray_srp_drag_batch(const facetray_table* table, const double* dirs, size_t n, double* srp_force,
                            double* srp_torque, double* drag_force, double* drag_torque);

/* Moves every torque to the point c (m, body frame): T_c = T_ref + (r_ref - c) x F. */
int facetray_set_center_of_mass(facetray_table* table, const double c[3]);
/* 0 = bilinear (default), 1 = bicubic (Catmull-Rom). */
int facetray_set_interpolation(facetray_table* table, int mode);
/* The point (m, body frame) torques are currently about: the file's reference point, or the centre of mass set. */
int facetray_reference_point(const facetray_table* table, double point[3]);

/* Message of the last failed call on this thread ("" if none). Valid until the next call on this thread. */
const char* facetray_last_error(void);

#ifdef __cplusplus
}
#endif

#endif /* FACETRAY_C_H */
