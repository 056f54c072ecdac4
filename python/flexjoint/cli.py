"""Command line: simulate one experiment, tune one controller, analyse stability, reproduce paper 1.

    python -m flexjoint simulate  --controller ndc --experiment step [--gains Kp=10,Ki=2] [--csv F]
    python -m flexjoint simulate  --ssp dist/ssp/FlexibleJointAxis.ssp [--parameter-set paper1-table2-ppi]
                                  [--coupling jacobi]
    python -m flexjoint tune      --controller ppi --experiment sine --start generic [--stability-aware]
    python -m flexjoint stability --controller ndc --gains-from table3 --experiment sine
    python -m flexjoint bench     [--reproduction] [--no-rust] [--no-libcosim] [--reuse]
    python -m flexjoint reproduce [--quick] [--out results] [--maxfev 600] [--workers 2]
    python -m flexjoint robust    {evaluate,tune,run,bench} ...   (robust/cli.py)

FLEXJOINT_QUICK=1 makes `reproduce` use the reduced settings of --quick. --engine (or
FLEXJOINT_ENGINE) chooses the co-simulation loop: native (default), python or auto. --fmi 3 (or
FLEXJOINT_FMI=3; simulate, tune, stability) runs the loop on the FMI 3.0 edition of the FMUs
(dist/fmi3/), on either loop.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from .experiments import Experiment
from .paper import GAIN_NAMES, GENERIC, NDC, PPI, TABLE_2, TABLE_3

CONTROLLER_NAMES = {"ndc": NDC, "nonlineardamping": NDC, "ppi": PPI, "cascadeppi": PPI, "p-pi": PPI}


def _controller(text: str) -> str:
    try:
        return CONTROLLER_NAMES[text.lower()]
    except KeyError:
        raise argparse.ArgumentTypeError(f"unknown controller {text!r} (ndc or ppi)") from None


def _gains(text: str) -> dict:
    out = {}
    for item in filter(None, (x.strip() for x in text.split(","))):
        name, _, value = item.partition("=")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {item!r}") from None
    return out


def _experiment_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("experiment")
    g.add_argument("--experiment", choices=("step", "sine"), default="step")
    g.add_argument("--horizon", type=float, help="seconds (default 2 for the step, 4 for the sine)")
    g.add_argument("--amplitude", type=float, default=1.0, help="rad (default 1)")
    g.add_argument("--frequency", type=float, default=1.0, help="sine frequency, Hz (default 1)")
    g.add_argument("--h", type=float, default=1e-3, help="communication step, s (default 1e-3)")
    g.add_argument("--C", type=float, default=0.0, help="shaft damping, N.m.s/rad (default 0)")
    g.add_argument("--m-link", type=float, default=0.0, help="link mass for gravity, kg (default 0: horizontal)")
    g.add_argument("--velocity-feedback", choices=("Motor", "Link"), default="Motor", help="P-PI inner loop")


def _gain_options(p: argparse.ArgumentParser, start: bool = False) -> None:
    p.add_argument("--controller", type=_controller, default=NDC, help="ndc or ppi (default ndc)")
    src = ("paper", "table2", "table3", "generic")
    p.add_argument(
        "--start" if start else "--gains-from",
        choices=src,
        default="paper",
        help="base gain set: paper = Table 2 for the step, Table 3 for the sine (default)",
    )
    p.add_argument("--gains", type=_gains, default={}, help="overrides, e.g. Kp=10,Ki=2")


def _exp(a) -> Experiment:
    return Experiment(a.experiment, a.amplitude, a.frequency, a.horizon, a.h, a.C, a.m_link, a.velocity_feedback)


def _base_gains(a, source: str) -> dict:
    if source == "generic":
        base = GENERIC[a.controller]
    elif source == "table2" or (source == "paper" and a.experiment == "step"):
        base = TABLE_2[a.controller]
    else:
        base = TABLE_3[a.controller]
    return {**base, **a.gains}


def _print_json(obj) -> None:
    from .formatting import json_clean

    print(json.dumps(json_clean(obj), indent=1))


def cmd_simulate_ssp(a) -> int:
    """The loop of an SSP package, wired from its SSD (docs/ssp.md): CSV + PNG, and the SSE."""
    import numpy as np

    from .ssp.fmu_info import SspError
    from .ssp.output import write_outputs
    from .ssp.run import simulate

    try:
        r = simulate(a.ssp, a.parameter_set, a.coupling, a.h_given, a.horizon, a.engine)
    except SspError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    paths = write_outputs(r, a.ssp, Path(a.out))
    out = {"package": str(a.ssp), "parameter_set": r.parameter_set, "coupling": r.coupling, "h": r.h,
           "stop_time": float(r.t[-1]), "files": [str(p) for p in paths]}  # fmt: skip
    pairs = [("reference.theta_ref", "plant.theta_l")] + [(f"reference{j}.theta_ref", f"arm.q{j}") for j in (1, 2)]
    for ref, y in pairs:
        if ref in r.columns and y in r.columns:
            out[f"sse_{y}"] = float(np.sum((r[ref][1:] - r[y][1:]) ** 2))
    _print_json(out)
    return 0


def cmd_simulate(a) -> int:
    if a.ssp is not None:
        if a.fmi is not None:
            print("error: --fmi chooses dist/ archives; an SSP package brings its own FMUs", file=sys.stderr)
            return 2
        return cmd_simulate_ssp(a)
    from .reproduce import evaluate

    exp = _exp(a)
    row, cols = evaluate(a.controller, _base_gains(a, a.gains_from), exp, a.long_factor)
    if a.csv and cols:
        import numpy as np

        names = list(cols)
        np.savetxt(
            a.csv,
            np.column_stack([cols[n] for n in names]),
            delimiter=",",
            header=",".join(names),
            comments="",
            fmt="%.10g",
        )
    row["stability"].pop("eigenvalues")
    _print_json(row)
    return 0


def cmd_stability(a) -> int:
    from .stability import analyse

    _print_json(analyse(a.controller, _base_gains(a, a.gains_from), _exp(a), a.long_factor).to_dict())
    return 0


def cmd_tune(a) -> int:
    from .reproduce import evaluate
    from .tuning import tune

    exp = _exp(a)
    names = GAIN_NAMES[a.controller] + (("kvff",) if a.controller == PPI and a.tune_kvff else ())
    result = tune(
        a.controller,
        exp,
        _base_gains(a, a.start),
        names=names,
        maxfev=a.maxfev,
        stability_aware=a.stability_aware,
        min_decay=a.min_decay,
        start_label=a.start,
        adaptive=a.adaptive,
        progress=not a.quiet,
    )
    row, _ = evaluate(a.controller, result.gains, exp, a.long_factor)
    out = {
        "tuning": {k: v for k, v in result.to_dict().items() if "history" not in k},
        "result": {k: v for k, v in row.items() if k != "stability"},
        "long_run": row["stability"]["long_run"],
    }
    if a.json:
        from .formatting import json_clean

        Path(a.json).write_text(json.dumps(json_clean({**out, "history": result.history}), indent=1))
    _print_json(out)
    return 0


def cmd_bench(a) -> int:
    from .bench import benchmark, compare

    if a.reuse:
        _print_json(benchmark(reps=a.reps, horizon=a.horizon, h=a.h))
    else:
        _print_json(
            compare(
                reps=a.reps, horizon=a.horizon, h=a.h, rust=a.rust, libcosim=a.libcosim, reproduction=a.reproduction
            )
        )
    return 0


def cmd_reproduce(a) -> int:
    from .reproduce import Settings, reproduce

    quick = a.quick or os.environ.get("FLEXJOINT_QUICK", "") not in ("", "0")
    given = {k: v for k, v in vars(a).items() if k in Settings.__dataclass_fields__ and v is not None}
    s = Settings.quick(**given) if quick else Settings(**given)
    timing = reproduce(s)
    print(f"report: {Path(s.out) / 'report.md'}  (wall time {timing['total_wall_s']:.1f} s)")
    # The SSP packages again, now with the tuned-<experiment>-<law> sets of this reproduction
    # (docs/ssp.md); only for the full run's summary in results/ (the sets' descriptions name
    # results/summary.json), in dist/ssp/ where the build put them.
    from .paths import RESULTS

    summary = Path(s.out) / "summary.json"
    if not quick and summary.is_file() and Path(s.out).resolve() == RESULTS.resolve():
        from .paths import DIST
        from .ssp.fmu_info import SspError
        from .ssp.write import build_all

        try:
            for path in build_all(DIST, DIST / "ssp", summary, RESULTS / "robust" / "certificate.json"):
                print(f"ssp package: {path}")
        except SspError as e:  # e.g. the FMUs not built: the reproduction itself is done
            print(f"ssp packages not written: {e}", file=sys.stderr)
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m flexjoint", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("simulate", help="run one experiment, print metrics and the stability verdict")
    _gain_options(s)
    _experiment_options(s)
    s.add_argument("--csv", help="write the trajectory here")
    s.add_argument("--long-factor", type=float, default=10.0, help="long run = factor × horizon (0: skip)")
    g = s.add_argument_group("SSP package (docs/ssp.md): the loop, parameters and experiment from its SSD")
    g.add_argument("--ssp", type=Path, help="an .ssp package, e.g. dist/ssp/FlexibleJointAxis.ssp")
    g.add_argument("--parameter-set", help="a set in its resources/ (default: the one the SSD binds)")
    g.add_argument(
        "--coupling",
        choices=("gauss-seidel", "jacobi", "jacobi-zero"),
        default="gauss-seidel",
        help="gauss-seidel: this master, OMSimulator; jacobi: libcosim, Ecos; jacobi-zero: fmpy",
    )
    g.add_argument("--step", dest="h_given", type=float, help="communication step (default: the set's)")
    g.add_argument("--out", default="results/ssp", help="directory of the CSV and PNG (default results/ssp)")
    _engine_option(s)
    _fmi_option(s)
    s.set_defaults(func=cmd_simulate)

    t = sub.add_parser("tune", help="Nelder-Mead on the SSE for one controller and experiment")
    _gain_options(t, start=True)
    _experiment_options(t)
    t.add_argument("--maxfev", type=int, default=600, help="evaluation budget (default 600)")
    t.add_argument("--stability-aware", action="store_true", help="penalise gain sets that are not stable")
    t.add_argument("--min-decay", type=float, default=0.1, help="stability margin σ, 1/s (default 0.1)")
    t.add_argument("--tune-kvff", action="store_true", help="P-PI: tune the velocity feedforward too")
    t.add_argument("--adaptive", action="store_true", help="scipy's adaptive Nelder-Mead parameters")
    t.add_argument("--long-factor", type=float, default=10.0, help="long run of the result = factor × horizon")
    t.add_argument("--json", help="write the result and the cost history here")
    t.add_argument("--quiet", action="store_true", help="no progress lines")
    _engine_option(t)
    _fmi_option(t)
    t.set_defaults(func=cmd_tune)

    a = sub.add_parser("stability", help="eigenvalues, Routh conditions, sampled loop and long run of a gain set")
    _gain_options(a)
    _experiment_options(a)
    a.add_argument("--long-factor", type=float, default=10.0, help="long run = factor × horizon (0: skip)")
    _engine_option(a)
    _fmi_option(a)
    a.set_defaults(func=cmd_stability)

    b = sub.add_parser(
        "bench", help="ms per 2 s closed-loop run: native and Python engines, the all-Rust loop, libcosim"
    )
    b.add_argument("--reps", type=int, default=30)
    b.add_argument("--horizon", type=float, default=2.0)
    b.add_argument("--h", type=float, default=1e-3)
    b.add_argument("--no-rust", dest="rust", action="store_false", help="skip the ABI benchmark (cargo)")
    b.add_argument("--no-libcosim", dest="libcosim", action="store_false", help="skip libcosim")
    b.add_argument(
        "--reproduction",
        action="store_true",
        help="also time the main command without the build, exact steps against DOP853 (minutes)",
    )
    b.add_argument("--reuse", action="store_true", help="instead: state restore vs fmi2Reset (the report's figures)")
    b.set_defaults(func=cmd_bench)

    r = sub.add_parser("reproduce", help="reproduce papers 1 and 2 and write the report (defaults: the full run)")
    r.add_argument("--out", help="output folder (default <repo>/results)")
    r.add_argument("--quick", action="store_true", help="reduced run (few evaluations, short horizons)")
    r.add_argument("--maxfev", type=int, help="evaluations per tuning (default 600)")
    r.add_argument("--workers", type=int, help="parallel processes (default 2)")
    r.add_argument("--step-horizon", type=float, help="s (default 2)")
    r.add_argument("--sine-horizon", type=float, help="s (default 4)")
    r.add_argument("--amplitude", type=float, help="rad (default 1)")
    r.add_argument("--frequency", type=float, help="sine frequency, Hz (default 1)")
    r.add_argument("--h", type=float, help="communication step, s (default 1e-3)")
    r.add_argument("--C", type=float, help="shaft damping, N.m.s/rad (default 0)")
    r.add_argument("--m-link", dest="m_link", type=float, help="link mass, kg (default 0)")
    r.add_argument("--long-factor", type=float, help="long run = factor × horizon (default 10)")
    r.add_argument(
        "--min-decay", type=float, help="stability margin σ of the stability-aware tunings, 1/s (default 0.1)"
    )
    r.add_argument("--no-figures", dest="figures", action="store_const", const=False, help="skip the PNG figures")
    r.add_argument("--quiet", action="store_const", const=True, help="no progress lines")
    r.add_argument(
        "--sliding-study",
        dest="sliding_study",
        choices=["full", "quick", "off"],
        help="paper 2's sliding-mode study (default full; quick with --quick)",
    )
    _engine_option(r)
    r.set_defaults(func=cmd_reproduce)

    from .robust.cli import add_parser as add_robust  # the robust study over plant uncertainty

    add_robust(sub)
    return p


def _engine_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--engine",
        choices=("native", "python", "auto"),
        help="co-simulation loop (default: $FLEXJOINT_ENGINE, else native)",
    )


def _fmi_option(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--fmi",
        type=int,
        choices=(2, 3),
        help="FMI edition of the FMUs: 2 (dist/*.fmu) or 3 (dist/fmi3/*.fmu, Python loop only); "
        "default: $FLEXJOINT_FMI, else 2. The stability analysis linearises the FMI 2 plant either way",
    )


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if getattr(args, "engine", None):
        os.environ["FLEXJOINT_ENGINE"] = args.engine  # also for the reproduction's worker processes
    if getattr(args, "fmi", None):
        os.environ["FLEXJOINT_FMI"] = str(args.fmi)  # read where the process's loop is made (experiments.py)
    if getattr(args, "long_factor", None) == 0:
        args.long_factor = None
    try:
        return args.func(args)
    except KeyboardInterrupt:
        return 130
    except (OSError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 1


__all__ = ["main", "parser"]
