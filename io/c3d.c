/* SPDX-License-Identifier: MIT */
#include <config.h>

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/error.h"
#include "core/base/grow.h"
#include "io/c3d.h"
#include "io/trc.h"

#define C3D_BLOCK 512
#define MAX_PARAMS 512
#define MAX_GROUPS 64

struct param {
	int group;            /* group id (positive) */
	char name[32];
	int type;             /* -1 char, 1 byte, 2 int16, 4 float */
	int ndims;
	int dims[7];
	size_t data, count;   /* offset into buf, number of elements */
};

struct ctx {
	const unsigned char *b;
	size_t len;
	int proc;
	struct param params[MAX_PARAMS];
	int nparams;
	char gname[MAX_GROUPS][32];
	int gid[MAX_GROUPS];
	int ngroups;
	char *err;
	size_t errlen;
};

static int fail(struct ctx *c, int code, size_t at, const char *msg)
{
	if (c->errlen)
		snprintf(c->err, c->errlen, "byte %zu: %s", at, msg);
	return code;
}

/* ---- numbers in the file's processor format (caller checked bounds) ---- */
static int16_t rd_i16(const struct ctx *c, size_t at)
{
	const unsigned char *p = c->b + at;
	uint16_t v = c->proc == C3D_MIPS ? (uint16_t)(p[0] << 8 | p[1]) : (uint16_t)(p[1] << 8 | p[0]);
	return (int16_t)v;
}

static uint16_t rd_u16(const struct ctx *c, size_t at)
{
	return (uint16_t)rd_i16(c, at);
}

