#!/usr/bin/python3
"""function-lengths.py [-n N] PATH...: the N longest C functions (default 10)
in the .c files among PATH (files, or folders searched recursively), longest
first, one a line: length in lines, then FILE:LINE and the function's name.

A function is a brace group at file scope whose declaration (the text since
the previous ';' or '}' at file scope, or the last preprocessor line) ends in
')' and holds no '='. Its length runs from the line of its name through the
line of its closing brace, comments and blank lines inside included; its line
is that of its name. Comments, string and character literals are skipped when
matching braces; preprocessor lines are not read. Ties keep the order of
FILE:LINE, so the same tree gives the same list.

Example: scripts/function-lengths.py core generator/main.c relax3d/main.c analysis/main.c"""
import argparse
import os
import re
import sys

LEXEME = re.compile(
    r"""(?P<skip>//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|'(?:\\.|[^'\\\n])*'|^[ \t]*#(?:\\\n|[^\n])*)"""
    r"""|(?P<id>[A-Za-z_]\w*)|(?P<p>[{};()=])""",
    re.S | re.M,
)
ATTRIBUTE = {"__attribute__", "_Alignas", "__declspec"}


def functions(text):
    """(name, first line, last line) of each function defined in C text."""
    out, decl, depth, start = [], [], 0, None

    def line_of(pos):
        return text.count("\n", 0, pos) + 1

    for m in LEXEME.finditer(text):
        if m.group("skip"):
            if depth == 0 and m.group("skip").lstrip().startswith("#"):
                decl = []
            continue
        tok = m.group(0)
        if depth > 0:
            depth += (tok == "{") - (tok == "}")
            if depth == 0 and start is not None:
                out.append((start[0], start[1], line_of(m.start())))
                start = None
            continue
        if tok == "{":
            depth = 1
            name = declared_function(decl)
            start = (name[0], line_of(name[1])) if name else None
            decl = []
        elif tok in (";", "}"):
            decl = []
        else:
            decl.append((tok, m.start()))
    return out


def declared_function(decl):
    """(name, position) if decl declares a function (ends in ')', no '=')."""
    toks = [t for t, _ in decl]
    if not toks or toks[-1] != ")" or "=" in toks:
        return None
    paren, prev = 0, None
    for i, (tok, pos) in enumerate(decl):
        if tok == "(":
            if paren == 0 and prev is not None and prev[0] not in ATTRIBUTE:
                return prev
            paren += 1
        elif tok == ")":
            paren -= 1
        elif paren == 0 and re.match(r"[A-Za-z_]", tok):
            prev = (tok, pos)
    return None


def c_files(paths):
    for p in paths:
        if os.path.isdir(p):
            for root, dirs, files in os.walk(p):
                dirs.sort()
                for f in sorted(files):
                    if f.endswith(".c"):
                        yield os.path.join(root, f)
        elif p.endswith(".c"):
            yield p
        else:
            raise OSError(f"{p}: not a .c file or a folder")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-n", type=int, default=10, help="how many functions (default 10)")
    ap.add_argument("paths", nargs="+")
    args = ap.parse_args()
    rows = []
    try:
        for f in c_files(args.paths):
            with open(f, encoding="utf-8") as fh:
                for name, first, last in functions(fh.read()):
                    rows.append((last - first + 1, f, first, name))
    except (OSError, UnicodeDecodeError) as e:
        print(f"function-lengths.py: {e}", file=sys.stderr)
        return 1
    rows.sort(key=lambda r: (-r[0], r[1], r[2]))
    for length, f, line, name in rows[: args.n]:
        print(f"{length:5d}  {f}:{line}  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
