/* Unit tests of core/magcal: the hard-iron sphere fit on readings
 * generated here (random orientations, seeded noise, 0.15 uT counts). */
#include <config.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"
#include "core/magcal.h"
#include "core/quat.h"
#include "core/rng.h"
#include "tests/testutil.h"

#define DEG (M_PI / 180.0)
enum { N = 2000 };

/* The earth's field of the synthesizer (49 uT, dip 60 deg) read by a
 * node in orientation q, with offset b, noise sd and 0.15 uT counts. */
static void reading(swl_quat q, const double b[3], double sd, swl_rng *r, double out[3])
{
	swl_vec3 h = swl_vec3_make(0.0, 49.0 * cos(60 * DEG), -49.0 * sin(60 * DEG));
	swl_vec3 m = swl_quat_rotate_inv(q, h);
	double v[3] = {m.x, m.y, m.z};
	for (int a = 0; a < 3; a++)
		out[a] = 0.15 * nearbyint((v[a] + b[a] + sd * swl_rng_normal(r)) / 0.15);
}

static swl_quat random_quat(swl_rng *r)
{
	swl_quat q = {swl_rng_normal(r), swl_rng_normal(r), swl_rng_normal(r), swl_rng_normal(r)};
	return swl_quat_normalize(q);
}

START_TEST(known_offset_from_random_orientations)
{
	static double m[N][3];
	const double b[3] = {12.5, -30.0, 4.25};
	swl_rng r;
	swl_rng_seed(&r, 5);
	for (int i = 0; i < N; i++)
		reading(random_quat(&r), b, 0.3, &r, m[i]);
	swl_magcal c;
	ck_assert_int_eq(swl_magcal_fit((const double(*)[3])m, N, &c), 0);
	for (int a = 0; a < 3; a++)
		ck_assert_double_eq_tol(c.offset[a], b[a], 0.05);
	ck_assert_double_eq_tol(c.radius, 49.0, 0.05);
	ck_assert_double_lt(c.rms, 0.6);
	ck_assert_double_gt(c.rms, 0.2); /* the noise is there */
	ck_assert_double_gt(c.coverage, 0.8);
	ck_assert_uint_eq(c.n, N);
}
END_TEST

/* Turned about one axis only, the readings lie on a circle: the offset
 * along that axis is unknown, and the fit says so. */
START_TEST(one_axis_rotation_refused)
{
	static double m[N][3];
	const double b[3] = {1.0, 2.0, 3.0};
	swl_rng r;
	swl_rng_seed(&r, 6);
	swl_quat tilt = swl_quat_from_axis_angle(swl_vec3_make(1, 0, 0), 25 * DEG);
	for (int i = 0; i < N; i++) {
		swl_quat q = swl_quat_mul(swl_quat_from_axis_angle(swl_vec3_make(0, 0, 1), 2 * M_PI * i / N), tilt);
		reading(q, b, 0.3, &r, m[i]);
	}
	swl_magcal c;
	ck_assert_int_eq(swl_magcal_fit((const double(*)[3])m, N, &c), SWL_ERR_DATA);
	ck_assert_double_lt(c.coverage, SWL_MAGCAL_MIN_COVERAGE);
}
END_TEST

/* Non-finite readings are skipped; fewer than 20 finite ones are too few. */
START_TEST(non_finite_skipped_and_too_few)
{
	static double m[200][3];
	const double b[3] = {-3.0, 0.5, 7.0};
	swl_rng r;
	swl_rng_seed(&r, 7);
	for (int i = 0; i < 200; i++) {
		reading(random_quat(&r), b, 0.1, &r, m[i]);
		if (i % 3 == 1)
			m[i][i % 2] = NAN;
	}
	swl_magcal c;
	ck_assert_int_eq(swl_magcal_fit((const double(*)[3])m, 200, &c), 0);
	ck_assert_uint_eq(c.n, 200 - 67);
	for (int a = 0; a < 3; a++)
		ck_assert_double_eq_tol(c.offset[a], b[a], 0.1);
	ck_assert_int_eq(swl_magcal_fit((const double(*)[3])m, 28, &c), SWL_ERR_ARG);
	ck_assert_uint_eq(c.n, 19);
}
END_TEST

static Suite *magcal_suite(void)
{
	Suite *s = suite_create("magcal");
	TCase *tc = tcase_create("fit");
	tcase_add_test(tc, known_offset_from_random_orientations);
	tcase_add_test(tc, one_axis_rotation_refused);
	tcase_add_test(tc, non_finite_skipped_and_too_few);
	suite_add_tcase(s, tc);
	return s;
}

SWL_TEST_MAIN(magcal_suite)
