/* SPDX-License-Identifier: MIT */
/* swinglab io: the streaming recording reader (the line source and the
 * public reader functions) and the truth loader. Lines are parsed in
 * io/recording_parse.c, whole files read in io/recording_load.c, written
 * in io/recording_write.c.
 *
 * Reading: large read() blocks into one fixed buffer, lines found with
 * memchr and parsed in place (no copy, no allocation per line). A line
 * longer than LINE_CAP is discarded while streaming (constant memory) and
 * counted bad. Bad lines keep only the first message, so any number of
 * them costs constant memory. */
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
#include "core/base/grow.h"
#include "core/base/numparse.h"
#include "core/base/series.h"
#include "io/recording.h"
#include "io/recording_internal.h"

/* ---- line source ------------------------------------------------------------ */

enum { GL_LINE = 1, GL_LONG = 2, GL_EOF = 0 };

static int src_fill(linesrc *r)
{
	if (r->end == r->cap && r->cap < BUF_SIZE) {
		/* Full with one partial line (the input outgrew its first
		 * size, or a line is long): grow to the full block. */
		char *nb = realloc(r->buf, BUF_SIZE);
		if (!nb) {
			r->err = ENOMEM;
			return SWL_ERR_IO;
		}
		r->buf = nb;
		r->cap = BUF_SIZE;
	}
	size_t room = r->cap - r->end;
	if (room == 0)
		return 0;
	for (;;) {
		ssize_t n;
		if (r->kind == SRC_FP) {
			size_t got = fread(r->buf + r->end, 1, room, r->fp);
			if (got == 0 && ferror(r->fp)) {
				r->err = errno ? errno : EIO;
				return SWL_ERR_IO;
			}
			n = (ssize_t)got;
		} else if (r->kind == SRC_RANGE) {
			off_t left = r->limit - r->pos;
			if (left <= 0) {
				n = 0;
			} else {
				if ((off_t)room > left)
					room = (size_t)left;
				n = pread(r->fd, r->buf + r->end, room, r->pos);
				if (n > 0)
					r->pos += n;
			}
		} else {
			n = read(r->fd, r->buf + r->end, room);
		}
		if (n < 0) {
			if (errno == EINTR)
				continue;
			r->err = errno;
			return SWL_ERR_IO;
		}
		if (n == 0)
			r->eof = 1;
		r->end += (size_t)n;
		r->consumed += n;
		return 0;
	}
}

/* Next line: GL_LINE (*line, *len without '\n'), GL_LONG (an over-long
 * line was discarded), GL_EOF (an unterminated tail is added to
 * *dropped), or SWL_ERR_IO. */
static int src_line(linesrc *r, const char **line, size_t *len, long *dropped)
{
	for (;;) {
		if (r->discarding) {
			char *nl = memchr(r->buf + r->start, '\n', r->end - r->start);
			if (nl) {
				r->start = (size_t)(nl + 1 - r->buf);
				r->discarding = 0;
				r->scanned = 0;
				return GL_LONG;
			}
			r->discard_len += (long long)(r->end - r->start);
			r->start = r->end = 0;
			if (r->eof) {
				*dropped += (long)r->discard_len;
				r->discarding = 0;
				return GL_EOF;
			}
			int rc = src_fill(r);
			if (rc < 0)
				return rc;
			continue;
		}
		size_t avail = r->end - r->start;
		if (avail > r->scanned) {
			char *nl = memchr(r->buf + r->start + r->scanned, '\n', avail - r->scanned);
			if (nl) {
				*line = r->buf + r->start;
				*len = (size_t)(nl - *line);
				r->start += *len + 1;
				r->scanned = 0;
				/* The cap holds whatever the buffer happened to hold. */
				return *len > LINE_CAP ? GL_LONG : GL_LINE;
			}
			r->scanned = avail;
		}
		if (avail > LINE_CAP) {
			r->discarding = 1;
			r->discard_len = (long long)avail;
			r->start = r->end = 0;
			r->scanned = 0;
			continue;
		}
		if (r->eof) {
			*dropped += (long)avail;
			r->start = r->end;
			r->scanned = 0;
			return GL_EOF;
		}
		if (r->start > 0) {
			memmove(r->buf, r->buf + r->start, avail);
			r->start = 0;
			r->end = avail;
		}
		int rc = src_fill(r);
		if (rc < 0)
			return rc;
	}
}

