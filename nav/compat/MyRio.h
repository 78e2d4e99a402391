/* MyRio.h - stand-in for NI's MyRio.h: session handle, open/close, register names (ks_nav_compat). */
#ifndef KS_COMPAT_MYRIO_H
#define KS_COMPAT_MYRIO_H

#include "NiFpga.h"
#include "MyRio1900.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef MyRio_1900
#define MyRio_1900
#endif

/** The FPGA session course code passes to NiFpga_* (the stub ignores it). */
extern NiFpga_Session myrio_session;

/** Opens the session; the stub always succeeds. */
NiFpga_Status MyRio_Open(void);

/** Closes the session; the stub always succeeds. */
NiFpga_Status MyRio_Close(void);

/** True when a status is not success (errors and warnings). */
#define MyRio_IsNotSuccess(status) ((status) != NiFpga_Status_Success)

#ifdef __cplusplus
}
#endif

#endif /* KS_COMPAT_MYRIO_H */
