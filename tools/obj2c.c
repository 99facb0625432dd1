/*
 * tools/obj2c.c - turn an OBJ file into a const qlight mesh for firmware.
 *
 *   obj2c [-n NAME] [-f RADIUS] [-o OUT.c] FILE.obj
 *
 * Writes C99 that needs only <qlight/mesh.h>: NAME_positions and
 * NAME_normals (ql_vec3, Q16.16), NAME_indices (ql_index = uint16_t, so at
 * most 65536 vertices) and `const ql_mesh NAME`, all const (flash), plus
 * NAME_VERTICES / NAME_TRIANGLES in a comment and as enum constants.
 * -f RADIUS centres the mesh and scales it to that bounding radius (needed
 * when the file's coordinates exceed the Q16 range).  NAME defaults to the
 * file's base name (non-identifier characters become '_'); names the
 * generated file could not compile (C keywords, reserved identifiers,
 * names of <stddef.h>/<stdint.h>, ql_/QL_, main) are refused.  Errors name
 * the file and line (the host OBJ reader's messages); exit status 1 (2 for
 * a bad command line); a partly written OUT.c is removed.  -h: usage.
 */
#include <ctype.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "obj.h"

#define USAGE "usage: obj2c [-n NAME] [-f RADIUS] [-o OUT.c] FILE.obj\n"

static int usage(void)
{
    fputs(USAGE, stderr);
    return 2;
}

/* Text inside a C comment: no "*" "/" or "/" "*" pair (a space goes
 * between), no control characters ('?' instead). */
static void put_comment_text(FILE *f, const char *s)
{
    int prev = 0;
    for (; *s; s++) {
        int ch = (unsigned char)*s;
        if (ch < 0x20 || ch == 0x7f)
            ch = '?';
        if ((prev == '*' && ch == '/') || (prev == '/' && ch == '*'))
            fputc(' ', f);
        fputc(ch, f);
        prev = ch;
    }
}

/* Why NAME cannot name the generated mesh, or NULL when it can.  NAME (and
 * NAME_positions, ...) are file-scope identifiers of a file that includes
 * <qlight/mesh.h>, hence <stddef.h> and <stdint.h>. */
static const char *bad_name(const char *name)
{
    static const char *const keywords[] = {
        /* C99 */
        "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
        "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
        "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch",
        "typedef", "union", "unsigned", "void", "volatile", "while",
        /* C23 (compilers that default to it): */
        "alignas", "alignof", "bool", "constexpr", "false", "nullptr", "static_assert",
        "thread_local", "true", "typeof", "typeof_unqual", NULL
    };
    static const char *const header_names[] = {
        /* <stddef.h>, <stdint.h> (the int*_t and INT*_MAX families are checked below) */
        "NULL", "offsetof", "ptrdiff_t", "size_t", "wchar_t", "max_align_t", "PTRDIFF_MIN",
        "PTRDIFF_MAX", "SIZE_MAX", "SIG_ATOMIC_MIN", "SIG_ATOMIC_MAX", "WCHAR_MIN", "WCHAR_MAX",
        "WINT_MIN", "WINT_MAX", "main", NULL
    };
    size_t n = strlen(name), k;
    for (k = 0; keywords[k]; k++)
        if (strcmp(name, keywords[k]) == 0)
            return "is a C keyword";
    if (name[0] == '_')
        return "is reserved (file-scope names may not begin with '_')";
    if (strstr(name, "__"))
        return "is reserved (it holds '__')";
    for (k = 0; header_names[k]; k++)
        if (strcmp(name, header_names[k]) == 0)
            return strcmp(name, "main") == 0 ? "is the program's entry point"
                                             : "is a name of <stddef.h> or <stdint.h>";
    if ((strncmp(name, "int", 3) == 0 || strncmp(name, "uint", 4) == 0) && n >= 2 &&
        strcmp(name + n - 2, "_t") == 0)
        return "is reserved by <stdint.h> (int..._t, uint..._t)";
    if ((strncmp(name, "INT", 3) == 0 || strncmp(name, "UINT", 4) == 0) &&
        ((n >= 4 && (strcmp(name + n - 4, "_MAX") == 0 || strcmp(name + n - 4, "_MIN") == 0)) ||
         (n >= 2 && strcmp(name + n - 2, "_C") == 0)))
        return "is reserved by <stdint.h> (INT..._MAX, _MIN, _C)";
    if (strncmp(name, "ql_", 3) == 0 || strncmp(name, "QL_", 3) == 0)
        return "is in qlight's own name space (ql_, QL_)";
    return NULL;
}

