#!/usr/bin/python3
"""check_circles.py SOURCE_ROOT | --self-test

Exit 0 if, inside each layer core/<layer>/, the uses between its .c files form
no circle (the graph "a.c uses a name defined in b.c" is acyclic); else print
each circle with the names that make its edges and exit 1. check_layers.py
keeps the layers apart; this keeps the files of one layer in an order too.
--self-test runs the check on a small made-up tree (one circle through an
object and a call; one order that comments, string literals and static names
would turn into a circle) and exits 0 if it finds exactly the one circle.

How it approximates (a static reading of the text, no preprocessor):
  - comments, string and character literals are removed first, and the
    preprocessor lines but #define (whose bodies count as uses);
  - a file's definitions are its file-scope names with external linkage:
    function definitions (a declarator with a parameter list followed by a
    body) and object definitions (declarators ending in ';', with or without
    an initializer), neither marked static, extern or typedef; found by
    walking the braces at file scope, after dropping __attribute__((...))
    and _Alignas(...);
  - a file uses every identifier that appears in it (calls, address-taken
    functions, object references, macros' bodies alike); a use of a name
    defined in another .c file of the same layer is an edge;
  - inline functions and macros in headers are not followed: a header's
    inline body that names a .c file's object counts only where a .c file
    names it itself.
A name reused as a struct member or a local adds an edge that is not there,
and a use hidden in a header is missed: a reported circle is to be read."""
import os
import re
import sys

from check_layers import report

TOKEN = re.compile(
    r"""//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|'(?:\\.|[^'\\\n])*'|"""
    r"""(?P<id>[A-Za-z_]\w*)|(?P<p>[{}();,=\[\]])""",
    re.S,
)
DROP_CALL = {"__attribute__", "_Alignas", "__declspec", "alignas"}
NOT_EXTERNAL = {"static", "extern", "typedef"}


def tokens(text, defines):
    """Identifiers and the punctuation the walk needs, comments and literals
    gone; preprocessor lines dropped, but for #define when defines (a macro's
    body may use names)."""
    text = re.sub(r"\\\n", " ", text)
    keep = r"(?!define\b)" if defines else ""
    text = re.sub(r"^\s*#\s*" + keep + r"[^\n]*", "", text, flags=re.M)
    return [m.group(0) for m in TOKEN.finditer(text) if m.group("id") or m.group("p")]


def skip_group(toks, i, open_, close):
    """Index just past the group that opens at toks[i] (open_ ... close, nested)."""
    depth = 0
    while i < len(toks):
        depth += toks[i] == open_
        depth -= toks[i] == close
        i += 1
        if depth == 0:
            break
    return i


def strip_attrs(decl):
    """decl without __attribute__((...)), _Alignas(...) and similar."""
    out, i = [], 0
    while i < len(decl):
        if decl[i] in DROP_CALL and i + 1 < len(decl) and decl[i + 1] == "(":
            i = skip_group(decl, i + 1, "(", ")")
            continue
        out.append(decl[i])
        i += 1
    return out


def split_top(decl, sep):
    """decl split at sep outside parentheses, brackets and braces."""
    parts, cur, depth = [], [], 0
    for t in decl:
        if t in "([{":
            depth += 1
        elif t in ")]}":
            depth -= 1
        if t == sep and depth == 0:
            parts.append(cur)
            cur = []
        else:
            cur.append(t)
    parts.append(cur)
    return parts


def declarator_name(part):
    """The name a declarator defines: the last identifier before its first
    top-level '[', '(' (a function) or '='; (name, is_function)."""
    name, depth = None, 0
    for t in part:
        if depth == 0 and t in "[=":
            break
        if depth == 0 and t == "(" and name is not None:
            return name, True
        if t in "([{":
            depth += 1
        elif t in ")]}":
            depth -= 1
        elif depth == 0 and re.match(r"[A-Za-z_]", t):
            name = t
    return name, False


