/*
 * ports/host/pathmsg.h - "PATH: problem" messages that keep the problem.
 *
 * ql_path_msg writes PATH followed by rest (e.g. ":12: face index 9 out of
 * range", ": cannot open: No such file or directory") into err.  When both
 * do not fit errlen, a long path is shortened from the front
 * ("...tail/of/it", at least QL_PATH_MSG_KEEP of its bytes kept) so that
 * the problem, which is what the reader needs, survives whole; when even
 * that does not fit (a small buffer), the message is PATH + rest cut at
 * errlen, so it still starts with the file's name.
 * Header only (static), for the host port's readers and writers.
 */
#ifndef QL_HOST_PATHMSG_H
#define QL_HOST_PATHMSG_H

#include <stdio.h>
#include <string.h>

/* The fewest path bytes a shortened "...tail" keeps. */
#define QL_PATH_MSG_KEEP 24u

static void ql_path_msg(char *err, size_t errlen, const char *path, const char *rest)
{
    size_t pl, rl;
    if (!err || errlen == 0)
        return;
    if (!path)
        path = "(null)";
    pl = strlen(path);
    rl = strlen(rest);
    if (pl + rl < errlen) {
        snprintf(err, errlen, "%s%s", path, rest);
    } else if (rl + 3 + QL_PATH_MSG_KEEP < errlen && pl > QL_PATH_MSG_KEEP) {
        size_t keep = errlen - 1 - rl - 3;   /* path bytes kept after "..." */
        snprintf(err, errlen, "...%s%s", path + pl - keep, rest);
    } else {
        snprintf(err, errlen, "%s%s", path, rest);   /* cut at errlen: the name first */
    }
}

#endif /* QL_HOST_PATHMSG_H */
