/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: the swing history, every analysed swing kept across sessions
 * in one SQLite 3 database (shared/spec/cli.md, section `history`; the
 * schema is in doc/history.md).
 *
 * A recording is known by its `session` header: adding a file whose
 * session is stored adds only the swings not stored yet (a swing is known
 * by its session and its impact time to the millisecond); a file without a
 * `session` line is known by its content hash. Every add is one
 * transaction: a crash leaves all or none of a recording's swings.
 *
 * A live session is added swing by swing as the analysis finds them: call
 * history_add with the same source each time (its session set; for its
 * hash any fixed text of 16 characters, e.g. the start of the session id,
 * since the file is still growing): each call stores only the new swings,
 * under one recording row.
 *
 * The database runs in WAL mode with a busy timeout, so the live interface
 * and a script may write at once: a writer that finds the file locked
 * waits (HISTORY_BUSY_MS by default), then fails with a message that says
 * the database is locked.
 *
 * Ownership: history_open() allocates the handle, history_close() frees
 * it; one handle is used by one thread at a time. Every string passed in
 * is copied; every struct filled out is the caller's. Errors are returned
 * as -1 with a message "FILE: cause" in err[0..errlen-1]. Every function
 * that touches the database may block for the busy timeout.
 */
#ifndef SWL_IO_HISTORY_H
#define SWL_IO_HISTORY_H

#include <stddef.h>
#include <stdint.h>

#include "core/swing/metric_table.h"
#include "core/swing/metrics.h"

/* The schema this code writes; a file with a larger PRAGMA user_version
 * is refused. */
#define HISTORY_SCHEMA_VERSION 1
/* PRAGMA application_id of a swinglab history ("SWLH"): a file that is an
 * SQLite database of another program is refused, not written to. */
#define HISTORY_APPLICATION_ID 0x53574c48
#define HISTORY_BUSY_MS 5000
#define HISTORY_MSG_LEN 512

typedef struct history history;

/* ---- the events and metrics a swing row carries -------------------------- */

enum history_event {
	HISTORY_EV_ADDRESS = 0, HISTORY_EV_TAKEAWAY, HISTORY_EV_TOP, HISTORY_EV_IMPACT,
	HISTORY_EV_FINISH, HISTORY_EV_COUNT
};
/* "address", "takeaway", ... as in `analyze --json`. */
const char *history_event_name(int ev);

/* The summary metrics, the ones `list` shows and `stats` summarises (a
 * column each in the swing_summary table), are the rows of the one metric
 * table (core/swing/metric_table.h) whose `summary` flag is set: their
 * names are its JSON keys, their targets swl_metric_target(). Arrays of
 * them below are indexed by enum swl_metric_id (HISTORY_M_COUNT slots);
 * the other slots hold NAN. Every metric of the table (and the peak
 * speeds) is also stored in long form. */
#define HISTORY_M_COUNT SWL_METRIC_COUNT

/* ---- opening -------------------------------------------------------------- */

/* The default database path: $SWINGLAB_HISTORY if set and not empty, else
 * $XDG_DATA_HOME/swinglab/history.db (~/.local/share/...). Returns 0, or
 * -1 when no path can be made (no HOME). */
int history_default_path(char *buf, size_t len);

/* Open (creating it and its folder if missing) the history at path. A file
 * that exists is checked before anything is written: it must be empty or
 * an SQLite database that is a swinglab history (or has no tables yet)
 * with a schema version this code knows; otherwise -1 and the file is left
 * byte for byte as it was. A database locked beyond the busy timeout
 * fails with "FILE: database is locked ...". Returns 0 and *out. */
int history_open(const char *path, history **out, char *err, size_t errlen);

/* Close the handle (NULL does nothing). */
void history_close(history *h);

/* The busy timeout for later calls, in milliseconds (tests shorten it). */
void history_set_busy_timeout(history *h, int ms);

/* ---- a recording's identity ---------------------------------------------- */

typedef struct history_club_change {
	double t_s;             /* the club from this time on */
	char name[32];
	double length_m;        /* 0 if not given */
} history_club_change;

/* What the history needs of a recording beyond its samples: the header's
 * session, golfer, creation time and club, the `# club_at` lines, and a
 * hash of the whole content. */
