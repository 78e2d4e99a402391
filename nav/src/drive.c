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
        /* The firmware only takes whole mm and mm/s. Candidates: the two nearest radii (0 and 1
         * mean straight and spin, so they are not arcs) with speeds around the outer wheel's, and
         * a spin for |R| < 2; keep the one whose wheel speeds come closest to l and r. */
        {
            double best = -1.0;
            const double outer = radius > 0 ? r : l;
            int k;
            int ds;
            for (k = 0; k < 3; k++) {
                double rr;
                double base;
                if (k == 2) {
                    if (fabs(radius) >= 2.0)
                        continue;
                    rr = 1.0;
                    base = (r - l) / 2.0;
                } else {
                    rr = k ? ceil(radius) : floor(radius);
                    base = outer;
                    if (rr == 0.0 || rr == 1.0 || fabs(rr) > 32767.0)
                        continue;
                }
                for (ds = -2; ds <= 2; ds++) {
                    KsBaseControl c;
                    double wl;
                    double wr;
                    double err;
                    c.radius_mm = (int16_t)rr;
                    c.speed_mm_s = clamp_i16(floor(base + 0.5) + ds);
                    ks_drive_to_wheels(c, &wl, &wr);
                    err = fmax(fabs(wl - l), fabs(wr - r));
                    if (best < 0.0 || err < best) {
                        best = err;
                        cmd = c;
                    }
                }
            }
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
