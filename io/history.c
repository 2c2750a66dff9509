/* SPDX-License-Identifier: MIT */
/* swinglab io: the swing history in SQLite 3 (see history.h; the schema
 * is documented in doc/history.md: keep the two in step). */
#include <config.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "io/history.h"
#include "io/history_db.h"
#include "io/xdg.h"

static const char *const event_names[HISTORY_EV_COUNT] = {
	"address", "takeaway", "top", "impact", "finish",
};

const char *history_event_name(int ev)
{
	return ev >= 0 && ev < HISTORY_EV_COUNT ? event_names[ev] : "?";
}

void history_db_summary_sql(char *buf, size_t len, const char *before, const char *after)
{
	size_t n = 0;
	buf[0] = '\0';
	for (int m = 0; m < SWL_METRIC_COUNT; m++) {
		if (!swl_metric_get(m)->summary)
			continue;
		if (n && n + 2 < len)
			n += (size_t)snprintf(buf + n, len - n, ", ");
		if (n < len)
			n += (size_t)snprintf(buf + n, len - n, "%s%s%s", before, swl_metric_get(m)->json_key, after);
	}
}

long history_db_scan_cache(history *h)
{
	long pages = 0;
	sqlite3_stmt *st;
	if (sqlite3_prepare_v2(h->db, "PRAGMA cache_size", -1, &st, NULL) == SQLITE_OK &&
	    sqlite3_step(st) == SQLITE_ROW)
		pages = (long)sqlite3_column_int64(st, 0);
	sqlite3_finalize(st);
	sqlite3_exec(h->db, "PRAGMA cache_size = -256", NULL, NULL, NULL);
	return pages;
}

void history_db_restore_cache(history *h, long pages)
{
	char sql[64];
	if (pages == 0)
		return;
	snprintf(sql, sizeof sql, "PRAGMA cache_size = %ld", pages);
	sqlite3_exec(h->db, sql, NULL, NULL, NULL);
}

int history_db_n_summary(void)
{
	int k = 0;
	for (int m = 0; m < SWL_METRIC_COUNT; m++)
		k += swl_metric_get(m)->summary;
	return k;
}

int history_default_path(char *buf, size_t len)
{
	const char *env = getenv("SWINGLAB_HISTORY");
	char dir[4096];
	int n;
	if (env && *env)
		n = snprintf(buf, len, "%s", env);
	else if (xdg_data_home(dir, sizeof dir) == 0)
		n = snprintf(buf, len, "%s/swinglab/history.db", dir);
	else
		return -1;
	return n > 0 && (size_t)n < len ? 0 : -1;
}

/* ---- errors ----------------------------------------------------------------- */

int history_db_fail(history *h, char *err, size_t errlen, const char *what)
{
	int code = sqlite3_extended_errcode(h->db) & 0xff;
	if (code == SQLITE_BUSY || code == SQLITE_LOCKED)
		snprintf(err, errlen, "%s: database is locked by another program (waited %d ms)%s%s",
			 h->path, h->busy_ms, what ? ": " : "", what ? what : "");
	else
		snprintf(err, errlen, "%s: %s%s%s", h->path, sqlite3_errmsg(h->db), what ? " (" : "",
			 what ? what : "");
	if (what && code != SQLITE_BUSY && code != SQLITE_LOCKED)
		strncat(err, ")", errlen - strlen(err) - 1);
	return -1;
}

int history_db_exec(history *h, const char *sql, char *err, size_t errlen)
{
	if (sqlite3_exec(h->db, sql, NULL, NULL, NULL) != SQLITE_OK)
		return history_db_fail(h, err, errlen, NULL);
	return 0;
}

int history_db_prepare(history *h, const char *sql, sqlite3_stmt **st, char *err, size_t errlen)
{
	if (sqlite3_prepare_v2(h->db, sql, -1, st, NULL) != SQLITE_OK)
		return history_db_fail(h, err, errlen, NULL);
	return 0;
}

/* ---- opening ------------------------------------------------------------------- */

/* The schema of version 1. Long form (event, metric) is the record; the
 * swing_summary table is derived from it and from the swing row (one row
 * per swing: the swing's club, session, time and exclusion copied, a
 * column per event and summary metric: the rows of core/swing/
 * metric_table.h flagged summary, by JSON key, appended by
 * history_db_summary_sql) so that stats reads 100 000 swings in one scan
 * of one table. */
