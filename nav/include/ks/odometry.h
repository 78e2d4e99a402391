/* ks/odometry.h - netDistance / netAngle from encoder ticks, in the robot and cybersim profiles. */
#ifndef KS_ODOMETRY_H
#define KS_ODOMETRY_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** How the caller computes the controller's inputs (course-interface.md, "How the callers ..."). */
typedef enum KsProfile {
    KS_PROFILE_ROBOT = 0,     /**< the course's myRIO loop: 80 ms, |travel| odometer, angle wrapped to [-180,180) */
    KS_PROFILE_CYBERSIM = 1   /**< CyberSim: 50 ms, signed translation, cumulative angle, auto B0 pulse */
} KsProfile;

/** Odometry state; zero-initialise, then ks_odometry_init. */
typedef struct KsOdometry {
    KsProfile profile;
    int initialized;          /**< 0 until the first encoder sample */
    uint16_t last_left;
    uint16_t last_right;
    double distance_mm;       /**< accumulated per the profile */
    double angle_deg;         /**< accumulated, unwrapped */
} KsOdometry;

void ks_odometry_init(KsOdometry *odo, KsProfile profile);

/** Feeds one encoder sample (16-bit wrap handled by int16 deltas). */
void ks_odometry_update(KsOdometry *odo, uint16_t left_ticks, uint16_t right_ticks);

/** netDistance as the profile defines it, mm. */
int32_t ks_odometry_net_distance(const KsOdometry *odo);

/** netAngle as the profile defines it, degrees (robot: wrapped to [-180, 180); cybersim: cumulative). */
int32_t ks_odometry_net_angle(const KsOdometry *odo);

#ifdef __cplusplus
}
#endif

#endif /* KS_ODOMETRY_H */
