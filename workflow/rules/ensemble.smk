# Ensembles of samples (docs/workflow.md, "Ensembles"): for each disorder level and tissue size,
# M independent samples (melt seeds 1..M, the preset's protocol, no --target-d selection), each
# generated, swept in p0 (projected model, --refine bracketing q*) and summarised by
# `epivae-analyze --ensemble` into one small HDF5 file under `keep` (committed, so that a run
# stopped anywhere goes on from its finished samples on another machine); then one row per level
# and size (`epivae-analyze --ensemble` over the kept files), the table results/<config>/ensemble.tsv,
# the figures and the page. Included at the end of the Snakefile when the configuration has
# `ensemble:`; the Snakefile's rule all then builds ensemble_targets().

ENS = config["ensemble"]
KEEP = config.get("keep", f"{RES}/samples")
PAGE = config.get("page", f"{FIG}/ensemble.md")
ENS_LEVELS = ENS.get("levels", ["d0.493", "d0.437", "d0.213"])
ENS_SIZES = [int(n) for n in ENS.get("sizes", [256])]
ENS_SEEDS = list(range(1, int(ENS.get("samples", 3)) + 1))

wildcard_constraints:
    level = r"d[0-9.]+|hex",
    n = r"[0-9]+",
    seed = r"[0-9]+",


def ens_side(n):
    """The lattice side of an N-cell tissue: N = side^2 with an even side (the generator's nx x ny)."""
    side = math.isqrt(int(n))
    if side * side != int(n) or side % 2:
        raise ValueError(f"ensemble size {n}: expected the square of an even number (256, 1024, 4096)")
    return side


def ens_kept(level, n, seed):
    return f"{KEEP}/{level}_N{n}_s{seed}.h5"


def ens_level_dir(level, n):
    return f"{RES}/levels/{level}_N{n}"


def ens_gen_args(level, n, seed):
    side = ens_side(n)
    args = [f"--preset {level}", f"--nx {side}", f"--ny {side}", f"--seed {seed}"]
    for k, v in (ENS.get("protocol") or {}).items():
        args.append(f"--{k.replace('_', '-')} {v}")
    return " ".join(args)


def ensemble_targets():
    """What `snakemake` builds for an ensemble configuration (the Snakefile's rule all)."""
    return [f"{RES}/ensemble.tsv", PAGE, f"{FIG}/ensemble_q_vs_d.png", f"{FIG}/ensemble_q_star_vs_N.png"]


# the tables, page and figures take seconds: they run where Snakemake runs, also with the Slurm profile
localrules: ensemble_level, ensemble_table, ensemble_report


rule ensemble_generate:
    input: tool=tool(GEN)
    output: temp(f"{RES}/tissues/{{level}}_N{{n}}_s{{seed}}.h5")
    log: f"{RES}/logs/generate_{{level}}_N{{n}}_s{{seed}}.log"
    benchmark: f"{RES}/benchmarks/generate_{{level}}_N{{n}}_s{{seed}}.tsv"
    params:
        args=lambda wc: ens_gen_args(wc.level, wc.n, wc.seed)
    resources: **res("generate")
    shell: "{GEN} {params.args} --progress -o {output} 2> {log}"


rule ensemble_p0_sweep:
    input:
        data=lambda wc: f"{RES}/tissues/{wc.level}_N{wc.n}_s{wc.seed}.h5",
        tool=tool(RELAX),
    output: temp(f"{RES}/p0/{{level}}_N{{n}}_s{{seed}}.h5")
    log: f"{RES}/logs/p0_{{level}}_N{{n}}_s{{seed}}.log"
    benchmark: f"{RES}/benchmarks/p0_{{level}}_N{{n}}_s{{seed}}.tsv"
    params:
        opts=lambda wc: (f"--p0-sweep {cfg('p0_sweep', 'range')} "
                         f"--refine {cfg('p0_sweep', 'refine')} {proj_opts()}")
    resources: **res("sweep")
    shell: sweep_shell("projected")


rule ensemble_sample:
    # one sample's summary: d, P(n), quadrilaterals, q_min, q*, xi*, S0*, critical and capped states
    input:
        sweep=lambda wc: f"{RES}/p0/{wc.level}_N{wc.n}_s{wc.seed}.h5",
        tool=tool(ANA),
    output: f"{KEEP}/{{level}}_N{{n}}_s{{seed}}.h5"
    log: f"{RES}/logs/sample_{{level}}_N{{n}}_s{{seed}}.log"
    params:
        th=cfg("threshold", default=1e-6)
    resources: **res("analyze")
    shell: "{ANA} --ensemble --label {wildcards.level} --threshold {params.th} -o {output} {input.sweep} > {log} 2>&1"


rule ensemble_level:
    # one level and size over its M kept samples: the row of ensemble.tsv and the samples' table
    input:
        samples=lambda wc: [ens_kept(wc.level, wc.n, s) for s in ENS_SEEDS],
        tool=tool(ANA),
    output:
        row=f"{RES}/levels/{{level}}_N{{n}}/ensemble.tsv",
        samples=f"{RES}/levels/{{level}}_N{{n}}/ensemble_samples.tsv",
    log: f"{RES}/logs/level_{{level}}_N{{n}}.log"
    params:
        dir=lambda wc: ens_level_dir(wc.level, wc.n),
        th=cfg("threshold", default=1e-6)
    resources: **res("analyze")
    shell:
        "{ANA} --ensemble --label {wildcards.level} --threshold {params.th} --tsv {params.dir} "
        "{input.samples} > {log} 2>&1"


def ens_rows(kind):
    return [f"{ens_level_dir(l, n)}/{kind}.tsv" for n in ENS_SIZES for l in ENS_LEVELS]


rule ensemble_table:
    # the rows of every level and size under one header (ensemble.tsv), and every sample's row
    input:
        rows=ens_rows("ensemble"),
        samples=ens_rows("ensemble_samples"),
    output:
        table=f"{RES}/ensemble.tsv",
        samples=f"{RES}/ensemble_samples.tsv",
    shell:
        "awk 'FNR > 1 || NR == 1' {input.rows} > {output.table} && "
        "awk 'FNR > 1 || NR == 1' {input.samples} > {output.samples}"


def ens_spec():
    return {"table": f"{RES}/ensemble.tsv", "samples": f"{RES}/ensemble_samples.tsv",
            "out": FIG, "page": PAGE, "config": NAME, "bin": BIN, "paper": cfg("paper", default={}),
            "p0_sweep": cfg("p0_sweep"), "levels": ENS_LEVELS, "sizes": ENS_SIZES,
            "n_samples": len(ENS_SEEDS), "protocol": ENS.get("protocol") or {}}


rule ensemble_report:
    input:
        f"{RES}/ensemble.tsv",
        f"{RES}/ensemble_samples.tsv",
        script_inputs("ensemble.py"),
    output:
        PAGE,
        f"{FIG}/ensemble_q_vs_d.png",
        f"{FIG}/ensemble_q_vs_d.pdf",
        f"{FIG}/ensemble_q_star_vs_N.png",
        f"{FIG}/ensemble_q_star_vs_N.pdf",
    log: f"{RES}/logs/ensemble_report.log"
    params:
        spec=spec(ens_spec())
    resources: **res("figure")
    shell: figure_rule_shell("ensemble.py")