def definitions(toks):
    """External names defined at file scope."""
    defs, decl, i = set(), [], 0
    while i < len(toks):
        t = toks[i]
        if t == "{":
            d = strip_attrs(decl)
            is_func = d and d[-1] == ")" and "=" not in d and not ({"struct", "union", "enum"} & set(d[:1]))
            i = skip_group(toks, i, "{", "}")  # a body or an aggregate/initializer
            if is_func:
                name, func = declarator_name(d)
                if name and func and not (NOT_EXTERNAL & set(d)):
                    defs.add(name)
                decl = []
            else:
                decl.append("{}")
            continue
        if t == ";":
            d = strip_attrs(decl)
            if d and not (NOT_EXTERNAL & set(d)):
                for part in split_top(d, ","):
                    if "{}" in part and "=" not in part[: part.index("{}")]:
                        part = part[part.index("{}") + 1:]  # struct/enum body: the declarators follow it
                    name, func = declarator_name(part)
                    if name and not func:
                        defs.add(name)
            decl = []
        else:
            decl.append(t)
        i += 1
    return defs


def circles(graph):
    """Strongly connected components of more than one file (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


SELF_TEST = {
    "x/a.c": "int ev_a(void) { return (int)ev_b_table[0]; }\n",
    "x/b.c": "double ev_b_table[4] = {1, 2, 3, 4}, ev_b_other;\n"
             "static int helper(void) { return ev_a(); }\n",
    "y/c.c": "/* ev_d_fn is not called here */\nconst char *ev_c_name = \"ev_d_fn\";\n"
             "int ev_c(int ev_d_local) { return ev_d_local; }\n",
    "y/d.c": "#include \"c.h\"\nstatic int ev_d_local(void) { return 1; }\n"
             "int ev_d_fn(void) { return ev_c(ev_d_local()); }\n",
}


def self_test():
    import contextlib
    import io
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        for rel, text in SELF_TEST.items():
            os.makedirs(os.path.join(tmp, "core", os.path.dirname(rel)), exist_ok=True)
            with open(os.path.join(tmp, "core", rel), "w", encoding="utf-8") as fh:
                fh.write(text)
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = check(tmp)
    fails = [line for line in out.getvalue().splitlines() if line.startswith("FAIL:")]
    want = "FAIL: core/x: circle a.c <-> b.c (a.c uses b.c's ev_b_table; b.c uses a.c's ev_a)"
    ok = rc == 1 and fails == [want]
    print(out.getvalue(), end="")
    print("self-test", "passed" if ok else f"FAILED: expected only [{want}]")
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    return check(sys.argv[1] if len(sys.argv) > 1 else ".")


def check(root):
    core = os.path.join(root, "core")
    bad, nfiles = [], 0
    layers = sorted(d for d in os.listdir(core) if os.path.isdir(os.path.join(core, d)))
    for layer in layers:
        files = sorted(f for f in os.listdir(os.path.join(core, layer)) if f.endswith(".c"))
        nfiles += len(files)
        defs, uses = {}, {}
        for f in files:
            with open(os.path.join(core, layer, f), encoding="utf-8") as fh:
                text = fh.read()
            defs[f] = definitions(tokens(text, False))
            uses[f] = {t for t in tokens(text, True) if re.match(r"[A-Za-z_]", t)}
        edges = {f: {g: sorted(uses[f] & defs[g]) for g in files if g != f and uses[f] & defs[g]} for f in files}
        for comp in circles({f: set(edges[f]) for f in files}):
            how = "; ".join(f"{a} uses {b}'s {', '.join(edges[a][b])}" for a in comp for b in comp if b in edges[a])
            bad.append(f"core/{layer}: circle {' <-> '.join(comp)} ({how})")
    return report(bad, f"{nfiles} files in {len(layers)} layers checked, {len(bad)} circles")


if __name__ == "__main__":
    sys.exit(main())
