/* SPDX-License-Identifier: MIT */
/* swinglab core: the synthesizer's body: segment poses of the golfer (canonical
 * right-handed frame), where each node sits on its segment, the node's
 * true pose, rate, specific force and field (mirror applied). */
#include <config.h>

#include <math.h>

#include "core/base/error.h"
#include "core/synth/synth_internal.h"

/* Two-link leg: hip H, ankle A, knee pointing along hint f. Returns the
 * thigh and shank orientations (bone = local +Z up, local +Y the knee's
 * forward direction) and the knee. */
static void leg_ik(swl_vec3 H, swl_vec3 A, swl_vec3 f, swl_quat *qt, swl_quat *qs, swl_vec3 *K)
{
	swl_vec3 d = swl_vec3_sub(H, A);
	double D = swl_vec3_norm(d);
	swl_vec3 e = swl_vec3_scale(d, 1.0 / D);
	double a = (SHANK_LEN * SHANK_LEN - THIGH_LEN * THIGH_LEN + D * D) / (2 * D);
	double h2 = SHANK_LEN * SHANK_LEN - a * a;
	double h = h2 > 0 ? sqrt(h2) : 0.0;
	swl_vec3 m = swl_vec3_normalize(swl_vec3_sub(f, swl_vec3_scale(e, swl_vec3_dot(f, e))));
	*K = swl_vec3_add(A, swl_vec3_add(swl_vec3_scale(e, a), swl_vec3_scale(m, h)));
	swl_vec3 zt = swl_vec3_normalize(swl_vec3_sub(H, *K));
	swl_vec3 zs = swl_vec3_normalize(swl_vec3_sub(*K, A));
	swl_vec3 yt = swl_vec3_normalize(swl_vec3_sub(f, swl_vec3_scale(zt, swl_vec3_dot(f, zt))));
	swl_vec3 ys = swl_vec3_normalize(swl_vec3_sub(f, swl_vec3_scale(zs, swl_vec3_dot(f, zs))));
	*qt = quat_from_cols(swl_vec3_cross(yt, zt), yt, zt);
	*qs = quat_from_cols(swl_vec3_cross(ys, zs), ys, zs);
}

/* ---- golf pose (canonical right-handed frame) ---------------------------- */

static double dv(const swl_synth *s, int d, double t) { return synth_dof_eval(&s->d[d], t, NULL); }

static swl_quat arm_quat(const swl_synth *s, double theta_deg, double roll_deg)
{
	return swl_quat_mul(swl_quat_from_axis_angle(s->plane_n, theta_deg * DEG),
			    swl_quat_mul(swl_quat_from_axis_angle(s->plane_u, roll_deg * DEG), s->arm0));
}

static swl_quat pelvis_quat(const swl_synth *s, double t)
{
	return swl_quat_mul(qaxis(1, 0, 0, -s->pelvis_tilt * DEG), qaxis(0, 0, 1, -dv(s, D_PELVIS, t) * DEG));
}

static swl_vec3 pelvis_pos(const swl_synth *s, double t)
{
	return swl_vec3_make(dv(s, D_SWAY, t), dv(s, D_WALK_Y, t), PELVIS_HEIGHT - dv(s, D_DROP, t));
}

