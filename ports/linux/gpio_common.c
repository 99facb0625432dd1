/* ports/linux/gpio_common.c - helpers shared by gpio_v1.c and gpio_v2.c. */
#include "gpio.h"

#include <stdio.h>
#include <string.h>

void qlp_gpio_chip_path(const char *chip, char *out, size_t n)
{
    size_t i = 0;
    int digits = chip[0] != '\0';
    for (i = 0; chip[i]; i++)
        if (chip[i] < '0' || chip[i] > '9') digits = 0;
    if (digits) snprintf(out, n, "/dev/gpiochip%s", chip);
    else if (strchr(chip, '/')) snprintf(out, n, "%s", chip);
    else snprintf(out, n, "/dev/%s", chip);
}
