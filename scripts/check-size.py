#!/usr/bin/env python3
"""Structure gate: no C function over 80 lines, no C file over 450 lines.

    scripts/check-size.py [--max-func N] [--max-file N] [--list] [PATH...]
    scripts/check-size.py --self-test

PATHs (files or directories; default lib host_sim, and codec when present; tests are never
scanned) are searched for *.c and *.h. A function's length counts from the line of its name to
its closing brace, both included. Exit 1 when anything is over a limit, listing each violator.
--list prints every function, longest first, and exits 0.

The parser works on tokens after removing comments, string and character literals and
preprocessor directives (with their continuation lines, so a macro's `do { } while (0)` is not
code): a brace at file scope opens a function when the declaration before it ends in `)`, has
no `=` at parenthesis depth 0, and names a non-keyword identifier before its first `(`.
"""
import argparse
import os
import re
import sys

MAX_FUNC = 80
MAX_FILE = 450
DEFAULT_DIRS = ("lib", "host_sim", "codec")
KEYWORDS = {"if", "while", "for", "switch", "do", "return", "sizeof", "else", "case", "defined",
            "_Static_assert", "__attribute__", "struct", "union", "enum"}

TOKEN = re.compile(r"[A-Za-z_]\w*|\d[\w.]*|\S")


def strip(src):
    """Blank out comments, literals and preprocessor lines; keep every newline."""
    out = []
    i, n = 0, len(src)
    line_start = True
    while i < n:
        c = src[i]
        if line_start and c in " \t":
            out.append(c)
            i += 1
            continue
        if line_start and c == "#":  # a directive, continued by trailing backslashes
            while i < n and src[i] != "\n":
                if src[i] == "\\" and i + 1 < n and src[i + 1] == "\n":
                    out.append("\n")
                    i += 2
                    continue
                if src.startswith("/*", i):  # a comment inside a directive may span lines
                    j = src.find("*/", i + 2)
                    j = n if j < 0 else j + 2
                    out.append(re.sub(r"[^\n]", " ", src[i:j]))
                    i = j
                    continue
                i += 1
            continue
        line_start = False
        if src.startswith("/*", i):
            j = src.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", src[i:j]))
            i = j
        elif src.startswith("//", i):
            while i < n and src[i] != "\n":
                i += 1
        elif c in "\"'":
            j = i + 1
            while j < n and src[j] != c and src[j] != "\n":
                j += 2 if src[j] == "\\" else 1
            out.append(c + c)
            i = j + 1
        else:
            if c == "\n":
                line_start = True
            out.append(c)
            i += 1
    return "".join(out)


def tokens(src):
    for lineno, line in enumerate(strip(src).split("\n"), 1):
        for m in TOKEN.finditer(line):
            yield lineno, m.group(0)


def function_name(decl):
    """The function a file-scope declaration `decl` (tokens before a `{`) defines, or None."""
    if not decl or decl[-1][1] != ")":
        return None
    depth = 0
    for k, (_, t) in enumerate(decl):
        if t == "(":
            if depth == 0:
                # a parenthesised name: `int (f)(void)`
                if k + 3 < len(decl) and re.match(r"[A-Za-z_]\w*$", decl[k + 1][1]) and \
                        decl[k + 2][1] == ")" and decl[k + 3][1] == "(":
                    return decl[k + 1]
                if k == 0 or not re.match(r"[A-Za-z_]\w*$", decl[k - 1][1]) or decl[k - 1][1] in KEYWORDS:
                    return None
                name_tok = decl[k - 1]
                # `= ...(...)` before the name: an initializer, not a definition
                if any(t2 == "=" for _, t2 in decl[:k]):
                    return None
                return name_tok
            depth += 1
        elif t == ")":
            depth -= 1
        elif t == "=" and depth == 0:
            return None
    return None


def functions(src):
    """[(length, line, name)] of every function defined in src."""
    out = []
    depth = 0
    decl = []
    current = None
    for lineno, t in tokens(src):
        if t == "{":
            if depth == 0:
                current = function_name(decl)
            depth += 1
            decl = []
        elif t == "}":
            depth = max(depth - 1, 0)
            if depth == 0:
                if current is not None:
                    out.append((lineno - current[0] + 1, current[0], current[1]))
                current = None
                decl = []
        elif depth == 0:
            if t == ";":
                decl = []
            else:
                decl.append((lineno, t))
    return out


def c_files(paths):
    for p in paths:
        if os.path.isfile(p):
            yield p
            continue
        for root, dirs, files in os.walk(p):
            dirs[:] = sorted(d for d in dirs if d not in ("tests", "build"))
            for f in sorted(files):
                if f.endswith((".c", ".h")):
                    yield os.path.join(root, f)


SELF_TEST = r'''
#define M(x) do { if (x) { (x)++; } } while (0)
#define LONG_MACRO(a) \
    { a; }
static const int table[] = { 1, 2, 3 };
struct s { int a; };
typedef struct { int b; } t_t;
static int f(int x)
{
    char c = '{';
    const char *s = "}}}";
    /* { */
    // }
    while (x) { x--; }
    return c + (int)s[0];
}
static int (g)(void) { return 0; }
int h(int (*cb)(int),
      int y)
{
    do {
        y++;
    } while (y < 3);
    return cb(y);
}
'''


def self_test():
    got = sorted((name, line, n) for n, line, name in functions(SELF_TEST))
    want = [("f", 8, 9), ("g", 17, 1), ("h", 18, 8)]
    if got != want:
        print(f"check-size: self-test FAILED: parsed {got}, expected {want}")
        return 1
    print("check-size: self-test OK")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("paths", nargs="*")
    ap.add_argument("--max-func", type=int, default=MAX_FUNC)
    ap.add_argument("--max-file", type=int, default=MAX_FILE)
    ap.add_argument("--list", action="store_true", help="print every function, longest first")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    if a.self_test:
        return self_test()
    paths = a.paths or [d for d in DEFAULT_DIRS if os.path.isdir(d)]
    funcs, long_files = [], []
    for path in c_files(paths):
        with open(path, encoding="utf-8", errors="replace") as fh:
            src = fh.read()
        nlines = src.count("\n") + (0 if src.endswith("\n") or not src else 1)
        if nlines > a.max_file:
            long_files.append((nlines, path))
        funcs += [(n, path, line, name) for n, line, name in functions(src)]
    funcs.sort(key=lambda f: (-f[0], f[1], f[2]))
    if a.list:
        for n, path, line, name in funcs:
            print(f"{n:5d} {path}:{line} {name}")
        return 0
    long_funcs = [f for f in funcs if f[0] > a.max_func]
    for n, path, line, name in long_funcs:
        print(f"check-size: {path}:{line}: {name}() is {n} lines (limit {a.max_func})")
    for n, path in sorted(long_files, key=lambda f: (-f[0], f[1])):
        print(f"check-size: {path}: {n} lines (limit {a.max_file})")
    scanned = " ".join(paths)
    if long_funcs or long_files:
        print(f"check-size: {len(long_funcs)} function(s) over {a.max_func} lines, {len(long_files)} file(s) "
              f"over {a.max_file} lines in {scanned}")
        return 1
    print(f"check-size: OK ({len(funcs)} functions in {scanned})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
