/*
 * swinglab core: magnetometer hard-iron calibration from a calibration
 * motion (the node turned through many orientations in one place, away
 * from steel: "figure eights").
 *
 * Owner: core/magcal.c. A magnetometer reads the local field rotated into
 * its frame plus a constant offset b (the board's own magnetised parts,
 * "hard iron"). While the node only sits still, or turns about one axis,
 * b cannot be told apart from the earth's field, and its horizontal part
 * turns straight into a heading error (1 uT is about 2.3 deg where the
 * horizontal field is 25 uT). Turned through many orientations, the
 * readings lie on a sphere |m - b| = |B| and a least-squares fit finds b.
 * The fit is a linear least-squares problem in (b, |B|^2 - |b|^2).
 *
 * No allocation, no printing; the caller owns every buffer.
 */
#ifndef SWL_MAGCAL_H
#define SWL_MAGCAL_H

#include <stddef.h>

typedef struct swl_magcal {
	double offset[3];   /* uT, subtract from every reading of the node */
	double radius;      /* uT, |B| of the fitted sphere */
	double rms;         /* uT, RMS of |m - offset| - radius */
	double coverage;    /* 0..1: smallest over largest variance of the
			     * readings along the principal axes (0: on one
			     * circle, a rotation about one axis; 1: spread
			     * over the whole sphere) */
	size_t n;           /* readings used */
} swl_magcal;

/* Smallest coverage swl_magcal_fit accepts: below it the motion turned
 * the node about (nearly) one axis and the offset along it is unknown. */
#define SWL_MAGCAL_MIN_COVERAGE 0.2

/* Fit the offset to n readings m[i][0..2] (uT); non-finite readings are
 * skipped. Returns 0 and fills *out; SWL_ERR_ARG when fewer than 20
 * readings are finite; SWL_ERR_DATA when the readings do not determine a
 * sphere (a degenerate motion) or the coverage is below
 * SWL_MAGCAL_MIN_COVERAGE (*out is still filled, for the message). */
int swl_magcal_fit(const double (*m)[3], size_t n, swl_magcal *out);

#endif
