/* SPDX-License-Identifier: MIT */
/* swinglab io: the crash-safe recording and truth writer.
 *
 * Lines are formatted into a user-space buffer (fixed formats, always in
 * the "C" locale, so the same samples give the same bytes) and handed to
 * write(2) when 100 ms (CLOCK_MONOTONIC) have passed since the last write
 * or the buffer is nearly full. Only whole lines are ever committed: when a
 * write fails half-way (disk full, EFBIG, EIO) the file is cut back with
 * ftruncate() to the end of its last whole line, and the writer stays
 * failed (every later call returns SWL_ERR_IO with the same message). */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "core/base/error.h"
#include "io/numfmt.h"
#include "io/recording.h"
#include "io/recording_internal.h"
#include "io/hostclock.h"

#define WBUF_SIZE (256u * 1024)
#define WLINE_MAX 1024          /* longest line the writer formats */
#define FLUSH_NS 100000000LL    /* 100 ms */

struct recording_writer {
	int fd;
	int truth;
	int cols_written;       /* truth: column line written */
	int failed;
	char *path;
	char *buf;
	size_t len;
	off_t committed;        /* bytes in the file, all whole lines */
	long long last_ns;      /* monotonic time of the last write() */
	unsigned char declared[256];
	locale_t cloc;
	char err[RECORDING_MSG_LEN + 256];
};

/* Append printf output to the buffer in the C locale. The caller has made
 * sure WLINE_MAX bytes are free. */