static const char schema_v1[] =
	"CREATE TABLE golfer (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE);"
	"CREATE TABLE club (id INTEGER PRIMARY KEY, name TEXT NOT NULL,"
	" length_m REAL NOT NULL DEFAULT 0, UNIQUE (name, length_m));"
	"CREATE TABLE session (id INTEGER PRIMARY KEY, uuid TEXT UNIQUE,"
	" golfer_id INTEGER REFERENCES golfer(id), handedness TEXT NOT NULL, started_at TEXT);"
	"CREATE TABLE recording (id INTEGER PRIMARY KEY,"
	" session_id INTEGER NOT NULL REFERENCES session(id), file TEXT NOT NULL,"
	" content_hash TEXT NOT NULL UNIQUE, analysis_version TEXT NOT NULL, added_at TEXT NOT NULL);"
	"CREATE TABLE swing (id INTEGER PRIMARY KEY,"
	" session_id INTEGER NOT NULL REFERENCES session(id),"
	" recording_id INTEGER NOT NULL REFERENCES recording(id),"
	" club_id INTEGER REFERENCES club(id), impact_ms INTEGER NOT NULL,"
	" recorded_at TEXT, t_epoch REAL,"
	" excluded INTEGER NOT NULL DEFAULT 0 CHECK (excluded IN (0, 1)), exclude_reason TEXT,"
	" benchmark INTEGER NOT NULL DEFAULT 0 CHECK (benchmark IN (0, 1)),"
	" UNIQUE (session_id, impact_ms));"
	"CREATE INDEX swing_by_club ON swing (club_id);"
	"CREATE TABLE event (swing_id INTEGER NOT NULL REFERENCES swing(id), name TEXT NOT NULL,"
	" t_s REAL NOT NULL, PRIMARY KEY (swing_id, name)) WITHOUT ROWID;"
	"CREATE TABLE metric_kind (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE, unit TEXT,"
	" target REAL);"
	"CREATE TABLE metric (swing_id INTEGER NOT NULL REFERENCES swing(id),"
	" kind_id INTEGER NOT NULL REFERENCES metric_kind(id), value REAL NOT NULL,"
	" PRIMARY KEY (swing_id, kind_id)) WITHOUT ROWID;"
	"CREATE TABLE swing_summary (swing_id INTEGER PRIMARY KEY REFERENCES swing(id),"
	" club_id INTEGER, session_id INTEGER NOT NULL, t_epoch REAL, excluded INTEGER NOT NULL,"
	" address REAL, takeaway REAL, top REAL, impact REAL, finish REAL";

static const unsigned char sqlite_magic[16] = "SQLite format 3";

/* Before SQLite touches it: path must be missing, empty, or start with
 * the SQLite header. Returns 1 missing, 0 present, -1 refused. */
static int check_file(const char *path, char *err, size_t errlen)
{
	int fd = open(path, O_RDONLY);
	if (fd < 0 && errno == ENOENT)
		return 1;
	if (fd < 0) {
		snprintf(err, errlen, "%s: %s", path, strerror(errno));
		return -1;
	}
	unsigned char head[16];
	ssize_t n = read(fd, head, sizeof head);
	struct stat sb;
	int is_reg = fstat(fd, &sb) == 0 && S_ISREG(sb.st_mode);
	close(fd);
	if (!is_reg) {
		snprintf(err, errlen, "%s: not a regular file", path);
		return -1;
	}
	if (n == 0)
		return 0;
	if (n < (ssize_t)sizeof head || memcmp(head, sqlite_magic, sizeof head) != 0) {
		snprintf(err, errlen, "%s: not a swinglab history database (not an SQLite 3 file)", path);
		return -1;
	}
	return 0;
}

/* mkdir -p of path's folder. */
static void make_parent(const char *path)
{
	char dir[4096];
	snprintf(dir, sizeof dir, "%s", path);
	char *slash = strrchr(dir, '/');
	if (!slash || slash == dir)
		return;
	*slash = '\0';
	xdg_make_dirs(dir);
}

static int pragma_int(history *h, const char *sql, int *v, char *err, size_t errlen)
{
	sqlite3_stmt *st;
	if (history_db_prepare(h, sql, &st, err, errlen) < 0)
		return -1;
	int rc = sqlite3_step(st);
	*v = rc == SQLITE_ROW ? sqlite3_column_int(st, 0) : 0;
	sqlite3_finalize(st);
	if (rc != SQLITE_ROW && rc != SQLITE_DONE)
		return history_db_fail(h, err, errlen, NULL);
	return 0;
}

