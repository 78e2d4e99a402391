/* KobukiSensorType.h - the course's Kobuki sensor types (names, types and field order are the course's). */
#ifndef KOBUKI_SENSOR_TYPE_H
#define KOBUKI_SENSOR_TYPE_H

#include <stdint.h>

#if defined(_MSC_VER) && !defined(__cplusplus)
/* The course header uses uint8_t as bool under MSVC's C compiler. */
typedef uint8_t bool;
#define true 1
#define false 0
#else
#include <stdbool.h>
#endif

#ifdef _WIN32
#define KS_COURSE_EXPORT __declspec(dllexport)
#else
#define KS_COURSE_EXPORT
#endif

/** myRIO accelerometer reading, in g; flat ground reads about (0, 0, 1). */
typedef struct {
    double x;
    double y;
    double z;
} accelerometer_t;

/** Bumper sectors and wheel-drop switches; a wheel drop is true when that wheel lost ground contact. */
typedef struct {
    bool wheeldropLeft;
    bool wheeldropRight;
    bool bumpLeft;
    bool bumpCenter;
    bool bumpRight;
} KobukiBumps_WheelDrops_t;

/** The three Kobuki buttons; B0 is the course's Play/Pause button. */
typedef struct {
    bool B0;
    bool B1;
    bool B2;
} KobukiButtons_t;

/** Charger state as the course numbers it (the wire codes 0, 2, 6, 18, 22 differ). */
typedef enum {
    DISCHARGING = 0,
    DOCKING_CHARGED,
    DOCKING_CHARGING,
    ADAPTER_CHARGED,
    ADAPTER_CHARGING
} chargerState_t;

/** One Kobuki feedback packet as the controller sees it. */
typedef struct {
    KobukiBumps_WheelDrops_t bumps_wheelDrops;
    bool cliffLeft;                 /**< true = no floor under the left cliff sensor */
    bool cliffCenter;
    bool cliffRight;
    uint16_t cliffLeftSignal;       /**< 12-bit ADC, 0..4095 */
    uint16_t cliffCenterSignal;
    uint16_t cliffRightSignal;
    KobukiButtons_t buttons;
    uint16_t LeftWheelEncoder;      /**< ticks, counts up going forward, wraps at 65535 */
    uint16_t RightWheelEncoder;
    int16_t LeftWheelCurrent;       /**< 10 mA units */
    int16_t RightWheelCurrent;
    int8_t LeftWheelPWM;            /**< signed, negative = backwards */
    int8_t RightWheelPWM;
    bool LeftWheelOverCurrent;
    bool RightWheelOverCurrent;
    uint16_t TimeStamp;             /**< ms, wraps at 65535 */
    uint8_t BatteryVoltage;         /**< 0.1 V units */
    chargerState_t chargingState;
    int16_t Angle;                  /**< gyro heading, 0.01 degree, relative to power-on */
    int16_t AngleRate;              /**< 0.01 degree/s */
} KobukiSensors_t;

#endif /* KOBUKI_SENSOR_TYPE_H */