static void put(recording_writer *w, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(recording_writer *w, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	locale_t old = uselocale(w->cloc);
	int n = vsnprintf(w->buf + w->len, WBUF_SIZE - w->len, fmt, ap);
	uselocale(old);
	va_end(ap);
	if (n > 0) {
		size_t room = WBUF_SIZE - w->len - 1;
		w->len += (size_t)n < room ? (size_t)n : room;
	}
}

/* Copy text to the buffer with newlines and control bytes as blanks
 * (blank: what replaces ' ' too, for one-token names). */
static void put_text(recording_writer *w, const char *s, size_t max, char blank)
{
	for (size_t i = 0; s && s[i] && i < max; i++) {
		unsigned char ch = (unsigned char)s[i];
		char o = (char)ch;
		if (ch < 0x20 || ch == 0x7f)
			o = blank;
		else if (ch == ' ')
			o = blank;
		w->buf[w->len++] = o;
	}
}

/* Write the whole buffer. On failure cut the file back to its last whole
 * line, keep the message and stay failed. */
static int wr_flush(recording_writer *w)
{
	if (w->failed)
		return SWL_ERR_IO;
	size_t done = 0;
	while (done < w->len) {
		ssize_t n = write(w->fd, w->buf + done, w->len - done);
		if (n < 0 && errno == EINTR)
			continue;
		if (n <= 0) {
			int e = n < 0 ? errno : ENOSPC;
			/* Keep the whole lines that made it; drop a partial one. */
			size_t whole = done;
			while (whole > 0 && w->buf[whole - 1] != '\n')
				whole--;
			w->committed += (off_t)whole;
			int cut = 1;
			if (whole != done && ftruncate(w->fd, w->committed) < 0)
				cut = 0;
			snprintf(w->err, sizeof w->err, "%s: write failed: %s%s", w->path, strerror(e),
				 cut ? " (the file ends at its last whole line)" : "");
			w->failed = 1;
			w->len = 0;
			return SWL_ERR_IO;
		}
		done += (size_t)n;
	}
	w->committed += (off_t)done;
	w->len = 0;
	w->last_ns = hostclock_mono_ns();
	return 0;
}

/* After a whole line was added: write out when due. */
static int wr_maybe(recording_writer *w)
{
	if (w->len + WLINE_MAX > WBUF_SIZE || hostclock_mono_ns() - w->last_ns >= FLUSH_NS)
		return wr_flush(w);
	return 0;
}

/* Make room for one line. */
static int wr_room(recording_writer *w)
{
	if (w->failed)
		return SWL_ERR_IO;
	if (w->len + WLINE_MAX > WBUF_SIZE)
		return wr_flush(w);
	return 0;
}

/* " KEY VALUE" for a one-word value (device, model); a blank inside is
 * written as '_' so the line stays key-value pairs; nothing when "". */
static void put_word(recording_writer *w, const char *key, const char *v)
{
	char word[64];
	size_t n = 0;
	for (; v[n] && n + 1 < sizeof word; n++)
		word[n] = (v[n] == ' ' || v[n] == '\t') ? '_' : v[n];
	word[n] = '\0';
	if (n)
		put(w, " %s %s", key, word);
}

static void put_node(recording_writer *w, const swl_node_info *ni)
{
	put(w, "# node %u %s acc_range_g %.10g gyro_range_dps %.10g mag %d", (unsigned)ni->id,
	    swl_placement_name(ni->placement), ni->acc_range_g, ni->gyro_range_dps, ni->has_mag ? 1 : 0);
	if (ni->rate_hz > 0 && isfinite(ni->rate_hz))
		put(w, " rate_hz %.10g", ni->rate_hz);
	put_word(w, "device", ni->device);
	put_word(w, "model", ni->model);
	char cal[160];
	recording_calibration_keys(ni, cal, sizeof cal);
	put(w, "%s\n", cal);
	w->declared[ni->id] = 1;
}

/* "# created": SOURCE_DATE_EPOCH (seconds since 1970, the reproducible
 * builds convention) when set and valid, else the current time; UTC. */
static void put_created(recording_writer *w)
{
	time_t t = time(NULL);
	const char *sde = getenv("SOURCE_DATE_EPOCH");
	if (sde && *sde) {
		char *end;
		long long v = strtoll(sde, &end, 10);
		if (*end == '\0' && v >= 0)
			t = (time_t)v;
	}
	struct tm tm;
	char ts[64];
	if (!gmtime_r(&t, &tm) || !strftime(ts, sizeof ts, "%Y-%m-%dT%H:%M:%SZ", &tm))
		snprintf(ts, sizeof ts, "unknown");
	put(w, "# created %s\n", ts);
}

static void put_session(recording_writer *w, const swl_session *s)
{
	put_created(w);
	if (s->rate_hz > 0 && isfinite(s->rate_hz))
		put(w, "# rate_hz %.10g\n", s->rate_hz);
	put(w, "# handedness %s\n", s->handedness == SWL_LEFT_HANDED ? "left" : "right");
	if (s->club[0]) {
		put(w, "# club ");
		put_text(w, s->club, sizeof s->club, ' ');
		put(w, " %.10g\n", isfinite(s->club_length_m) && s->club_length_m > 0 ? s->club_length_m : 0.0);
	}
	for (int i = 0; i < s->n_nodes && i < SWL_MAX_NODES; i++)
		if (s->nodes[i].id)
			put_node(w, &s->nodes[i]);
}

static void writer_free(recording_writer *w)
{
	if (w->fd >= 0)
		close(w->fd);
	if (w->cloc)
		freelocale(w->cloc);
	free(w->buf);
	free(w->path);
	free(w);
}

static int writer_new(const char *path, int is_truth, recording_writer **out, char *err, size_t errlen)
{
	*out = NULL;
	if (!path)
		return SWL_ERR_ARG;
	recording_writer *w = calloc(1, sizeof *w);
	if (!w) {
		recording_set_err(err, errlen, "%s: out of memory", path);
		return SWL_ERR_MEM;
	}
	w->fd = -1;
	w->truth = is_truth;
	w->path = strdup(path);
	w->buf = malloc(WBUF_SIZE);
	w->cloc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
	if (!w->path || !w->buf || !w->cloc) {
		writer_free(w);
		recording_set_err(err, errlen, "%s: out of memory", path);
		return SWL_ERR_MEM;
	}
	w->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
	if (w->fd < 0) {
		recording_set_err(err, errlen, "%s: cannot create: %s", path, strerror(errno));
		writer_free(w);
		return SWL_ERR_IO;
	}
	w->last_ns = hostclock_mono_ns();
	*out = w;
	return 0;
}

int recording_writer_open(const char *path, const swl_session *s, const char *note, recording_writer **out,
			  char *err, size_t errlen)
{
	return recording_writer_open_extra(path, s, note, NULL, out, err, errlen);
}

/* "# KEY TEXT" for a free-text header key, if there is text. */
static void put_free_text(recording_writer *w, const char *key, const char *text)
{
	if (!text || !*text)
		return;
	put(w, "# %s ", key);
	put_text(w, text, 512, ' ');
	put(w, "\n");
}

/* The header reaches the file at once; then the writer is the caller's
 * (*out), or freed on a failure. */
static int writer_publish(recording_writer *w, recording_writer **out, char *err, size_t errlen)
{
	int rc = wr_flush(w);
	if (rc < 0) {
		recording_set_err(err, errlen, "%s", w->err);
		writer_free(w);
		return rc;
	}
	*out = w;
	return 0;
}

int recording_writer_open_extra(const char *path, const swl_session *s, const char *note,
				const recording_header_extra *extra, recording_writer **out, char *err,
				size_t errlen)
{
	recording_writer *w;
	*out = NULL;
	int rc = writer_new(path, 0, &w, err, errlen);
	if (rc < 0)
		return rc;
	put(w, "%s\n", RECORDING_MAGIC);
	put_session(w, s);
	if (extra) {
		put_free_text(w, "session", extra->session);
		put_free_text(w, "golfer", extra->golfer);
		put_free_text(w, "note", extra->note);
	}
	put_free_text(w, "note", note);
	put(w, "%s\n", RECORDING_COLUMNS);
	w->cols_written = 1;
	return writer_publish(w, out, err, errlen);
}

int recording_writer_open_truth(const char *path, const swl_session *s, recording_writer **out, char *err,
				size_t errlen)
{
	recording_writer *w;
	*out = NULL;
	int rc = writer_new(path, 1, &w, err, errlen);
	if (rc < 0)
		return rc;
	put(w, "%s\n", TRUTH_MAGIC);
	put_session(w, s);
	return writer_publish(w, out, err, errlen);
}

/* Append v with dec decimals: printf's bytes (io/numfmt.h), without
 * printf in the common case. wr_room left WLINE_MAX bytes free. */
static void put_fixed(recording_writer *w, double v, int dec)
{
	w->len += numfmt_fixed(w->buf + w->len, WBUF_SIZE - 1 - w->len, v, dec, 0);
}

/* Acc/gyro value: ",", fixed decimals, "nan" when missing. */
static void put_num(recording_writer *w, double v, int dec)
{
	w->buf[w->len++] = ',';
	if (isfinite(v))
		put_fixed(w, v, dec);
	else
		put(w, "nan");
}

static void put_uint(recording_writer *w, unsigned v)
{
	w->len += numfmt_uint(w->buf + w->len, v);
}

int recording_writer_add(recording_writer *w, const swl_sample *s)
{
	int rc = wr_room(w);
	if (rc < 0)
		return rc;
	if (w->truth || s->node == 0 || !isfinite(s->t)) {
		snprintf(w->err, sizeof w->err, "%s: %s", w->path,
			 w->truth ? "a truth file takes rows, not samples"
			 : s->node == 0 ? "node id 0 is not valid" : "sample time is not finite");
		return SWL_ERR_ARG;
	}
	if (!w->declared[s->node]) {
		swl_node_info ni;
		swl_node_info_default(&ni, s->node);
		put_node(w, &ni);
	}
	put_fixed(w, s->t, 6);
	w->buf[w->len++] = ',';
	put_uint(w, s->node);
	for (int k = 0; k < 3; k++)
		put_num(w, s->acc[k], 5);
	for (int k = 0; k < 3; k++)
		put_num(w, s->gyro[k], 6);
	if ((s->flags & SWL_FLAG_MAG_MISSING) || !isfinite(s->mag[0]) || !isfinite(s->mag[1]) ||
	    !isfinite(s->mag[2])) {
		memcpy(w->buf + w->len, ",,,", 3);
		w->len += 3;
	} else {
		for (int k = 0; k < 3; k++)
			put_num(w, s->mag[k], 3);
	}
	w->buf[w->len++] = '\n';
	return wr_maybe(w);
}

/* Truth files: the column line goes before the first row. */
static void truth_columns(recording_writer *w)
{
	if (w->truth && !w->cols_written) {
		put(w, "%s\n", TRUTH_COLUMNS);
		w->cols_written = 1;
	}
}

int recording_writer_club_at(recording_writer *w, double t, const char *name, double length_m)
{
	int rc = wr_room(w);
	if (rc < 0)
		return rc;
	if (!name || !*name || !isfinite(t)) {
		snprintf(w->err, sizeof w->err, "%s: a club change needs a club and a finite time", w->path);
		return SWL_ERR_ARG;
	}
	put(w, "# club_at %.6f ", t);
	put_text(w, name, sizeof ((swl_session *)0)->club - 1, '_');
	put(w, " %.10g\n", isfinite(length_m) && length_m > 0 ? length_m : 0.0);
	return wr_maybe(w);
}

int recording_writer_event(recording_writer *w, const char *name, double t)
{
	int rc = wr_room(w);
	if (rc < 0)
		return rc;
	if (!name || !*name || !isfinite(t)) {
		snprintf(w->err, sizeof w->err, "%s: an event needs a name and a finite time", w->path);
		return SWL_ERR_ARG;
	}
	put(w, "# event ");
	put_text(w, name, sizeof ((recording_event *)0)->name - 1, '_');
	put(w, " %.6f\n", t);
	return wr_maybe(w);
}

int recording_writer_metric(recording_writer *w, const char *name, double value)
{
	int rc = wr_room(w);
	if (rc < 0)
		return rc;
	if (!name || !*name) {
		snprintf(w->err, sizeof w->err, "%s: a metric needs a name", w->path);
		return SWL_ERR_ARG;
	}
	put(w, "# metric ");
	put_text(w, name, sizeof ((recording_metric *)0)->name - 1, '_');
	if (isnan(value))
		put(w, " nan\n");
	else
		put(w, " %.10g\n", value);
	return wr_maybe(w);
}

int recording_writer_node(recording_writer *w, const swl_node_info *info)
{
	int rc = wr_room(w);
	if (rc < 0)
		return rc;
	if (!info || info->id == 0) {
		snprintf(w->err, sizeof w->err, "%s: node id 0 is not valid", w->path);
		return SWL_ERR_ARG;
	}
	put_node(w, info);
	return wr_maybe(w);
}

int recording_writer_add_truth(recording_writer *w, double t, int node, const double q[4])
{
	int rc = wr_room(w);
	if (rc < 0)
		return rc;
	if (!w->truth || node < 1 || node > 255 || !isfinite(t)) {
		snprintf(w->err, sizeof w->err, "%s: %s", w->path,
			 !w->truth ? "truth rows go to a truth file"
			 : !isfinite(t) ? "row time is not finite" : "node id must be 1..255");
		return SWL_ERR_ARG;
	}
	truth_columns(w);
	put_fixed(w, t, 6);
	w->buf[w->len++] = ',';
	put_uint(w, (unsigned)node);
	for (int k = 0; k < 4; k++)
		put_num(w, q[k], 7);
	w->buf[w->len++] = '\n';
	return wr_maybe(w);
}

int recording_writer_flush(recording_writer *w)
{
	return wr_flush(w);
}

int recording_writer_tick(recording_writer *w)
{
	if (w->failed)
		return SWL_ERR_IO;
	if (w->len && hostclock_mono_ns() - w->last_ns >= FLUSH_NS)
		return wr_flush(w);
	return 0;
}

const char *recording_writer_error(const recording_writer *w)
{
	return w->err;
}

int recording_writer_close(recording_writer *w)
{
	return recording_writer_close_err(w, NULL, 0);
}

int recording_writer_close_err(recording_writer *w, char *err, size_t errlen)
{
	if (!w)
		return 0;
	int rc = 0;
	if (!w->failed) {
		truth_columns(w);
		rc = wr_flush(w);
	} else {
		rc = SWL_ERR_IO;
	}
	/* fsync: pipes and character devices cannot, that is no error. */
	if (rc == 0 && fsync(w->fd) < 0 && errno != EINVAL && errno != EROFS && errno != ENOTSUP) {
		snprintf(w->err, sizeof w->err, "%s: fsync failed: %s", w->path, strerror(errno));
		rc = SWL_ERR_IO;
	}
	if (close(w->fd) < 0 && rc == 0) {
		snprintf(w->err, sizeof w->err, "%s: close failed: %s", w->path, strerror(errno));
		rc = SWL_ERR_IO;
	}
	w->fd = -1;
	if (rc < 0)
		recording_set_err(err, errlen, "%s", w->err);
	writer_free(w);
	return rc;
}