static float rd_f32(const struct ctx *c, size_t at)
{
	const unsigned char *p = c->b + at;
	uint32_t u;
	if (c->proc == C3D_MIPS)
		u = (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
	else if (c->proc == C3D_DEC)
		/* VAX F-floating: two little-endian 16-bit words, the one with
		 * sign and exponent first; exponent bias 128 and the hidden bit
		 * at 0.5 make it 4 times the IEEE value of the same bits */
		u = (uint32_t)p[1] << 24 | (uint32_t)p[0] << 16 | (uint32_t)p[3] << 8 | p[2];
	else
		u = (uint32_t)p[3] << 24 | (uint32_t)p[2] << 16 | (uint32_t)p[1] << 8 | p[0];
	float f;
	memcpy(&f, &u, sizeof f);
	if (c->proc == C3D_DEC) {
		if (((u >> 23) & 0xff) == 0)
			return 0.0f; /* VAX zero (or reserved operand) */
		f /= 4.0f;
	}
	return f;
}

/* ---- parameter section ---- */
static const struct param *find_param(const struct ctx *c, const char *group, const char *name)
{
	int gid = 0;
	for (int i = 0; i < c->ngroups; i++)
		if (strcmp(c->gname[i], group) == 0)
			gid = c->gid[i];
	if (!gid)
		return NULL;
	for (int i = 0; i < c->nparams; i++)
		if (c->params[i].group == gid && strcmp(c->params[i].name, name) == 0)
			return &c->params[i];
	return NULL;
}

static double param_num(const struct ctx *c, const struct param *p, size_t i)
{
	size_t at = p->data + i * (size_t)abs(p->type);
	switch (p->type) {
	case 1: return (double)c->b[at];
	case 2: return (double)rd_i16(c, at);
	case 4: return (double)rd_f32(c, at);
	default: return NAN;
	}
}

static int parse_params(struct ctx *c, size_t start, size_t end)
{
	size_t pos = start;
	while (pos + 2 <= end) {
		int nlen = (int8_t)c->b[pos];
		int id = (int8_t)c->b[pos + 1];
		if (nlen == 0 || id == 0)
			return 0; /* end of the section */
		size_t namelen = (size_t)abs(nlen);
		if (pos + 2 + namelen + 2 > end)
			return fail(c, SWL_ERR_DATA, pos, "parameter record runs past the parameter section");
		char name[32];
		size_t nl = namelen < sizeof name - 1 ? namelen : sizeof name - 1;
		memcpy(name, c->b + pos + 2, nl);
		name[nl] = '\0';
		for (size_t k = 0; k < nl; k++)
			if (name[k] >= 'a' && name[k] <= 'z')
				name[k] = (char)(name[k] - 'a' + 'A');
		size_t offpos = pos + 2 + namelen;
		int next = rd_i16(c, offpos);
		size_t body = offpos + 2;
		if (id < 0) {
			if (c->ngroups < MAX_GROUPS) {
				snprintf(c->gname[c->ngroups], sizeof c->gname[0], "%s", name);
				c->gid[c->ngroups] = -id;
				c->ngroups++;
			}
		} else {
			if (body + 2 > end)
				return fail(c, SWL_ERR_DATA, body, "parameter record runs past the parameter section");
			struct param p;
			memset(&p, 0, sizeof p);
			p.group = id;
			snprintf(p.name, sizeof p.name, "%s", name);
			p.type = (int8_t)c->b[body];
			p.ndims = c->b[body + 1];
			if (p.type != -1 && p.type != 1 && p.type != 2 && p.type != 4)
				return fail(c, SWL_ERR_DATA, body, "parameter of unknown data type");
			if (p.ndims > 7)
				return fail(c, SWL_ERR_DATA, body + 1, "parameter with more than 7 dimensions");
			if (body + 2 + (size_t)p.ndims > end)
				return fail(c, SWL_ERR_DATA, body, "parameter dimensions run past the parameter section");
			size_t count = 1;
			for (int k = 0; k < p.ndims; k++) {
				p.dims[k] = c->b[body + 2 + (size_t)k];
				count *= (size_t)p.dims[k];
			}
			p.data = body + 2 + (size_t)p.ndims;
			p.count = count;
			if (p.data + count * (size_t)abs(p.type) > end)
				return fail(c, SWL_ERR_DATA, p.data, "parameter data run past the parameter section");
			if (c->nparams < MAX_PARAMS)
				c->params[c->nparams++] = p;
		}
		if (next == 0)
			return 0; /* the last record */
		if (next < 0)
			return fail(c, SWL_ERR_DATA, offpos, "negative offset to the next parameter record");
		pos = offpos + (size_t)next;
	}
	return 0;
}

/* copy a fixed-width label, trimming spaces and NULs */
static void get_label(const struct ctx *c, const struct param *p, int idx, char *out, size_t outlen)
{
	size_t w = p->ndims >= 1 ? (size_t)p->dims[0] : 0;
	/* only inside the parameter's data: a later dimension of 0 makes the
	 * element count 0 while dims[1] still says how many labels (a heap
	 * read past the end, found by fuzzing) */
	if (w == 0 || ((size_t)idx + 1) * w > p->count) {
		out[0] = '\0';
		return;
	}
	const unsigned char *s = c->b + p->data + (size_t)idx * w;
	size_t a = 0, e = w;
	while (a < e && (s[a] == ' ' || s[a] == 0))
		a++;
	while (e > a && (s[e - 1] == ' ' || s[e - 1] == 0))
		e--;
	size_t n = e - a < outlen - 1 ? e - a : outlen - 1;
	memcpy(out, s + a, n);
	out[n] = '\0';
}

/* The header's key, the parameter section's place, its processor type
 * (into c->proc) and its parameters; *pend is where the section ends.
 * Returns 0 or the error fail() set. */
static int read_sections(struct ctx *c, size_t *pend)
{
	if (c->len < C3D_BLOCK)
		return fail(c, SWL_ERR_DATA, c->len, "file ends inside the 512-byte header");
	if (c->b[1] != 0x50)
		return fail(c, SWL_ERR_FORMAT, 1, "not a C3D file (no 0x50 key in the header)");
	size_t pblock = c->b[0];
	if (pblock < 2)
		return fail(c, SWL_ERR_DATA, 0, "parameter section would overlap the header");
	size_t poff = (pblock - 1) * C3D_BLOCK;
	if (poff + 4 > c->len)
		return fail(c, SWL_ERR_DATA, poff, "file ends before its parameter section");
	int pt = c->b[poff + 3];
	if (pt < 84 || pt > 86)
		return fail(c, SWL_ERR_FORMAT, poff + 3, "unknown processor type (not Intel, DEC or MIPS)");
	c->proc = pt - 83;
	size_t nblocks = c->b[poff + 2];
	*pend = poff + (nblocks ? nblocks : 1) * C3D_BLOCK;
	if (*pend > c->len)
		return fail(c, SWL_ERR_DATA, c->len, "file ends inside its parameter section");
	return parse_params(c, poff + 4, *pend);
}

/* The units and the point labels (POINT:LABELS, LABELS2, ... until every
 * point has one; P001, P002, ... for the rest) into m. Returns 0 or the
 * error of swl_markers_set_label. */
static int read_labels(const struct ctx *c, swl_markers *m, int npoints, c3d_info *inf)
{
	const struct param *p;
	int rc;
	snprintf(m->units, sizeof m->units, "mm");
	if ((p = find_param(c, "POINT", "UNITS")) && p->type == -1 && p->count > 0) {
		char u[16];
		struct param q = *p;
		if (q.ndims == 0)
			q.dims[0] = 1;
		q.ndims = 1;
		q.dims[0] = (int)(p->ndims >= 1 ? p->dims[0] : 1);
		get_label(c, &q, 0, u, sizeof u);
		if (u[0])
			snprintf(m->units, sizeof m->units, "%s", u);
	}
	/* labels: LABELS, then LABELS2, LABELS3, ... until npoints */
	int have = 0;
	for (int k = 1; k < 100 && have < npoints; k++) {
		char pname[16];
		if (k == 1)
			snprintf(pname, sizeof pname, "LABELS");
		else
			snprintf(pname, sizeof pname, "LABELS%d", k);
		p = find_param(c, "POINT", pname);
		if (!p)
			break;
		if (p->type != -1 || p->ndims < 1)
			continue;
		int cnt = p->ndims >= 2 ? p->dims[1] : 1;
		for (int i = 0; i < cnt; i++) {
			char lab[64];
			get_label(c, p, i, lab, sizeof lab);
			inf->labels++;
			if (have < npoints && (rc = swl_markers_set_label(m, have++, lab)) != 0)
				return rc;
		}
	}
	for (int i = 0; i < npoints; i++) {
		if (!m->labels[i] || !m->labels[i][0]) {
			char lab[16];
			snprintf(lab, sizeof lab, "P%03d", i + 1);
			if ((rc = swl_markers_set_label(m, i, lab)) != 0)
				return rc;
		}
	}
	return 0;
}

/* The frames' coordinates (integers times the scale s, or floats) and
 * their validity (a negative residual marks a missing sample) into m,
 * allocated for m->n_frames frames of fsize bytes from doff. */
static void read_frames(const struct ctx *c, swl_markers *m, size_t doff, size_t fsize, double s,
			c3d_info *inf)
{
	int npoints = m->n_points;
	size_t wsize = inf->is_float ? 4 : 2;
	for (int f = 0; f < m->n_frames; f++) {
		size_t at = doff + (size_t)f * fsize;
		for (int i = 0; i < npoints; i++) {
			size_t pa = at + (size_t)i * 4 * wsize;
			double v[3];
			int resid;
			if (inf->is_float) {
				for (int k = 0; k < 3; k++)
					v[k] = rd_f32(c, pa + 4 * (size_t)k);
				/* only the sign matters; converting a float beyond
				 * int's range is undefined (fuzz finding), so compare
				 * instead of converting: (int)r < 0 exactly when
				 * r <= -1 */
				float r = rd_f32(c, pa + 12);
				resid = isfinite(r) && r > -1.0f ? 0 : -1;
			} else {
				for (int k = 0; k < 3; k++)
					v[k] = rd_i16(c, pa + 2 * (size_t)k) * s;
				resid = rd_i16(c, pa + 6);
			}
			size_t idx = (size_t)f * (size_t)npoints + (size_t)i;
			if (resid < 0) {
				inf->invalid_samples++;
				m->valid[idx] = 0;
				continue;
			}
			m->valid[idx] = 1;
			memcpy(m->xyz + 3 * idx, v, sizeof v);
		}
	}
}

int c3d_parse(const unsigned char *buf, size_t len, swl_markers *m, c3d_info *info,
	      char *err, size_t errlen)
{
	/* 47 kB of parameter slots, read only below nparams / ngroups: not
	 * cleared (calloc's memset was a quarter of a fuzzing run's time) */
	struct ctx *c = malloc(sizeof *c);
	if (!c)
		return SWL_ERR_MEM;
	c->nparams = 0;
	c->ngroups = 0;
	c->proc = 0;
	c->b = buf;
	c->len = len;
	c->err = err;
	c->errlen = errlen;
	if (errlen)
		err[0] = '\0';
	memset(m, 0, sizeof *m);
	int rc = 0;
	c3d_info inf;
	memset(&inf, 0, sizeof inf);
	inf.used = -1;
	size_t pend;
	if ((rc = read_sections(c, &pend)) != 0)
		goto done;
	inf.processor = c->proc;

	int npoints = rd_u16(c, 2);
	int analog = rd_u16(c, 4);
	int first = rd_u16(c, 6), last = rd_u16(c, 8);
	double scale = rd_f32(c, 12);
	size_t dstart = rd_u16(c, 16);
	double rate = rd_f32(c, 20);
	const struct param *p;
	if ((p = find_param(c, "POINT", "SCALE")) && p->count >= 1 && p->type == 4)
		scale = param_num(c, p, 0);
	if ((p = find_param(c, "POINT", "RATE")) && p->count >= 1 && p->type == 4)
		rate = param_num(c, p, 0);
	/* the header's data pointer rules; POINT:DATA_START only stands in
	 * for a header that has none */
	if (dstart < 2 && (p = find_param(c, "POINT", "DATA_START")) && p->count >= 1 && p->type == 2) {
		double v = param_num(c, p, 0);
		if (v >= 1)
			dstart = (size_t)(uint16_t)(int)v;
	}
	if ((p = find_param(c, "POINT", "USED")) && p->count >= 1 && p->type == 2)
		inf.used = (uint16_t)(int)param_num(c, p, 0);
	if (!isfinite(scale) || scale == 0) {
		rc = fail(c, SWL_ERR_DATA, 12, "point scale factor is zero or not a number");
		goto done;
	}
	int nframes = last >= first ? last - first + 1 : 0;
	if (last < first && (p = find_param(c, "POINT", "FRAMES")) && p->count >= 1) {
		/* an int16 count above 32767 reads negative; files with more
		 * frames store a float, which must be a finite count: a NaN
		 * (or a character parameter's) converted to int is undefined
		 * (a fuzz finding) */
		double v = param_num(c, p, 0);
		if (p->type == 1 || p->type == 2)
			nframes = (int)(uint16_t)(int)v;
		else if (v >= 0 && v <= INT_MAX)
			nframes = (int)v;
		else {
			rc = fail(c, SWL_ERR_DATA, p->data, "POINT:FRAMES is not a frame count");
			goto done;
		}
	}
	inf.header_points = npoints;
	inf.header_frames = nframes;
	inf.is_float = scale < 0;
	inf.scale = scale;
	inf.analog_per_frame = analog;
	if (dstart < 2) {
		rc = fail(c, SWL_ERR_DATA, 16, "data section would overlap the header");
		goto done;
	}
	size_t doff = (dstart - 1) * C3D_BLOCK;
	if (doff < pend && nframes > 0) {
		rc = fail(c, SWL_ERR_DATA, 16, "data section overlaps the parameter section");
		goto done;
	}
	size_t wsize = inf.is_float ? 4 : 2;
	size_t fsize = (4 * (size_t)npoints + (size_t)analog) * wsize;
	/* A frame larger than the whole file: the header's point or analog
	 * count is corrupt (a truncated file still holds its header's frame
	 * size). Checked before anything is allocated per point, so a
	 * damaged count word cannot cost 65535 labels. */
	if (fsize > len) {
		if (c->errlen)
			snprintf(c->err, c->errlen,
				 "byte 2: header claims %d points and %d analog values a frame (%zu bytes), "
				 "more than the whole file (%zu bytes)", npoints, analog, fsize, len);
		rc = SWL_ERR_DATA;
		goto done;
	}
	size_t avail = 0;
	if (fsize > 0 && doff <= len)
		avail = (len - doff) / fsize;
	else if (fsize == 0)
		avail = (size_t)nframes;
	if (doff > len && nframes > 0) {
		rc = fail(c, SWL_ERR_DATA, len, "file ends before its data section");
		goto done;
	}
	int nf = (size_t)nframes <= avail ? nframes : (int)avail;
	if ((rc = swl_markers_alloc(m, npoints, nf)) != 0)
		goto done;
	m->truncated = nframes - nf;
	m->first_frame = first;
	m->rate = rate;
	if ((rc = read_labels(c, m, npoints, &inf)) != 0)
		goto done;
	read_frames(c, m, doff, fsize, fabs(scale), &inf);
done:
	if (rc != 0)
		swl_markers_free(m);
	else if (info)
		*info = inf;
	free(c);
	return rc;
}

int c3d_slurp(const char *path, unsigned char **buf, size_t *len)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return SWL_ERR_IO;
	size_t cap = 1 << 16, n = 0;
	unsigned char *b = malloc(cap);
	while (b) {
		if (swl_grow((void **)&b, &cap, n + 1, 1, 1 << 16) < 0) {
			free(b);
			b = NULL;
			break;
		}
		size_t r = fread(b + n, 1, cap - n, f);
		n += r;
		if (r == 0)
			break;
	}
	int bad = ferror(f);
	int e = errno;
	fclose(f);
	if (!b)
		return SWL_ERR_MEM;
	if (bad) {
		free(b);
		errno = e;
		return SWL_ERR_IO;
	}
	*buf = b;
	*len = n;
	return 0;
}