/* Read-only checks of a database that exists: ours (or empty) and not
 * newer. Returns 0 with *version, or -1 (nothing written). */
static int check_identity(history *h, int *version, char *err, size_t errlen)
{
	int app, tables;
	if (pragma_int(h, "PRAGMA application_id", &app, err, errlen) < 0 ||
	    pragma_int(h, "PRAGMA user_version", version, err, errlen) < 0 ||
	    pragma_int(h, "SELECT count(*) FROM sqlite_master", &tables, err, errlen) < 0)
		return -1;
	if (app != HISTORY_APPLICATION_ID && !(app == 0 && tables == 0 && *version == 0)) {
		snprintf(err, errlen, "%s: not a swinglab history database (an SQLite database of another program)",
			 h->path);
		return -1;
	}
	if (*version > HISTORY_SCHEMA_VERSION) {
		snprintf(err, errlen, "%s: history schema version %d is newer than this swinglab knows (%d): "
			 "use a newer swinglab", h->path, *version, HISTORY_SCHEMA_VERSION);
		return -1;
	}
	return 0;
}

/* Create the schema unless another process did first (checked again
 * inside the write transaction). */
static int create_schema(history *h, char *err, size_t errlen)
{
	if (history_db_exec(h, "BEGIN IMMEDIATE", err, errlen) < 0)
		return -1;
	int version;
	if (pragma_int(h, "PRAGMA user_version", &version, err, errlen) < 0)
		goto fail;
	if (version == 0) {
		char sql[sizeof schema_v1 + 1024];
		int n = snprintf(sql, sizeof sql, "%s, ", schema_v1);
		history_db_summary_sql(sql + n, sizeof sql - (size_t)n, "", " REAL");
		strcat(sql, ");");
		if (history_db_exec(h, sql, err, errlen) < 0)
			goto fail;
		snprintf(sql, sizeof sql, "PRAGMA application_id = %d; PRAGMA user_version = %d",
			 HISTORY_APPLICATION_ID, HISTORY_SCHEMA_VERSION);
		if (history_db_exec(h, sql, err, errlen) < 0)
			goto fail;
	}
	return history_db_exec(h, "COMMIT", err, errlen);
fail:
	sqlite3_exec(h->db, "ROLLBACK", NULL, NULL, NULL);
	return -1;
}

int history_open(const char *path, history **out, char *err, size_t errlen)
{
	*out = NULL;
	int missing = check_file(path, err, errlen);
	if (missing < 0)
		return -1;
	if (missing)
		make_parent(path);
	history *h = calloc(1, sizeof *h);
	if (!h) {
		snprintf(err, errlen, "%s: out of memory", path);
		return -1;
	}
	snprintf(h->path, sizeof h->path, "%s", path);
	h->busy_ms = HISTORY_BUSY_MS;
	/* Read-write but not create until the checks pass: a file of another
	 * program is then never changed (not even by a journal). */
	/* NOMUTEX: one handle is used by one thread at a time (history.h). */
	int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX | (missing ? SQLITE_OPEN_CREATE : 0);
	if (sqlite3_open_v2(path, &h->db, flags, NULL) != SQLITE_OK) {
		snprintf(err, errlen, "%s: %s", path, h->db ? sqlite3_errmsg(h->db) : "cannot open");
		history_close(h);
		return -1;
	}
	sqlite3_busy_timeout(h->db, h->busy_ms);
	int version = 0;
	if (check_identity(h, &version, err, errlen) < 0)
		goto fail;
	/* A new file: 16 KiB pages (before WAL, which fixes the page size).
	 * The scan of `stats` over 100 000 swings costs 36 ms of CPU with
	 * them against 43 ms with SQLite's 4 KiB; an add writes a few pages
	 * either way. A file with pages already keeps its size. */
	if (version == 0 && history_db_exec(h, "PRAGMA page_size = 16384", err, errlen) < 0)
		goto fail;
	/* WAL: readers and one writer at once; FULL: a committed add survives a
	 * power cut too. */
	if (history_db_exec(h, "PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL;"
			    " PRAGMA foreign_keys = ON", err, errlen) < 0)
		goto fail;
	if (version == 0 && create_schema(h, err, errlen) < 0)
		goto fail;
	*out = h;
	return 0;
fail:
	history_close(h);
	return -1;
}

void history_close(history *h)
{
	if (!h)
		return;
	sqlite3_close(h->db);
	free(h);
}

