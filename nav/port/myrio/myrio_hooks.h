/* myrio_hooks.h - the robot runtime's only contact with myRIO hardware: accelerometer and LEDs. */
#ifndef KS_MYRIO_HOOKS_H
#define KS_MYRIO_HOOKS_H

#include <stddef.h>
#include <stdint.h>

#include "KobukiSensorType.h"

#ifdef __cplusplus
extern "C" {
#endif

/*
 * Two implementations:
 *  - myrio_hooks_stub.c (default): the accelerometer reads (0, 0, 0) g and LED writes do nothing,
 *    so kobuki-robot needs no proprietary library and runs on any Linux (and under qemu-arm).
 *  - myrio_hooks_ni.c: built when CMake is configured with -DKS_WITH_NI_MYRIO=ON
 *    -DKS_NI_MYRIO_DIR=<folder of NI's "C Support for myRIO" (MyRio.h, MyRio.c, NiFpga.c, ...)>;
 *    it opens the FPGA session through NI's MyRio_Open and reads the on-board accelerometer.
 */

/** Opens the hardware. Returns 0 on success, else writes a sentence into err and returns -1. */
int ks_myrio_hooks_open(char *err, size_t err_cap);

/** Closes what ks_myrio_hooks_open opened (safe to call when open failed). */
void ks_myrio_hooks_close(void);

/** Raw accelerometer reading in g (stub: all zero). */
accelerometer_t ks_myrio_accel_read(void);

/** Sets the four user LEDs, bit 0 = LED0 (stub: no effect). */
void ks_myrio_leds_write(uint8_t mask);

/** Short description for the start-up log, e.g. "stub hooks (no NI myRIO library)". */
const char *ks_myrio_hooks_name(void);

#ifdef __cplusplus
}
#endif

#endif /* KS_MYRIO_HOOKS_H */
