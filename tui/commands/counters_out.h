/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui/commands: the "key=value" counter lines that record and
 * node-sim print on stderr at the end, from one table of names and
 * values, so that every command spells its counters the same way and a
 * test reads them with one pattern.
 *
 * Ownership: nothing is kept; the table is the caller's. Writes to the
 * stream given; never blocks beyond it.
 */
#ifndef SWL_TUI_COUNTERS_OUT_H
#define SWL_TUI_COUNTERS_OUT_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct counters_out_row {
	const char *key;
	uint64_t value;
} counters_out_row;

#define COUNTERS_OUT_COUNT(rows) (sizeof(rows) / sizeof((rows)[0]))

/* Write " key=value" for each of rows[0..n-1] to f. */
void counters_out_print(FILE *f, const counters_out_row *rows, size_t n);

#endif
