/* SPDX-License-Identifier: MIT */
/*
 * swinglab tui: the live view's state (shared by screen_live.c, which
 * reads the port, fuses, records and draws, and live_swing.c), and its
 * swing analysis: the joints and the hinge the nodes allow, the node
 * that drives the detector, and what the detector's events do (the
 * joints' and the hinge's zero at address, the card of a swing, the
 * bell, the events in the session file).
 *
 * Memory is the view's, fixed at enter(); nothing here allocates except
 * the detector (swl_phase_new) once a driver is known. Never blocks.
 */
#ifndef SWL_TUI_LIVE_SWING_H
#define SWL_TUI_LIVE_SWING_H

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>

#include "core/sensor/fusion.h"
#include "core/sensor/joints.h"
#include "core/swing/metrics.h"
#include "core/swing/phase.h"
#include "io/history.h"
#include "io/live.h"
#include "io/nodesim.h"
#include "io/recording.h"
#include "tui/app.h"

#define LIVE_NODES SWL_MAX_NODES /* every node a session holds */
#define LIVE_HIST 16384      /* samples of history per node */
#define LIVE_PANELS 4
#define LIVE_RATE_PROBE 64   /* samples to estimate an unknown rate */
#define RAD2DEG (180.0 / M_PI)
/* The facing of the golfer at address for the joint calibration: ENU yaw
 * 90 deg (north), the convention of the bundled recordings (core/sensor/joints.h
 * states the assumption). */
#define LIVE_FACING_RAD (M_PI / 2)

struct live_joint {
	int kind;              /* enum swl_joint_kind */
	int prox, dist;        /* node indices */
	swl_joint j;
	/* What each node's filter knew of its magnetometer offset at the
	 * calibration: the offset learnt since then corrects the address
	 * headings (swl_joint_shift_address). */
	swl_fusion_mark mark_prox, mark_dist;
};

struct live_node {
	int used;
	uint8_t id;
	swl_fusion *fu;
	double rate;           /* Hz, from the session or estimated */
	long count;            /* samples seen */
	int64_t us_first;      /* node clock of the first sample, us */
	double probe_t[LIVE_RATE_PROBE]; /* node clock of the first samples, s from us_first */
	size_t n;              /* history length */
	double *t, *speed;     /* s (session time), |w| rad/s */
	swl_quat *q;
	swl_vec3 *gyro, *acc;
	uint32_t *flags;
	uint8_t *phase;        /* detector state after each sample (driver only) */
	double *hinge;         /* wrist hinge after each sample, rad (hand node only) */
	long saturated;
	int declared;          /* its INFO went into the session file */
};

struct live_view {
	live *src;
	int fd;                /* registered with the loop, -1 none */
	/* the demo's node */
	recording *demo_rec;
	nodesim *ns;
	pthread_t ns_thread;
	int ns_running;
	atomic_int ns_stop;
	double known_rate;     /* rate of the demo recording, 0 unknown */
	double time_scale;     /* session time per host second (demo speed), 0 = 1 */
	/* nodes and analysis */
	struct live_node node[LIVE_NODES];
	int n_nodes;
	int plot_first;        /* node[] index of the first node plotted (Tab) */
	int driver;            /* index into node[] of the detector's node, -1 */
	struct live_joint joint[SWL_JOINT_KIND_COUNT];
	int n_joints;
	int joints_nodes;      /* n_nodes when the joints were set up */
	/* The wrist hinge, as core/metrics measures it: the angle the lead
	 * hand node has turned against the lead wrist/forearm node since
	 * address (its value at the top is the card's "hinge top"). */
	int hinge_arm, hinge_hand; /* node indices, -1 none */
	swl_quat hinge_rel0;   /* relative orientation at address */
	int hinge_ok;          /* an address was seen */
	double address_t;      /* session time of the last address */
	swl_phase *ph;
	int phase;             /* enum swl_phase_state */
	int have_card;
	swl_swing_metrics card;
	int n_swings, n_rejected;
	double t0;             /* host time of the first sample */
	double t_last;
	/* latency from a sample's arrival (host time) to the frame showing it */
	double newest_host;    /* host time of the newest sample not yet drawn */
	double lat_sum, lat_max;
	long lat_n;
	long lat_hist[201];    /* frames per latency in ms; the last bin: >= 200 */
	/* recording */
	recording_writer *w;
	char club_written[32]; /* the club the file says holds now */
	double club_len_written;
	char file[1024];
	char werr[320];
	long written;
	history_live *hist;    /* the swings into the history (tui/live_history.h), NULL: not stored */
	/* options */
	int bell;
	double window;
	char title[96];
	char port[160];
};

/* The golfer's handedness and club: the demo recording's header, else
 * the settings (a port says neither). */
int live_swing_handedness(const app *a, const struct live_view *s);
void live_swing_club(const app *a, const struct live_view *s, char *name, size_t len, double *length);

/* The placement node id announced (SWL_PLACE_UNKNOWN before its INFO). */
int live_swing_placement(const struct live_view *s, uint8_t id);

/* The joints the nodes allow (wrist, hip, knee; lead side first) and the
 * hinge's nodes (core/swing/metrics.h's rule): again whenever a node
 * appears, once every node has told its placement. */
void live_swing_joints_setup(app *a, struct live_view *s);

/* The detector's node (core/swing/phase.h's choice), once every node of
 * the port has shown up; its detector is made then. */
void live_swing_driver_pick(struct live_view *s);

/* What the detector's events ev[0..n-1] do: the session file's event
 * lines, the bell, the joints' and the hinge's zero at address, the swing
 * card (core/swing/metrics.h) and the counts. */
void live_swing_events(app *a, struct live_view *s, const swl_phase_event *ev, int n);

/* Last index of the history of nd with t <= tc, or -1. O(log n). */
long live_swing_hist_index(const struct live_node *nd, double tc);

/* The hinge, rad: the rotation of the hand node against the arm node
 * since the hinge's zero (hinge_rel0). */
double live_swing_hinge_value(const struct live_view *s, swl_quat q_arm, swl_quat q_hand);

#endif
