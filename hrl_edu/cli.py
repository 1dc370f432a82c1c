"""The ``hrl-edu`` command.

    hrl-edu doctor                      check rendering, ffmpeg and versions
    hrl-edu envs                        list the environments
    hrl-edu train ALGO ENV --steps N --seed S --out DIR [--set key=value ...] [--resume]
    hrl-edu train --recipe NAME --seed S --out DIR [--steps N] [--set key=value ...]
    hrl-edu recipes                     the set-ups that learn, with their measured sustained success
    hrl-edu eval DIR --episodes N [--video FILE]
    hrl-edu sweep SPEC --out DIR [--backend local|ray] [--workers N] [--address ADDR]
    hrl-edu report DIR [--out DIR] [--metric M ...] [--threshold 0.9]
    hrl-edu report --compare NAME       an experiment's verdicts by the protocol; rewrites its README
    hrl-edu experiments                 the experiments (experiments/NAME/spec.yaml) and their runs
    hrl-edu run-experiment NAME [--workers N] [--sweep S]
"""

from __future__ import annotations

import argparse
import importlib.metadata
import platform
import sys
import time


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def doctor(args=None) -> int:
    """Print the GL backend, renderer string, ffmpeg, versions and a measured frame rate."""
    from hrl_edu import render, video

    ok = True
    print(f"python      {platform.python_version()} ({platform.platform()})")
    for dist in ("hrl-edu", "mujoco", "gymnasium", "torch", "numpy", "mediapy", "matplotlib"):
        print(f"{dist:<11} {_version(dist)}")
    choice = render.backend_choice()
    if choice.backend is None:
        print("GL backend  NONE")
        print(render._no_backend_message(choice.failures))
        return 1
    try:
        info = render.gl_info()
        print(f"GL backend  {info['backend']} (chosen by {info['chosen_by']})")
        print(f"GL renderer {info.get('renderer', '?')} / {info.get('version', '?')}")
    except Exception as exc:
        print(f"GL backend  {choice.backend} FAILED to make a context: {type(exc).__name__}: {exc}")
        print(render.INSTALL_HELP)
        return 1
    exe = video.ffmpeg_path()
    print(f"ffmpeg      {exe or 'NOT FOUND (videos cannot be written: apt-get install ffmpeg)'}")
    ok &= exe is not None
    try:
        fps = measure_fps()
        print(f"render      {fps:.0f} frames/s (PointFourRooms, 320x240, cheap settings)")
    except Exception as exc:
        print(f"render      FAILED: {type(exc).__name__}: {exc}")
        return 1
    print("OK" if ok else "PROBLEMS (see above)")
    return 0 if ok else 1


def measure_fps(env_id: str = "hrl_edu/PointFourRooms-v0", frames: int = 100, **kwargs) -> float:
    """Frames per second of ``env.render()`` (after a warm-up frame)."""
    import gymnasium as gym
    import numpy as np

    import hrl_edu  # noqa: F401  (registers the envs)

    env = gym.make(env_id, render_mode="rgb_array", **kwargs)
    env.reset(seed=0)
    img = env.render()
    if img.std() == 0:
        raise RuntimeError("rendered frame is blank (a single colour): see README, troubleshooting")
    t = time.perf_counter()
    for _ in range(frames):
        env.step(np.zeros(env.action_space.shape, dtype=env.action_space.dtype))
        env.render()
    fps = frames / (time.perf_counter() - t)
    env.close()
    return fps


def list_envs(args=None) -> int:
    import gymnasium as gym

    from hrl_edu import envs

    for env_id in envs.env_ids():
        spec = gym.spec(env_id)
        env = gym.make(env_id)
        space = env.observation_space
        print(
            f"{env_id:<32} obs {space['observation'].shape[0]:>3}  goal {space['desired_goal'].shape[0]}  "
            f"action {env.action_space.shape[0]}  steps {spec.max_episode_steps}"
        )
        env.close()
    return 0


def _parse_sets(pairs: list[str]) -> dict[str, str]:
    out = {}
    for pair in pairs or []:
        if "=" not in pair:
            raise SystemExit(f"--set expects key=value; got {pair!r}")
        key, value = pair.split("=", 1)
        out[key.strip()] = value.strip()
    return out


