"""Self-describing datasets: every dataset the three tools write has a non-empty `description` and
a `units` attribute; counts, flags and indices are integers; /sweep/control is the dimension scale
of every /sweep row dataset; P_n is an object in --json; python/epivae still reads every file.

usage: test_describe.py WRITE_FIXTURES   Environment: EPIVAE_BUILD, EPIVAE_SOURCE. Exit 77 = skipped.
"""
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# the shared setup of the Python tests: h5py/numpy (else skipped), paths, python/epivae, run()
from test_python import ANALYZE, BUILD, RELAX, epivae, h5py, np, run as run_checked  # noqa: E402

GEN = os.path.join(BUILD, "generator", "epivae-generate")
FIXTURES = sys.argv[1]
UNITS = {"V0^(1/3)", "V0^(2/3)", "V0", "kS V0^(4/3)", "kS V0", "V0^(-1/3)", "V0^(-2/3)", "1", ""}


def run(*cmd, codes=(0,)):
    r = run_checked(*cmd, ok=False)
    assert r.returncode in codes, "%s: exit %d: %s" % (" ".join(map(str, cmd)), r.returncode, r.stderr)
    return r.stdout


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def check_described(path):
    """Every dataset: a known `units`, a non-empty `description`; unitless numbers are integers
    unless they carry NaN for 'not applicable'. Returns the number of datasets."""
    seen = []

    def visit(name, obj):
        if not isinstance(obj, h5py.Dataset):
            return
        seen.append(name)
        a = obj.attrs
        assert "units" in a, "%s: /%s has no units" % (path, name)
        assert text(a["units"]) in UNITS, "%s: /%s units %r" % (path, name, text(a["units"]))
        assert text(a.get("description", "")).strip(), "%s: /%s has no description" % (path, name)
        kind = obj.dtype.kind
        if text(a["units"]) == "" and kind == "f":
            assert np.isnan(obj[()]).any(), "%s: /%s is a count, flag or index stored as %s" % (path, name, obj.dtype)
        if kind in "iu":
            assert text(a["units"]) in ("", "1") or name.endswith("rng_state"), "%s: /%s" % (path, name)

    with h5py.File(path, "r") as f:
        f.visititems(visit)
    assert seen, path
    return len(seen)


def check_scales(path):
    with h5py.File(path, "r") as f:
        ctl = f["sweep/control"]
        assert text(ctl.attrs["CLASS"]) == "DIMENSION_SCALE", path
        n = 0
        for name, d in f["sweep"].items():
            if name == "control":
                continue
            scales = [s.name for s in d.dims[0].values()]
            assert scales == ["/sweep/control"], "%s: /sweep/%s axis 0 scales %s" % (path, name, scales)
            assert d.shape[0] == ctl.shape[0]
            n += 1
    return n


def main():
    with tempfile.TemporaryDirectory() as d:
        j = lambda name: os.path.join(d, name)  # noqa: E731
        run(GEN, "--nx", 6, "--ny", 6, "--melt-time", 10, "--relax-time", 10, "--seed", 3, "--quiet",
            "--checkpoint", j("ck.h5"), "--checkpoint-interval", 5, "-o", j("gen.h5"))
        run(GEN, "--nx", 6, "--ny", 6, "--melt-time", 10, "--relax-time", 5, "--seed", 3, "--target-d", 0.3,
            "--target-max-attempts", 2, "--keep-closest", "--quiet", "-o", j("target.h5"))
        run(GEN, "--nx", 6, "--ny", 6, "--melt-time", 10, "--relax-time", 0, "--t1-log", "--quiet", "-o", j("t1.h5"))
        run(GEN, "--preset", "hex", "--nx", 4, "--ny", 4, "--quiet", "-o", j("hex.h5"))
        run(RELAX, j("gen.h5"), "--S0", 5.9, "--xi-sweep", "0.8:1.2:3", "--quiet", "-o", j("vae.h5"))
        run(RELAX, j("gen.h5"), "--model", "projected", "--p0-sweep", "3.7:3.9:3", "--quiet", "-o", j("proj.h5"))
        run(RELAX, j("gen.h5"), "--asymmetric", "--S0", 5.9, "--xi", 1.0, "--minimizer", "fire", "--max-steps",
            2000, "--quiet", "-o", j("asym.h5"), codes=(0, 3))
        run(ANALYZE, "--quiet", "-o", j("an.h5"), j("gen.h5"), j("vae.h5"), j("proj.h5"))
        fx = j("fx")
        os.mkdir(fx)
        run(FIXTURES, fx)
        mf = sorted(os.path.join(fx, x) for x in os.listdir(fx) if x.startswith(("hex_xi_", "gamma_")))
        run(ANALYZE, "--quiet", "-o", j("mf.h5"), *mf, os.path.join(fx, "hex.h5"))

        for name in ["gen.h5", "ck.h5", "target.h5", "t1.h5", "hex.h5", "vae.h5", "proj.h5", "asym.h5", "an.h5", "mf.h5"]:
            print("ok: %s: %d datasets described" % (name, check_described(j(name))))
        with h5py.File(j("target.h5"), "r") as f:
            assert "target/d" in f and "history/time" in f
        with h5py.File(j("t1.h5"), "r") as f:
            assert "t1_events/cells" in f
        with h5py.File(j("mf.h5"), "r") as f:
            assert "mean_field/window/Xi_half" in f and "mean_field/susceptibility/chi" in f
            for col in ["steps/row", "steps/converged", "steps/compatible", "steps/status", "sidedness/count",
                        "cells/n", "structure_factor/count"]:
                g = [k for k in f["files"] if "files/%s/%s" % (k, col) in f][0]
                assert f["files/%s/%s" % (g, col)].dtype.kind == "i", col
        for name in ["vae.h5", "proj.h5", "asym.h5"]:
            print("ok: %s: /sweep/control is the scale of %d row datasets" % (name, check_scales(j(name))))
        with h5py.File(j("asym.h5"), "r") as f:
            assert "sweep/position_basal" in f and "sweep/cell_q_basal" in f

        out = json.loads(run(ANALYZE, "--json", j("gen.h5"), j("proj.h5")))
        for sec in out["files"]:
            p = sec["P_n"]
            assert isinstance(p, dict) and p, p
            assert all(int(k) >= 3 for k in p) and abs(sum(p.values()) - 1) < 1e-12, p
        txt = run(ANALYZE, j("gen.h5"))
        pn = dict(kv.split(":") for kv in txt.split("P_n: ")[1].split("\n")[0].split())
        assert {int(k): float(v) for k, v in pn.items()} == {int(k): round(v, 6) for k, v in out["files"][0]["P_n"].items()}
        print("ok: P_n is an object in --json and the same distribution as the text summary")

        t = epivae.read_tissue(j("gen.h5"))
        s = epivae.read_sweep(j("vae.h5"))
        a = epivae.read_analysis(j("an.h5"))
        assert len(t.cells) == 36 and len(s["control"]) == 3 and len(a["files"]) == 3
        assert a["files"][1]["tables"]["steps"]["converged"].dtype.kind == "i"
        print("ok: python/epivae reads the described files")
    print("PASS")


if __name__ == "__main__":
    main()
