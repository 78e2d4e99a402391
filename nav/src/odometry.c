/* odometry.c - netDistance/netAngle from encoder deltas (int16 deltas handle the 16-bit wrap). */
#include "ks/odometry.h"

#include <math.h>

#include "ks/kobuki.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void ks_odometry_init(KsOdometry *odo, KsProfile profile)
{
    odo->profile = profile;
    odo->initialized = 0;
    odo->last_left = 0;
    odo->last_right = 0;
    odo->distance_mm = 0.0;
    odo->angle_deg = 0.0;
}

/* Wraps to [-180, 180). */
static double wrap180(double deg)
{
    double w = fmod(deg + 180.0, 360.0);
    if (w < 0.0)
        w += 360.0;
    return w - 180.0;
}

void ks_odometry_update(KsOdometry *odo, uint16_t left_ticks, uint16_t right_ticks)
{
    int dl;
    int dr;
    if (!odo->initialized) {
        odo->initialized = 1;
        odo->last_left = left_ticks;
        odo->last_right = right_ticks;
        return;
    }
    dl = (int16_t)(uint16_t)(left_ticks - odo->last_left);
    dr = (int16_t)(uint16_t)(right_ticks - odo->last_right);
    odo->last_left = left_ticks;
    odo->last_right = right_ticks;

    if (odo->profile == KS_PROFILE_ROBOT) {
        /* The course's myRIO loop: an odometer of absolute wheel travel, heading wrapped. */
        odo->distance_mm += (fabs((double)dl) + fabs((double)dr)) / 2.0 * KS_COURSE_MM_PER_TICK;
        odo->angle_deg = wrap180(odo->angle_deg + (double)(dr - dl) * KS_COURSE_DEG_PER_TICK);
    } else {
        /* CyberSim: signed translation, cumulative heading, from the exact geometry. */
        const double deg_per_tick = KS_MM_PER_TICK / KS_WHEEL_BASE_MM * 180.0 / M_PI;
        odo->distance_mm += ((double)dl + (double)dr) / 2.0 * KS_MM_PER_TICK;
        odo->angle_deg += (double)(dr - dl) * deg_per_tick;
    }
}

int32_t ks_odometry_net_distance(const KsOdometry *odo)
{
    return (int32_t)odo->distance_mm;
}

int32_t ks_odometry_net_angle(const KsOdometry *odo)
{
    return (int32_t)odo->angle_deg;
}
