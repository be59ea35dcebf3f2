#!/usr/bin/python3
"""make-man.py HELP2MAN ARGS...: help2man ARGS, then the page gets an OPTIONS section where
help2man gave none (it makes one only from a heading 'Options:'; the tools group their options
under headings of their own: 'Model:', 'Protocol:', 'options:'): `.SH OPTIONS` goes before the
first subsection or option entry of DESCRIPTION. Writes help2man's --output file."""
import re
import subprocess
import sys


def add_options_section(page):
    if re.search(r"^\.SH OPTIONS$", page, re.M):
        return page
    lines = page.split("\n")
    try:
        desc = lines.index(".SH DESCRIPTION")
    except ValueError:
        return page
    for i in range(desc + 1, len(lines)):
        if lines[i].startswith(".SH "):
            break
        if lines[i].startswith((".SS ", ".TP")):
            return "\n".join(lines[:i] + [".SH OPTIONS"] + lines[i:])
    return page


def main():
    args = sys.argv[1:]
    out = next(a.split("=", 1)[1] for a in args if a.startswith("--output="))
    subprocess.run(args, check=True)
    with open(out) as fh:
        page = fh.read()
    with open(out, "w") as fh:
        fh.write(add_options_section(page))


if __name__ == "__main__":
    main()
