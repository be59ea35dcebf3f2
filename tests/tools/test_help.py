#!/usr/bin/python3
"""Every tool's --help, man page and bash completion: --help exits 0 with 'Usage: TOOL' on stdout and
names no macro left unexpanded (no name #defined in the C sources, no printf or Python format
placeholder); each man page made at build time has a SYNOPSIS naming the tool and an OPTIONS section
with every option of the --help's option list; each completion offers exactly the options of that
list (nothing from the prose, such as 'Long options take --opt=value'). Usage: test_help.py BUILD SRC"""
import glob
import os
import re
import subprocess
import sys

B, SRC = (os.path.abspath(a) for a in sys.argv[1:3])
TOOLS = {"epivae-generate": os.path.join(B, "generator", "epivae-generate"),
         "epivae-relax3d": os.path.join(B, "relax3d", "epivae-relax3d"),
         "epivae-analyze": os.path.join(B, "analysis", "epivae-analyze"),
         "epivae-import": os.path.join(SRC, "tools", "epivae-import"),
         "epivae-xdmf": os.path.join(SRC, "tools", "epivae-xdmf")}
macros = set()
for f in glob.glob(os.path.join(SRC, "**", "*.[ch]"), recursive=True):
    if os.sep + "build" in f[len(SRC):]:
        continue
    with open(f, errors="replace") as fh:
        macros |= set(re.findall(r"^\s*#\s*define\s+([A-Za-z_]\w*)", fh.read(), re.M))
macros = {m for m in macros if len(m) > 2}
assert "CK_INTERVAL" in macros, "the macro scan found none of relax3d's"
PLACEHOLDER = re.compile(r"%\(\w+\)[sd]|%[-+ #0]*\d*(?:\.\d+)?(?:l|ll|z)?[sdgfeiu](?![\w%])|\{\w*\}")
LISTED = re.compile(r"(?<![\w-])(--[A-Za-z0-9][A-Za-z0-9-]*|-[A-Za-z](?![\w-]))")

failed = []


def check(ok, msg):
    if not ok:
        failed.append(msg)
        print("FAIL:", msg)


for tool, exe in TOOLS.items():
    r = subprocess.run([exe, "--help"], capture_output=True, text=True)
    check(r.returncode == 0 and r.stdout.startswith("Usage: %s " % tool) and r.stderr == "",
          "%s --help: exit %d, starts %r" % (tool, r.returncode, r.stdout[:30]))
    words = set(re.findall(r"[A-Za-z_]\w*", r.stdout))
    check(not (words & macros), "%s --help names macros %s" % (tool, sorted(words & macros)))
    check(not PLACEHOLDER.search(r.stdout), "%s --help has a placeholder: %r" % (tool, PLACEHOLDER.findall(r.stdout)))
    listed = set(LISTED.findall("\n".join(l for l in r.stdout.splitlines() if re.match(r"\s+-", l))))
    check({"-h", "--help", "--version"} <= listed, "%s --help lists %s" % (tool, sorted(listed)))
    man = os.path.join(B, "share", tool + ".1")
    if os.path.exists(man):
        with open(man) as fh:
            page = fh.read()
        syn = re.search(r"^\.SH SYNOPSIS\n(.*?)^\.SH", page, re.M | re.S)
        check(syn and tool in syn.group(1).replace("\\-", "-"), "%s.1: no SYNOPSIS naming the tool" % tool)
        check(re.search(r"^\.SH OPTIONS$", page, re.M), "%s.1: no OPTIONS section" % tool)
        opts = re.sub(r"\\f[BIRP]|\\[/,]", "", page.split(".SH OPTIONS", 1)[-1]).replace("\\-", "-")
        missing = sorted(o for o in listed if not re.search(r"(?<![\w-])%s(?![\w-])" % re.escape(o), opts))
        check(not missing, "%s.1: OPTIONS lacks %s" % (tool, missing))
    comp = os.path.join(B, "share", tool)
    check(os.path.exists(comp), "no completion %s" % comp)
    if os.path.exists(comp):
        with open(comp) as fh:
            m = re.search(r'compgen -W "(--[^"]*)"', fh.read())
        offered = set(m.group(1).split()) if m else set()
        check(offered == listed, "%s completion offers %s more, %s fewer than --help lists"
              % (tool, sorted(offered - listed), sorted(listed - offered)))
        check("--opt" not in offered, "%s completion offers --opt" % tool)
print("%d failure(s)" % len(failed) if failed else "every tool: help, man page, completion ok")
sys.exit(1 if failed else 0)
