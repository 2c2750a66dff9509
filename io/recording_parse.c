/* SPDX-License-Identifier: MIT */
/* swinglab io: parsing a recording's lines in place, one at a time: the
 * comment and header lines (nodes, calibration, events, metrics) and the
 * data lines (a one-pass fast path for the common line, the general one
 * for the rest), into a parse context (io/recording_internal.h). No I/O:
 * the readers in io/recording.c and io/recording_load.c feed it. */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/base/error.h"
#include "core/base/numparse.h"
#include "core/base/series.h"
#include "io/recording.h"
#include "io/recording_internal.h"

/* ---- small helpers ------------------------------------------------------- */

/* Copy at most 24 bytes of [p, e) for a message, printable ASCII only. */
void recording_parse_shown(char *dst, size_t dlen, const char *p, const char *e)
{
	size_t n = 0;
	for (; p < e && n + 4 < dlen && n < 24; p++) {
		unsigned char ch = (unsigned char)*p;
		dst[n++] = (ch >= 0x20 && ch < 0x7f) ? (char)ch : '?';
	}
	if (p < e && n + 4 < dlen) {
		memcpy(dst + n, "...", 3);
		n += 3;
	}
	dst[n] = '\0';
}

static void update_thresholds(parse_ctx *c, const swl_node_info *ni)
{
	/* Saturated: the value reaches full scale less one count of the
	 * protocol's 16-bit quantisation (raw +32767 / -32768), with half a
	 * count of slack for the rounding of the text form. */
	double acc_fs = ni->acc_range_g * SWL_GRAVITY;
	double gyro_fs = ni->gyro_range_dps * (M_PI / 180.0);
	c->sat_acc[ni->id] = acc_fs * (32766.5 / 32768.0);
	c->sat_gyro[ni->id] = gyro_fs * (32766.5 / 32768.0);
	c->declared[ni->id] = 1;
}

static void declare_node(parse_ctx *c, const swl_node_info *ni)
{
	/* The table covers all 255 ids even when the session (SWL_MAX_NODES)
	 * is full: such a node's lines still read, only the session lacks it. */
	swl_session_set_node(&c->session, ni);
	update_thresholds(c, ni);
}

void recording_parse_note_bad(parse_ctx *c, const char *cause)
{
	c->st.bad_lines++;
	if (c->first_bad_local)
		return;
	c->first_bad_local = c->lineno;
	snprintf(c->first_bad_cause, sizeof c->first_bad_cause, "%s", cause);
	if (c->line_base >= 0) {
		c->st.first_bad_line = c->line_base + c->lineno;
		snprintf(c->st.first_bad_msg, sizeof c->st.first_bad_msg, "%s:%ld: %s (skipped)",
			 c->name, c->st.first_bad_line, cause);
	}
}

/* Messages are formatted for the first bad line only: a file of ten
 * million bad lines must not pay a snprintf for each. */
static int need_msg(const parse_ctx *c)
{
	return c->first_bad_local == 0;
}

/* Room for one more element in a list of at most MAX_LIST: 1 if there is
 * (*out: the list, maybe moved), 0 if the list is full, SWL_ERR_MEM. */
static int list_room(void *list, int n, int *cap, size_t elem, void **out)
{
	*out = list;
	if (n >= MAX_LIST)
		return 0;
	if (n == *cap) {
		int nc = *cap ? 2 * *cap : 16;
		void *nl = realloc(list, (size_t)nc * elem);
		if (!nl)
			return SWL_ERR_MEM;
		*out = nl;
		*cap = nc;
	}
	return 1;
}

/* Copy a name span into a fixed buffer, cut to fit. */
static void copy_name(char *dst, size_t dlen, const char *name, size_t nlen)
{
	if (nlen >= dlen)
		nlen = dlen - 1;
	memcpy(dst, name, nlen);
	dst[nlen] = '\0';
}