int c3d_read_as(const char *path, int kind, swl_markers *m, c3d_info *info, const char **format, char *err,
		size_t errlen)
{
	unsigned char *b = NULL;
	size_t n = 0;
	int rc = c3d_slurp(path, &b, &n);
	if (rc != 0) {
		if (errlen)
			snprintf(err, errlen, "%s: %s", path, rc == SWL_ERR_IO ? strerror(errno) : swl_strerror(rc));
		return rc;
	}
	char msg[200];
	int is_trc = kind == C3D_KIND_ANY ? n >= 12 && memcmp(b, "PathFileType", 12) == 0 : kind == C3D_KIND_TRC;
	if (format)
		*format = is_trc ? "TRC" : "C3D";
	if (is_trc) {
		rc = trc_parse((const char *)b, n, m, msg, sizeof msg);
		/* "FILE:LINE: cause", as the recordings' messages */
		if (rc != 0 && errlen)
			snprintf(err, errlen, "%s:%s", path, msg + (strncmp(msg, "line ", 5) == 0 ? 5 : 0));
	} else {
		rc = c3d_parse(b, n, m, info, msg, sizeof msg);
		if (rc != 0 && errlen)
			snprintf(err, errlen, "%s: %s", path, msg);
	}
	free(b);
	return rc;
}

int c3d_read(const char *path, swl_markers *m, c3d_info *info, char *err, size_t errlen)
{
	return c3d_read_as(path, C3D_KIND_C3D, m, info, NULL, err, errlen);
}

int c3d_read_any(const char *path, swl_markers *m, c3d_info *info, const char **format,
		 char *err, size_t errlen)
{
	return c3d_read_as(path, C3D_KIND_ANY, m, info, format, err, errlen);
}
