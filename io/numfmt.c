/* SPDX-License-Identifier: MIT */
/* swinglab io: the fixed-point number formatter (see numfmt.h). */
#include <config.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "io/numfmt.h"

static const double numfmt_p10[10] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

static size_t numfmt_copy(char *out, size_t room, const char *s, size_t n)
{
	if (n > room)
		n = room;
	memcpy(out, s, n);
	return n;
}

/* |v| * 10^dec rounded to an integer as printf rounds it; x is that
 * product in double arithmetic, below 2^52 so that floor(x) and x - floor(x)
 * are exact. Below 2^52 every n + 0.5 is a double and rounding is
 * monotonic, so x lies on the same side of each tie as the exact product,
 * or on the tie itself: only then (d == 0) does the product's error e
 * decide (x + e is the exact product: 10^dec <= 1e9 is exact, so fma
 * gives e exactly). */
static uint64_t numfmt_round(double a, double scale, double x)
{
	double fl = floor(x), d = (x - fl) - 0.5; /* 0 on the tie alone (x - fl is exact) */
	if (d != 0)
		return (uint64_t)fl + (d > 0);
	double e = fma(a, scale, -x);
	double s = d + e; /* its sign is exact: rounding keeps signs and zero */
	if (s > 0 || (s == 0 && ((uint64_t)fl & 1u)))
		return (uint64_t)fl + 1;
	return (uint64_t)fl;
}

size_t numfmt_fixed(char *out, size_t room, double v, int dec, unsigned flags)
{
	if (!isfinite(v))
		return numfmt_copy(out, room, "nan", 3);
	if (dec < 0)
		dec = 0;
	if (dec > 9)
		dec = 9;
	double a = fabs(v), x = a * numfmt_p10[dec];
	char tmp[512];
	if (!(x < 4503599627370496.0)) { /* 2^52: printf decides */
		int n = snprintf(tmp, sizeof tmp, "%.*f", dec, v);
		return numfmt_copy(out, room, tmp, n > 0 ? (size_t)n : 0);
	}
	uint64_t r = numfmt_round(a, numfmt_p10[dec], x);
	/* digits from the last decimal backwards */
	int n = 0;
	int neg = signbit(v) && !(r == 0 && (flags & NUMFMT_NO_NEG_ZERO));
	for (int k = 0; k < dec; k++) {
		tmp[n++] = (char)('0' + r % 10);
		r /= 10;
	}
	if (dec > 0)
		tmp[n++] = '.';
	do {
		tmp[n++] = (char)('0' + r % 10);
		r /= 10;
	} while (r);
	if (neg)
		tmp[n++] = '-';
	size_t w = (size_t)n < room ? (size_t)n : room;
	for (size_t i = 0; i < w; i++)
		out[i] = tmp[n - 1 - (int)i];
	return w;
}

size_t numfmt_uint(char *out, unsigned long long v)
{
	char tmp[24];
	size_t n = 0;
	do {
		tmp[n++] = (char)('0' + v % 10);
		v /= 10;
	} while (v);
	for (size_t i = 0; i < n; i++)
		out[i] = tmp[n - 1 - i];
	return n;
}
