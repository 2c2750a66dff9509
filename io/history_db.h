/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: the parts of the history's files share (io/history*.c);
 * not for other callers, who use io/history.h.
 */
#ifndef SWL_IO_HISTORY_DB_H
#define SWL_IO_HISTORY_DB_H

#include <sqlite3.h>

#include "io/history.h"

/* Long-form metric kinds cached per handle (metric_kind rows). */
#define HISTORY_MAX_KINDS 64

struct history {
	sqlite3 *db;
	char path[4096];
	int busy_ms;
	void (*add_hook)(void *ctx);
	void *add_hook_ctx;
	int n_kinds;
	struct { long id; char name[64]; } kinds[HISTORY_MAX_KINDS];
};

/* err = "PATH: SQLite's message [(what)]", or the locked message when the
 * busy timeout ran out. Returns -1. */
int history_db_fail(history *h, char *err, size_t errlen, const char *what);
/* sqlite3_exec / sqlite3_prepare_v2 with the message of history_db_fail. */
int history_db_exec(history *h, const char *sql, char *err, size_t errlen);
int history_db_prepare(history *h, const char *sql, sqlite3_stmt **st, char *err, size_t errlen);
/* The summary metrics' JSON keys (the swing_summary columns), in the
 * metric table's order, each between before and after, joined by ", "
 * into buf: ("", " REAL") for the schema, ("m.", "") for a select. Schema
 * version 1 has the nine of today's table; changing the table's summary
 * flags needs a new schema version. */
void history_db_summary_sql(char *buf, size_t len, const char *before, const char *after);
/* How many there are. */
int history_db_n_summary(void);

/* Before a scan that reads each page once (stats, list): a page cache of
 * 256 KiB instead of SQLite's 2 MB, which a scan of 100 000 swings fills
 * with fresh memory for nothing (a page fault costs about 11 us on the
 * benchmark machine: 11 ms of `stats`). Returns the handle's setting for
 * history_db_restore_cache after the scan. */
long history_db_scan_cache(history *h);
void history_db_restore_cache(history *h, long pages);

/* Load the metric_kind rows into h->kinds. Returns 0 or -1. */
int history_db_kinds(history *h, char *err, size_t errlen);

#endif
