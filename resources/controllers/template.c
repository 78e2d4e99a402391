/*
 * template.c - Kobuki Studio's starting controller, with the course template's behaviour:
 * waits for Play (B0), pauses and resumes on B0 press/release (with history), and drives a
 * 250 mm square clockwise. Written for Kobuki Studio; the shape (state enum, transitions,
 * state actions) is the one the workshop teaches.
 */
#include "kobukiNavigationStatechart.h"
#include <math.h>
#include <stdlib.h>

typedef enum {
    INITIAL = 0,
    PAUSE_WAIT_BUTTON_RELEASE,
    UNPAUSE_WAIT_BUTTON_PRESS,
    UNPAUSE_WAIT_BUTTON_RELEASE,
    DRIVE,
    TURN
} robotState_t;

#define SIDE_LENGTH_MM 250
#define TURN_ANGLE_DEG 90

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
    static robotState_t state = INITIAL;
    static robotState_t unpausedState = DRIVE;   /* history of the running region */
    static int32_t distanceAtManeuverStart = 0;
    static int32_t angleAtManeuverStart = 0;

    int16_t leftWheelSpeed = 0;
    int16_t rightWheelSpeed = 0;

    (void)maxWheelSpeed;
    (void)accelAxes;
    (void)isSimulator;

    /* ---- Pause region: evaluated first, B0 press/release toggles running ---- */
    if (state == INITIAL || state == PAUSE_WAIT_BUTTON_RELEASE ||
        state == UNPAUSE_WAIT_BUTTON_PRESS || state == UNPAUSE_WAIT_BUTTON_RELEASE ||
        sensors.buttons.B0) {
        switch (state) {
        case INITIAL:
            state = UNPAUSE_WAIT_BUTTON_PRESS;
            break;
        case PAUSE_WAIT_BUTTON_RELEASE:
            if (!sensors.buttons.B0)
                state = UNPAUSE_WAIT_BUTTON_PRESS;
            break;
        case UNPAUSE_WAIT_BUTTON_PRESS:
            if (sensors.buttons.B0)
                state = UNPAUSE_WAIT_BUTTON_RELEASE;
            break;
        case UNPAUSE_WAIT_BUTTON_RELEASE:
            if (!sensors.buttons.B0) {
                /* Released: start or resume where the running region left off. */
                state = unpausedState;
                distanceAtManeuverStart = netDistance;
                angleAtManeuverStart = netAngle;
            }
            break;
        default:
            /* B0 pressed while running: remember where we were, then wait for the release. */
            unpausedState = state;
            state = PAUSE_WAIT_BUTTON_RELEASE;
            break;
        }
    }
    /* ---- Running region: at most one transition per call ---- */
    else if (state == DRIVE) {
        if (abs(netDistance - distanceAtManeuverStart) >= SIDE_LENGTH_MM) {
            state = TURN;
            distanceAtManeuverStart = netDistance;
            angleAtManeuverStart = netAngle;
        }
    } else if (state == TURN) {
        if (abs(netAngle - angleAtManeuverStart) >= TURN_ANGLE_DEG) {
            state = DRIVE;
            distanceAtManeuverStart = netDistance;
            angleAtManeuverStart = netAngle;
        }
    }

    /* ---- State actions ---- */
    switch (state) {
    case DRIVE:
        leftWheelSpeed = 100;
        rightWheelSpeed = 100;
        break;
    case TURN:
        /* clockwise: left forward, right backward */
        leftWheelSpeed = 100;
        rightWheelSpeed = -100;
        break;
    default:
        leftWheelSpeed = 0;
        rightWheelSpeed = 0;
        break;
    }

    *pLeftWheelSpeed = leftWheelSpeed;
    *pRightWheelSpeed = rightWheelSpeed;
}
