/* broken.c - scenario fixture: a controller with a syntax error on line 12 (missing semicolon). */
#include "kobukiNavigationStatechart.h"

void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,
                                const int32_t netAngle, const KobukiSensors_t sensors,
                                const accelerometer_t accelAxes, int16_t *const pRightWheelSpeed,
                                int16_t *const pLeftWheelSpeed, const bool isSimulator)
{
    (void)maxWheelSpeed; (void)netDistance; (void)netAngle; (void)sensors; (void)accelAxes;
    (void)isSimulator;
    *pRightWheelSpeed = 0;
    *pLeftWheelSpeed = 0
}
