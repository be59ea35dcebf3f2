"""The C tools' command-line contract for the Python tools (README, "Every tool's contract").

`-h`/`--help` on stdout (exit 0), `--version`, `--opt=value` or `--opt value`, unique prefixes,
`-oFILE`/`--output FILE`, `--` ends the options; a bad argument: one `prog: message` line and a
hint on stderr, exit 2; bad input: one `prog: FILE: problem` line, exit 1, no output left. `-` is
standard input or output, refused when it is a terminal. Output is written under a hidden
temporary name and renamed into place (or copied to stdout).
"""
import argparse
import os
import shutil
import sys
import tempfile

from . import __version__


class Failure(Exception):
    """Bad input: the one line `prog: message`, exit 1."""


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Options as the C tools' --help lists them: `-o, --output OUT` (the metavariable once)."""

    def __init__(self, prog):
        super().__init__(prog, max_help_position=26, width=100)

    def _format_action_invocation(self, action):
        if not action.option_strings or action.nargs == 0:
            return super()._format_action_invocation(action)
        return "%s %s" % (", ".join(action.option_strings), self._format_args(action, action.dest.upper()))


class Parser(argparse.ArgumentParser):
    """argparse with the C tools' usage errors: `prog: message`, `Try 'prog --help'.`, exit 2."""

    def __init__(self, prog, description, **kw):
        super().__init__(prog=prog, description=description, allow_abbrev=True,
                         formatter_class=HelpFormatter, **kw)
        self.add_argument("--version", action="version", version="%s %s" % (prog, __version__))

    def error(self, message):
        usage_error(self.prog, message)

    def format_usage(self):  # "Usage:", as the C tools (help2man and the tests look for it)
        return super().format_usage().replace("usage:", "Usage:", 1)

    def format_help(self):
        return super().format_help().replace("usage:", "Usage:", 1)


def usage_error(prog, message):
    sys.stderr.write("%s: %s\nTry '%s --help'.\n" % (prog, message, prog))
    sys.exit(2)


def add_progress(p):
    """--progress / --quiet, as the C tools."""
    g = p.add_mutually_exclusive_group()
    g.add_argument("--progress", action="store_true", help="report each stage on stderr")
    g.add_argument("--quiet", action="store_true", help="print nothing on stderr but errors")


def refuse_terminal(prog, path, reading):
    """`-` as input or output must not be a terminal: a usage error, exit 2."""
    if path != "-":
        return
    if reading and sys.stdin.isatty():
        usage_error(prog, "refusing to read HDF5 from a terminal ('-'): redirect or pipe standard input")
    if not reading and sys.stdout.isatty():
        usage_error(prog, "refusing to write HDF5 to a terminal (-o -): redirect or pipe standard output")


class Input:
    """A named input path; `-` is standard input, copied to a temporary file (h5py and PyTables
    read files by name). `name` is what messages say: the path, or `-` as `standard input`."""

    def __init__(self, prog, path):
        refuse_terminal(prog, path, reading=True)
        self.name = "standard input" if path == "-" else path
        self._tmp = None
        if path == "-":
            fd, self._tmp = tempfile.mkstemp(prefix="epivae-stdin-", suffix=".h5")
            with os.fdopen(fd, "wb") as fh:
                shutil.copyfileobj(sys.stdin.buffer, fh)
            self.path = self._tmp
        else:
            if not os.path.isfile(path):
                raise Failure("%s: no such file" % path)
            self.path = path

    def close(self):
        if self._tmp and os.path.exists(self._tmp):
            os.unlink(self._tmp)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Output:
    """Where a result goes: a hidden temporary file beside `path` (or in the temporary folder for
    `-`), renamed into place, or copied to stdout, by commit(); removed by close() otherwise."""

    def __init__(self, prog, path, suffix=".h5"):
        refuse_terminal(prog, path, reading=False)
        self.target = path
        folder = tempfile.gettempdir() if path == "-" else os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(folder):
            raise Failure("%s: no such folder for the output" % path)
        base = "stdout" if path == "-" else os.path.basename(path)
        fd, self.tmp = tempfile.mkstemp(prefix="." + base + ".", suffix=suffix, dir=folder)
        os.close(fd)

    def commit(self):
        if self.target == "-":
            with open(self.tmp, "rb") as fh:
                shutil.copyfileobj(fh, sys.stdout.buffer)
            sys.stdout.buffer.flush()
            os.unlink(self.tmp)
        else:
            os.replace(self.tmp, self.target)

    def close(self):
        if os.path.exists(self.tmp):
            os.unlink(self.tmp)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def run(prog, main, argv=None):
    """Run main(argv); a Failure becomes its one line on stderr and exit 1."""
    try:
        return main(sys.argv[1:] if argv is None else argv) or 0
    except Failure as e:
        sys.stderr.write("%s: %s\n" % (prog, e))
        return 1
    except ImportError as e:
        sys.stderr.write("%s: needs the Python module %s (Debian: python3-%s)\n" % (prog, e.name, e.name))
        return 1
    except BrokenPipeError:
        return 1
