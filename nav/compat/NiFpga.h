/* NiFpga.h - stand-in declarations for the NI FPGA interface calls students use (ks_nav_compat). */
#ifndef KS_COMPAT_NIFPGA_H
#define KS_COMPAT_NIFPGA_H

/*
 * Kobuki Studio's stand-in, not NI's header: the same function names and parameter types, so a
 * student file calling e.g. NiFpga_WriteU8(myrio_session, DOLED30, 0x0F) compiles and links in
 * the simulator and in a robot build without NI's library. The stub implementation
 * (nav/compat/nifpga_stub.c) keeps the last value written to each register and reads it back
 * (registers never written read 0). Configure with KS_WITH_NI_MYRIO to use NI's library instead.
 */
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t NiFpga_Status;       /**< 0 = success, < 0 = error, > 0 = warning */
typedef uint32_t NiFpga_Session;
typedef uint8_t NiFpga_Bool;

#define NiFpga_Status_Success 0
#define NiFpga_False ((NiFpga_Bool)0)
#define NiFpga_True ((NiFpga_Bool)1)
/** Error the stub returns for a null output pointer. */
#define NiFpga_Status_InvalidParameter (-52005)

#define NiFpga_IsError(status) ((status) < NiFpga_Status_Success)
#define NiFpga_IsNotError(status) ((status) >= NiFpga_Status_Success)

/** Register writes and reads; the stub stores one value per register. */
NiFpga_Status NiFpga_WriteBool(NiFpga_Session session, uint32_t control, NiFpga_Bool value);
NiFpga_Status NiFpga_WriteU8(NiFpga_Session session, uint32_t control, uint8_t value);
NiFpga_Status NiFpga_WriteI8(NiFpga_Session session, uint32_t control, int8_t value);
NiFpga_Status NiFpga_WriteU16(NiFpga_Session session, uint32_t control, uint16_t value);
NiFpga_Status NiFpga_WriteI16(NiFpga_Session session, uint32_t control, int16_t value);
NiFpga_Status NiFpga_WriteU32(NiFpga_Session session, uint32_t control, uint32_t value);
NiFpga_Status NiFpga_WriteI32(NiFpga_Session session, uint32_t control, int32_t value);
NiFpga_Status NiFpga_ReadBool(NiFpga_Session session, uint32_t indicator, NiFpga_Bool *value);
NiFpga_Status NiFpga_ReadU8(NiFpga_Session session, uint32_t indicator, uint8_t *value);
NiFpga_Status NiFpga_ReadI8(NiFpga_Session session, uint32_t indicator, int8_t *value);
NiFpga_Status NiFpga_ReadU16(NiFpga_Session session, uint32_t indicator, uint16_t *value);
NiFpga_Status NiFpga_ReadI16(NiFpga_Session session, uint32_t indicator, int16_t *value);
NiFpga_Status NiFpga_ReadU32(NiFpga_Session session, uint32_t indicator, uint32_t *value);
NiFpga_Status NiFpga_ReadI32(NiFpga_Session session, uint32_t indicator, int32_t *value);

/** Kobuki Studio only: the last value written to a register by any NiFpga_Write* (0 if never). */
uint32_t ks_compat_register_value(uint32_t reg);

/** Kobuki Studio only: forgets every stored register value (between simulator runs). */
void ks_compat_reset(void);

#ifdef __cplusplus
}
#endif

#endif /* KS_COMPAT_NIFPGA_H */