/* ---- the streaming reader ------------------------------------------------ */

void recording_set_err(char *err, size_t errlen, const char *fmt, ...)
{
	if (!err || !errlen)
		return;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(err, errlen, fmt, ap);
	va_end(ap);
}



/* The column line: the base columns, then extras kept by name. */
static int column_line(recording_reader *r, const char *p, const char *e)
{
	parse_ctx *c = &r->c;
	const char *fb[MAX_FIELDS], *fe[MAX_FIELDS];
	int nf = recording_parse_split_fields(p, e, fb, fe, MAX_FIELDS);
	int nbase = c->truth ? 6 : 11;
	const char *const *names = c->truth ? recording_parse_truth_cols : recording_parse_rec_cols;
	int ok = nf >= nbase;
	for (int i = 0; ok && i < nbase; i++)
		ok = recording_parse_tok_is(fb[i], fe[i], names[i]);
	if (!ok) {
		recording_set_err(r->err, sizeof r->err, "%s:%ld: bad column line (expected %s)", r->name, c->lineno,
			c->truth ? TRUTH_COLUMNS : RECORDING_COLUMNS);
		return SWL_ERR_FORMAT;
	}
	c->ncols = nf;
	c->nextra = nf - nbase;
	if (c->nextra > RECORDING_MAX_EXTRA)
		c->nextra = RECORDING_MAX_EXTRA;
	for (int i = 0; i < c->nextra; i++) {
		size_t n = (size_t)(fe[nbase + i] - fb[nbase + i]);
		if (n >= sizeof c->extra_names[i])
			n = sizeof c->extra_names[i] - 1;
		memcpy(c->extra_names[i], fb[nbase + i], n);
		c->extra_names[i][n] = '\0';
		c->extra_val[i] = NAN;
	}
	return 0;
}

static int read_header(recording_reader *r)
{
	parse_ctx *c = &r->c;
	const char *magic = c->truth ? TRUTH_MAGIC : RECORDING_MAGIC;
	for (;;) {
		const char *line;
		size_t len = 0;
		long dropped = 0;
		int rc = src_line(&r->src, &line, &len, &dropped);
		if (rc < 0) {
			recording_set_err(r->err, sizeof r->err, "%s: read error: %s", r->name, strerror(r->src.err));
			return rc;
		}
		c->st.dropped_bytes += dropped;
		if (rc == GL_EOF) {
			if (c->lineno == 0)
				recording_set_err(r->err, sizeof r->err, "%s:1: not a swinglab %s (%s)", r->name,
					c->truth ? "truth file" : "recording",
					dropped ? "no complete first line" : "empty file");
			else
				recording_set_err(r->err, sizeof r->err, "%s:%ld: the header ends without the column line %s",
					r->name, c->lineno + 1, c->truth ? TRUTH_COLUMNS : RECORDING_COLUMNS);
			return SWL_ERR_FORMAT;
		}
		c->lineno++;
		c->st.lines++;
		if (rc == GL_LONG) {
			if (c->lineno == 1) {
				recording_set_err(r->err, sizeof r->err, "%s:1: not a swinglab %s (first line is over %d bytes)",
					r->name, c->truth ? "truth file" : "recording", LINE_CAP);
				return SWL_ERR_FORMAT;
			}
			char why[64];
			snprintf(why, sizeof why, "line longer than %d bytes", LINE_CAP);
			recording_parse_note_bad(c, why);
			continue;
		}
		const char *e = line + len;
		if (len && e[-1] == '\r')
			e--;
		if (c->lineno == 1) {
			if (!recording_parse_tok_is(line, e, magic)) {
				char sh[40];
				recording_parse_shown(sh, sizeof sh, line, e);
				recording_set_err(r->err, sizeof r->err, "%s:1: not a swinglab %s (first line \"%s\", expected \"%s\")",
					r->name, c->truth ? "truth file" : "recording", sh, magic);
				return SWL_ERR_FORMAT;
			}
			continue;
		}
		if (e == line)
			continue;
		if (*line == '#') {
			char why[200] = "";
			int bad = recording_parse_comment_line(c, line, e, 1, why, sizeof why);
			if (bad < 0) {
				recording_set_err(r->err, sizeof r->err, "%s: out of memory", r->name);
				return bad;
			}
			if (bad)
				recording_parse_note_bad(c, why);
			continue;
		}
		return column_line(r, line, e);
	}
}

