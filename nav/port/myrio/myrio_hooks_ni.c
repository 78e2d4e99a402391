/* myrio_hooks_ni.c - hardware hooks over NI's "C Support for myRIO" (only with KS_WITH_NI_MYRIO). */
/*
 * Not compiled by default and not testable here (NI's library is proprietary and not on the
 * build machine). It uses only NI's documented entry points: MyRio_Open/MyRio_Close, and
 * NiFpga_ReadU16/NiFpga_ReadU32/NiFpga_WriteU8 on the MyRio1900.h registers ACCXVAL, ACCYVAL,
 * ACCZVAL (raw 16-bit accelerometer counts), ACCSCALEWT (counts per g) and DOLED30 (LEDs).
 */
#include "myrio_hooks.h"

#include <stdio.h>

#include "MyRio.h"

extern NiFpga_Session myrio_session;

static int g_open = 0;
static double g_counts_per_g = 256.0;

int ks_myrio_hooks_open(char *err, size_t err_cap)
{
    NiFpga_Status status = MyRio_Open();
    uint32_t weight = 0;
    if (MyRio_IsNotSuccess(status)) {
        snprintf(err, err_cap, "NI MyRio_Open failed with status %d (is the FPGA personality loaded?)",
                 (int)status);
        return -1;
    }
    g_open = 1;
    if (!NiFpga_IsError(NiFpga_ReadU32(myrio_session, ACCSCALEWT, &weight)) && weight != 0)
        g_counts_per_g = (double)weight;
    return 0;
}

void ks_myrio_hooks_close(void)
{
    if (g_open)
        MyRio_Close();
    g_open = 0;
}

static double read_axis(uint32_t reg)
{
    uint16_t raw = 0;
    if (!g_open || NiFpga_IsError(NiFpga_ReadU16(myrio_session, reg, &raw)))
        return 0.0;
    return (double)(int16_t)raw / g_counts_per_g;
}

accelerometer_t ks_myrio_accel_read(void)
{
    accelerometer_t a;
    a.x = read_axis(ACCXVAL);
    a.y = read_axis(ACCYVAL);
    a.z = read_axis(ACCZVAL);
    return a;
}

void ks_myrio_leds_write(uint8_t mask)
{
    if (g_open)
        (void)NiFpga_WriteU8(myrio_session, DOLED30, (uint8_t)(mask & 0x0Fu));
}

const char *ks_myrio_hooks_name(void)
{
    return "NI myRIO hooks (accelerometer and LEDs through NI's C library)";
}
