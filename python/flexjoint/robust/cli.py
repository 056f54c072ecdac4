"""``python -m flexjoint robust {evaluate,tune,run,bench}``: the robust study's command line.

    python -m flexjoint robust evaluate [--set FILE] [--gains FILE] [--gain-sets paper,nominal-tuned,...]
                                        [--controllers ndc,ppi,smc] [--full | --samples N]
    python -m flexjoint robust tune     [--starts paper,nominal-tuned] [--tune-controllers ndc,ppi] [--maxfev N]
    python -m flexjoint robust run      both: the main command's part (scripts/run.sh)
    python -m flexjoint robust certify  [--gain-sets ...] [--tuned-from tuning.json] [--certify-cells N]
                                        stability over the whole box, per gain set (docs/certificate.md)
    python -m flexjoint robust bench    evaluations/s serial and on LocalClusters, per-task overhead

Execution (every command): a LocalCluster on 127.0.0.1 with one worker per core by default
(``--workers N``), an existing cluster with ``--scheduler tcp://HOST:PORT`` (or
$DASK_SCHEDULER_ADDRESS), or ``--serial`` in this process.
"""

from __future__ import annotations

import argparse
import json
import sys

from .study import Options


def _names(text: str) -> tuple:
    return tuple(x.strip() for x in text.split(",") if x.strip())