typedef struct history_source {
	char file[256];         /* base name, as `analyze --json` shows it */
	char session[96];       /* the session header, "" if none */
	char golfer[64];        /* "" if none */
	char created[40];       /* ISO 8601 text of the header, "" if none */
	char handedness[8];     /* "right" (default) or "left" */
	char club[32];          /* the header's club, "" if unknown */
	double club_length_m;   /* 0 if unknown */
	int n_club_at;
	history_club_change *club_at; /* owned: history_source_clear() */
	char hash[17];          /* 64-bit content hash, hex (not cryptographic:
				 * it tells the same file from another) */
} history_source;

/* Read path's identity: one pass over the file (header lines, `# club_at`
 * lines, every byte into the hash). Returns 0, or -1 with err "FILE:
 * cause" (unreadable, not a recording). Blocks for the read. */
int history_source_read(const char *path, history_source *src, char *err, size_t errlen);

/* Free what src owns and zero it. */
void history_source_clear(history_source *src);

/* The club in use at time t_s: the last `club_at` at or before t_s, else
 * the header's; *name "" when unknown. */
void history_source_club_at(const history_source *src, double t_s, const char **name,
			    double *length_m);

/* Parse an ISO 8601 date (YYYY-MM-DD, local midnight) or date-time
 * (YYYY-MM-DDTHH:MM[:SS[.frac]][Z|+HH:MM|-HH:MM]; local time without a
 * zone) into seconds since the epoch. Returns 0, or -1 if s is not one. */
int history_parse_time(const char *s, double *epoch);

/* ---- adding --------------------------------------------------------------- */

typedef struct history_add_opts {
	const char *club;       /* NULL: the recording's clubs; else every swing's */
	double club_length_m;   /* with club: its length, 0 unknown */
	const char *golfer;     /* NULL: the recording's golfer header */
	const char *analysis_version; /* NULL: "swinglab VERSION" */
} history_add_opts;

typedef struct history_add_result {
	int added;              /* swings stored now */
	int known;              /* swings that were stored already */
	int known_content;      /* 1: the same content was stored before (without
				 * a session: nothing done; with one: only the
				 * session's new swings stored) */
} history_add_result;

/* Store swings[0..n-1] of the recording src (analysed by
 * recording_analysis_run or the live analysis) in one transaction.
 * Idempotent as the top of this file says. o may be NULL. Returns 0 and
 * *res (may be NULL), or -1 with err (then nothing of this call is
 * stored). */
int history_add(history *h, const history_source *src, const swl_swing_metrics *swings, int n,
		const history_add_opts *o, history_add_result *res, char *err, size_t errlen);

/* ---- a live session, swing by swing (io/history_live.c) ------------------- */

/* What the live interface keeps to store each swing as it is found: the
 * database's path and the session file's, and once the first swing comes,
 * the open handle and the session's identity (read from the file's
 * header: its session id, golfer, start; the hash is the start of the
 * session id, since the file is still growing). A later `history add` of
 * the finished file adds nothing twice: its swings are known by session
 * and impact time. */
typedef struct history_live history_live;

/* A link for the session file session_file (its header must be on disk
 * before the first history_live_add) to the history at db_path (NULL: the
 * default path). Nothing is opened yet. Returns NULL only when out of
 * memory. */
history_live *history_live_new(const char *db_path, const char *session_file);

/* Store swing sw, played with club (NULL or "": unknown) of club_length_m
 * (0 unknown), in one transaction. The history is opened at the first
 * call, and again at the next call after a failure. Returns 0, or -1 with
 * err ("FILE: cause"); the caller goes on either way. Blocks for at most
 * the busy timeout. */
int history_live_add(history_live *hl, const swl_swing_metrics *sw, const char *club, double club_length_m,
		     char *err, size_t errlen);

/* Close the handle and free hl (NULL does nothing). */
void history_live_free(history_live *hl);

/* For tests of the crash case: hook(ctx) is called inside the add
 * transaction after the swings are written and before the commit. NULL
 * removes it. */
void history_set_add_hook(history *h, void (*hook)(void *ctx), void *ctx);

/* ---- reading -------------------------------------------------------------- */

