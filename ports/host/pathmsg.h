/*
 * ports/host/pathmsg.h - "PATH: problem" messages that keep the problem.
 *
 * ql_path_msg writes PATH followed by rest (e.g. ":12: face index 9 out of
 * range", ": cannot open: No such file or directory") into err.  When both
 * do not fit errlen, the path is shortened from the front ("...tail/of/it")
 * so that the problem, which is what the reader needs, survives whole.
 * Header only (static), for the host port's readers and writers.
 */
#ifndef QL_HOST_PATHMSG_H
#define QL_HOST_PATHMSG_H

#include <stdio.h>
#include <string.h>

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
    } else if (rl + 3 < errlen) {
        size_t keep = errlen - 1 - rl - 3;   /* path bytes kept after "..." */
        snprintf(err, errlen, "...%s%s", path + pl - keep, rest);
    } else {
        snprintf(err, errlen, "%s", rest);   /* (cut: even the problem does not fit) */
    }
}

#endif /* QL_HOST_PATHMSG_H */
