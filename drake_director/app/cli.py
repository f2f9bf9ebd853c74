"""The ``drake-director`` command: one subcommand per process of the system."""

from __future__ import annotations

import argparse
import logging
import sys

from drake_director.config.paths import DEMO_SCENARIO
from drake_director.config.typed_yaml import ConfigError


def _positive_or_zero(text: str) -> float:
    value = float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def _add_sim(sub) -> None:
    p = sub.add_parser(
        "sim",
        help="run the robot side: simulated robot and world, on LCM",
        description="Simulate a scenario's robot and world and serve the robot's LCM interface "
        "(state, joint commands, sim status, Drake viewer messages) until stopped.",
    )
    p.add_argument("--scenario", default=DEMO_SCENARIO,
                   help=f"scenario name in diagrams/ or a path to its YAML (default: {DEMO_SCENARIO})")
    p.add_argument("--base", choices=["floating", "harnessed"], help="override the scenario's robot base mode")
    p.add_argument("--realtime-rate", type=_positive_or_zero, default=1.0,
                   help="target sim seconds per wall second; 0 runs as fast as possible (default: 1)")
    p.add_argument("--meshcat", action="store_true", help="also draw the sim in Meshcat on 127.0.0.1")
    p.add_argument("--meshcat-port", type=int, help="Meshcat port (default: first free from 7000)")
    p.add_argument("--duration", type=_positive_or_zero, help="stop after this many sim seconds")
    p.add_argument("--trial", type=int, metavar="SEED",
                   help="the scenario's randomized trial SEED (what it varies is the scenario's own: the factory "
                   "its 'trials:' names)")
    p.add_argument("--lcm-url", help="LCM URL (default: $LCM_DEFAULT_URL)")
    p.set_defaults(run=_run_sim)


def _run_sim(args) -> int:
    from drake_director.sim.runner import SimOptions, run_sim

    return run_sim(
        SimOptions(
            scenario=args.scenario,
            base=args.base,
            realtime_rate=args.realtime_rate,
            meshcat=args.meshcat or args.meshcat_port is not None,
            meshcat_port=args.meshcat_port,
            duration=args.duration,
            lcm_url=args.lcm_url,
            trial=args.trial,
        )
    )


def _add_planner(sub) -> None:
    p = sub.add_parser(
        "planner",
        help="run the planning service: IK, reach, posture and footstep plans on LCM",
        description="Answer planner_request_t messages (reach, posture, footsteps) with "
        "planner_response_t until stopped; requests queue and are solved in turn.",
    )
    which = p.add_mutually_exclusive_group()
    which.add_argument("--robot", help="robot file to plan for")
    which.add_argument("--scenario", help=f"plan for this scenario's robot (default: {DEMO_SCENARIO}'s)")
    p.add_argument("--lcm-url", help="LCM URL (default: $LCM_DEFAULT_URL)")
    p.set_defaults(run=_run_planner)


def _run_planner(args) -> int:
    import signal
    import threading
    from pathlib import Path

    from drake_director.comms.lcm_handle import make_lcm
    from drake_director.config.paths import MODELS_DIR
    from drake_director.planning.service import PlannerService
    from drake_director.config.robot_config import load_robot_config

    if args.robot is not None:
        path = Path(args.robot)
        if not path.exists() and args.robot.startswith("models/"):
            path = MODELS_DIR / Path(args.robot).relative_to("models")
    else:
        from drake_director.config.scenario import load_scenario
        path = load_scenario(args.scenario or DEMO_SCENARIO).robot_path()
    robot = load_robot_config(path)
    service = PlannerService(robot, make_lcm(args.lcm_url))
    stop = threading.Event()
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda *_: stop.set())
    print(f"drake-director planner: {robot.name}; requests on {robot.channels.planner_request}, "
          f"responses on {robot.channels.planner_response}", flush=True)
    service.serve(stop)
    print(f"drake-director planner: stopped after {service.answered} responses ({service.busy_answers} of them "
          f"'busy'; {service.undecodable} undecodable requests ignored)", flush=True)
    return 0


