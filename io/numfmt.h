/* SPDX-License-Identifier: MIT */
/*
 * swinglab io: the one fixed-point number formatter of the program's text
 * outputs (recordings and truth files, fuse's CSV, the commands' JSON).
 *
 * Rounding: the bytes are those of printf("%.*f", dec, v) in the C locale,
 * that is the exact binary value of v rounded to dec decimals, to nearest,
 * an exact tie to the even last digit (0.125 with 2 decimals: "0.12",
 * 0.375: "0.38"). Printing v * 10^dec rounded in double arithmetic, as
 * fast formatters do, differs from that on the products that land exactly
 * on a tie; this one then computes the product's rounding error (fma) and
 * decides exactly. Only values of 2^52 / 10^dec and
 * above go through snprintf (the program keeps LC_NUMERIC "C", STYLE.md).
 *
 * Ownership: the caller's buffer; nothing allocated. Never blocks;
 * thread-safe (no state).
 */
#ifndef NUMFMT_H
#define NUMFMT_H

#include <stddef.h>

/* Bytes that always suffice for a value below 10^15 with at most 9
 * decimals (sign, 15 digits, point, 9 decimals). */
#define NUMFMT_SHORT 32

enum numfmt_flags {
	/* A value that rounds to zero prints without a sign ("0.00", not
	 * printf's "-0.00" for -0.001): fuse's CSV and JSON want it. */
	NUMFMT_NO_NEG_ZERO = 1u << 0,
};

/* Write v with exactly dec decimals (0..9) to out, at most room bytes, no
 * terminating NUL; a value that is not finite writes "nan". Returns the
 * bytes written: the whole number whenever room >= NUMFMT_SHORT and
 * |v| < 1e15, else up to room of its bytes (a longer one is cut). */
size_t numfmt_fixed(char *out, size_t room, double v, int dec, unsigned flags);

/* Write the decimal digits of v to out (room for 20 bytes needed).
 * Returns the bytes written. */
size_t numfmt_uint(char *out, unsigned long long v);

#endif