def _parse_env_kwargs(pairs: list[str]) -> dict:
    """``KEY=VALUE`` pairs; VALUE is read as JSON (numbers, lists, true/false), else kept as a string."""
    import json

    out = {}
    for key, value in _parse_sets(pairs).items():
        try:
            out[key] = json.loads(value)
        except json.JSONDecodeError:
            out[key] = value
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="hrl-edu", description="hierarchical RL, one idea per module")
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("doctor", help="check rendering, ffmpeg, versions")
    sub.add_parser("envs", help="list the environments")
    sub.add_parser("recipes", help="the set-ups that learn, their budget and measured sustained success")
    tr = sub.add_parser("train", help="train an agent into a run directory")
    tr.add_argument("algo", nargs="?", help="an algorithm (hrl_edu.algorithms); not with --recipe")
    tr.add_argument("env", nargs="?", help="an env id; not with --recipe")
    tr.add_argument("--recipe", default=None, help="a set-up by name (`hrl-edu recipes`): algo, env, env "
                    "arguments, preset, settings and budget; --steps, --set and --env-kwarg go on top")
    tr.add_argument("--steps", type=int, default=None, help="env steps (default: the algorithm's)")
    tr.add_argument("--seed", type=int, default=0)
    tr.add_argument("--out", required=True, help="run directory")
    tr.add_argument("--levels", type=int, default=None, help="hierarchy levels (hac and its variants)")
    tr.add_argument("--preset", default=None, help="named hyperparameter preset")
    tr.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a config field")
    tr.add_argument("--env-kwarg", action="append", default=[], metavar="KEY=VALUE",
                    help="an argument of the env's constructor (VALUE in JSON, else a string), e.g. body=heavy")
    tr.add_argument("--resume", action="store_true", help="continue the run in --out")
    tr.add_argument("--quiet", action="store_true", help="no progress bar")
    ev = sub.add_parser("eval", help="evaluate a run directory greedily")
    ev.add_argument("run_dir")
    ev.add_argument("--episodes", type=int, default=20)
    ev.add_argument("--seed", type=int, default=12345)
    ev.add_argument("--video", default=None, help="write an mp4 of the first episodes here")
    sw = sub.add_parser("sweep", help="run configs x seeds from a YAML/JSON spec (resumable)")
    sw.add_argument("spec", help="the spec file (see hrl_edu/sweep.py for its format)")
    sw.add_argument("--out", required=True, help="sweep directory: one run directory per run, and manifest.json")
    sw.add_argument("--backend", choices=("local", "ray"), default="local")
    sw.add_argument("--workers", type=int, default=None, help="runs at once (default: the cores, or the Ray CPUs)")
    sw.add_argument("--address", default=None, help="a running Ray cluster (HOST:PORT, ray://HOST:10001, auto)")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sl = sub.add_parser("slim", help="make a run's checkpoint.pt evaluation-only (no optimisers or target networks)")
    sl.add_argument("run_dir", nargs="+")
    dg = sub.add_parser("diagnose", help="read a run's per-level instruments: saturation, critic, relabels")
    dg.add_argument("run_dir")
    rp = sub.add_parser("report", help="statistics over seeds, curves and steps-to-threshold for a dir of runs")
    rp.add_argument("run_dir", nargs="?", help="a sweep directory, or any directory of run directories")
    rp.add_argument("--compare", metavar="NAME", default=None,
                    help="an experiment (experiments/NAME, or 'all'): its verdicts by the protocol, and its README rewritten")
    rp.add_argument("--no-write", action="store_true", help="with --compare: print only, leave the README")
    rp.add_argument("--out", default=None, help="where to write report.csv and the plots (default: run_dir)")
    rp.add_argument("--metric", action="append", default=None, help="metric columns (default: eval_success_rate, eval_return)")
    rp.add_argument("--threshold", type=float, default=0.9, help="success rate for steps-to-threshold")
    rp.add_argument("--n-boot", type=int, default=10_000, help="bootstrap resamples")
    rp.add_argument("--seed", type=int, default=0, help="bootstrap seed")
    rp.add_argument("--no-plots", action="store_true")
    sub.add_parser("experiments", help="list the experiments (experiments/NAME/spec.yaml) and their runs")
    rx = sub.add_parser("run-experiment", help="train (or continue) an experiment's sweeps, every seed to its budget")
    rx.add_argument("name", help="an experiment's name (a folder of experiments/) or its spec.yaml")
    rx.add_argument("--workers", type=int, default=None, help="runs at once (default: the cores)")
    rx.add_argument("--sweep", default=None, help="only this sweep of the experiment")
    rx.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)

    if args.command == "doctor":
        return doctor(args)
    if args.command == "envs":
        return list_envs(args)
    from hrl_edu import train

    try:
        if args.command == "recipes":
            from hrl_edu import recipes

            print(recipes.table())
            return 0
        if args.command == "train":
            overrides = _parse_sets(args.set)
            if args.levels is not None:
                overrides["levels"] = str(args.levels)
            kwargs = {"steps": args.steps, "overrides": overrides, "preset": args.preset,
                      "env_kwargs": _parse_env_kwargs(args.env_kwarg)}
            if args.recipe is not None:
                from hrl_edu import recipes

                if args.algo is not None or args.env is not None:
                    raise ValueError(f"--recipe {args.recipe} names the algorithm and the env; got also "
                                     f"{' '.join(a for a in (args.algo, args.env) if a)}")
                kwargs = recipes.train_kwargs(args.recipe, **kwargs)
            elif args.algo is None or args.env is None:
                raise ValueError("train needs ALGO and ENV, or --recipe NAME (`hrl-edu recipes` lists them)")
            else:
                kwargs.update(algo=args.algo, env_id=args.env)
            train.train(seed=args.seed, out=args.out, resume=args.resume, progress=not args.quiet, **kwargs)
            return 0
        if args.command == "eval":
            result = train.evaluate_run(args.run_dir, episodes=args.episodes, seed=args.seed, video=args.video)
            print(" ".join(f"{k}={v:.3f}" if isinstance(v, float) else f"{k}={v}" for k, v in result.items()))
            return 0
        if args.command == "slim":
            for run_dir in args.run_dir:
                before, after = train.slim_checkpoint(run_dir)
                print(f"{run_dir}/checkpoint.pt: {before / 1e6:.2f} MB -> {after / 1e6:.2f} MB (evaluation only: "
                      "load_run and `hrl-edu eval` read it; training cannot continue from it)")
            return 0
        if args.command == "sweep":
            from hrl_edu import sweep

            if args.workers is not None and args.workers < 1:
                raise ValueError(f"--workers must be >= 1; got {args.workers}")
            try:
                manifest = sweep.run_sweep(args.spec, args.out, backend=args.backend, workers=args.workers,
                                           address=args.address, progress=not args.quiet)
            except KeyboardInterrupt:
                print("hrl-edu sweep: interrupted; run the same command again to continue", file=sys.stderr)
                return 130
            return 1 if sweep.summary(manifest).get("failed") else 0
        if args.command == "diagnose":
            from hrl_edu import diagnostics

            print(diagnostics.diagnose(args.run_dir))
            return 0
        if args.command == "experiments":
            from hrl_edu import experiments

            for name in experiments.experiment_names():
                try:
                    exp = experiments.load_experiment(name)
                except experiments.ExperimentError as exc:
                    print(f"{name}: cannot be read: {exc}")
                    continue
                runs = [r for rs in exp.arms.values() for r in rs]
                done = sum(r.counted for r in runs)
                budgets = " / ".join(f"{b:,}" for b in sorted(set(exp.budgets.values()))) or "?"
                print(f"{name}: {exp.spec['question']}\n    {len(exp.arms)} arms, {done} of {len(runs)} runs in one piece at "
                      f"their budget ({budgets} env steps)")
            return 0
        if args.command == "run-experiment":
            from hrl_edu import experiments, sweep

            if args.workers is not None and args.workers < 1:
                raise ValueError(f"--workers must be >= 1; got {args.workers}")
            manifests = experiments.run(args.name, workers=args.workers, only=args.sweep, progress=not args.quiet)
            return 1 if any(sweep.summary(m).get("failed") for m in manifests.values()) else 0
        if args.command == "report" and args.compare is not None:
            from hrl_edu import experiments

            if args.run_dir is not None:
                raise ValueError(f"give a run directory ({args.run_dir}) or --compare NAME, not both")
            if args.compare == "all":
                for name in experiments.experiment_names():
                    print(experiments.format_compare(experiments.load_experiment(name)) + "\n")
                if not args.no_write:
                    print("wrote " + ", ".join(str(p) for p in experiments.write_all()))
                return 0
            exp = experiments.load_experiment(args.compare)
            print(experiments.format_compare(exp))
            if not args.no_write:   # the index quotes every experiment's answers, so it is rewritten too
                print(f"wrote {experiments.write_readme(exp)}, {experiments.write_index()}")
            return 0
        if args.command == "report":
            from hrl_edu import report

            if args.run_dir is None:
                raise ValueError("give a run directory, or --compare NAME for an experiment")

            result = report.report(args.run_dir, out=args.out, metrics=args.metric or report.DEFAULT_METRICS,
                                   threshold=args.threshold, n_boot=args.n_boot, seed=args.seed,
                                   plots=not args.no_plots)
            print(report.format_summary(result, args.threshold))
            print("wrote " + ", ".join(str(p) for p in result["files"]))
            return 0
    except (ValueError, FileNotFoundError, KeyError) as exc:
        print(f"hrl-edu {args.command}: error: {exc}", file=sys.stderr)
        return 2
    return 1


if __name__ == "__main__":
    sys.exit(main())
