/*
 * libswingcore: the computing half of swinglab, usable by any front end.
 *
 * No curses, no ports, no printing: functions take samples and parameters
 * and return results; messages go through swl_log_set_handler(). This is
 * the one header a user of the library includes; it pulls in each module's
 * header, each of which documents ownership and blocking per function.
 */
#ifndef SWINGCORE_H
#define SWINGCORE_H

#include "core/error.h"
#include "core/sample.h"
#include "core/quat.h"
#include "core/numparse.h"
#include "core/rng.h"
#include "core/ode.h"
#include "core/series.h"
#include "core/robot.h"
#include "core/pendulum.h"
#include "core/synth.h"
#include "core/phase.h"
#include "core/metrics.h"
#include "core/gait.h"
#include "core/analysis.h"
#include "core/fusion.h"
#include "core/calib.h"
#include "core/joints.h"
#include "core/chain.h"
#include "core/smooth.h"
#include "core/smooth_study.h"

#endif
