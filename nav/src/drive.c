/* drive.c - wheel speeds <-> base-control (speed, radius) from exact differential-drive geometry. */
#include "ks/drive.h"

#include <math.h>
#include <stdlib.h>

#include "ks/kobuki.h"

static int16_t clamp_i16(double v)
{
    if (v > 32767.0)
        return 32767;
    if (v < -32768.0)
        return -32768;
    return (int16_t)lround(v);
}

KsBaseControl ks_drive_from_wheels(int16_t left_mm_s, int16_t right_mm_s)
{
    KsBaseControl cmd;
    const double l = left_mm_s;
    const double r = right_mm_s;
    const double half_base = KS_WHEEL_BASE_MM / 2.0;

    if (left_mm_s == right_mm_s) {
        cmd.speed_mm_s = left_mm_s;
        cmd.radius_mm = 0;
        return cmd;
    }
    if (left_mm_s == -right_mm_s) {
        /* Spin in place: speed = omega * b / 2, positive counter-clockwise (right wheel forward). */
        cmd.speed_mm_s = right_mm_s;
        cmd.radius_mm = 1;
        return cmd;
    }
    {
        /* Arc: R = b (r + l) / (2 (r - l)), centre to the left when R > 0; speed = outer wheel. */
        const double radius = KS_WHEEL_BASE_MM * (r + l) / (2.0 * (r - l));
        if (fabs(radius) > 32767.0) {
            cmd.speed_mm_s = clamp_i16((l + r) / 2.0);
            cmd.radius_mm = 0;
            return cmd;
        }
        if (fabs(radius) < 1.5) {
            /* |R| rounds to 0 or 1: as good as a spin about the centre. */
            cmd.speed_mm_s = clamp_i16((r - l) / 2.0);
            cmd.radius_mm = 1;
            return cmd;
        }
        cmd.radius_mm = clamp_i16(radius);
        /* Speed refers to the outer wheel for the rounded radius, so the firmware's arc keeps omega. */
        {
            const double omega = (r - l) / KS_WHEEL_BASE_MM; /* rad/s */
            const double rr = cmd.radius_mm;
            cmd.speed_mm_s = clamp_i16(rr > 0 ? (rr + half_base) * omega : (rr - half_base) * omega);
        }
        return cmd;
    }
}

void ks_drive_to_wheels(KsBaseControl cmd, double *left_mm_s, double *right_mm_s)
{
    const double half_base = KS_WHEEL_BASE_MM / 2.0;
    const double speed = cmd.speed_mm_s;
    if (cmd.radius_mm == 0) {
        *left_mm_s = speed;
        *right_mm_s = speed;
    } else if (cmd.radius_mm == 1) {
        *left_mm_s = -speed;
        *right_mm_s = speed;
    } else {
        const double radius = cmd.radius_mm;
        const double omega = radius > 0 ? speed / (radius + half_base) : speed / (radius - half_base);
        *left_mm_s = (radius - half_base) * omega;
        *right_mm_s = (radius + half_base) * omega;
    }
}
