/* MyRio1900.h - stand-in register names of the myRIO 1900 that course code uses (ks_nav_compat). */
#ifndef KS_COMPAT_MYRIO1900_H
#define KS_COMPAT_MYRIO1900_H

/*
 * Names only: the numbers are Kobuki Studio's own and match nothing in NI's header. A student
 * file written for NI's headers uses the names, so it compiles against either.
 */
#define DOLED30        0x0001u   /**< the four user LEDs, bits 0..3 */
#define DIBTN          0x0002u   /**< the user button */
#define ACCXVAL        0x0010u   /**< accelerometer X, raw counts */
#define ACCYVAL        0x0011u
#define ACCZVAL        0x0012u
#define ACCSCALEWT     0x0013u   /**< accelerometer counts per g */
#define ACCSCALEOFFSET 0x0014u

#endif /* KS_COMPAT_MYRIO1900_H */