static int add_event(parse_ctx *c, const char *name, size_t nlen, double t)
{
	void *nl;
	int rc = list_room(c->ev, c->n_ev, &c->cap_ev, sizeof *c->ev, &nl);
	c->ev = nl;
	if (rc <= 0)
		return rc;
	recording_event *e = &c->ev[c->n_ev++];
	copy_name(e->name, sizeof e->name, name, nlen);
	e->t = t;
	return 0;
}

static int add_metric(parse_ctx *c, const char *name, size_t nlen, double v)
{
	void *nl;
	int rc = list_room(c->met, c->n_met, &c->cap_met, sizeof *c->met, &nl);
	c->met = nl;
	if (rc <= 0)
		return rc;
	recording_metric *m = &c->met[c->n_met++];
	copy_name(m->name, sizeof m->name, name, nlen);
	m->value = v;
	return 0;
}

static int is_space(char ch)
{
	return ch == ' ' || ch == '\t';
}

/* Split [p, e) at blanks; returns the token count (at most max kept). */
static int tokens(const char *p, const char *e, const char **tb, const char **te, int max)
{
	int n = 0;
	while (p < e) {
		while (p < e && is_space(*p))
			p++;
		if (p >= e)
			break;
		const char *s = p;
		while (p < e && !is_space(*p))
			p++;
		if (n < max) {
			tb[n] = s;
			te[n] = p;
		}
		n++;
	}
	return n;
}

int recording_parse_tok_is(const char *b, const char *e, const char *word)
{
	size_t n = strlen(word);
	return (size_t)(e - b) == n && memcmp(b, word, n) == 0;
}

/* ---- comment and header lines ------------------------------------------- */

/* prefix followed by x, y or z: a calibration key of a node line. */
static int calib_key(const char *b, const char *e, const char *prefix)
{
	size_t n = strlen(prefix);
	return (size_t)(e - b) == n + 1 && memcmp(b, prefix, n) == 0 && (b[n] == 'x' || b[n] == 'y' || b[n] == 'z');
}

/* While reading: bit a of *have says component a was given. */
static void set_component(double v3[3], int *have, char axis, double v)
{
	v3[axis - 'x'] = v;
	*have |= 1 << (axis - 'x');
}

static void all_or_none(double v3[3], int *have)
{
	if (*have == 7) {
		*have = 1;
	} else {
		*have = 0;
		v3[0] = v3[1] = v3[2] = 0.0;
	}
}

/* A one-word key (device, model): 1 when tb[i] is key, its value (cut to
 * len - 1) in out. */
static int word_key(const char **tb, const char **te, int i, const char *key, char *out, size_t len)
{
	if (!recording_parse_tok_is(tb[i], te[i], key))
		return 0;
	size_t n = (size_t)(te[i + 1] - tb[i + 1]);
	if (n >= len)
		n = len - 1;
	memcpy(out, tb[i + 1], n);
	out[n] = '\0';
	return 1;
}

/* A "# node ID PLACEMENT [key value]..." line. Returns 0, or 1 if bad
 * (cause in why). */