static void golf_pose(const swl_synth *s, int seg, double t, swl_quat *q, swl_vec3 *o)
{
	swl_vec3 P = pelvis_pos(s, t);
	swl_quat qp = pelvis_quat(s, t);
	if (seg == SEG_PELVIS) {
		*q = qp;
		*o = P;
		return;
	}
	if (seg >= SEG_THIGH_T) {
		int trail = seg <= SEG_FOOT_T;
		double side = trail ? 1.0 : -1.0;
		swl_vec3 H = swl_vec3_add(P, swl_quat_rotate(qp, swl_vec3_make(side * HIP_X, 0, -HIP_DOWN)));
		/* The feet stay planted, except when the golfer steps. */
		double fy = dv(s, trail ? D_TRAIL_Y : D_LEAD_Y, t), fz = dv(s, trail ? D_TRAIL_LIFT : D_LEAD_LIFT, t);
		swl_vec3 A0 = {side * ANKLE_X, fy, ANKLE_Z + fz};
		swl_vec3 toe = {side * ANKLE_X, TOE_Y + fy, fz};
		swl_quat qf = SWL_QUAT_IDENTITY;
		if (trail)
			qf = qaxis(1, 0, 0, -dv(s, D_HEEL, t) * DEG);
		swl_vec3 A = swl_vec3_add(toe, swl_quat_rotate(qf, swl_vec3_sub(A0, toe)));
		if (seg == SEG_FOOT_T || seg == SEG_FOOT_L) {
			*q = qf;
			*o = A;
			return;
		}
		double yaw = dv(s, trail ? D_THIGH_T : D_THIGH_L, t);
		/* Knees point slightly out and forward; the thigh turn turns them. */
		swl_vec3 f = swl_quat_rotate(qaxis(0, 0, 1, -(yaw - side * 8.0) * DEG), swl_vec3_make(0, 1, 0));
		swl_quat qt, qs;
		swl_vec3 K;
		leg_ik(H, A, f, &qt, &qs, &K);
		if (seg == SEG_THIGH_T || seg == SEG_THIGH_L) {
			*q = qt;
			*o = H;
		} else {
			*q = qs;
			*o = K;
		}
		return;
	}
	swl_vec3 L = swl_vec3_add(P, swl_quat_rotate(qp, swl_vec3_make(0, 0, LUMBAR_UP)));
	swl_quat qt = swl_quat_mul(qaxis(1, 0, 0, -dv(s, D_TILT, t) * DEG), qaxis(0, 0, 1, -dv(s, D_THORAX, t) * DEG));
	if (seg == SEG_THORAX) {
		*q = qt;
		*o = L;
		return;
	}
	swl_vec3 S = swl_vec3_add(L, swl_quat_rotate(qt, swl_vec3_make(-SHOULDER_X, 0, SHOULDER_UP)));
	double th = dv(s, D_ARM, t), roll = dv(s, D_ROLL, t);
	swl_quat qa = arm_quat(s, th, roll);
	swl_vec3 along = swl_quat_rotate(qa, swl_vec3_make(0, 0, -1));
	switch (seg) {
	case SEG_UPPER_ARM:
		*q = arm_quat(s, th, 0.9 * roll);
		*o = S;
		break;
	case SEG_FOREARM:
		*q = qa;
		*o = swl_vec3_add(S, swl_vec3_scale(along, ELBOW_AT));
		break;
	default: /* club, held by the lead hand at the grip */
		*q = arm_quat(s, th + dv(s, D_HINGE, t), roll);
		*o = swl_vec3_add(S, swl_vec3_scale(along, ARM_LEN));
		break;
	}
}

void synth_seg_pose(const swl_synth *s, int seg, double t, swl_quat *q, swl_vec3 *o)
{
	if (s->walk)
		synth_walk_pose(s, seg, t, q, o);
	else
		golf_pose(s, seg, t, q, o);
}

/* Node pose in the world frame (mirror applied). */
void synth_node_pose(const swl_synth *s, const node_state *n, double t, swl_quat *q, swl_vec3 *p)
{
	swl_quat qs;
	swl_vec3 o;
	synth_seg_pose(s, n->seg, t, &qs, &o);
	swl_vec3 pp = swl_vec3_add(o, swl_quat_rotate(qs, n->offset));
	swl_quat qq = swl_quat_mul(qs, n->mount);
	if (s->mirror < 0) {
		pp.x = -pp.x;
		qq = (swl_quat){qq.w, qq.x, -qq.y, -qq.z};
	}
	if (qq.w < 0)
		qq = (swl_quat){-qq.w, -qq.x, -qq.y, -qq.z};
	*q = qq;
	*p = pp;
}

swl_vec3 synth_node_rate(const swl_synth *s, const node_state *n, double t)
{
	swl_quat q0, q1;
	swl_vec3 p;
	synth_node_pose(s, n, t - H_RATE, &q0, &p);
	synth_node_pose(s, n, t + H_RATE, &q1, &p);
	return swl_vec3_scale(swl_quat_to_rotvec(swl_quat_mul(swl_quat_conj(q0), q1)), 0.5 / H_RATE);
}

