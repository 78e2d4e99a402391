/* nifpga_stub.c - stand-in NI FPGA calls: remembers register writes, reads them back, never fails. */
#include "MyRio.h"

#include <stddef.h>

#define KS_COMPAT_REGISTERS 64

typedef struct KsCompatRegister {
    uint32_t reg;
    uint32_t value;
} KsCompatRegister;

static KsCompatRegister g_regs[KS_COMPAT_REGISTERS];
static size_t g_reg_count = 0;

NiFpga_Session myrio_session = 0;

/* The slot of reg, created on first write; NULL when the table is full (writes are then dropped). */
static KsCompatRegister *find(uint32_t reg, int create)
{
    size_t i;
    for (i = 0; i < g_reg_count; i++)
        if (g_regs[i].reg == reg)
            return &g_regs[i];
    if (!create || g_reg_count == KS_COMPAT_REGISTERS)
        return NULL;
    g_regs[g_reg_count].reg = reg;
    g_regs[g_reg_count].value = 0;
    return &g_regs[g_reg_count++];
}

static NiFpga_Status store(uint32_t reg, uint32_t value)
{
    KsCompatRegister *r = find(reg, 1);
    if (r)
        r->value = value;
    return NiFpga_Status_Success;
}

uint32_t ks_compat_register_value(uint32_t reg)
{
    const KsCompatRegister *r = find(reg, 0);
    return r ? r->value : 0u;
}

void ks_compat_reset(void)
{
    g_reg_count = 0;
}

NiFpga_Status MyRio_Open(void)
{
    return NiFpga_Status_Success;
}

NiFpga_Status MyRio_Close(void)
{
    return NiFpga_Status_Success;
}

#define KS_COMPAT_WRITE(name, type)                                                     \
    NiFpga_Status name(NiFpga_Session session, uint32_t control, type value)            \
    {                                                                                   \
        (void)session;                                                                  \
        return store(control, (uint32_t)value);                                         \
    }

#define KS_COMPAT_READ(name, type)                                                      \
    NiFpga_Status name(NiFpga_Session session, uint32_t indicator, type *value)         \
    {                                                                                   \
        (void)session;                                                                  \
        if (value == NULL)                                                              \
            return NiFpga_Status_InvalidParameter;                                      \
        *value = (type)ks_compat_register_value(indicator);                             \
        return NiFpga_Status_Success;                                                   \
    }

KS_COMPAT_WRITE(NiFpga_WriteBool, NiFpga_Bool)
KS_COMPAT_WRITE(NiFpga_WriteU8, uint8_t)
KS_COMPAT_WRITE(NiFpga_WriteI8, int8_t)
KS_COMPAT_WRITE(NiFpga_WriteU16, uint16_t)
KS_COMPAT_WRITE(NiFpga_WriteI16, int16_t)
KS_COMPAT_WRITE(NiFpga_WriteU32, uint32_t)
KS_COMPAT_WRITE(NiFpga_WriteI32, int32_t)
KS_COMPAT_READ(NiFpga_ReadBool, NiFpga_Bool)
KS_COMPAT_READ(NiFpga_ReadU8, uint8_t)
KS_COMPAT_READ(NiFpga_ReadI8, int8_t)
KS_COMPAT_READ(NiFpga_ReadU16, uint16_t)
KS_COMPAT_READ(NiFpga_ReadI16, int16_t)
KS_COMPAT_READ(NiFpga_ReadU32, uint32_t)
KS_COMPAT_READ(NiFpga_ReadI32, int32_t)
