/* ks/drive.h - wheel speeds <-> Kobuki base-control (speed, radius) from exact geometry. */
#ifndef KS_DRIVE_H
#define KS_DRIVE_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** A Kobuki base-control command (protocol command 0x01). */
typedef struct KsBaseControl {
    int16_t speed_mm_s;   /**< straight: body speed; spin (radius 1): wheel speed, + = CCW; arc: outer wheel */
    int16_t radius_mm;    /**< 0 = straight, 1 = rotate in place, else arc centre to the left when > 0 */
} KsBaseControl;

/**
 * Base-control command that makes the wheels turn at left/right mm/s (wheel base KS_WHEEL_BASE_MM).
 * Equal speeds give radius 0; opposite speeds give radius 1; otherwise the exact arc radius,
 * clamped to int16 (a radius beyond int16 becomes a straight command at the mean speed).
 */
KsBaseControl ks_drive_from_wheels(int16_t left_mm_s, int16_t right_mm_s);

/** What the Kobuki firmware does with a base-control command: the wheel speeds it drives, mm/s. */
void ks_drive_to_wheels(KsBaseControl cmd, double *left_mm_s, double *right_mm_s);

#ifdef __cplusplus
}
#endif

#endif /* KS_DRIVE_H */