/* Where the disturbing dipole is at t: set down at dipole_pos from
 * mag_dist_in_s to mag_dist_out_s, before and after on the target line
 * through it, walking pace away (a steel basket carried in and away). */
static swl_vec3 dipole_at(const swl_synth *s, double t)
{
	double away = 0;
	if (s->p.mag_dist_in_s > 0 && t < s->p.mag_dist_in_s)
		away = s->p.mag_dist_in_s - t;
	else if (s->p.mag_dist_out_s > 0 && t > s->p.mag_dist_out_s)
		away = t - s->p.mag_dist_out_s;
	return swl_vec3_add(s->dipole_pos, swl_vec3_make(-s->mirror * SWL_SYNTH_DIPOLE_SPEED * away, 0, 0));
}

swl_vec3 swl_synth_field(const swl_synth *s, swl_vec3 pos, double t)
{
	swl_vec3 b = s->field;
	if (s->p.mag_disturbance) {
		swl_vec3 r = swl_vec3_sub(pos, dipole_at(s, t));
		double d = swl_vec3_norm(r);
		if (d < 0.05)
			d = 0.05;
		swl_vec3 u = swl_vec3_scale(r, 1.0 / d);
		/* mu0 / (4 pi) = 1e-7 T m / A; in uT: 0.1 / r^3. */
		double k = 0.1 / (d * d * d);
		swl_vec3 db = swl_vec3_sub(swl_vec3_scale(u, 3 * swl_vec3_dot(s->dipole_m, u)), s->dipole_m);
		b = swl_vec3_add(b, swl_vec3_scale(db, k));
	}
	return b;
}

void synth_node_truth(const swl_synth *s, const node_state *n, double t, swl_quat *q, swl_vec3 *pos,
		       swl_vec3 *rate, swl_vec3 *force, swl_vec3 *field)
{
	swl_quat qq;
	swl_vec3 p;
	synth_node_pose(s, n, t, &qq, &p);
	if (q)
		*q = qq;
	if (pos)
		*pos = p;
	if (rate)
		*rate = synth_node_rate(s, n, t);
	if (force) {
		swl_quat qa, qb;
		swl_vec3 pa, pb;
		synth_node_pose(s, n, t - H_ACC, &qa, &pa);
		synth_node_pose(s, n, t + H_ACC, &qb, &pb);
		swl_vec3 acc = swl_vec3_scale(swl_vec3_add(swl_vec3_sub(pa, swl_vec3_scale(p, 2.0)), pb),
					      1.0 / (H_ACC * H_ACC));
		acc.z += SWL_GRAVITY;
		*force = swl_quat_rotate_inv(qq, acc);
	}
	if (field)
		*field = swl_quat_rotate_inv(qq, swl_synth_field(s, p, t));
}

int swl_synth_truth(const swl_synth *s, int i, double t, swl_quat *q, swl_vec3 *pos,
		    swl_vec3 *rate, swl_vec3 *force, swl_vec3 *field)
{
	if (!s || i < 0 || i >= s->p.n_nodes)
		return SWL_ERR_ARG;
	synth_node_truth(s, &s->node[i], t, q, pos, rate, force, field);
	return 0;
}


/* ---- nodes: segment and mount --------------------------------------------- */