static int node_line(parse_ctx *c, const char **tb, const char **te, int nt, char *why, size_t wlen)
{
	long id;
	if (nt < 2 || swl_parse_long(tb[1], te[1], &id) < 0 || id < 1 || id > 255) {
		char s[40];
		recording_parse_shown(s, sizeof s, nt >= 2 ? tb[1] : "", nt >= 2 ? te[1] : "");
		if (need_msg(c))
			snprintf(why, wlen, "bad node line: id \"%s\" is not 1..255", s);
		return 1;
	}
	swl_node_info ni;
	swl_node_info_default(&ni, (uint8_t)id);
	if (nt >= 3) {
		char pl[32];
		size_t n = (size_t)(te[2] - tb[2]);
		if (n < sizeof pl) {
			memcpy(pl, tb[2], n);
			pl[n] = '\0';
			ni.placement = swl_placement_from_name(pl);
		}
	}
	/* Invalid values of known keys keep the default; unknown keys are
	 * ignored (the format may grow). */
	for (int i = 3; i + 1 < nt; i += 2) {
		double v;
		if (word_key(tb, te, i, "device", ni.device, sizeof ni.device) ||
		    word_key(tb, te, i, "model", ni.model, sizeof ni.model))
			continue;
		if (swl_parse_double(tb[i + 1], te[i + 1], &v) < 0 || !isfinite(v))
			continue;
		if (recording_parse_tok_is(tb[i], te[i], "acc_range_g") && v > 0)
			ni.acc_range_g = v;
		else if (recording_parse_tok_is(tb[i], te[i], "gyro_range_dps") && v > 0)
			ni.gyro_range_dps = v;
		else if (recording_parse_tok_is(tb[i], te[i], "mag") && (v == 0 || v == 1))
			ni.has_mag = (int)v;
		else if (calib_key(tb[i], te[i], "mag_offset_"))
			set_component(ni.mag_offset, &ni.has_mag_offset, te[i][-1], v);
		else if (calib_key(tb[i], te[i], "acc_offset_"))
			set_component(ni.acc_offset, &ni.has_acc_offset, te[i][-1], v);
		else if (recording_parse_tok_is(tb[i], te[i], "mag_field_ut") && v > 0)
			ni.mag_field_ut = v;
		else if (recording_parse_tok_is(tb[i], te[i], "rate_hz") && v > 0)
			ni.rate_hz = v;
	}
	/* A calibration (swinglab calibrate) counts with all three components. */
	all_or_none(ni.mag_offset, &ni.has_mag_offset);
	all_or_none(ni.acc_offset, &ni.has_acc_offset);
	declare_node(c, &ni);
	return 0;
}

/* A '#' line: header keys (in_header) or comments after the column line,
 * where only event, metric and node mean something. Returns 0, 1 if the
 * line is bad (counted by the caller with why), or SWL_ERR_MEM. */
int recording_parse_comment_line(parse_ctx *c, const char *p, const char *e, int in_header, char *why, size_t wlen)
{
	enum { MAX_TOK = 32 }; /* a node line with every known key has 20 */
	const char *tb[MAX_TOK], *te[MAX_TOK];
	p++; /* '#' */
	int nt = tokens(p, e, tb, te, MAX_TOK);
	if (nt == 0)
		return 0;
	int kept = nt < MAX_TOK ? nt : MAX_TOK;
	if (recording_parse_tok_is(tb[0], te[0], "event")) {
		double t;
		if (nt != 3 || swl_parse_double(tb[2], te[2], &t) < 0 || !isfinite(t)) {
			if (need_msg(c))
				snprintf(why, wlen, "bad event line: expected \"# event NAME T\"");
			return 1;
		}
		return add_event(c, tb[1], (size_t)(te[1] - tb[1]), t);
	}
	if (recording_parse_tok_is(tb[0], te[0], "metric")) {
		double v;
		if (nt != 3 || swl_parse_double(tb[2], te[2], &v) < 0) {
			if (need_msg(c))
				snprintf(why, wlen, "bad metric line: expected \"# metric NAME VALUE\"");
			return 1;
		}
		return add_metric(c, tb[1], (size_t)(te[1] - tb[1]), v);
	}
	if (recording_parse_tok_is(tb[0], te[0], "node")) {
		int bad = node_line(c, tb, te, kept, why, wlen);
		if (!bad && !in_header)
			c->session_changed = 1;
		return bad;
	}
	if (!in_header)
		return 0;
	if (recording_parse_tok_is(tb[0], te[0], "rate_hz")) {
		double v;
		if (nt >= 2 && swl_parse_double(tb[1], te[1], &v) == 0 && isfinite(v) && v > 0)
			c->session.rate_hz = v;
		else {
			if (need_msg(c))
				snprintf(why, wlen, "bad rate_hz line: expected a positive number");
			return 1;
		}
	} else if (recording_parse_tok_is(tb[0], te[0], "handedness")) {
		if (nt >= 2 && recording_parse_tok_is(tb[1], te[1], "left"))
			c->session.handedness = SWL_LEFT_HANDED;
		else if (nt >= 2 && recording_parse_tok_is(tb[1], te[1], "right"))
			c->session.handedness = SWL_RIGHT_HANDED;
		else {
			if (need_msg(c))
				snprintf(why, wlen, "bad handedness line: expected right or left");
			return 1;
		}
	} else if (recording_parse_tok_is(tb[0], te[0], "club") && nt >= 2) {
		/* "club NAME LENGTH_M"; the name may have blanks. */
		double len;
		int last = kept - 1;
		const char *ne = te[kept - 1];
		if (kept >= 3 && swl_parse_double(tb[last], te[last], &len) == 0 && isfinite(len) && len >= 0) {
			c->session.club_length_m = len;
			ne = te[last - 1];
		}
		size_t n = (size_t)(ne - tb[1]);
		if (n >= sizeof c->session.club)
			n = sizeof c->session.club - 1;
		memcpy(c->session.club, tb[1], n);
		c->session.club[n] = '\0';
		for (size_t i = 0; i < n; i++)
			if ((unsigned char)c->session.club[i] < 0x20)
				c->session.club[i] = '?';
	}
	/* created, note, subject, device and unknown keys: free text. */
	return 0;
}