def _add_ui(sub) -> None:
    p = sub.add_parser(
        "ui",
        help="run an operator instance: task panel, main window, Meshcat 3D view",
        description="Open the operator UI (task panel and main window over the shared-autonomy core) "
        "on LCM, with its own Meshcat 3D view on 127.0.0.1; several may run at once.",
    )
    p.add_argument("--scenario", default=DEMO_SCENARIO, help=f"scenario whose robot is operated (default: {DEMO_SCENARIO})")
    p.add_argument("--sequence", action="append", default=[], metavar="NAME",
                   help="task sequence to load in the task panel (repeatable)")
    p.add_argument("--meshcat-port", type=int, help="Meshcat port (default: first free from 7000)")
    p.add_argument("--duration", type=_positive_or_zero, help="quit after this many wall seconds")
    p.add_argument("--instance-id", help="this instance's id in the affordance sync (default: random)")
    p.add_argument("--lcm-url", help="LCM URL (default: $LCM_DEFAULT_URL)")
    p.set_defaults(run=_run_ui)


def _run_ui(args) -> int:
    from drake_director.app.ui_command import UiOptions, run_ui

    return run_ui(UiOptions(scenario=args.scenario, sequences=args.sequence, meshcat_port=args.meshcat_port,
                            lcm_url=args.lcm_url, duration=args.duration, instance_id=args.instance_id))


def _add_report(sub) -> None:
    p = sub.add_parser(
        "report",
        help="per-task timing of a run: robot time versus waiting for the operator",
        description="Read a run's task-event record (JSON, written by the core: core/task_record.py), print "
        "per task the time the robot and autonomy worked and the time its prompts waited for the operator, "
        "and write the timing plot (PNG).",
    )
    p.add_argument("record", help="a run's LCM log (the record travels in it) or its task record file (JSON)")
    p.add_argument("--plot", help="PNG to write (default: the record's name with .png)")
    p.set_defaults(run=_run_report)


def _run_report(args) -> int:
    from pathlib import Path

    from drake_director.core.task_record import RecordError, format_report, read_record, task_timing
    from drake_director.ui.timing_plot import plot_timing

    try:
        name, records = read_record(args.record)
    except RecordError as e:
        print(f"drake-director report: {e}", file=sys.stderr)
        return 2
    print(format_report(name, task_timing(records)))
    if records:
        plot = Path(args.plot) if args.plot else Path(args.record).with_suffix(".png")
        print(f"plot: {plot_timing(records, plot, f'task timing of {name}')}")
    return 0


def _add_run(sub) -> None:
    p = sub.add_parser(
        "run",
        help="run a task sequence headless with a scripted operator (sim, planner and core in one process)",
        description="Run a task sequence on the simulated robot with no UI: a scripted operator (an operator file: "
        "prompt answers, clicks, nudges, parameters) drives the task queue, the planner answers between sim "
        "steps, and the run repeats step for step. Writes the task-event record (kept up to date after every task "
        "event) and an LCM log (lcm-logger format) into a new directory per run, runs/NNNN-YYYYmmdd-HHMMSS, "
        "with runs/latest pointing at it (or into --out); `drake-director report` reads either. Ctrl-C ends the "
        "run where it is (exit 130) and keeps the record up to there.",
    )
    p.add_argument("sequence", help="task sequence name in task_sequences/")
    p.add_argument("--operator", required=True, metavar="FILE", help="operator file (YAML; see "
                   "drake_director/app/operator_script.py)")
    p.add_argument("--scenario", help="scenario name or file (default: the sequence's name)")
    p.add_argument("--trial", type=int, metavar="SEED",
                   help="the scenario's randomized trial SEED (the factory its 'trials:' names)")
    p.add_argument("--out", metavar="DIR", help="directory for record.json and run.lcmlog, new or empty "
                   "(default: a new runs/NNNN-YYYYmmdd-HHMMSS, runs/latest then points at it)")
    p.add_argument("--force", action="store_true", help="let --out name a directory that already holds a run "
                   "(its record and log are replaced)")
    p.add_argument("--sim-limit", type=_positive_or_zero, default=300.0,
                   help="give up after this much robot time [s] (default 300)")
    p.set_defaults(run=_run_run)