static int reader_new(const char *name, int is_truth, recording_reader **out)
{
	recording_reader *r = calloc(1, sizeof *r);
	if (!r)
		return SWL_ERR_MEM;
	r->name = strdup(name ? name : "(stream)");
	r->src.cap = 64 * 1024;
	r->src.buf = malloc(r->src.cap);
	if (!r->name || !r->src.buf) {
		free(r->name);
		free(r->src.buf);
		free(r);
		return SWL_ERR_MEM;
	}
	recording_parse_ctx_init(&r->c, r->name, is_truth);
	r->src.fd = -1;
	*out = r;
	return 0;
}

static int reader_start(recording_reader *r, recording_reader **out, char *err, size_t errlen)
{
	int rc = read_header(r);
	if (rc < 0) {
		recording_set_err(err, errlen, "%s", r->err);
		recording_close(r);
		*out = NULL;
		return rc;
	}
	r->err[0] = '\0';
	*out = r;
	return 0;
}

int recording_open(const char *path, int is_truth, recording_reader **out, char *err, size_t errlen)
{
	recording_reader *r;
	*out = NULL;
	if (!path)
		return SWL_ERR_ARG;
	int fd = open(path, O_RDONLY | O_CLOEXEC);
	if (fd < 0) {
		recording_set_err(err, errlen, "%s: %s", path, strerror(errno));
		return SWL_ERR_IO;
	}
	if (reader_new(path, is_truth, &r) < 0) {
		close(fd);
		recording_set_err(err, errlen, "%s: out of memory", path);
		return SWL_ERR_MEM;
	}
	r->src.kind = SRC_FD;
	r->src.fd = fd;
	r->own_fd = 1;
	/* Big files get the full read block at once. */
	struct stat sb;
	if (fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode) && sb.st_size > (off_t)r->src.cap) {
		char *nb = realloc(r->src.buf, BUF_SIZE);
		if (nb) {
			r->src.buf = nb;
			r->src.cap = BUF_SIZE;
		}
	}
	return reader_start(r, out, err, errlen);
}

int recording_open_stream(FILE *fp, const char *name, int is_truth, recording_reader **out, char *err, size_t errlen)
{
	recording_reader *r;
	*out = NULL;
	if (!fp)
		return SWL_ERR_ARG;
	if (reader_new(name, is_truth, &r) < 0) {
		recording_set_err(err, errlen, "%s: out of memory", name ? name : "(stream)");
		return SWL_ERR_MEM;
	}
	r->src.kind = SRC_FP;
	r->src.fp = fp;
	return reader_start(r, out, err, errlen);
}

const swl_session *recording_session(const recording_reader *r)
{
	return &r->c.session;
}

/* Next data line through ctx c from source src. */
int recording_next_parsed(parse_ctx *c, linesrc *src, swl_sample *s, double q[4])
{
	for (;;) {
		const char *line;
		size_t len = 0;
		int rc = src_line(src, &line, &len, &c->st.dropped_bytes);
		if (rc < 0)
			return rc;
		if (rc == GL_EOF)
			return 0;
		c->lineno++;
		c->st.lines++;
		if (rc == GL_LONG) {
			char why[64];
			snprintf(why, sizeof why, "line longer than %d bytes", LINE_CAP);
			recording_parse_note_bad(c, why);
			continue;
		}
		rc = recording_parse_body_line(c, line, len, s, q);
		if (rc < 0)
			return rc;
		if (rc == LINE_DATA)
			return 1;
	}
}

static int reader_next(recording_reader *r, swl_sample *s, double q[4])
{
	int rc = recording_next_parsed(&r->c, &r->src, s, q);
	if (rc == SWL_ERR_IO)
		snprintf(r->err, sizeof r->err, "%s:%ld: read error: %s", r->name, r->c.lineno + 1,
			 strerror(r->src.err));
	else if (rc == SWL_ERR_MEM)
		snprintf(r->err, sizeof r->err, "%s: out of memory", r->name);
	return rc;
}

int recording_next(recording_reader *r, swl_sample *s)
{
	double q[4];
	if (r->c.truth)
		return SWL_ERR_ARG;
	return reader_next(r, s, q);
}

int recording_next_truth(recording_reader *r, double *t, int *node, double q[4])
{
	swl_sample s;
	if (!r->c.truth)
		return SWL_ERR_ARG;
	int rc = reader_next(r, &s, q);
	if (rc == 1) {
		*t = s.t;
		*node = s.node;
	}
	return rc;
}

