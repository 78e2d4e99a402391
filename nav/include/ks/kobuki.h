/* ks/kobuki.h - Kobuki physical constants shared by the runtime, the simulator and the tools. */
#ifndef KS_KOBUKI_H
#define KS_KOBUKI_H

#define KS_WHEEL_BASE_MM            230.0     /**< wheel to wheel */
#define KS_WHEEL_RADIUS_MM          35.0
#define KS_TICKS_PER_MM             11.7244   /**< encoder ticks per mm of wheel travel */
#define KS_MM_PER_TICK              0.085292
#define KS_COURSE_MM_PER_TICK       0.08532   /**< the course's myRIO odometry constant */
#define KS_COURSE_DEG_PER_TICK      0.021255  /**< the course's myRIO heading constant */
#define KS_MAX_WHEEL_SPEED_MM_S     700       /**< physical limit; beyond it a command is out of range */
#define KS_COURSE_MAX_WHEEL_SPEED   200       /**< maxWheelSpeed passed to the controller */
#define KS_ROBOT_PERIOD_MS          80        /**< control period of the course's myRIO loop */
#define KS_CYBERSIM_PERIOD_MS       50        /**< control period of CyberSim */
#define KS_FEEDBACK_PERIOD_MS       20        /**< the Kobuki streams feedback at 50 Hz */

#endif /* KS_KOBUKI_H */