def _run_run(args) -> int:
    import signal
    import threading

    from drake_director.app.headless_run import HeadlessRun, RunDirError, RunSupportError, check_out_dir, new_run_dir
    from drake_director.app.operator_script import load_operator_script
    from drake_director.config.scenario import load_scenario

    script = load_operator_script(args.operator)
    try:
        if args.out is not None:
            check_out_dir(args.out, force=args.force)
    except RunDirError as e:
        print(f"drake-director run: {e}", file=sys.stderr)
        return 2
    scenario = load_scenario(args.scenario or args.sequence, trial=args.trial)
    if args.trial is not None:
        print(scenario.description)
    stop = threading.Event()

    def interrupt(*_) -> None:  # the first Ctrl-C ends the run cleanly, a second one at once
        stop.set()
        signal.signal(signal.SIGINT, signal.default_int_handler)

    on_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, interrupt) if on_main else None
    try:
        run = HeadlessRun(scenario, script, out_dir=args.out if args.out is not None else new_run_dir("runs"))
        try:
            result = run.run(args.sequence, sim_limit=args.sim_limit, stop=stop)
        except RunSupportError as e:
            print(f"drake-director run: {e}", file=sys.stderr)
            return 2
        finally:
            run.close()
    finally:
        if on_main:
            signal.signal(signal.SIGINT, previous)
    print(f"{args.sequence}: {result.state}{': ' + result.message if result.message else ''}")
    print(f"robot time {result.sim_time:.1f} s (wall {result.wall_time:.1f} s); operator actions "
          f"{result.action_count} ({', '.join(f'{k} {n}' for k, n in result.actions.items() if n)}), "
          f"modelled operator time {result.operator_time:.0f} s")
    for measured in result.measured.values():
        print(f"{measured} (read from the simulation)")
    print(f"record: {result.record}\nlog: {result.log}")
    for problem in result.problems:
        print(f"drake-director run: {problem}", file=sys.stderr)
    if result.interrupted:
        print("interrupted: the record and the log keep the run up to here")
        return 130
    return 0 if result.state == "finished" else 1


def _add_demo(sub) -> None:
    from drake_director.app.demo import LIFETIME_HELP

    p = sub.add_parser(
        "demo",
        help="start every process of a scenario on this machine",
        description="Start the processes of drake-director for a scenario on this machine "
        "(the simulated robot, the planner and the operator UI, whose Meshcat 3D view is on "
        "127.0.0.1). " + LIFETIME_HELP,
    )
    p.add_argument("scenario", nargs="?", default=DEMO_SCENARIO, help=f"scenario name in diagrams/ (default: {DEMO_SCENARIO})")
    p.add_argument("--base", choices=["floating", "harnessed"], default="floating",
                   help="robot base mode: floating stands under the balance controller, "
                   "harnessed hangs on joint servos (default: floating)")
    p.add_argument("--meshcat-port", type=int, help="Meshcat port (default: first free from 7000)")
    p.add_argument("--headless", action="store_true",
                   help="no operator UI: the sim draws itself in Meshcat instead (also when there is no display)")
    p.add_argument("--sequence", action="append", metavar="NAME",
                   help="task sequence for the UI's task panel (repeatable; default: the scenario's name, if "
                   "there is such a sequence)")
    p.add_argument("--duration", type=_positive_or_zero, help="stop after this many wall seconds")
    p.set_defaults(run=_run_demo)


def _run_demo(args) -> int:
    from drake_director.app.demo import run_demo

    return run_demo(args.scenario, base=args.base, meshcat_port=args.meshcat_port, duration=args.duration,
                    headless=args.headless, sequences=args.sequence)


def make_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="drake-director",
        description="Operator interface with shared autonomy for robots simulated or driven through Drake.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    _add_sim(sub)
    _add_planner(sub)
    _add_ui(sub)
    _add_report(sub)
    _add_run(sub)
    _add_demo(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = make_parser().parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO,
        format="%(levelname)s %(name)s: %(message)s",
    )
    try:
        return args.run(args)
    except ConfigError as e:
        print(f"drake-director {args.command}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
