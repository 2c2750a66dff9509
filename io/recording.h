/*
 * swinglab io: reading and writing recordings (shared/spec/recording-format.md)
 * and their ground-truth siblings (*.truth).
 *
 * Reading is streaming (constant memory, one line at a time) with a
 * whole-file convenience on top. Every robustness rule of the format is
 * honoured: a truncated last line is dropped and its bytes reported; a bad
 * data line is skipped and counted with the first bad line's number and
 * cause; nan/empty acc or gyro fields mark a missing sample; unknown header
 * keys and extra columns are kept (extra columns readable by name) or
 * ignored; comment lines after the column line are not data, except
 * "# event NAME T" (collected) and "# node ..." (a late node declaration,
 * as `record` writes when a node appears mid-session).
 *
 * Details the spec leaves open, decided here: a line longer than 65536
 * bytes is a bad line (streamed past, never held in memory); blank lines
 * and a trailing '\r' (CRLF files) are ignored; a malformed known header
 * line ("# rate_hz fast", "# node 0 ...") or "# event"/"# metric" line is
 * counted like a bad data line; a node line with a placement this version
 * does not know is accepted (SWL_PLACE_UNKNOWN), invalid range values keep
 * the protocol defaults; the data line's field count must equal the
 * column line's; text in an extra column reads as nan; truth rows need no
 * node declarations. At most 2^20 events and 2^20 metrics are kept.
 * Saturated: |value| >= full scale * (32766.5 / 32768), i.e. the value
 * rounds to the protocol's raw +32767 or -32768 (acc_range_g * 9.80665
 * m/s^2, gyro_range_dps in rad/s).
 *
 * Numbers are parsed locale-independently. No function prints: messages
 * for people are returned in caller-supplied buffers as
 * "FILE:LINE: cause".
 *
 * Ownership: a reader or writer is owned by the caller and freed with its
 * _close(); pointers returned by getters stay valid until then.
 * Blocking: readers block on file reads only; the writer's add() may
 * block on write() (and fsync() at close).
 */
#ifndef SWL_IO_RECORDING_H
#define SWL_IO_RECORDING_H

#include <stddef.h>
#include <stdio.h>

#include "core/sample.h"

#define RECORDING_MAGIC "# swinglab-recording 1"
#define TRUTH_MAGIC "# swinglab-truth 1"
#define RECORDING_COLUMNS "t_s,node,ax,ay,az,gx,gy,gz,mx,my,mz"
#define TRUTH_COLUMNS "t_s,node,qw,qx,qy,qz"
#define RECORDING_MAX_EXTRA 16  /* extra trailing columns kept per line */
#define RECORDING_MSG_LEN 256

typedef struct recording_stats {
	long lines;              /* lines read in all (header included) */
	long samples;            /* data lines accepted */
	long bad_lines;          /* data lines skipped */
	long first_bad_line;     /* line number of the first, 0 if none */
	char first_bad_msg[RECORDING_MSG_LEN]; /* "FILE:LINE: cause (skipped)" */
	long missing_samples;    /* accepted samples with a missing acc/gyro value */
	long saturated_samples;  /* accepted samples with a saturated axis */
	long dropped_bytes;      /* bytes of an unterminated last line */
} recording_stats;

typedef struct recording_event {
	double t;        /* s */
	char name[32];   /* takeaway, top, impact, finish, ... */
} recording_event;

typedef struct recording_metric {
	char name[48];
	double value;
} recording_metric;

/* ---- streaming reader -------------------------------------------------- */

typedef struct recording_reader recording_reader;

/* Open a recording (first line RECORDING_MAGIC) or, with truth = 1, a
 * truth file (TRUTH_MAGIC). Reads the header up to the column line.
 * Returns 0 and *out, or a negative SWL_ERR_* with a one-line message in
 * err ("swing.swrec:1: not a swinglab recording (first line ...)"). */
int recording_open(const char *path, int truth, recording_reader **out,
		   char *err, size_t errlen);

/* Same, over an already open stream (not closed by recording_close).
 * name is used in messages. */
int recording_open_stream(FILE *fp, const char *name, int truth,
			  recording_reader **out, char *err, size_t errlen);

/* Header information: rate, handedness, club, nodes (ranges, placement). */
const swl_session *recording_session(const recording_reader *r);

/* Read the next data line of a recording into *s. Returns 1 with *s
 * filled, 0 at the end of the file, or SWL_ERR_IO on a read error. Bad
 * lines are skipped and counted in the stats. Saturation flags are set
 * from the header's ranges. */
int recording_next(recording_reader *r, swl_sample *s);

/* Read the next line of a truth file: time, node and quaternion (nan in
 * all four where unknown). Returns 1, 0 at end, or SWL_ERR_IO. */
int recording_next_truth(recording_reader *r, double *t, int *node, double q[4]);

/* Extra columns of the line last returned: their count, and per column
 * its name (from the column line) and value (nan when empty). */
int recording_extra_count(const recording_reader *r);
const char *recording_extra_name(const recording_reader *r, int i);
double recording_extra_value(const recording_reader *r, int i);
/* Index of the extra column with this name, or -1. */
int recording_extra_index(const recording_reader *r, const char *name);

const recording_stats *recording_get_stats(const recording_reader *r);

