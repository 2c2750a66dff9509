/* SPDX-License-Identifier: MIT */
#include <config.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/numparse.h"
#include "io/c3d.h"
#include "io/trc.h"

struct span {
	const char *s, *e;
};

/* next line of [*pos, end) without its line end; 0 at the end */
static int next_line(const char **pos, const char *end, struct span *out)
{
	if (*pos >= end)
		return 0;
	const char *s = *pos, *e = s;
	while (e < end && *e != '\n')
		e++;
	*pos = e < end ? e + 1 : e;
	if (e > s && e[-1] == '\r')
		e--;
	out->s = s;
	out->e = e;
	return 1;
}

/* field k (tab-separated) of a line; 0 when the line has fewer fields */
static int field(struct span line, int k, struct span *out)
{
	const char *s = line.s;
	for (int i = 0; i < k; i++) {
		while (s < line.e && *s != '\t')
			s++;
		if (s == line.e)
			return 0;
		s++;
	}
	const char *e = s;
	while (e < line.e && *e != '\t')
		e++;
	/* trim spaces */
	while (s < e && *s == ' ')
		s++;
	while (e > s && e[-1] == ' ')
		e--;
	out->s = s;
	out->e = e;
	return 1;
}

static int nfields(struct span line)
{
	int n = 1;
	for (const char *p = line.s; p < line.e; p++)
		n += *p == '\t';
	return n;
}

static int is_blank(struct span l)
{
	for (const char *p = l.s; p < l.e; p++)
		if (*p != ' ' && *p != '\t')
			return 0;
	return 1;
}

static int err_at(char *err, size_t errlen, int code, int line, const char *msg)
{
	if (errlen)
		snprintf(err, errlen, "line %d: %s", line, msg);
	return code;
}

int trc_parse(const char *text, size_t len, swl_markers *m, char *err, size_t errlen)
{
	const char *pos = text, *end = text + len;
	struct span l1, l2, l3, l4, l5, f;
	memset(m, 0, sizeof *m);
	if (errlen)
		err[0] = '\0';
	if (!next_line(&pos, end, &l1) || (size_t)(l1.e - l1.s) < 12 || memcmp(l1.s, "PathFileType", 12) != 0)
		return err_at(err, errlen, SWL_ERR_FORMAT, 1, "not a TRC file (no PathFileType)");
	if (!next_line(&pos, end, &l2) || !next_line(&pos, end, &l3))
		return err_at(err, errlen, SWL_ERR_DATA, 2, "file ends inside the header");
	/* header values by name */
	double rate = NAN;
	long frames = -1, markers = -1;
	char units[16] = "mm";
	int n2 = nfields(l2);
	for (int k = 0; k < n2; k++) {
		struct span nm, v;
		if (!field(l2, k, &nm) || !field(l3, k, &v))
			continue;
		size_t nl = (size_t)(nm.e - nm.s);
		if (nl == 8 && memcmp(nm.s, "DataRate", 8) == 0)
			swl_parse_double(v.s, v.e, &rate);
		else if (nl == 9 && memcmp(nm.s, "NumFrames", 9) == 0)
			swl_parse_long(v.s, v.e, &frames);
		else if (nl == 10 && memcmp(nm.s, "NumMarkers", 10) == 0)
			swl_parse_long(v.s, v.e, &markers);
		else if (nl == 5 && memcmp(nm.s, "Units", 5) == 0 && v.e > v.s) {
			size_t ul = (size_t)(v.e - v.s) < sizeof units - 1 ? (size_t)(v.e - v.s) : sizeof units - 1;
			memcpy(units, v.s, ul);
			units[ul] = '\0';
		}
	}
	if (!(rate > 0) || frames < 0 || markers < 0 || markers > 100000 || frames > 100000000)
		return err_at(err, errlen, SWL_ERR_DATA, 3, "DataRate, NumFrames or NumMarkers missing or out of range");
	if (!next_line(&pos, end, &l4) || !next_line(&pos, end, &l5))
		return err_at(err, errlen, SWL_ERR_DATA, 4, "file ends before the marker names");
	/* count data lines */
	const char *data = pos;
	long lines = 0;
	struct span l;
	for (const char *p = data; next_line(&p, end, &l);)
		lines += !is_blank(l);
	long nf = lines < frames ? lines : frames;
	int rc = swl_markers_alloc(m, (int)markers, (int)nf);
	if (rc)
		return rc;
	m->rate = rate;
	m->truncated = (int)(frames - nf);
	snprintf(m->units, sizeof m->units, "%s", units);
	int got = 0;
	for (int k = 2; got < markers; k++) {
		if (!field(l4, k, &f))
			break;
		if (f.e == f.s)
			continue;
		char lab[64];
		size_t ll = (size_t)(f.e - f.s) < sizeof lab - 1 ? (size_t)(f.e - f.s) : sizeof lab - 1;
		memcpy(lab, f.s, ll);
		lab[ll] = '\0';
		if ((rc = swl_markers_set_label(m, got++, lab)) != 0)
			goto bad;
	}
	if (got != markers) {
		rc = err_at(err, errlen, SWL_ERR_DATA, 4, "fewer marker names than NumMarkers");
		goto bad;
	}
	int lineno = 5, fi = 0;
	for (const char *p = data; fi < nf && next_line(&p, end, &l);) {
		lineno++;
		if (is_blank(l))
			continue;
		struct span ff;
		double frame;
		if (!field(l, 0, &ff) || swl_parse_double(ff.s, ff.e, &frame) != 0) {
			rc = err_at(err, errlen, SWL_ERR_DATA, lineno, "expected a frame number");
			goto bad;
		}
		if (fi == 0)
			m->first_frame = (int)frame;
		for (int k = 0; k < markers; k++) {
			double v[3];
			int ok = 1;
			for (int c = 0; c < 3; c++) {
				if (!field(l, 2 + 3 * k + c, &ff) || ff.e == ff.s) {
					ok = 0;
					continue;
				}
				if (swl_parse_double(ff.s, ff.e, &v[c]) != 0) {
					char msg[96];
					snprintf(msg, sizeof msg, "marker %s: coordinate is not a number", m->labels[k]);
					rc = err_at(err, errlen, SWL_ERR_DATA, lineno, msg);
					goto bad;
				}
				if (!isfinite(v[c]))
					ok = 0;
			}
			size_t idx = (size_t)fi * (size_t)markers + (size_t)k;
			m->valid[idx] = (unsigned char)ok;
			if (ok)
				memcpy(m->xyz + 3 * idx, v, sizeof v);
		}
		fi++;
	}
	return 0;
bad:
	swl_markers_free(m);
	return rc;
}

