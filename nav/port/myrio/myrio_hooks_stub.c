/* myrio_hooks_stub.c - hardware hooks without NI's library: zero accelerometer, LEDs ignored. */
#include "myrio_hooks.h"

int ks_myrio_hooks_open(char *err, size_t err_cap)
{
    (void)err;
    (void)err_cap;
    return 0;
}

void ks_myrio_hooks_close(void)
{
}

accelerometer_t ks_myrio_accel_read(void)
{
    accelerometer_t a;
    a.x = 0.0;
    a.y = 0.0;
    a.z = 0.0;
    return a;
}

void ks_myrio_leds_write(uint8_t mask)
{
    (void)mask;
}

const char *ks_myrio_hooks_name(void)
{
    return "stub hooks (no NI myRIO library: accelerometer reads 0 g, LEDs do nothing)";
}