/* ---- data lines ------------------------------------------------------------ */


const char *const recording_parse_rec_cols[11] = {"t_s", "node", "ax", "ay", "az", "gx", "gy", "gz", "mx", "my", "mz"};
const char *const recording_parse_truth_cols[6] = {"t_s", "node", "qw", "qx", "qy", "qz"};

/* Field spans of a line; returns the field count (at most max kept). A
 * plain loop: fields are a few bytes, too short for memchr to pay. */
int recording_parse_split_fields(const char *p, const char *e, const char **fb, const char **fe, int max)
{
	int n = 0;
	const char *s = p;
	for (; p < e; p++) {
		if (*p == ',') {
			if (n < max) {
				fb[n] = s;
				fe[n] = p;
			}
			n++;
			s = p + 1;
		}
	}
	if (n < max) {
		fb[n] = s;
		fe[n] = e;
	}
	return n + 1;
}

static int bad_value(parse_ctx *c, int field, const char *col, const char *b, const char *e, char *why, size_t wlen)
{
	char s[40];
	if (!need_msg(c))
		return LINE_BAD;
	recording_parse_shown(s, sizeof s, b, e);
	snprintf(why, wlen, "field %d (%s) is not a number: \"%s\"", field + 1, col, s);
	return LINE_BAD;
}

/* Fill a sample from a parsed line: v holds acc, gyro, mag. */
static void set_sample(swl_sample *s, double t, unsigned id, const double v[9], uint32_t flags)
{
	s->t = t;
	s->node = (uint8_t)id;
	memcpy(s->acc, v, sizeof s->acc);
	memcpy(s->gyro, v + 3, sizeof s->gyro);
	memcpy(s->mag, v + 6, sizeof s->mag);
	s->flags = flags;
}

/* ---- the common data line, in one pass ------------------------------------ */

static const double pow10_tab[23] = {
	1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
};

/* A number of the common form [-]DIGITS[.DIGITS] (at most 19 digits, the
 * value exact below 2^53 before the scaling) ending at ',' or e: *out gets
 * exactly what swl_parse_double gives (the same integer mantissa divided
 * by the same exact power of ten). Returns the end, or NULL for anything
 * else, which the general path decides. */
static const char *fast_num(const char *p, const char *e, double *out)
{
	int neg = 0;
	if (p < e && *p == '-') {
		neg = 1;
		p++;
	}
	uint64_t m = 0;
	const char *d = p;
	while (p < e && (unsigned)(*p - '0') < 10u)
		m = m * 10 + (uint64_t)(*p++ - '0');
	long nd = p - d, frac = 0;
	if (p < e && *p == '.') {
		const char *f = ++p;
		while (p < e && (unsigned)(*p - '0') < 10u && p - f < 23)
			m = m * 10 + (uint64_t)(*p++ - '0');
		frac = p - f;
		nd += frac;
	}
	if (nd == 0 || nd > 19 || frac > 22 || m > (UINT64_C(1) << 53) || (p < e && *p != ','))
		return NULL;
	double v = (double)m;
	if (frac)
		v /= pow10_tab[frac];
	*out = neg ? -v : v;
	return p;
}

