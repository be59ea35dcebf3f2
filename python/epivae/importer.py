"""epivae-import: an epivae tissue file from a tyssue sheet, a cellGPU state or a text file.

The input's kind is guessed from its content (an HDF5 file with a vert table is tyssue, one with
boxMatrix/BoxMatrix or a netCDF file is cellGPU, anything else text) unless --from says it. The
tissue is checked as the C reader checks it (a tiling of the torus, cells counter-clockwise, 3 to
32 sides), written under a temporary name, read back by epivae-analyze, and only then renamed to
OUT (or copied to standard output with -o -). Bad input: one line naming the file and the
problem, exit 1, nothing written. The text format is in docs/python.md.
"""
import os
import shlex
import shutil
import subprocess
import sys

from . import __version__, cli
from .cellgpu import from_cellgpu
from .text import read_text
from .topology import FormatError
from .tyssue import from_tyssue
from .files import write_tissue

PROG = "epivae-import"
KINDS = ("tyssue", "cellgpu", "text")


def guess_kind(path, name):
    """tyssue, cellgpu or text, from the first bytes (and the HDF5 root's names)."""
    with open(path, "rb") as fh:
        magic = fh.read(8)
    if magic[:3] == b"CDF":
        return "cellgpu"
    if magic == b"\x89HDF\r\n\x1a\n":
        import h5py
        try:
            with h5py.File(path, "r") as f:
                keys = set(f.keys())
        except OSError:
            raise cli.Failure("%s: HDF5 file cannot be opened (truncated or damaged)" % name)
        if keys & {"vert", "vert_df"}:
            return "tyssue"
        if keys & {"boxMatrix", "BoxMatrix"}:
            return "cellgpu"
        raise cli.Failure("%s: HDF5 but neither a tyssue store (vert, edge, face) nor a cellGPU "
                          "database (boxMatrix or BoxMatrix)" % name)
    return "text"


def analyze_candidates(argv0):
    """Where epivae-analyze is looked for, in order: $EPIVAE_BUILD/analysis, beside the command
    (an installed prefix's bin/), the build tree of the checkout the command or this package is in
    (build/analysis), then PATH."""
    here = os.path.dirname(os.path.abspath(argv0))
    pkg = os.path.dirname(os.path.abspath(__file__))
    build = os.environ.get("EPIVAE_BUILD")
    c = [os.path.join(build, "analysis", "epivae-analyze")] if build else []
    c += [os.path.join(here, "epivae-analyze"),
          os.path.join(here, "..", "build", "analysis", "epivae-analyze"),
          os.path.join(pkg, "..", "..", "build", "analysis", "epivae-analyze")]
    on_path = shutil.which("epivae-analyze")
    return c + ([on_path] if on_path else [])


def find_analyze(argv0):
    for exe in analyze_candidates(argv0):
        if os.path.isfile(exe) and os.access(exe, os.X_OK):
            return os.path.normpath(exe)
    return None


def _box(s):
    try:
        box = [float(x) for x in s.split(",")]
    except ValueError:
        box = []
    if len(box) != 2 or min(box) <= 0:
        raise ValueError(s)
    return box


def _positive(s):
    v = float(s)
    if not v > 0:
        raise ValueError(s)
    return v


_box.__name__ = "two positive lengths LX,LY"
_positive.__name__ = "a positive number"


def parser():
    p = cli.Parser(PROG, __doc__.split("\n", 2)[2], usage="%(prog)s INPUT -o OUT [options]")
    p.add_argument("input", metavar="INPUT", help="a tyssue store, cellGPU database or text file ('-': standard input)")
    p.add_argument("-o", "--output", metavar="OUT", required=True,
                   help="the epivae tissue file to write ('-': standard output, refused when it is a terminal)")
    p.add_argument("--from", dest="kind", choices=KINDS, metavar="|".join(KINDS), help="the input's kind (default: guessed)")
    p.add_argument("--box", type=_box, metavar="LX,LY",
                   help="tyssue: the periodic box when the store has no settings boundaries "
                        "(default: from the boundary edges' dx, dy)")
    p.add_argument("--record", type=int, default=-1, metavar="N",
                   help="cellGPU: the record to take (default -1, the last)")
    p.add_argument("--height", type=_positive, metavar="H", help="write a 3D state of prism height H")
    v = p.add_mutually_exclusive_group()
    v.add_argument("--analyze", metavar="PATH",
                   help="the epivae-analyze to validate the output with (default: $EPIVAE_BUILD/analysis, "
                        "beside this command, the checkout's build/, then PATH)")
    v.add_argument("--no-validate", dest="validate", action="store_false", help="do not validate the output")
    cli.add_progress(p)
    return p


def read_input(path, name, kind, box=None, record=-1):
    """The tissue of INPUT as write_tissue's keyword arguments."""
    try:
        if kind == "tyssue":
            d = from_tyssue(path, box=box)
        elif kind == "cellgpu":
            d = from_cellgpu(path, record=record)
        else:
            d = read_text(path)
    except FormatError as e:
        raise cli.Failure(str(e).replace(path, name))
    except ImportError as e:
        raise cli.Failure("%s: reading %s needs the Python module %s (Debian: python3-%s)" % (name, kind, e.name, e.name))
    return d


def main(argv):
    a = parser().parse_args(argv)
    exe = None
    if a.validate:
        exe = a.analyze or find_analyze(sys.argv[0])
        if exe is None:
            raise cli.Failure("epivae-analyze not found to validate the output (looked in: %s; "
                              "or --analyze PATH, --no-validate)" % ", ".join(os.path.normpath(c) for c in analyze_candidates(sys.argv[0])))
    say = (lambda m: sys.stderr.write("%s: %s\n" % (PROG, m))) if a.progress else (lambda m: None)
    with cli.Input(PROG, a.input) as src:
        kind = a.kind or guess_kind(src.path, src.name)
        say("reading %s as %s" % (src.name, kind))
        d = read_input(src.path, src.name, kind, a.box, a.record)
        if a.height is not None:
            d["height"] = a.height
        attrs = d.pop("attrs", {})
        attrs.setdefault("source", kind)
        attrs.setdefault("source_file", "-" if a.input == "-" else os.path.basename(a.input))
        with cli.Output(PROG, a.output) as out:
            try:
                write_tissue(out.tmp, attrs=attrs, producer="%s %s" % (PROG, __version__),
                             command=shlex.join([PROG] + list(argv)), **d)
            except FormatError as e:
                raise cli.Failure("%s: %s" % (src.name, str(e).replace(out.tmp, a.output)))
            say("wrote %d cells, %d vertices" % (len(d["cells"]), len(d["positions"])))
            if exe:
                r = subprocess.run([exe, out.tmp], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                if r.returncode != 0:
                    msg = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else "exit %d" % r.returncode
                    raise cli.Failure("%s: epivae-analyze refuses the result: %s" % (src.name, msg.replace(out.tmp, a.output)))
                say("validated by %s" % exe)
            out.commit()
    return 0


def console():
    sys.exit(cli.run(PROG, main))