int recording_extra_count(const recording_reader *r)
{
	return r->c.nextra;
}

const char *recording_extra_name(const recording_reader *r, int i)
{
	if (i < 0 || i >= r->c.nextra)
		return NULL;
	return r->c.extra_names[i];
}

double recording_extra_value(const recording_reader *r, int i)
{
	if (i < 0 || i >= r->c.nextra)
		return NAN;
	return r->c.extra_val[i];
}

int recording_extra_index(const recording_reader *r, const char *name)
{
	for (int i = 0; i < r->c.nextra; i++)
		if (strcmp(r->c.extra_names[i], name) == 0)
			return i;
	return -1;
}

const recording_stats *recording_get_stats(const recording_reader *r)
{
	return &r->c.st;
}

int recording_events(const recording_reader *r, const recording_event **ev)
{
	*ev = r->c.ev;
	return r->c.n_ev;
}

int recording_metrics(const recording_reader *r, const recording_metric **m)
{
	*m = r->c.met;
	return r->c.n_met;
}

const char *recording_error(const recording_reader *r)
{
	return r->err;
}

void recording_close(recording_reader *r)
{
	if (!r)
		return;
	if (r->own_fd && r->src.fd >= 0)
		close(r->src.fd);
	recording_parse_ctx_free(&r->c);
	free(r->src.buf);
	free(r->name);
	free(r);
}

/* ---- truth files --------------------------------------------------------- */

int truth_load(const char *path, truth **out, char *err, size_t errlen)
{
	recording_reader *r;
	*out = NULL;
	int rc = recording_open(path, 1, &r, err, errlen);
	if (rc < 0)
		return rc;
	truth *tr = calloc(1, sizeof *tr);
	if (!tr) {
		recording_close(r);
		recording_set_err(err, errlen, "%s: out of memory", path);
		return SWL_ERR_MEM;
	}
	int mi = recording_extra_index(r, "movement");
	size_t cap_t = 0, cap_node = 0, cap_q = 0, cap_mv = 0; /* each array's own */
	double t, q[4];
	int node;
	while ((rc = recording_next_truth(r, &t, &node, q)) == 1) {
		size_t need = tr->n + 1;
		if (swl_grow((void **)&tr->t, &cap_t, need, sizeof *tr->t, 4096) < 0 ||
		    swl_grow((void **)&tr->node, &cap_node, need, sizeof *tr->node, 4096) < 0 ||
		    swl_grow((void **)&tr->q, &cap_q, need, sizeof *tr->q, 4096) < 0 ||
		    (mi >= 0 && swl_grow((void **)&tr->movement, &cap_mv, need, sizeof *tr->movement, 4096) < 0)) {
			rc = SWL_ERR_MEM;
			break;
		}
		tr->t[tr->n] = t;
		tr->node[tr->n] = node;
		memcpy(tr->q[tr->n], q, sizeof tr->q[0]);
		if (mi >= 0)
			tr->movement[tr->n] = recording_extra_value(r, mi);
		tr->n++;
	}
	if (rc == 0) {
		const recording_event *ev;
		const recording_metric *m;
		int ne = recording_events(r, &ev);
		int nm = recording_metrics(r, &m);
		if (ne > 0 && (tr->events = malloc((size_t)ne * sizeof *ev)) != NULL) {
			memcpy(tr->events, ev, (size_t)ne * sizeof *ev);
			tr->n_events = ne;
		} else if (ne > 0) {
			rc = SWL_ERR_MEM;
		}
		if (nm > 0 && (tr->metrics = malloc((size_t)nm * sizeof *m)) != NULL) {
			memcpy(tr->metrics, m, (size_t)nm * sizeof *m);
			tr->n_metrics = nm;
		} else if (nm > 0) {
			rc = SWL_ERR_MEM;
		}
		tr->stats = r->c.st;
	}
	if (rc < 0) {
		recording_set_err(err, errlen, "%s", rc == SWL_ERR_MEM ? "out of memory" : r->err);
		recording_close(r);
		truth_free(tr);
		return rc;
	}
	recording_close(r);
	*out = tr;
	return 0;
}

void truth_free(truth *t)
{
	if (!t)
		return;
	free(t->t);
	free(t->node);
	free(t->q);
	free(t->movement);
	free(t->events);
	free(t->metrics);
	free(t);
}