/* The message of the last error of the reader (a read error, "FILE:LINE:
 * read error: cause"), "" if none. Valid until the next call. */
const char *recording_error(const recording_reader *r);

/* Events ("# event NAME T") and metrics ("# metric NAME V") seen so far. */
int recording_events(const recording_reader *r, const recording_event **ev);
int recording_metrics(const recording_reader *r, const recording_metric **m);

/* Free the reader and close its file (not a stream given to _open_stream). */
void recording_close(recording_reader *r);

/* ---- whole file in memory ---------------------------------------------- */

typedef struct recording {
	swl_session session;
	swl_sample *samples;      /* n_samples, in file order */
	size_t n_samples;
	recording_event *events;  /* "# event" lines, in file order */
	int n_events;
	recording_stats stats;
} recording;

/* Load a whole recording. Returns 0 and *out (free with recording_free),
 * or negative with err set. */
int recording_load(const char *path, recording **out, char *err, size_t errlen);
/* Same with an explicit thread count (1: one thread; 2..16: the data of a
 * regular file is cut at newlines into that many chunks parsed in parallel;
 * <= 0: automatic, 2 threads for files over 8 MiB). The result (samples,
 * events, stats, first bad line and its message) is identical for every
 * thread count and equal to the streaming reader's. Blocks on reads. */
int recording_load_threads(const char *path, int nthreads, recording **out, char *err, size_t errlen);
void recording_free(recording *rec);

typedef struct truth {
	double *t;                /* n rows */
	int *node;
	double (*q)[4];           /* w, x, y, z; nan where unknown */
	double *movement;         /* the "movement" column, or NULL if absent */
	size_t n;
	recording_event *events;
	int n_events;
	recording_metric *metrics;
	int n_metrics;
	recording_stats stats;    /* bad lines, rows with nan (missing_samples) */
} truth;

int truth_load(const char *path, truth **out, char *err, size_t errlen);
void truth_free(truth *t);

/* ---- crash-safe writer --------------------------------------------------- */

typedef struct recording_writer recording_writer;

/* Formats are fixed, so the same samples give the same bytes: t_s %.6f,
 * acc %.5f, gyro %.6f, mag %.3f (three empty fields when MAG_MISSING or
 * not finite), "nan" for a non-finite acc/gyro value, events "# event NAME
 * %.6f", truth quaternions %.7f; always '.' whatever LC_NUMERIC says.
 * "# created" is the current UTC time, or SOURCE_DATE_EPOCH (seconds since
 * 1970, the reproducible-builds convention) when that variable is set.
 * A write that fails half-way (disk full, EFBIG, EIO) cuts the file back to
 * its last whole line; the writer then stays failed: every call returns
 * SWL_ERR_IO and recording_writer_error() names the file and the cause.
 * For EFBIG to be reported rather than kill the process, SIGXFSZ must be
 * ignored (the writer leaves signal dispositions to the program).
 * Not thread-safe: one thread per writer. */

/* Create (truncate) path and write the header for session s, with an
 * optional free-text note (NULL for none) and the column line. The header
 * is written at once.
 * Returns 0 and *out, or negative with err set. */
int recording_writer_open(const char *path, const swl_session *s,
			  const char *note, recording_writer **out,
			  char *err, size_t errlen);

/* Append one sample as one whole line. Lines reach the file at least every
 * 100 ms (monotonic clock), so a crash loses at most that much. A node not
 * yet declared gets a "# node" line first. Returns 0 or SWL_ERR_IO (disk
 * full: the message says so; the lines before stay readable). */
int recording_writer_add(recording_writer *w, const swl_sample *s);

/* Append "# event NAME T". */
int recording_writer_event(recording_writer *w, const char *name, double t);

/* Append "# node ..." for a node learnt mid-session (INFO arrived late). */
int recording_writer_node(recording_writer *w, const swl_node_info *info);

/* Write out buffered lines now. */
int recording_writer_flush(recording_writer *w);

/* Write out buffered lines if 100 ms passed since the last write. add()
 * does this itself; call tick() from an idle poll loop so lines do not
 * wait in memory while no samples arrive. Returns 0 or SWL_ERR_IO. */
int recording_writer_tick(recording_writer *w);

/* Create a truth file (TRUTH_MAGIC, the session's header lines). Add its
 * "# event" and "# metric" lines with recording_writer_event() and
 * recording_writer_metric() before the first row; the column line
 * TRUTH_COLUMNS is written before the first row (or at close). */
int recording_writer_open_truth(const char *path, const swl_session *s,
				recording_writer **out, char *err, size_t errlen);

/* Append "# metric NAME VALUE" (truth files, before the first row). */
int recording_writer_metric(recording_writer *w, const char *name, double value);

/* Append one truth row: time, node, quaternion w x y z (nan: unknown). */
int recording_writer_add_truth(recording_writer *w, double t, int node, const double q[4]);

/* Last error message of the writer ("" if none). */
const char *recording_writer_error(const recording_writer *w);

/* Flush, fsync and close; frees w. Returns 0 or SWL_ERR_IO. */
int recording_writer_close(recording_writer *w);
/* Same, with the message of a failure (or of an earlier sticky one) copied
 * to err ("" untouched on success). */
int recording_writer_close_err(recording_writer *w, char *err, size_t errlen);

#endif
