# Where epivae and the paper differ (docs/results.md, "Where we differ from the paper, and why"):
# 1. the paper's relaxation method, explicit Euler with dt/eta = 1e-3 run for a fixed time T a
#    state, on projected p0 sweeps near the converged q* (continued from below) and at low p0 (q_min);
# 2. the generator's conventions at the paper's three quench rates, N = 256 screen;
# 3. P(n) of the data samples beside the ensemble's, in the style of Fig. S1 d-f.
# Included at the end of the Snakefile when the configuration has `paper_method:`
# (workflow/config/paper-method.yaml); the small outputs go to figures/paper-method/.

PM = config["paper_method"]
PM_SAMPLES = PM["samples"]
PM_SCREEN = config.get("generator_screen", {})
PM_PN = config.get("pn", {})

wildcard_constraints:
    sample = r"d[0-9.]+_N[0-9]+",
    kind = r"near|low",
    variant = r"[A-Za-z0-9.+-]+",
    preset = r"d[0-9.]+",
    seed = r"[0-9]+",


def pm_tissue(sample):
    s = PM_SAMPLES[sample]
    return os.path.join(ROOT, s["tissue"]) if "tissue" in s else f"{RES}/tissues/{sample}.h5"


def pm_near(sample, T):
    """The near-q* p0 sweep A:B:N of one sample and integration time: q* - below .. q* + above."""
    q, step = float(PM_SAMPLES[sample]["q_star"]), float(PM["runs"][sample][int(T)])
    lo, hi = q - float(PM["below"]), q + float(PM["above"])
    n = int(round((hi - lo) / step)) + 1
    return f"{lo:.6f}:{lo + (n - 1) * step:.6f}:{n}"


def pm_runs():
    return [(s, int(T)) for s, Ts in PM["runs"].items() for T in Ts]


def pm_euler(sample, T, kind):
    return f"{RES}/euler/{sample}_T{T}_{kind}.h5"


def pm_screen_file(variant, preset, seed):
    return f"{RES}/screen/{variant}_{preset}_s{seed}.h5"


def pm_screen_files():
    return [pm_screen_file(v, p, s) for v in PM_SCREEN.get("variants", {})
            for p in PM_SCREEN.get("presets", []) for s in PM_SCREEN.get("seeds", [])]


def paper_method_targets():
    out = [f"{FIG}/qstar_euler.md", f"{FIG}/qstar_euler.png"]
    if PM_SCREEN:
        out.append(f"{FIG}/generator_screen.md")
    if PM_PN:
        out.append(f"{FIG}/pn_vs_paper.png")
    return out


localrules: pm_report, pm_screen_report, pm_pn


rule pm_generate:
    input: tool=tool(GEN)
    output: f"{RES}/tissues/{{sample}}.h5"
    log: f"{RES}/logs/generate_{{sample}}.log"
    benchmark: f"{RES}/benchmarks/generate_{{sample}}.tsv"
    params: args=lambda wc: PM_SAMPLES[wc.sample]["generate"]
    resources: **res("generate")
    shell: "{GEN} {params.args} --progress -o {output} 2> {log}"


rule pm_euler_sweep:
    # explicit Euler for T time units a state (T/dt steps; a state reaching max force 1e-12
    # earlier stops there); the states are not converged by design, so the warnings go to the log
    input:
        data=lambda wc: pm_tissue(wc.sample),
        tool=tool(RELAX),
    output: f"{RES}/euler/{{sample}}_T{{T}}_{{kind}}.h5"
    log: f"{RES}/logs/euler_{{sample}}_T{{T}}_{{kind}}.log"
    benchmark: f"{RES}/benchmarks/euler_{{sample}}_T{{T}}_{{kind}}.tsv"
    params:
        sweep=lambda wc: pm_near(wc.sample, wc.T) if wc.kind == "near" else PM["low"],
        steps=lambda wc: int(round(float(wc.T) / float(PM["dt"]))),
    resources: **res("sweep")
    shell:
        "{RELAX} {input.data} --model projected --minimizer euler --dt {PM[dt]} "
        "--max-steps {params.steps} --p0-sweep {params.sweep} --quiet -o {output} 2> {log}"


