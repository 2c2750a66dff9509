/* SPDX-License-Identifier: MIT */
/* swinglab: checked option values (see opts.h). */
#include <config.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "core/base/numparse.h"
#include "tui/opts.h"

int opts_usage_error(const char *cmd, const char *fmt, ...)
{
	va_list ap;
	fprintf(stderr, "swinglab %s: ", cmd);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	return 2;
}

static int parse_finite(const char *cmd, const char *opt, const char *val, double *v)
{
	if (!val || swl_parse_double_str(val, v) != 0) {
		opts_usage_error(cmd, "%s: '%s' is not a number", opt, val ? val : "");
		return -1;
	}
	if (!isfinite(*v)) {
		opts_usage_error(cmd, "%s: '%s' is not a finite number", opt, val);
		return -1;
	}
	return 0;
}

/* One checked double for both kinds of range: closed [lo, hi] or open
 * (lo, hi), the message naming the brackets the user must meet. */
static int ranged_double(const char *cmd, const char *opt, const char *val, double lo, double hi,
			 int open, double *out)
{
	double v;
	if (parse_finite(cmd, opt, val, &v) < 0)
		return -1;
	if (open ? !(v > lo && v < hi) : v < lo || v > hi) {
		opts_usage_error(cmd, open ? "%s: %s is out of range (%g, %g)" : "%s: %s is out of range [%g, %g]",
				 opt, val, lo, hi);
		return -1;
	}
	*out = v;
	return 0;
}

int opts_double(const char *cmd, const char *opt, const char *val,
		double lo, double hi, double *out)
{
	return ranged_double(cmd, opt, val, lo, hi, 0, out);
}

int opts_double_open(const char *cmd, const char *opt, const char *val,
		     double lo, double hi, double *out)
{
	return ranged_double(cmd, opt, val, lo, hi, 1, out);
}

int opts_long(const char *cmd, const char *opt, const char *val,
	      long lo, long hi, long *out)
{
	long v;
	if (!val || swl_parse_long(val, val + strlen(val), &v) != 0) {
		opts_usage_error(cmd, "%s: '%s' is not an integer", opt, val ? val : "");
		return -1;
	}
	if (v < lo || v > hi) {
		opts_usage_error(cmd, "%s: %s is out of range [%ld, %ld]", opt, val, lo, hi);
		return -1;
	}
	*out = v;
	return 0;
}

int opts_choice(const char *cmd, const char *opt, const char *val,
		const char *const *choices, int *out)
{
	for (int i = 0; choices[i]; i++) {
		if (val && strcmp(val, choices[i]) == 0) {
			*out = i;
			return 0;
		}
	}
	fprintf(stderr, "swinglab %s: %s: '%s' is not one of:", cmd, opt, val ? val : "");
	for (int i = 0; choices[i]; i++)
		fprintf(stderr, " %s", choices[i]);
	fputc('\n', stderr);
	return -1;
}

int opts_num_table(const char *cmd, const opts_num *table, size_t n,
		   const char *opt, const char *val)
{
	for (size_t k = 0; k < n; k++) {
		if (strcmp(opt, table[k].name) != 0)
			continue;
		int r = ranged_double(cmd, opt, val, table[k].lo, table[k].hi, table[k].open, table[k].dst);
		return r < 0 ? -1 : 1;
	}
	return 0;
}

int opts_subcommand_start(int argc, char **argv, void (*usage)(FILE *fp))
{
	if (argc < 2) {
		usage(stderr);
		return 2;
	}
	if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
		usage(stdout);
		return 0;
	}
	return -1;
}
