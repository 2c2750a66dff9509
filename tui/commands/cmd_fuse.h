/* SPDX-License-Identifier: MIT */
/*
 * swinglab fuse, private to its files: cmd_fuse.c (the command's table,
 * the row format and the messages both paths print), cmd_fuse_stream.c
 * (the streamed path: recording_scan's pipeline through swl_analysis),
 * cmd_fuse_whole.c (the whole-file path: --smooth, --joints, pipes and
 * files without a rate) and cmd_fuse_joints.c (the joint-angle columns).
 *
 * Ownership: nothing here allocates except where said; paths and buffers
 * stay the caller's.
 */
#ifndef CMD_FUSE_H
#define CMD_FUSE_H

#include <stddef.h>

#include "core/base/quat.h"
#include "core/base/sample.h"
#include "core/sensor/fusion.h"
#include "core/sensor/joints.h"
#include "io/numfmt.h"
#include "io/recording.h"

/* What the command line asked for. */
typedef struct cmd_fuse_opts {
	const char *path, *out_path; /* out_path NULL: stdout */
	int no_mag, smooth, joints, timing;
	int threads;                 /* 1..16 */
	double facing_deg, calib_s;
} cmd_fuse_opts;

/* Longest "t_s,node,qw,qx,qy,qz" (put_row, no newline), and longest
 * ",angle" of a joint column. */
#define CMD_FUSE_ROW_MAX 80
#define CMD_FUSE_ANG_MAX 12

/* v with exactly dec decimals at p, printf's rounding, "nan" when not
 * finite, no sign on a zero (io/numfmt.h); at most NUMFMT_SHORT bytes for
 * |v| < 1e15. Returns the end. */
static inline char *cmd_fuse_put_fixed(char *p, double v, int dec)
{
	return p + numfmt_fixed(p, NUMFMT_SHORT, v, dec, NUMFMT_NO_NEG_ZERO);
}

/* "t_s,node,qw,qx,qy,qz" of one row (q NULL: not yet fused, nan), the
 * scalar part made non-negative, without the newline; at most
 * CMD_FUSE_ROW_MAX bytes. Returns the end. */
char *cmd_fuse_put_row(char *p, const swl_sample *s, const swl_quat *q);

/* The messages both paths print alike on stderr (tests/fuse.sh compares
 * them): a node whose field was off its calibrated strength, the bad
 * lines the reader skipped, the samples not fed or bridged. */
void cmd_fuse_warn_field(const char *path, const swl_node_info *ni, const swl_fusion_stats *st);
void cmd_fuse_say_bad_lines(const recording *rec);
void cmd_fuse_say_missing(const char *path, long missing, long saturated);

/* The streamed path: returns the exit status, or -1 when the file needs
 * the whole-file path (not a regular file, no rate_hz). */
int cmd_fuse_stream_run(const cmd_fuse_opts *o);

/* The whole-file path: returns the exit status. */
int cmd_fuse_whole_run(const cmd_fuse_opts *o);

#endif
