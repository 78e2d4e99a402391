// ks/sim/robot_params.h - every physical and sensor parameter of the simulated Kobuki, with units.
#pragma once

#include <cstdint>

namespace ks::sim {

/** Defaults are the real Kobuki's (kobuki-protocol.md); a world may override any field ("robot": {...}). */
struct RobotParams {
    double wheelBase_m = 0.230;
    double wheelRadius_m = 0.035;
    double bodyRadius_m = 0.176;          ///< Ø 352 mm
    double mass_kg = 2.4;
    double maxWheelSpeed_m_s = 0.7;
    double wheelAccel_m_s2 = 1.0;         ///< per-wheel acceleration limit of the firmware's ramp
    double ticksPerMeter = 11724.4;
    // cliff sensors, body frame (x forward, y left), m
    double cliffLeftX_m = 0.087, cliffLeftY_m = 0.136;
    double cliffCenterX_m = 0.156, cliffCenterY_m = 0.0;
    double cliffRightX_m = 0.085, cliffRightY_m = -0.136;
    uint16_t cliffFloorSignal = 750;      ///< ADC over the floor
    uint16_t cliffDropSignal = 10;        ///< ADC over a drop-off
    double cliffSignalNoise = 8.0;        ///< ADC counts, 1 sigma
    // noise (seeded)
    double gyroDrift_deg_s = 0.02;        ///< constant drift magnitude, sign from the seed
    double gyroNoise_deg = 0.05;          ///< per sample, 1 sigma
    double encoderSlip = 0.002;           ///< relative per-wheel scale error, 1 sigma, from the seed
    // myRIO accelerometer
    double accelNoise_g = 0.003;
    double mountTiltX_deg = 0.0;          ///< myRIO tilt about its X axis (CyberSim used 2 deg)
    // battery
    double batteryVoltage_V = 16.2;
    // stall model
    double stallCurrent_A = 1.5;          ///< wheel current when stalled
    double freeCurrent_A = 0.15;          ///< wheel current cruising
    double overCurrentAfter_s = 0.4;      ///< stalled longer than this sets the over-current flag
    // ground contact
    double tractionMu = 0.8;              ///< wheel-floor friction: caps the drive force at mu*m*g
    double droppedWheelTraction = 0.3;    ///< share of a dropped wheel's speed that still moves the body
    double cliffDropThreshold_m = 0.03;   ///< floor this far below the robot's plane reads as a cliff
    double fallHeight_m = 0.05;           ///< the centre dropping this far at once is a fall
};

} // namespace ks::sim