def _common(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("uncertainty set and sample")
    g.add_argument(
        "--set",
        dest="set_file",
        help="uncertainty-set file, TOML or JSON (default: the package's data/uncertainty-default.toml)",
    )
    g.add_argument(
        "--full",
        action="store_true",
        help="the full study (the file's full_samples, full_tune_samples; 600 evaluations per tuning)",
    )
    g.add_argument("--samples", type=int, help="sample size (besides the nominal plant and the corners)")
    g.add_argument("--horizon", type=float, help="override the experiment's horizon, s")
    g.add_argument("--h", type=float, help="override the communication step, s")
    g = p.add_argument_group("execution")
    g.add_argument(
        "--scheduler",
        help="address of an existing Dask scheduler, tcp://HOST:PORT "
        "(default: $DASK_SCHEDULER_ADDRESS, else a LocalCluster)",
    )
    g.add_argument("--workers", type=int, help="LocalCluster worker processes (default: one per core)")
    g.add_argument("--serial", action="store_true", help="no cluster: every batch in this process")
    g.add_argument("--batch", dest="batch_size", type=int, default=32, help="evaluations per task (default 32)")
    g.add_argument(
        "--engine",
        choices=("auto", "native", "python"),
        default="auto",
        help="co-simulation loop on the workers (default auto: $FLEXJOINT_ENGINE if set, else native "
        "where its library, shipped to the workers with the FMUs, loads)",
    )
    g.add_argument("--connect-timeout", type=float, default=10.0, help="s to reach --scheduler (default 10)")
    g = p.add_argument_group("output")
    g.add_argument("--out", help="output folder (default <repo>/results/robust)")
    g.add_argument("--no-figures", dest="figures", action="store_false", help="skip the PNG figures")
    g.add_argument("--quiet", action="store_true", help="no progress output")


def _evaluate_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("gain sets")
    g.add_argument(
        "--gain-sets", type=_names, help="built-in sets: paper, nominal-tuned, sliding-study (default all three)"
    )
    g.add_argument("--gains", dest="gains_file", help="TOML/JSON file of further gain sets")
    g.add_argument("--controllers", type=_names, help="controller modes: ndc, ppi, smc (default all)")
    g.add_argument(
        "--nominal-from", help="the reproduction's summary.json for nominal-tuned (default <repo>/results/summary.json)"
    )


def _certify_options(p: argparse.ArgumentParser, step: bool) -> None:
    g = p.add_argument_group("certificate over the box (docs/certificate.md)")
    g.add_argument("--certify-cells", type=int, help="the certifier's budget of cells per gain set (default 8000)")
    if step:
        g.add_argument("--no-certify", dest="certify", action="store_false", default=None, help="skip the certifier")
    else:
        g.add_argument(
            "--tuned-from",
            help="a robust study's tuning.json: its robust sets are certified too (default <out>/tuning.json if there)",
        )


def _tune_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("robust tuning")
    g.add_argument("--starts", type=_names, help="start gain sets: paper, nominal-tuned (default both)")
    g.add_argument("--tune-controllers", type=_names, help="controllers to tune (default ndc,ppi)")
    g.add_argument("--tune-samples", type=int, help="the tuning set's sample size besides the corners")
    g.add_argument("--maxfev", type=int, help="evaluations per tuning (default 200, 600 with --full)")
    g.add_argument("--min-decay", type=float, default=0.1, help="stability margin σ at every plant, 1/s (default 0.1)")


def options(a: argparse.Namespace) -> Options:
    o = Options()
    for k, v in vars(a).items():
        if k in Options.__dataclass_fields__ and v is not None:
            setattr(o, k, v)
    return o


def cmd_study(a) -> int:
    from .study import run

    tune = a.robust_command in ("tune", "run")
    evaluate_sets = a.robust_command in ("evaluate", "run")
    o = options(a)
    result = run(o, tune=tune, evaluate_sets=evaluate_sets)
    _repack_ssp(o)
    s = result["summaries"]
    print(
        f"report: {result['files']['report']}  ({len(result['records'])} evaluations, "
        f"{result['timing']['total_s']:.1f} s)"
    )
    for row in s:
        print(
            f"  {row['gain_set']:>28} {row['controller']:<17} worst SSE {row['worst_sse']:.5g}  "
            f"stable {100 * row['fraction_stable']:.1f} %"
        )
    return 0


def cmd_certify(a) -> int:
    from .certify import verdict_text
    from .study import certify_only

    o = options(a)
    result = certify_only(o)
    _repack_ssp(o)
    print(f"certificates: {result['files']['dir']}/certificate.json  ({result['timing']['total_s']:.1f} s)")
    for c in result["certificates"]:
        print(f"  {c['gain_set']:>28} {c['controller']:<17} {verdict_text(c)}")
    return 0


def _repack_ssp(o) -> None:
    """The SSP packages in dist/ssp again, now with the tuned-robust-* sets and their certificates
    (docs/ssp.md), when the study wrote results/robust/certificate.json (their descriptions name it)."""
    from pathlib import Path

    from ..paths import DIST, RESULTS

    cert = Path(o.out) / "certificate.json"
    if not (cert.is_file() and Path(o.out).resolve() == (RESULTS / "robust").resolve() and (DIST / "ssp").is_dir()):
        return
    from ..ssp.fmu_info import SspError
    from ..ssp.write import build_all

    try:
        for path in build_all(DIST, DIST / "ssp", RESULTS / "summary.json", cert):
            print(f"ssp package: {path}")
    except SspError as e:  # e.g. the FMUs not built: the study itself is done
        print(f"ssp packages not written: {e}", file=sys.stderr)


def cmd_bench(a) -> int:
    from .bench import benchmark

    print(
        json.dumps(
            benchmark(
                plants=a.plants,
                reps=a.reps,
                out=a.out,
                quiet=a.quiet,
                engine=a.engine,
                batch_size=a.batch_size,
                tasks=a.tasks,
            ),
            indent=1,
        )
    )
    return 0


def add_parser(sub) -> None:
    r = sub.add_parser(
        "robust",
        help="robust gains over plant uncertainty (Monte Carlo, worst-case tuning, Dask)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    rs = r.add_subparsers(dest="robust_command", required=True)
    e = rs.add_parser(
        "evaluate", help="gain sets over the uncertainty set: SSE, overshoot, settling, torque, stability"
    )
    _common(e)
    _evaluate_options(e)
    t = rs.add_parser("tune", help="Nelder-Mead on the worst-case SSE with stability at every plant")
    _common(t)
    _tune_options(t)
    t.add_argument("--nominal-from", help="the reproduction's summary.json (start nominal-tuned)")
    u = rs.add_parser("run", help="evaluate and tune, one report (the main command's part)")
    _common(u)
    _evaluate_options(u)
    _tune_options(u)
    for p in (e, t, u):
        p.set_defaults(func=cmd_study)
    for p in (e, t, u):
        _certify_options(p, step=True)
    c = rs.add_parser("certify", help="stability certified over the whole uncertainty box, per gain set")
    _common(c)
    _evaluate_options(c)
    _certify_options(c, step=False)
    c.set_defaults(func=cmd_certify)
    b = rs.add_parser("bench", help="evaluations/s serial, LocalCluster 1 and 2 workers; per-task overhead")
    b.add_argument("--plants", type=int, default=400, help="plants per measurement (default 400)")
    b.add_argument("--reps", type=int, default=3, help="interleaved repetitions, medians kept (default 3)")
    b.add_argument("--tasks", type=int, default=400, help="empty tasks for the overhead (default 400)")
    b.add_argument("--batch", dest="batch_size", type=int, default=32, help="evaluations per task (default 32)")
    b.add_argument("--engine", choices=("auto", "native", "python"), default="auto")
    b.add_argument("--out", help="write bench.json here (default <repo>/results/robust)")
    b.add_argument("--quiet", action="store_true")
    b.set_defaults(func=cmd_bench)


def main(argv: list[str] | None = None) -> int:
    """Standalone entry (``python -m flexjoint.robust.cli``); the same as ``python -m flexjoint robust``."""
    p = argparse.ArgumentParser(prog="python -m flexjoint")
    add_parser(p.add_subparsers(dest="command", required=True))
    args = p.parse_args(["robust", *(sys.argv[1:] if argv is None else argv)])
    try:
        return args.func(args)
    except (OSError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 1


__all__ = ["add_parser", "main", "options"]
