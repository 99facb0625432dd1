/* ports/linux/errmsg.c - see errmsg.h. */
#include "errmsg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* The group's name from /etc/group (no NSS: the port may be linked
 * statically), else its number. */
static const char *group_name(unsigned gid, char *buf, size_t n)
{
    char line[512];
    FILE *f = fopen("/etc/group", "r");
    snprintf(buf, n, "%u", gid);
    if (!f) return buf;
    while (fgets(line, sizeof line, f)) {
        char *c1 = strchr(line, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
        if (c2 && (unsigned)strtoul(c2 + 1, NULL, 10) == gid && c2[1] >= '0' && c2[1] <= '9') {
            size_t len = (size_t)(c1 - line) < n - 1 ? (size_t)(c1 - line) : n - 1;
            memcpy(buf, line, len);
            buf[len] = '\0';
            break;
        }
    }
    fclose(f);
    return buf;
}

void qlp_perm_msg(char *err, size_t errlen, const char *path, int errnum)
{
    struct stat st;
    const char *gname = NULL;
    char gbuf[64];
    if (stat(path, &st) == 0) gname = group_name((unsigned)st.st_gid, gbuf, sizeof gbuf);
    if (gname && strcmp(gname, "root") != 0)
        snprintf(err, errlen,
                 "permission denied on %s (%s): it belongs to group '%s'; add yourself with "
                 "'sudo usermod -aG %s $USER' and log in again, or run as root",
                 path, strerror(errnum), gname, gname);
    else
        snprintf(err, errlen,
                 "permission denied on %s (%s): only root may open it; run as root or add a udev "
                 "rule giving it a group (Raspberry Pi OS uses 'spi' and 'gpio')",
                 path, strerror(errnum));
}