rule pm_newton_low:
    # the converged reference of the low-p0 sweep (the tool's default minimizer, Newton)
    input:
        data=lambda wc: pm_tissue(wc.sample),
        tool=tool(RELAX),
    output: f"{RES}/newton/{{sample}}_low.h5"
    log: f"{RES}/logs/newton_{{sample}}_low.log"
    resources: **res("sweep")
    shell: "{RELAX} {input.data} --model projected --p0-sweep {PM[low]} --quiet -o {output} 2> {log}"


def pm_spec():
    return {"mode": "euler", "out": FIG, "config": NAME, "paper": cfg("paper", default={}),
            "mean_tol": PM["mean_tol"], "cell_tol": PM["cell_tol"], "dt": PM["dt"],
            "runs": [{"sample": s, "T": T, "q_star": PM_SAMPLES[s]["q_star"],
                      "near": pm_euler(s, T, "near"), "low": pm_euler(s, T, "low"),
                      "newton_low": f"{RES}/newton/{s}_low.h5",
                      "benchmarks": [f"{RES}/benchmarks/euler_{s}_T{T}_{k}.tsv" for k in ("near", "low")]}
                     for s, T in pm_runs()]}


rule pm_report:
    input:
        [pm_euler(s, T, k) for s, T in pm_runs() for k in ("near", "low")],
        [f"{RES}/newton/{s}_low.h5" for s in PM_SAMPLES],
        script_inputs("paper_method.py"),
    output: f"{FIG}/qstar_euler.md", f"{FIG}/qstar_euler.csv", f"{FIG}/qstar_euler.png"
    log: f"{RES}/logs/pm_report.log"
    params: spec=lambda wc: spec(pm_spec())
    resources: **res("figure")
    shell: figure_rule_shell("paper_method.py")


rule pm_screen_generate:
    input: tool=tool(GEN)
    output: f"{RES}/screen/{{variant}}_{{preset}}_s{{seed}}.h5"
    log: f"{RES}/logs/screen_{{variant}}_{{preset}}_s{{seed}}.log"
    benchmark: f"{RES}/benchmarks/screen_{{variant}}_{{preset}}_s{{seed}}.tsv"
    params:
        args=lambda wc: (f"--preset {wc.preset} --nx {PM_SCREEN['size']} --ny {PM_SCREEN['size']} "
                         f"--seed {wc.seed} {PM_SCREEN['variants'][wc.variant]}")
    resources: **res("generate")
    shell: "{GEN} {params.args} --quiet -o {output} 2> {log}"


rule pm_screen_report:
    input: pm_screen_files(), script_inputs("paper_method.py")
    output: f"{FIG}/generator_screen.md", f"{FIG}/generator_screen.csv"
    log: f"{RES}/logs/pm_screen_report.log"
    params:
        spec=lambda wc: spec({"mode": "screen", "out": FIG, "config": NAME,
                              "paper": cfg("paper", default={}), "screen": PM_SCREEN,
                              "files": {f"{v}|{p}|{s}": pm_screen_file(v, p, s)
                                        for v in PM_SCREEN["variants"] for p in PM_SCREEN["presets"]
                                        for s in PM_SCREEN["seeds"]}})
    resources: **res("figure")
    shell: figure_rule_shell("paper_method.py")


rule pm_pn:
    input:
        [os.path.join(ROOT, t) for t in PM_PN.get("tissues", {}).values()],
        script_inputs("paper_method.py"),
    output: f"{FIG}/pn_vs_paper.png", f"{FIG}/pn_vs_paper.pdf", f"{FIG}/pn_vs_paper.md"
    log: f"{RES}/logs/pm_pn.log"
    params:
        spec=lambda wc: spec({"mode": "pn", "out": FIG, "config": NAME,
                              "tissues": {k: os.path.join(ROOT, v) for k, v in PM_PN["tissues"].items()},
                              "ensemble": os.path.join(ROOT, PM_PN["ensemble"]),
                              "size": PM_PN.get("size", 1024)})
    resources: **res("figure")
    shell: figure_rule_shell("paper_method.py")
