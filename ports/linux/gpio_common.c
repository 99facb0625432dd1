/* ports/linux/gpio_common.c - helpers shared by gpio_v1.c and gpio_v2.c. */
#include "gpio.h"
#include "errmsg.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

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

void qlp_gpio_open_msg(const char *chip, const char *path, int errnum, char *err, size_t errlen)
{
    struct stat st;
    if (errnum == EACCES || errnum == EPERM) qlp_perm_msg(err, errlen, path, errnum);
    else if (stat(path, &st) != 0)
        snprintf(err, errlen,
                 "no GPIO chip '%s' (%s missing): list the chips with 'gpiodetect' (or ls /dev/gpiochip*) "
                 "and pass --gpiochip NAME",
                 chip, path);
    else if (errnum == ENOTTY || errnum == ENODEV)
        snprintf(err, errlen,
                 "%s is not a GPIO chip (%s): list the chips with 'gpiodetect' (or ls /dev/gpiochip*) "
                 "and pass --gpiochip NAME",
                 path, strerror(errnum));
    else snprintf(err, errlen, "cannot open GPIO chip '%s' (%s): %s", chip, path, strerror(errnum));
}