int trc_read(const char *path, swl_markers *m, char *err, size_t errlen)
{
	return c3d_read_as(path, C3D_KIND_TRC, m, NULL, NULL, err, errlen);
}

int trc_write(FILE *fp, const swl_markers *m, const char *name)
{
	fprintf(fp, "PathFileType\t4\t(X/Y/Z)\t%s\n", name ? name : "markers.trc");
	fprintf(fp, "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
	fprintf(fp, "%.17g\t%.17g\t%d\t%d\t%s\t%.17g\t%d\t%d\n", m->rate, m->rate, m->n_frames, m->n_points,
		m->units, m->rate, m->first_frame, m->n_frames);
	fprintf(fp, "Frame#\tTime");
	for (int k = 0; k < m->n_points; k++)
		fprintf(fp, "\t%s\t\t", m->labels[k] ? m->labels[k] : "");
	fprintf(fp, "\n\t");
	for (int k = 0; k < m->n_points; k++)
		fprintf(fp, "\tX%d\tY%d\tZ%d", k + 1, k + 1, k + 1);
	fprintf(fp, "\n\n");
	for (int f = 0; f < m->n_frames; f++) {
		fprintf(fp, "%d\t%.17g", m->first_frame + f, f / m->rate);
		for (int k = 0; k < m->n_points; k++) {
			size_t idx = (size_t)f * (size_t)m->n_points + (size_t)k;
			if (m->valid[idx])
				fprintf(fp, "\t%.17g\t%.17g\t%.17g", m->xyz[3 * idx], m->xyz[3 * idx + 1], m->xyz[3 * idx + 2]);
			else
				fprintf(fp, "\t\t\t");
		}
		fprintf(fp, "\n");
	}
	fflush(fp);
	return ferror(fp) ? SWL_ERR_IO : 0;
}
