#!/usr/bin/python3
"""make-completion.py TOOL EXECUTABLE OUT: a bash completion for TOOL, made from `EXECUTABLE --help`.

The options are every `--name` the help text names; an option takes a value when the help writes
it with a metavariable (`--seed S`, `--model vae|projected`, `--xi-sweep A:B:N`). Values are
completed as file names (FILE, OUTPUT, CHECKPOINT), directory names (DIR), or from the
alternatives the help lists (`vae|projected`, `hex | d0.493 (...) | d0.437`). Anything else
(a non-option word) completes as a file name: the tools' inputs.
"""
import re
import subprocess
import sys

OPT = re.compile(r"(?<![\w-])(--[A-Za-z0-9][A-Za-z0-9-]*|-[A-Za-z](?![\w-]))")
# an option followed by its metavariable: upper-case (N, FILE|-, A:B:N, R|inf) or a|b choices
WITH_ARG = re.compile(r"(?<![\w-])(--?[A-Za-z0-9][A-Za-z0-9-]*)[ =]"
                      r"([A-Z][A-Za-z0-9_|:,-]*|[a-z0-9.-]+(?:\|[a-z0-9.-]+)+)(?![\w(])")
# alternatives listed at the start of an entry's text or after its colon: `a | b | c`, `a, b, c`
CHOICES = re.compile(r"(?:^\s*|:\s+)([a-z][\w.-]*(?:(?:\s+\|\s+|\|)[a-z][\w.-]*)+|"
                     r"[a-z][\w.-]*(?:\s*,\s*[a-z][\w.-]*){2,}(?=\s*$|\s*[;.]))")
# a short and a long spelling of one option: `-o, --output FILE`
PAIR = re.compile(r"(?<![\w-])(-[A-Za-z]), (--[A-Za-z0-9][\w-]*)")
FILE_VARS = {"FILE", "FILE|-", "OUTPUT", "CHECKPOINT", "PATH", "INPUT"}


def strip_parens(text):
    while True:
        t = re.sub(r"\([^()]*\)", "", text)
        if t == text:
            return t
        text = t


def entries(help_text):
    """(option, metavar, description) for each option that starts an entry of the option list."""
    out = []
    lines = help_text.splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"\s+(--?[A-Za-z0-9][\w-]*)(?:[ =](\S+))?", line)
        if not m:
            continue
        desc = line[m.end():]
        j = i + 1
        while j < len(lines) and re.match(r"\s{8,}\S", lines[j]):
            desc += " " + lines[j].strip()
            j += 1
        out.append((m.group(1), m.group(2), desc))
    return out


def analyse(help_text):
    body = help_text.split("\n", 1)[1] if help_text.startswith("Usage") else help_text
    longs, shorts = [], []
    # the options are those of the option list (lines that start with an option), not every
    # word of the prose that looks like one ("Long options take --opt=value")
    listed = "\n".join(l for l in help_text.splitlines() if re.match(r"\s+-", l))
    for o in OPT.findall(listed):
        lst = longs if o.startswith("--") else shorts
        if o not in lst and o != "-":
            lst.append(o)
    values = {}
    for o, var in WITH_ARG.findall(body):
        if var in FILE_VARS:
            values[o] = ("files", None)
        elif var == "DIR":
            values[o] = ("dirs", None)
        elif re.fullmatch(r"[a-z0-9.-]+(\|[a-z0-9.-]+)+", var):
            values[o] = ("words", var.split("|"))
        else:
            values.setdefault(o, ("value", None))
    for o, var, desc in entries(body):
        if o in values and values[o][0] == "value":
            m = CHOICES.search(strip_parens(desc))
            if m:
                values[o] = ("words", [w.strip() for w in re.split(r"[|,]", m.group(1))])
    for short, long_ in PAIR.findall(body):
        if long_ in values:
            values[short] = values[long_]
    return longs, shorts, values


def completion(tool, help_text):
    longs, shorts, values = analyse(help_text)
    fn = "_" + re.sub(r"\W", "_", tool)
    groups = {}
    for o, (kind, words) in values.items():
        key = (kind, tuple(words or ()))
        groups.setdefault(key, []).append(o)
    cases = []
    for (kind, words), opts in sorted(groups.items()):
        pat = "|".join(opts)
        if kind == "files":
            act = 'COMPREPLY=($(compgen -f -- "$cur"))'
        elif kind == "dirs":
            act = 'COMPREPLY=($(compgen -d -- "$cur"))'
        elif kind == "words":
            act = 'COMPREPLY=($(compgen -W "%s" -- "$cur"))' % " ".join(words)
        else:
            act = "COMPREPLY=()"
        cases.append("        %s) %s; return ;;" % (pat, act))
    return """# bash completion for %(tool)s, made from `%(tool)s --help` (share/make-completion.py)
%(fn)s() {
    local cur=${COMP_WORDS[COMP_CWORD]} prev=
    [ "$COMP_CWORD" -gt 0 ] && prev=${COMP_WORDS[COMP_CWORD-1]}
    case $prev in
%(cases)s
    esac
    if [[ $cur == -* ]]; then
        COMPREPLY=($(compgen -W "%(opts)s" -- "$cur"))
        return
    fi
    COMPREPLY=($(compgen -f -- "$cur"))
}
complete -o filenames -F %(fn)s %(tool)s
""" % {"tool": tool, "fn": fn, "cases": "\n".join(cases), "opts": " ".join(longs + shorts)}


def main():
    if len(sys.argv) != 4:
        sys.stderr.write("usage: make-completion.py TOOL EXECUTABLE OUT\n")
        return 2
    tool, exe, out = sys.argv[1:]
    r = subprocess.run([exe, "--help"], stdout=subprocess.PIPE, check=True)
    text = completion(tool, r.stdout.decode())
    with open(out, "w") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