int main(int argc, char **argv)
{
    const char *name = NULL, *outp = NULL, *in = NULL;
    char ident[128], err[512];
    ql_obj_options opt = { 0 };
    ql_obj obj;
    FILE *f;
    int i, regular = 0;
    uint32_t v;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            fputs(USAGE "Write FILE.obj as a const qlight mesh (C99, <qlight/mesh.h>) to OUT.c or stdout.\n"
                  "  -n NAME    the mesh's C name (default: the file's base name)\n"
                  "  -f RADIUS  centre the mesh and scale it to this bounding radius\n"
                  "  -o OUT.c   output file (default stdout)\n", stdout);
            return fflush(stdout) != 0 || ferror(stdout) ? 1 : 0;
        }
        if (strcmp(argv[i], "-n") == 0 && i + 1 < argc) name = argv[++i];
        else if (strcmp(argv[i], "-o") == 0 && i + 1 < argc) outp = argv[++i];
        else if (strcmp(argv[i], "-f") == 0 && i + 1 < argc) {
            char *end;
            opt.fit_radius = strtod(argv[++i], &end);
            if (*end || !(opt.fit_radius > 0)) {
                fprintf(stderr, "obj2c: -f: '%s' is not a positive radius\n", argv[i]);
                return 2;
            }
        } else if (argv[i][0] == '-' && argv[i][1]) return usage();
        else if (!in) in = argv[i];
        else return usage();
    }
    if (!in)
        return usage();
    {
        const char *b = strrchr(in, '/');
        const char *src = name ? name : (b ? b + 1 : in);
        size_t k, n = 0;
        const char *why;
        for (k = 0; src[k] && !(!name && src[k] == '.'); k++) {
            char ch = src[k];
            if (n + 1 >= sizeof ident) {
                fprintf(stderr, "obj2c: the name '%.20s...' is too long (at most %zu characters; use -n)\n",
                        src, sizeof ident - 1);
                return 2;
            }
            ident[n++] = (isalnum((unsigned char)ch) || ch == '_') ? ch : '_';
        }
        ident[n] = 0;
        if (n == 0 || isdigit((unsigned char)ident[0])) {
            fprintf(stderr, "obj2c: '%s' is not a usable C name (use -n)\n", ident);
            return 2;
        }
        if ((why = bad_name(ident)) != NULL) {
            fprintf(stderr, "obj2c: the mesh name '%s' %s (use -n NAME)\n", ident, why);
            return 2;
        }
    }
    /* beyond a file size limit (ulimit -f) a write fails with EFBIG and the
     * message names the file, instead of the signal killing the process */
    (void)signal(SIGXFSZ, SIG_IGN);
    if (ql_obj_load(in, &opt, &obj, err, sizeof err)) {
        fprintf(stderr, "obj2c: %s\n", err);
        return 1;
    }
    f = outp ? fopen(outp, "w") : stdout;
    if (!f) {
        fprintf(stderr, "obj2c: cannot write %s: %s\n", outp, strerror(errno));
        ql_obj_free(&obj);
        return 1;
    }
    /* A file that cannot be written completely is removed again, but only
     * a plain one: not a device or a pipe (/dev/full stays), and not one
     * reached through a symbolic link or with other hard links (removing
     * the name would leave the truncated data behind another name). */
    if (outp) {
        struct stat st, ln;
        regular = fstat(fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_nlink == 1 &&
                  lstat(outp, &ln) == 0 && S_ISREG(ln.st_mode) && ln.st_dev == st.st_dev &&
                  ln.st_ino == st.st_ino;
    }
    errno = 0;
    fputs("/* Generated by obj2c from ", f);
    put_comment_text(f, in);
    fprintf(f, ": %u vertices, %u triangles, 16-bit indices.", obj.mesh.vertex_count,
            obj.mesh.triangle_count);
    if (opt.fit_radius > 0)
        fprintf(f, "\n * Fitted: (file - (%.9g, %.9g, %.9g)) * %.9g.", obj.fit_center[0], obj.fit_center[1],
                obj.fit_center[2], obj.fit_scale);
    fprintf(f, " */\n#include <qlight/mesh.h>\n\n");
    fprintf(f, "enum { %s_VERTICES = %u, %s_TRIANGLES = %u };\n\n", ident, obj.mesh.vertex_count, ident,
            obj.mesh.triangle_count);
    fprintf(f, "static const ql_vec3 %s_positions[%u] = {\n", ident, obj.mesh.vertex_count);
    for (v = 0; v < obj.mesh.vertex_count; v++)
        fprintf(f, "    { %ld, %ld, %ld },\n", (long)obj.positions[v].x, (long)obj.positions[v].y, (long)obj.positions[v].z);
    fprintf(f, "};\n\nstatic const ql_vec3 %s_normals[%u] = {\n", ident, obj.mesh.vertex_count);
    for (v = 0; v < obj.mesh.vertex_count; v++)
        fprintf(f, "    { %ld, %ld, %ld },\n", (long)obj.normals[v].x, (long)obj.normals[v].y, (long)obj.normals[v].z);
    fprintf(f, "};\n\nstatic const ql_index %s_indices[%u] = {\n", ident, 3 * obj.mesh.triangle_count);
    for (v = 0; v < obj.mesh.triangle_count; v++)
        fprintf(f, "    %u, %u, %u,\n", obj.indices[3 * v], obj.indices[3 * v + 1], obj.indices[3 * v + 2]);
    fprintf(f, "};\n\nconst ql_mesh %s = {\n    %s_positions, %s_normals, %s_indices, %uu, %uu\n};\n", ident,
            ident, ident, ident, obj.mesh.vertex_count, obj.mesh.triangle_count);
    /* a full disk or a closed pipe shows up here, on stdout too */
    {
        int bad, e;
        bad = fflush(f) != 0 || ferror(f);
        e = errno;
        if (outp && fclose(f) != 0 && !bad) {
            bad = 1;
            e = errno;
        }
        if (bad) {
            int removed = regular && remove(outp) == 0;
            fprintf(stderr, "obj2c: error writing %s: %s%s\n", outp ? outp : "stdout",
                    e ? strerror(e) : "I/O error", removed ? " (incomplete file removed)" : "");
            ql_obj_free(&obj);
            return 1;
        }
    }
    ql_obj_free(&obj);
    return 0;
}
