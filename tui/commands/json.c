/* SPDX-License-Identifier: MIT */
/* swinglab: streaming JSON writer (see json.h). */
#include <config.h>

#include <math.h>
#include <string.h>

#include "io/numfmt.h"
#include "tui/commands/json.h"

void json_init(json_out *j, FILE *fp, int pretty)
{
	memset(j, 0, sizeof *j);
	j->fp = fp;
	j->pretty = pretty;
}

static void write_string(FILE *fp, const char *s)
{
	fputc('"', fp);
	for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
		switch (*p) {
		case '"': fputs("\\\"", fp); break;
		case '\\': fputs("\\\\", fp); break;
		case '\n': fputs("\\n", fp); break;
		case '\r': fputs("\\r", fp); break;
		case '\t': fputs("\\t", fp); break;
		default:
			if (*p < 0x20)
				fprintf(fp, "\\u%04x", *p);
			else
				fputc(*p, fp);
		}
	}
	fputc('"', fp);
}

static void begin_value(json_out *j, const char *key)
{
	if (j->count[j->depth]++ > 0)
		fputc(',', j->fp);
	if (j->pretty && j->depth > 0) {
		fputc('\n', j->fp);
		for (int i = 0; i < j->depth; i++)
			fputs("  ", j->fp);
	} else if (j->count[j->depth] > 1) {
		fputc(' ', j->fp);
	}
	if (key) {
		write_string(j->fp, key);
		fputs(": ", j->fp);
	}
}

static void open_(json_out *j, const char *key, char c)
{
	begin_value(j, key);
	fputc(c, j->fp);
	if (j->depth + 1 < JSON_MAX_DEPTH)
		j->depth++;
	j->count[j->depth] = 0;
}

static void close_(json_out *j, char c)
{
	int had = j->count[j->depth] > 0;
	if (j->depth > 0)
		j->depth--;
	if (j->pretty && had) {
		fputc('\n', j->fp);
		for (int i = 0; i < j->depth; i++)
			fputs("  ", j->fp);
	}
	fputc(c, j->fp);
}

void json_obj_begin(json_out *j, const char *key) { open_(j, key, '{'); }
void json_obj_end(json_out *j) { close_(j, '}'); }
void json_arr_begin(json_out *j, const char *key) { open_(j, key, '['); }
void json_arr_end(json_out *j) { close_(j, ']'); }

void json_num(json_out *j, const char *key, double v)
{
	begin_value(j, key);
	if (!isfinite(v))
		fputs("null", j->fp);
	else
		fprintf(j->fp, "%.10g", v);
}

void json_fixed(json_out *j, const char *key, double v, int decimals)
{
	begin_value(j, key);
	if (!isfinite(v)) {
		fputs("null", j->fp);
		return;
	}
	/* printf's rounding (io/numfmt.h), no sign on a zero */
	char buf[64];
	buf[numfmt_fixed(buf, sizeof buf - 1, v, decimals, NUMFMT_NO_NEG_ZERO)] = '\0';
	/* Trim trailing zeros (and a bare point) so 3.10 prints as 3.1. */
	char *dot = strchr(buf, '.');
	if (dot) {
		char *e = buf + strlen(buf) - 1;
		while (e > dot && *e == '0')
			*e-- = '\0';
		if (e == dot)
			*e = '\0';
	}
	fputs(buf, j->fp);
}

void json_int(json_out *j, const char *key, long v)
{
	begin_value(j, key);
	fprintf(j->fp, "%ld", v);
}

void json_str(json_out *j, const char *key, const char *s)
{
	begin_value(j, key);
	if (s)
		write_string(j->fp, s);
	else
		fputs("null", j->fp);
}

void json_bool(json_out *j, const char *key, int b)
{
	begin_value(j, key);
	fputs(b ? "true" : "false", j->fp);
}

void json_null(json_out *j, const char *key)
{
	begin_value(j, key);
	fputs("null", j->fp);
}

void json_finish(json_out *j)
{
	fputc('\n', j->fp);
	fflush(j->fp);
}
