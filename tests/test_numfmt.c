/* SPDX-License-Identifier: MIT */
/* Unit tests of io/numfmt: the one fixed-point formatter prints the bytes
 * of printf("%.*f") for every decimal count, on random values of every
 * magnitude the outputs see, on exact binary ties (to even) and on the
 * doubles next to them; the sign of a zero per flag; nan; a short room;
 * unsigned digits. */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/base/rng.h"
#include "io/numfmt.h"
#include "tests/testutil.h"

/* numfmt_fixed(v, dec) must equal printf's bytes. */
static void same_as_printf(double v, int dec)
{
	char want[512], got[512];
	snprintf(want, sizeof want, "%.*f", dec, v);
	size_t n = numfmt_fixed(got, sizeof got, v, dec, 0);
	got[n] = '\0';
	ck_assert_msg(strcmp(want, got) == 0, "%.17g with %d decimals: printf %s, numfmt %s", v, dec, want, got);
}

START_TEST(random_values)
{
	swl_rng r;
	swl_rng_seed(&r, 20261222u);
	for (int i = 0; i < 200000; i++) {
		/* magnitudes 1e-9 .. 1e12, both signs */
		double mag = pow(10.0, -9.0 + 21.0 * swl_rng_uniform(&r));
		double v = (swl_rng_uniform(&r) < 0.5 ? -1.0 : 1.0) * mag * swl_rng_uniform(&r);
		same_as_printf(v, i % 10);
	}
}
END_TEST

START_TEST(ties_to_even)
{
	/* k / 2^m: exact binary values, many of them exact decimal ties */
	for (int m = 1; m <= 12; m++)
		for (int k = -3000; k <= 3000; k++) {
			double v = ldexp((double)k, -m);
			for (int dec = 0; dec <= 9; dec++) {
				same_as_printf(v, dec);
				same_as_printf(nextafter(v, INFINITY), dec);
				same_as_printf(nextafter(v, -INFINITY), dec);
			}
		}
	char b[32];
	size_t n = numfmt_fixed(b, sizeof b, 0.125, 2, 0);
	ck_assert(n == 4 && memcmp(b, "0.12", 4) == 0);
	n = numfmt_fixed(b, sizeof b, 2.5, 0, 0);
	ck_assert(n == 1 && b[0] == '2');
	/* near ties where the double product's error is large (x between
	 * 2^40 and 2^52: up to half a unit of x's last place) */
	swl_rng r;
	swl_rng_seed(&r, 7u);
	for (int k = 0; k < 100000; k++) {
		int dec = 1 + k % 9;
		double m = ldexp(1.0, 40) + floor(swl_rng_uniform(&r) * (ldexp(1.0, 52) - ldexp(1.0, 41)));
		double v = (m + 0.5) / pow(10.0, dec);
		same_as_printf(v, dec);
		same_as_printf(nextafter(v, 0.0), dec);
		same_as_printf(nextafter(v, INFINITY), dec);
	}
	/* decimal-looking ties that are not exact in binary */
	for (int k = 0; k < 100000; k++) {
		double v = (k + 0.5) / 1000.0;
		same_as_printf(v, 3);
		same_as_printf(-v, 3);
	}
}
END_TEST

START_TEST(large_and_special)
{
	double big[] = {4.5e9, 9e9, 1.5e15, 1e20, -3.25e17, 1e300};
	for (size_t i = 0; i < sizeof big / sizeof big[0]; i++)
		for (int dec = 0; dec <= 9; dec++) {
			char want[512], got[512];
			snprintf(want, sizeof want, "%.*f", dec, big[i]);
			size_t n = numfmt_fixed(got, sizeof got, big[i], dec, 0);
			got[n] = '\0';
			ck_assert_str_eq(got, want);
		}
	char b[8];
	ck_assert_uint_eq(numfmt_fixed(b, sizeof b, NAN, 3, 0), 3);
	ck_assert(memcmp(b, "nan", 3) == 0);
	ck_assert_uint_eq(numfmt_fixed(b, sizeof b, -INFINITY, 3, 0), 3);
	/* a room too short cuts the number, never writes past it */
	memset(b, 'x', sizeof b);
	ck_assert_uint_eq(numfmt_fixed(b, 4, 123.456, 3, 0), 4);
	ck_assert(memcmp(b, "123.x", 5) == 0);
}
END_TEST

START_TEST(negative_zero)
{
	char b[32];
	size_t n = numfmt_fixed(b, sizeof b, -0.0004, 3, 0);
	ck_assert(n == 6 && memcmp(b, "-0.000", 6) == 0); /* printf's */
	n = numfmt_fixed(b, sizeof b, -0.0004, 3, NUMFMT_NO_NEG_ZERO);
	ck_assert(n == 5 && memcmp(b, "0.000", 5) == 0);
	n = numfmt_fixed(b, sizeof b, -0.0, 2, NUMFMT_NO_NEG_ZERO);
	ck_assert(n == 4 && memcmp(b, "0.00", 4) == 0);
	n = numfmt_fixed(b, sizeof b, -0.0006, 3, NUMFMT_NO_NEG_ZERO);
	ck_assert(n == 6 && memcmp(b, "-0.001", 6) == 0);
}
END_TEST

START_TEST(unsigned_digits)
{
	unsigned long long v[] = {0, 7, 10, 255, 1234567890ull, 18446744073709551615ull};
	for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
		char want[32], got[32];
		snprintf(want, sizeof want, "%llu", v[i]);
		got[numfmt_uint(got, v[i])] = '\0';
		ck_assert_str_eq(got, want);
	}
}
END_TEST

Suite *numfmt_suite(void);
Suite *numfmt_suite(void)
{
	Suite *s = suite_create("numfmt");
	TCase *tc = tcase_create("numfmt");
	tcase_set_timeout(tc, 60);
	tcase_add_test(tc, random_values);
	tcase_add_test(tc, ties_to_even);
	tcase_add_test(tc, large_and_special);
	tcase_add_test(tc, negative_zero);
	tcase_add_test(tc, unsigned_digits);
	suite_add_tcase(s, tc);
	return s;
}

SWL_TEST_MAIN(numfmt_suite)