int synth_node_place(swl_synth *s, int i, int place)
{
	node_state *n = &s->node[i];
	n->place = place;
	n->shock_scale = 0;
	/* Arm-frame mount: sensor z along the limb (distal), x = local x. */
	swl_quat limb = quat_from_cols(swl_vec3_make(1, 0, 0), swl_vec3_make(0, -1, 0), swl_vec3_make(0, 0, -1));
	/* Leg mount: z up the bone, y lateral (+X), x = y cross z. */
	swl_quat leg = quat_from_cols(swl_vec3_make(0, -1, 0), swl_vec3_make(1, 0, 0), swl_vec3_make(0, 0, 1));
	switch (place) {
	case SWL_PLACE_PELVIS:
		n->seg = SEG_PELVIS;
		n->mount = quat_from_cols(swl_vec3_make(0, 0, 1), swl_vec3_make(-1, 0, 0), swl_vec3_make(0, -1, 0));
		n->offset = swl_vec3_make(0, -0.12, 0.02);
		break;
	case SWL_PLACE_THORAX:
		n->seg = SEG_THORAX;
		n->mount = quat_from_cols(swl_vec3_make(0, 0, 1), swl_vec3_make(1, 0, 0), swl_vec3_make(0, 1, 0));
		n->offset = swl_vec3_make(0, 0.11, 0.28);
		break;
	case SWL_PLACE_LEAD_UPPER_ARM:
		n->seg = SEG_UPPER_ARM;
		n->mount = limb;
		n->offset = swl_vec3_make(0.04, 0, -0.15);
		n->shock_scale = 0.25;
		break;
	case SWL_PLACE_LEAD_FOREARM:
		n->seg = SEG_FOREARM;
		n->mount = limb;
		n->offset = swl_vec3_make(0.03, 0, -0.12);
		n->shock_scale = 0.6;
		break;
	case SWL_PLACE_LEAD_WRIST:
		n->seg = SEG_FOREARM;
		n->mount = limb;
		n->offset = swl_vec3_make(0.03, 0, -0.25);
		n->shock_scale = 0.7;
		break;
	case SWL_PLACE_LEAD_THUMB:
		n->seg = SEG_CLUB;
		/* Along the thumb: tilted 30 deg from the shaft. */
		n->mount = swl_quat_mul(limb, qaxis(0, 1, 0, 30 * DEG));
		n->offset = swl_vec3_make(0.03, 0.02, -0.06);
		n->shock_scale = 1.0;
		break;
	case SWL_PLACE_LEAD_HAND:
		n->seg = SEG_CLUB;
		n->mount = limb;
		n->offset = swl_vec3_make(0.04, 0, -0.03);
		n->shock_scale = 1.0;
		break;
	case SWL_PLACE_CLUB:
		n->seg = SEG_CLUB;
		n->mount = limb;
		n->offset = swl_vec3_make(0.01, 0, -0.30);
		n->shock_scale = 2.5;
		break;
	case SWL_PLACE_TRAIL_THIGH: case SWL_PLACE_LEAD_THIGH:
		n->seg = place == SWL_PLACE_TRAIL_THIGH ? SEG_THIGH_T : SEG_THIGH_L;
		n->mount = leg;
		n->offset = swl_vec3_make(place == SWL_PLACE_TRAIL_THIGH ? 0.07 : -0.07, 0, -0.2);
		break;
	case SWL_PLACE_TRAIL_SHANK: case SWL_PLACE_LEAD_SHANK:
		n->seg = place == SWL_PLACE_TRAIL_SHANK ? SEG_SHANK_T : SEG_SHANK_L;
		n->mount = leg;
		n->offset = swl_vec3_make(place == SWL_PLACE_TRAIL_SHANK ? 0.05 : -0.05, 0, -0.15);
		break;
	case SWL_PLACE_TRAIL_FOOT: case SWL_PLACE_LEAD_FOOT:
		n->seg = place == SWL_PLACE_TRAIL_FOOT ? SEG_FOOT_T : SEG_FOOT_L;
		/* On the instep: z forward along the foot, y lateral, x up. */
		n->mount = quat_from_cols(swl_vec3_make(0, 0, 1), swl_vec3_make(1, 0, 0), swl_vec3_make(0, 1, 0));
		n->offset = swl_vec3_make(0, 0.06, 0.03);
		break;
	default:
		swl_log(SWL_LOG_ERROR, "synth: no model for placement '%s'", swl_placement_name(place));
		return SWL_ERR_ARG;
	}
	if (s->walk && !(n->seg == SEG_PELVIS || n->seg == SEG_THORAX || n->seg >= SEG_THIGH_T)) {
		swl_log(SWL_LOG_ERROR, "synth: the walking model has no '%s' (legs, pelvis, thorax only)",
			swl_placement_name(place));
		return SWL_ERR_ARG;
	}
	return 0;
}
