/* swinglab magcal CAL.swrec [--apply REC -o OUT]: each node's
 * magnetometer offset (hard iron) fitted to a recording of a calibration
 * motion (core/magcal), and with --apply a copy of another recording
 * with those offsets in its node lines, where fuse, analyze and replay
 * take them from. */
#include <config.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/error.h"
#include "core/magcal.h"
#include "io/recording.h"
#include "tui/commands.h"

static void magcal_usage(FILE *fp)
{
	fprintf(fp, "usage: swinglab magcal CAL.swrec [--apply REC.swrec -o OUT.swrec]\n\n"
		    "Fit every node's magnetometer offset (hard iron) to CAL.swrec, a recording\n"
		    "of the calibration motion: away from steel, turn each node slowly through\n"
		    "figure eights for 20-30 s, so that it points every way. Prints per node the\n"
		    "offset (uT), the field strength, the fit's RMS residual and its coverage\n"
		    "(0: turned about one axis only, 1: every direction alike; at least %.1f).\n\n"
		    "  --apply REC   copy REC with the fitted offsets in its node lines (same node\n"
		    "                ids): fuse, analyze and replay subtract them from mx my mz\n"
		    "  -o OUT        where the copy goes (may be REC itself)\n"
		    "  --help        this text\n",
		SWL_MAGCAL_MIN_COVERAGE);
}

int cmd_magcal(int argc, char **argv)
{
	const char *cal_path = NULL, *apply = NULL, *out = NULL;
	for (int i = 1; i < argc; i++) {
		if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
			magcal_usage(stdout);
			return 0;
		} else if (strcmp(argv[i], "--apply") == 0 || strcmp(argv[i], "-o") == 0) {
			if (i + 1 >= argc) {
				fprintf(stderr, "swinglab magcal: %s needs a file\n", argv[i]);
				return 2;
			}
			*(strcmp(argv[i], "-o") == 0 ? &out : &apply) = argv[i + 1];
			i++;
		} else if (argv[i][0] == '-' && argv[i][1] != '\0') {
			fprintf(stderr, "swinglab magcal: unknown option %s\n", argv[i]);
			magcal_usage(stderr);
			return 2;
		} else if (!cal_path) {
			cal_path = argv[i];
		} else {
			fprintf(stderr, "swinglab magcal: one calibration recording only (%s)\n", argv[i]);
			return 2;
		}
	}
	if (!cal_path) {
		magcal_usage(stderr);
		return 2;
	}
	if (!apply != !out) {
		fprintf(stderr, "swinglab magcal: --apply and -o go together\n");
		return 2;
	}
	recording *rec;
	char err[600];
	if (recording_load(cal_path, &rec, err, sizeof err) != 0) {
		fprintf(stderr, "swinglab magcal: %s\n", err);
		return 1;
	}
	swl_session *ses = &rec->session;
	double (*m)[3] = malloc((rec->n_samples ? rec->n_samples : 1) * sizeof *m);
	if (!m) {
		recording_free(rec);
		fprintf(stderr, "swinglab magcal: out of memory\n");
		return 1;
	}
	int fitted = 0;
	printf("node,placement,offset_x_ut,offset_y_ut,offset_z_ut,field_ut,rms_ut,coverage,readings,result\n");
	for (int k = 0; k < ses->n_nodes; k++) {
		swl_node_info *ni = &ses->nodes[k];
		size_t n = 0;
		for (size_t i = 0; i < rec->n_samples; i++) {
			const swl_sample *s = &rec->samples[i];
			if (s->node == ni->id && !(s->flags & SWL_FLAG_MAG_MISSING))
				memcpy(m[n++], s->mag, sizeof m[0]);
		}
		ni->has_mag_offset = 0;
		swl_magcal c;
		int rc = n ? swl_magcal_fit((const double(*)[3])m, n, &c) : SWL_ERR_ARG;
		const char *result = "ok";
		if (!ni->has_mag || n == 0)
			result = "no magnetometer readings";
		else if (rc == SWL_ERR_ARG)
			result = "too few readings";
		else if (rc < 0)
			result = "not turned through enough orientations: turn it about every axis";
		if (rc == 0 && ni->has_mag && n > 0) {
			ni->has_mag_offset = 1;
			memcpy(ni->mag_offset, c.offset, sizeof c.offset);
			fitted++;
		}
		if (!ni->has_mag || n == 0)
			printf("%d,%s,,,,,,,0,%s\n", ni->id, swl_placement_name(ni->placement), result);
		else
			printf("%d,%s,%.3f,%.3f,%.3f,%.2f,%.3f,%.3f,%zu,%s\n", ni->id, swl_placement_name(ni->placement),
			       c.offset[0], c.offset[1], c.offset[2], c.radius, c.rms, c.coverage, c.n, result);
	}
	free(m);
	int status = 0;
	if (fitted == 0) {
		fprintf(stderr, "swinglab magcal: %s: no node could be calibrated\n", cal_path);
		status = 1;
	} else if (apply) {
		int applied = 0;
		if (recording_apply_mag_offsets(apply, out, ses->nodes, ses->n_nodes, &applied, err, sizeof err) != 0) {
			fprintf(stderr, "swinglab magcal: %s\n", err);
			status = 1;
		} else {
			fprintf(stderr, "swinglab magcal: %s: %d node%s calibrated\n", out, applied, applied == 1 ? "" : "s");
			if (applied == 0) {
				fprintf(stderr, "swinglab magcal: %s has none of the node ids of %s\n", apply, cal_path);
				status = 1;
			}
		}
	}
	recording_free(rec);
	if (fflush(stdout) != 0) {
		fprintf(stderr, "swinglab magcal: writing the output failed\n");
		status = 1;
	}
	return status;
}