/* A recording line of exactly the 11 base columns, every acc/gyro field a
 * plain number, mag three numbers or three empty fields (by far the common
 * case): parsed in one pass into *s with the general path's result.
 * Returns 1, or 0 (nothing changed) to leave the line to data_line(). */
static int fast_line(const parse_ctx *c, const char *p, const char *e, swl_sample *s)
{
	double t, v[9];
	const char *q = fast_num(p, e, &t);
	if (!q || q == e)
		return 0;
	const char *ns = ++q;
	unsigned id = 0;
	while (q < e && (unsigned)(*q - '0') < 10u && q - ns < 4)
		id = id * 10 + (unsigned)(*q++ - '0');
	if (q == ns || q - ns > 3 || q == e || *q != ',' || id < 1 || id > 255 || !c->declared[id])
		return 0;
	q++;
	uint32_t flags = 0;
	for (int k = 0; k < 6; k++) {
		q = fast_num(q, e, &v[k]);
		if (!q || q == e)
			return 0;
		q++;
		if (k < 3 ? fabs(v[k]) >= c->sat_acc[id] : fabs(v[k]) >= c->sat_gyro[id])
			flags |= k < 3 ? SWL_FLAG_ACC_SAT(k) : SWL_FLAG_GYRO_SAT(k - 3);
	}
	int empty = 0;
	for (int k = 6; k < 9; k++) {
		if (q == e || *q == ',') {
			v[k] = NAN;
			empty++;
		} else if (!(q = fast_num(q, e, &v[k]))) {
			return 0;
		}
		if (k < 8) {
			if (q == e)
				return 0;
			q++;
		} else if (q != e) {
			return 0;
		}
	}
	set_sample(s, t, id, v, flags | (empty ? SWL_FLAG_MAG_MISSING : 0));
	return 1;
}

/* Parse a data line into *s (recordings) or t/node/q (truth), and the
 * extras into c->extra_val. Returns LINE_DATA or LINE_BAD (why set). */
