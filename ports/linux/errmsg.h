/* ports/linux/errmsg.h - messages shared by the Linux port's backends. */
#ifndef QLP_ERRMSG_H
#define QLP_ERRMSG_H

#include <stddef.h>

/* "permission denied on PATH (owner:group mode): add yourself to group G
 * (sudo usermod -aG G $USER, log in again) or run as root". */
void qlp_perm_msg(char *err, size_t errlen, const char *path, int errnum);

#endif
