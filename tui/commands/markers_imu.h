/* SPDX-License-Identifier: MIT */
/* swinglab markers --imu: an IMU recording (OUT.swrec) and its truth
 * (OUT.truth) from a golf swing capture whose markers carry the labels of
 * golf-iron-tour-average.c3d (shared/data/c3d/README.md), through the
 * marker model of core/synth/from_markers.h. */
#ifndef SWL_TUI_MARKERS_IMU_H
#define SWL_TUI_MARKERS_IMU_H

#include <stdint.h>

#include "core/kalman/chain.h"

/* 0 if out ends in .swrec, else 1 with a message naming --imu. */
int markers_imu_check_name(const char *out);

/* Convert m (read from path) at rate_hz; ideal: no sensor errors but the
 * anti-alias filter. Messages go to stderr as "swinglab markers: ...".
 * Returns the exit code (0, or 1 on bad input or a failed write). */
int markers_imu_write(const swl_markers *m, const char *path, const char *out_swrec, double rate_hz,
		      uint64_t seed, int ideal);

#endif