static int data_line(parse_ctx *c, const char *p, const char *e, swl_sample *s, double q[4], char *why, size_t wlen)
{
	if (!c->truth && c->ncols == 11 && fast_line(c, p, e, s))
		return LINE_DATA;
	const char *fb[MAX_FIELDS], *fe[MAX_FIELDS];
	int nf = recording_parse_split_fields(p, e, fb, fe, MAX_FIELDS);
	if (nf != c->ncols) {
		if (need_msg(c))
			snprintf(why, wlen, "expected %d fields, found %d", c->ncols, nf);
		return LINE_BAD;
	}
	double t;
	if (swl_parse_double(fb[0], fe[0], &t) < 0 || !isfinite(t)) {
		char sh[40];
		recording_parse_shown(sh, sizeof sh, fb[0], fe[0]);
		if (need_msg(c))
			snprintf(why, wlen, "field 1 (t_s) is not a time: \"%s\"", sh);
		return LINE_BAD;
	}
	long id;
	if (swl_parse_long(fb[1], fe[1], &id) < 0 || id < 1 || id > 255) {
		char sh[40];
		recording_parse_shown(sh, sizeof sh, fb[1], fe[1]);
		if (need_msg(c))
			snprintf(why, wlen, "field 2 (node) is not a node id 1..255: \"%s\"", sh);
		return LINE_BAD;
	}
	const int nbase = c->truth ? 6 : 11;
	if (c->truth) {
		for (int k = 0; k < 4; k++) {
			double v = NAN;
			if (fb[2 + k] != fe[2 + k] && swl_parse_double(fb[2 + k], fe[2 + k], &v) < 0)
				return bad_value(c, 2 + k, recording_parse_truth_cols[2 + k], fb[2 + k], fe[2 + k], why, wlen);
			q[k] = v;
		}
		s->t = t;
		s->node = (uint8_t)id;
	} else {
		if (!c->declared[id]) {
			if (need_msg(c))
				snprintf(why, wlen, "node %ld not declared in the header", id);
			return LINE_BAD;
		}
		uint32_t flags = 0;
		double v[9];
		for (int k = 0; k < 6; k++) {
			int f = 2 + k;
			if (fb[f] == fe[f]) {
				v[k] = NAN;
			} else if (swl_parse_double(fb[f], fe[f], &v[k]) < 0) {
				return bad_value(c, f, recording_parse_rec_cols[f], fb[f], fe[f], why, wlen);
			} else if (!isfinite(v[k])) {
				v[k] = NAN;
			}
			if (isnan(v[k]))
				flags |= k < 3 ? SWL_FLAG_ACC_MISSING : SWL_FLAG_GYRO_MISSING;
			else if (k < 3 ? fabs(v[k]) >= c->sat_acc[id] : fabs(v[k]) >= c->sat_gyro[id])
				flags |= k < 3 ? SWL_FLAG_ACC_SAT(k) : SWL_FLAG_GYRO_SAT(k - 3);
		}
		int mag_ok = 1;
		for (int k = 6; k < 9; k++) {
			int f = 2 + k;
			if (fb[f] == fe[f]) {
				v[k] = NAN;
				mag_ok = 0;
			} else if (swl_parse_double(fb[f], fe[f], &v[k]) < 0) {
				return bad_value(c, f, recording_parse_rec_cols[f], fb[f], fe[f], why, wlen);
			} else if (!isfinite(v[k])) {
				v[k] = NAN;
				mag_ok = 0;
			}
		}
		set_sample(s, t, (unsigned)id, v, flags | (mag_ok ? 0 : SWL_FLAG_MAG_MISSING));
	}
	for (int k = 0; k < c->nextra; k++) {
		double v = NAN;
		int f = nbase + k;
		if (fb[f] == fe[f] || swl_parse_double(fb[f], fe[f], &v) < 0)
			v = NAN;
		c->extra_val[k] = v;
	}
	return LINE_DATA;
}

/* One line after the column line. Returns LINE_SKIP, LINE_DATA (*s or q
 * filled), LINE_BAD (already counted) or SWL_ERR_MEM. */
int recording_parse_body_line(parse_ctx *c, const char *p, size_t n, swl_sample *s, double q[4])
{
	char why[200] = "";
	const char *e = p + n;
	if (n && e[-1] == '\r')
		e--;
	if (e == p)
		return LINE_SKIP; /* blank line */
	if (*p == '#') {
		int rc = recording_parse_comment_line(c, p, e, 0, why, sizeof why);
		if (rc < 0)
			return rc;
		if (rc) {
			recording_parse_note_bad(c, why);
			return LINE_BAD;
		}
		return LINE_SKIP;
	}
	int rc = data_line(c, p, e, s, q, why, sizeof why);
	if (rc == LINE_BAD) {
		recording_parse_note_bad(c, why);
		return LINE_BAD;
	}
	c->st.samples++;
	if (!c->truth) {
		if (s->flags & (SWL_FLAG_ACC_MISSING | SWL_FLAG_GYRO_MISSING))
			c->st.missing_samples++;
		if (s->flags & SWL_FLAG_SAT_ANY)
			c->st.saturated_samples++;
	} else if (isnan(q[0]) || isnan(q[1]) || isnan(q[2]) || isnan(q[3])) {
		c->st.missing_samples++;
	}
	return LINE_DATA;
}

/* ---- a context's lifetime ---------------------------------------------- */

void recording_parse_ctx_init(parse_ctx *c, const char *name, int is_truth)
{
	memset(c, 0, sizeof *c);
	c->name = name;
	c->truth = is_truth;
	swl_session_init(&c->session);
	c->line_base = 0;
}

void recording_parse_ctx_free(parse_ctx *c)
{
	free(c->ev);
	free(c->met);
	c->ev = NULL;
	c->met = NULL;
	c->n_ev = c->cap_ev = c->n_met = c->cap_met = 0;
}
