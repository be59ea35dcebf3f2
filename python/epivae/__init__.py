"""epivae: read and write the files of the epivae tools (docs/FORMAT*.md); import tyssue and cellGPU states.

    import epivae
    t = epivae.read_tissue("data/tissue_d0.437.h5")      # t.box, t.positions, t.cells, t.height, t.attrs
    s = epivae.read_sweep("sweep.h5")                     # s["p0"], s["status"], s.attrs, s.status_codes
    a = epivae.read_analysis("analysis.h5")               # a["files"][0]["attrs"]["d"], ...["tables"]
    t.face_df, t.edge_df, t.vert_df, t.to_tyssue()        # pandas tables, tyssue's column names
    s.to_frame(), s.tissue(k), len(s), list(s)            # one row a state; the tissue at state k
    epivae.write_tissue("mine.h5", box, positions, cells)
    epivae.write_tissue("from_tyssue.h5", **epivae.from_tyssue("sheet.hf5"))
"""
__version__ = "0.6.0"

from .topology import FormatError, check_cells, orient_ccw  # noqa: E402
from .files import Sweep, Tissue, read_analysis, read_sweep, read_tissue, write_tissue  # noqa: E402
from .tyssue import from_tyssue  # noqa: E402
from .cellgpu import from_cellgpu  # noqa: E402
from .text import read_text, write_text  # noqa: E402
from .geometry import cell_polygons, unwrap  # noqa: E402

__all__ = ["FormatError", "Sweep", "Tissue", "check_cells", "orient_ccw", "read_tissue", "read_sweep",
           "read_analysis", "write_tissue", "from_tyssue", "from_cellgpu", "read_text", "write_text",
           "cell_polygons", "unwrap"]