void history_set_busy_timeout(history *h, int ms)
{
	h->busy_ms = ms;
	sqlite3_busy_timeout(h->db, ms);
}

void history_set_add_hook(history *h, void (*hook)(void *ctx), void *ctx)
{
	h->add_hook = hook;
	h->add_hook_ctx = ctx;
}

/* ---- exclusion and benchmarks ----------------------------------------------- */

/* Run a one-swing update; 1 if no row changed. */
static int update_swing(history *h, const char *sql, long id, const char *text, char *err,
			size_t errlen)
{
	sqlite3_stmt *st;
	if (history_db_prepare(h, sql, &st, err, errlen) < 0)
		return -1;
	sqlite3_bind_int64(st, 1, id);
	if (text)
		sqlite3_bind_text(st, 2, text, -1, SQLITE_TRANSIENT);
	int rc = sqlite3_step(st);
	sqlite3_finalize(st);
	if (rc != SQLITE_DONE)
		return history_db_fail(h, err, errlen, NULL);
	return sqlite3_changes(h->db) > 0 ? 0 : 1;
}

int history_exclude(history *h, long id, int excluded, const char *reason, char *err, size_t errlen)
{
	if (history_db_exec(h, "BEGIN IMMEDIATE", err, errlen) < 0)
		return -1;
	int rc;
	if (!excluded)
		rc = update_swing(h, "UPDATE swing SET excluded = 0, exclude_reason = NULL WHERE id = ?1",
				  id, NULL, err, errlen);
	else if (reason)
		rc = update_swing(h, "UPDATE swing SET excluded = 1, exclude_reason = ?2 WHERE id = ?1",
				  id, reason, err, errlen);
	else
		rc = update_swing(h, "UPDATE swing SET excluded = 1 WHERE id = ?1", id, NULL, err, errlen);
	/* The summary's copy, in the same transaction. */
	if (rc == 0)
		rc = update_swing(h, excluded ? "UPDATE swing_summary SET excluded = 1 WHERE swing_id = ?1"
					      : "UPDATE swing_summary SET excluded = 0 WHERE swing_id = ?1",
				  id, NULL, err, errlen) < 0 ? -1 : 0;
	if (rc != 0) {
		sqlite3_exec(h->db, "ROLLBACK", NULL, NULL, NULL);
		return rc;
	}
	return history_db_exec(h, "COMMIT", err, errlen);
}

/* The swings of one golfer and club as the given one: the same session
 * golfer (NULL matches NULL, as IS does) and the same club row. */
#define SAME_GOLFER_CLUB \
	" club_id IS (SELECT club_id FROM swing WHERE id = ?1)" \
	" AND session_id IN (SELECT s.id FROM session s WHERE s.golfer_id IS" \
	" (SELECT golfer_id FROM session WHERE id = (SELECT session_id FROM swing WHERE id = ?1)))"

int history_benchmark(history *h, long id, char *err, size_t errlen)
{
	if (history_db_exec(h, "BEGIN IMMEDIATE", err, errlen) < 0)
		return -1;
	int rc = update_swing(h, "UPDATE swing SET benchmark = 1 WHERE id = ?1", id, NULL, err, errlen);
	if (rc == 0)
		rc = update_swing(h, "UPDATE swing SET benchmark = 0 WHERE benchmark = 1 AND id != ?1 AND"
				  SAME_GOLFER_CLUB, id, NULL, err, errlen) < 0 ? -1 : 0;
	if (rc != 0) {
		sqlite3_exec(h->db, "ROLLBACK", NULL, NULL, NULL);
		return rc;
	}
	return history_db_exec(h, "COMMIT", err, errlen);
}

int history_benchmark_of(history *h, long id, long *bench_id, char *err, size_t errlen)
{
	sqlite3_stmt *st;
	if (history_db_prepare(h, "SELECT id FROM swing WHERE benchmark = 1 AND" SAME_GOLFER_CLUB
			       " ORDER BY id DESC LIMIT 1", &st, err, errlen) < 0)
		return -1;
	sqlite3_bind_int64(st, 1, id);
	int rc = sqlite3_step(st);
	if (rc == SQLITE_ROW)
		*bench_id = (long)sqlite3_column_int64(st, 0);
	sqlite3_finalize(st);
	if (rc != SQLITE_ROW && rc != SQLITE_DONE)
		return history_db_fail(h, err, errlen, NULL);
	return rc == SQLITE_ROW ? 0 : 1;
}
