/* SPDX-License-Identifier: MIT */
/* swinglab fuse FILE [-o OUT] [--no-mag] [--smooth] [--joints] ...:
 * the fused orientation (sensor -> ENU) of every sample as CSV
 * t_s,node,qw,qx,qy,qz, one line per input sample in input order, plus
 * joint-angle columns with --joints.
 *
 * This file: the command's table, the row format and the messages both
 * paths print. The default (causal, no joints) of a regular file with a
 * rate_hz header is streamed (cmd_fuse_stream.c); --smooth, --joints,
 * pipes and files without a rate take the whole-file path
 * (cmd_fuse_whole.c). Both give the same bytes (tests/fuse.sh), except
 * that a node redeclared mid-file with other ranges is fused streamed with
 * the ranges it had at its first sample, whole-file with the last ones. */
#include <config.h>

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "core/base/workpool.h"
#include "tui/cmdtable.h"
#include "tui/commands/cmd_fuse.h"
#include "tui/commands/commands.h"

static const cmdtable_opt fuse_opts[] = {
	{CT_FILE("--output", "OUT", "write to OUT instead of stdout"), .short_name = 'o'},
	{CT_FLAG("--no-mag", "6D: ignore the magnetometers (heading relative)")},
	{CT_FLAG("--smooth", "offline forward-backward fusion instead of the causal filter")},
	{CT_FLAG("--joints", "add joint-angle columns (deg) for every joint whose two nodes the recording has: "
			     "lead wrist (wrist/forearm, thumb/hand), hips (pelvis, thigh), knees (thigh, shank), "
			     "ankles (shank, foot); columns SIDE_JOINT_ANGLE_deg, angles flexion, adduction, "
			     "rotation (wrist: flexion, ulnar_dev, pronation), ISB Z-X-Y, zero at the address "
			     "pose; needs the magnetometer")},
	{CT_DOUBLE("--facing", "DEG", -360, 360, "90", "deg",
		   "the golfer's facing at address, ENU yaw from east towards north (90: facing north)")},
	{CT_DOUBLE("--calib", "S", 0, 3600, "0.5", "s",
		   "the address pose used for the calibration: the first S seconds of the recording; its "
		   "headings are corrected as the magnetometer offsets get learnt later")},
	{CT_INT("--threads", "N", 1, SWL_WORKPOOL_MAX_THREADS, "2", "", "worker threads")},
	{CT_FLAG("--timing", "print the wall time of each stage (read, fuse, joints, format+write) and the "
			     "samples on stderr")},
};

static int fuse_exec(const cmdtable_args *a);

const cmdtable_command cmd_fuse_table = {
	.name = "fuse",
	.synopsis = "FILE [-o OUT] [--no-mag] [--smooth] [--joints] [--facing DEG] [--calib S] [--threads N]",
	.about = "Fused orientation of every sample of the recording FILE, as CSV\n"
		 "t_s,node,qw,qx,qy,qz (sensor to world, ENU, scalar first), one line per\n"
		 "input sample in input order (nan before a node's first usable sample).\n",
	.opts = fuse_opts,
	.n_opts = CT_COUNT(fuse_opts),
	.min_args = 1,
	.max_args = 1,
	.exec = fuse_exec,
};

char *cmd_fuse_put_row(char *p, const swl_sample *s, const swl_quat *q)
{
	p = cmd_fuse_put_fixed(p, s->t, 6);
	*p++ = ',';
	p += numfmt_uint(p, s->node);
	if (q) {
		double v[4] = {q->w, q->x, q->y, q->z};
		if (v[0] < 0.0)
			for (int i = 0; i < 4; i++)
				v[i] = -v[i]; /* scalar part non-negative */
		for (int i = 0; i < 4; i++) {
			*p++ = ',';
			p = cmd_fuse_put_fixed(p, v[i], 7);
		}
	} else {
		memcpy(p, ",nan,nan,nan,nan", 16);
		p += 16;
	}
	return p;
}

/* A calibrated node whose field had another strength than where it was
 * calibrated for most of the recording: steel nearby, and no filter can
 * tell magnetic north there. Said once per node, on stderr. */
void cmd_fuse_warn_field(const char *path, const swl_node_info *ni, const swl_fusion_stats *st)
{
	if (!ni || !(ni->mag_field_ut > 0.0) || st->mag_used == 0 || 2 * st->mag_off_strength < st->mag_used)
		return;
	fprintf(stderr, "swinglab fuse: %s: node %d (%s): the field's strength was off its calibrated %.1f uT "
		"in %.0f %% of the samples (steel nearby?): its heading need not point to magnetic north\n", path,
		ni->id, swl_placement_name(ni->placement), ni->mag_field_ut,
		100.0 * (double)st->mag_off_strength / (double)st->mag_used);
}

void cmd_fuse_say_bad_lines(const recording *rec)
{
	if (rec->stats.bad_lines > 0)
		fprintf(stderr, "swinglab fuse: %ld bad line%s skipped; first: %s\n", rec->stats.bad_lines,
			rec->stats.bad_lines == 1 ? "" : "s", rec->stats.first_bad_msg);
}

void cmd_fuse_say_missing(const char *path, long missing, long saturated)
{
	if (missing > 0 || saturated > 0)
		fprintf(stderr, "swinglab fuse: %s: %ld sample%s with missing acc/gyro not fed; "
			"%ld with a saturated gyroscope axis bridged\n", path, missing, missing == 1 ? "" : "s",
			saturated);
}

int cmd_fuse(int argc, char **argv)
{
	return cmdtable_run(&cmd_fuse_table, argc, argv);
}

static int fuse_exec(const cmdtable_args *args)
{
	cmd_fuse_opts o = {
		.path = args->argv[0],
		.out_path = cmdtable_string(args, "--output"),
		.no_mag = cmdtable_given(args, "--no-mag"),
		.smooth = cmdtable_given(args, "--smooth"),
		.joints = cmdtable_given(args, "--joints"),
		.timing = cmdtable_given(args, "--timing"),
		.threads = (int)cmdtable_long(args, "--threads"),
		.facing_deg = cmdtable_double(args, "--facing"),
		.calib_s = cmdtable_double(args, "--calib"),
	};
	if (o.joints && o.no_mag)
		return cmdtable_usage_error(args, "--joints needs the magnetometer heading to put the "
					       "segments in one frame; drop --no-mag");
	if (!o.smooth && !o.joints) {
		int r = cmd_fuse_stream_run(&o);
		if (r >= 0)
			return r;
	}
	return cmd_fuse_whole_run(&o);
}
