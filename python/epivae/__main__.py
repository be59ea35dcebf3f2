"""python -m epivae: the package's command lines (epivae-import, epivae-xdmf) and its version.

    python -m epivae import sheet.hf5 -o tissue.h5
    python -m epivae xdmf tissue.h5
    python -m epivae --version
"""
import sys

from . import __version__, cli, importer, xdmf

COMMANDS = {"import": importer, "xdmf": xdmf}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if not argv:
        cli.usage_error("epivae", "a command: import or xdmf")
    if argv[0] in ("-h", "--help"):
        sys.stdout.write("Usage: python -m epivae import|xdmf ARGS... (their --help) | --version\n\n"
                         + __doc__.split("\n", 2)[2])
        return 0
    if argv[0] == "--version":
        print("epivae %s" % __version__)
        return 0
    mod = COMMANDS.get(argv[0])
    if mod is None:
        cli.usage_error("epivae", "unknown command '%s' (import or xdmf)" % argv[0])
    return cli.run(mod.PROG, mod.main, argv[1:])


if __name__ == "__main__":
    sys.exit(main())
