/* SPDX-License-Identifier: MIT */
/* swinglab tui/commands: counter lines of record and node-sim (see
 * counters_out.h). */
#include <config.h>

#include "tui/commands/counters_out.h"

void counters_out_print(FILE *f, const counters_out_row *rows, size_t n)
{
	for (size_t i = 0; i < n; i++)
		fprintf(f, " %s=%llu", rows[i].key, (unsigned long long)rows[i].value);
}