typedef struct history_swing {
	long id;
	char file[256];         /* the recording it was first added from */
	char session[96];       /* the session header, "" if none */
	long session_id;        /* the session's row */
	char recorded_at[40];   /* ISO 8601 UTC of the impact, "" if unknown */
	double t_epoch;         /* the same as seconds since the epoch, NAN */
	char club[32];          /* "" if unknown */
	double club_length_m;   /* 0 if unknown */
	char golfer[64];        /* "" if unknown */
	int excluded, benchmark;
	char reason[128];       /* why excluded, "" if none given */
	double ev[HISTORY_EV_COUNT];     /* t_s; NAN if unknown */
	double metric[HISTORY_M_COUNT];  /* by swl_metric_id: NAN if unknown or not a summary metric */
} history_swing;

typedef struct history_filter {
	const char *club;       /* NULL: all; "" or "unknown": swings without a club */
	double since_epoch;     /* NAN: all; else swings at or after it */
	int include_excluded;   /* 0: excluded swings are left out */
} history_filter;

/* A filter that keeps everything (excluded swings too). */
void history_filter_all(history_filter *f);

/* Call fn(ctx, swing) for each swing that passes f, by id; fn returns 0 to
 * go on, else the walk stops and that value is returned. Returns 0, the
 * stopping value, or -1 with err. */
int history_swings(history *h, const history_filter *f,
		   int (*fn)(void *ctx, const history_swing *s), void *ctx, char *err, size_t errlen);

/* One swing by id. Returns 0, 1 if there is none, or -1 with err. */
int history_swing_get(history *h, long id, history_swing *out, char *err, size_t errlen);

/* Every long-form metric of swing id, by name: fn(ctx, name, value).
 * Returns 0 or -1 with err. */
int history_swing_metrics(history *h, long id, void (*fn)(void *ctx, const char *name, double v),
			  void *ctx, char *err, size_t errlen);

/* The name of every long-form metric the database holds, in the order
 * they were first stored: fn(ctx, name). Returns 0 or -1 with err. */
int history_metric_kinds(history *h, void (*fn)(void *ctx, const char *name), void *ctx, char *err,
			 size_t errlen);

/* ---- changing ------------------------------------------------------------- */

/* Leave swing id out of the statistics (excluded 1, with reason, may be
 * NULL) or take it back (excluded 0, the reason cleared). Returns 0, 1 if
 * there is no such swing, or -1 with err. */
int history_exclude(history *h, long id, int excluded, const char *reason, char *err, size_t errlen);

/* Make swing id the benchmark of its golfer and club (the club unknown is
 * a club of its own here): any other benchmark of the pair is unmarked.
 * Returns 0, 1 if there is no such swing, or -1 with err. */
int history_benchmark(history *h, long id, char *err, size_t errlen);

/* The benchmark of swing id's golfer and club into *bench_id. Returns 0,
 * 1 if there is none, or -1 with err. */
int history_benchmark_of(history *h, long id, long *bench_id, char *err, size_t errlen);

/* ---- statistics (io/history_stats.c) ------------------------------------- */

enum history_group_by { HISTORY_BY_CLUB = 0, HISTORY_BY_SESSION, HISTORY_BY_WEEK };

typedef struct history_metric_stat {
	int n;                  /* swings with a value */
	double mean, sd;        /* sd: sample (n - 1), NAN below 2 */
	double median, min, max;
	double best;            /* closest to the target, else the largest */
} history_metric_stat;

typedef struct history_group {
	char club[32];          /* "" unknown; with HISTORY_BY_CLUB the key */
	char session[96];       /* with HISTORY_BY_SESSION: its header, "" none */
	long session_id;        /* with HISTORY_BY_SESSION */
	char week[16];          /* with HISTORY_BY_WEEK: "2026-W51", "" unknown */
	int count;
	history_metric_stat metric[HISTORY_M_COUNT]; /* by swl_metric_id; n 0 where not a summary metric */
} history_group;

/* Statistics of the swings that pass f (excluded ones never count),
 * grouped by `by` (weeks are ISO 8601 weeks in local time). Returns the
 * number of groups (sorted by key) in a new *groups the caller frees with
 * free(), or -1 with err. */
int history_stats(history *h, const history_filter *f, int by, history_group **groups,
		  char *err, size_t errlen);

/* Statistics of values[0..n-1] (NANs skipped; values is reordered) with
 * the given target (NAN: best = the largest). */
void history_stat_compute(double *values, int n, double target, history_metric_stat *out);

#endif
