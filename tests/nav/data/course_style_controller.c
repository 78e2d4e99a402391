/* course_style_controller.c - a controller written the way course files are: type macros first,
 * the 8-parameter prototype, myRIO LED calls through NiFpga_WriteU8. Must compile unchanged. */
#define int16_t short
#define int32_t int
#define int64_t long int

#include "kobukiNavigationStatechart.h"
#include "MyRio.h"

static int64_t ticks = 0;

void KobukiNavigationStatechart(
    const int16_t maxWheelSpeed,
    const int32_t netDistance,
    const int32_t netAngle,
    const KobukiSensors_t sensors,
    const accelerometer_t accelAxes,
    int16_t * const pRightWheelSpeed,
    int16_t * const pLeftWheelSpeed,
    const bool isSimulator)
{
    int16_t speed = sensors.buttons.B0 ? 0 : maxWheelSpeed / 2;
    ticks++;
    if (sensors.bumps_wheelDrops.bumpCenter || netDistance > 1000 || accelAxes.z < 0.5)
        speed = 0;
    if (!isSimulator)
        NiFpga_WriteU8(myrio_session, DOLED30, (uint8_t)((ticks / 10) & 0x0F));
    *pLeftWheelSpeed = speed;
    *pRightWheelSpeed = (int16_t)(netAngle > 0 ? speed - 10 : speed);
}
