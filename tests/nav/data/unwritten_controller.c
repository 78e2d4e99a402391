/* unwritten_controller.c - a faulty controller for the runtime tests: it never writes its outputs. */
#include "kobukiNavigationStatechart.h"

void KobukiNavigationStatechart(const int16_t maxWheelSpeed, const int32_t netDistance,
                                const int32_t netAngle, const KobukiSensors_t sensors,
                                const accelerometer_t accelAxes, int16_t *const pRightWheelSpeed,
                                int16_t *const pLeftWheelSpeed, const bool isSimulator)
{
    (void)maxWheelSpeed;
    (void)netDistance;
    (void)netAngle;
    (void)sensors;
    (void)accelAxes;
    (void)pRightWheelSpeed;
    (void)pLeftWheelSpeed;
    (void)isSimulator;
}
