"""``drake-director demo``: every process of a scenario on one machine.

The demo is a small supervisor: it starts each process (the simulated robot,
the planner and the operator UI, or with ``headless`` no UI and the sim drawing
itself in Meshcat), relays their output with a prefix, and prints the Meshcat
URL. Its processes' lifetimes follow the robot's (see ``LIFETIME_HELP``):

- the demo ends when the sim ends, on Ctrl-C, on SIGTERM, or after
  ``duration``, and then stops every process it started, by PID;
- an operator UI that exits or crashes does not stop the robot: the sim and
  planner keep running, the demo says so and prints the command that starts
  a UI again; a UI (or planner) that crashed after running a while is
  restarted, one that the operator closed (exit code 0) or that failed at
  start is not;
- a demo that is itself killed (SIGKILL, OOM) takes its processes with it:
  see ``orphan_guard_argv``.
"""

from __future__ import annotations

import os
import shlex
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # (the CLI imports this module for its help: no pydrake at import)
    from drake_director.config.scenario import Scenario

RESTART_AFTER = 30.0
"""A crashed process that had run at least this long [s] is restarted; one that
crashed sooner failed at start, and would only fail again."""
RESTART_DELAY = 2.0
"""Seconds between a crash and the restart (the old process's Meshcat port frees)."""

LIFETIME_HELP = (
    "The demo ends when the sim ends, on Ctrl-C or SIGTERM, or after --duration, and stops all its processes "
    "(also when the demo itself is killed). A UI that is closed or crashes does not stop the robot: the sim and "
    "planner keep running and the demo prints the command that starts a UI again; a UI or planner that crashed "
    f"after running {RESTART_AFTER:.0f} s is restarted, one closed by the operator or failing at start is not.")
"""For the demo's --help (cli.py)."""

_GUARD = """\
import ctypes, os, signal, sys
parent = int(sys.argv[1])
try:
    ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGTERM), 0, 0, 0)  # PR_SET_PDEATHSIG
except (OSError, AttributeError):
    pass  # not Linux: no parent-death signal (the demo's stop still ends it)
if os.getppid() != parent:
    sys.exit(f"{sys.argv[2:4]}: its parent ended while it started")
os.execv(sys.argv[2], sys.argv[2:])
"""


def orphan_guard_argv(argv: list[str]) -> list[str]:
    """``argv`` run so that the process gets SIGTERM when this one (the demo, or
    a tool) dies, however it dies (Linux's PR_SET_PDEATHSIG, which survives
    the exec into ``argv``).

    Why this way: a process group plus a watchdog needs a watchdog that
    outlives a SIGKILLed demo, i.e. another process; Popen's ``preexec_fn``
    runs Python between fork and exec, which may deadlock once the demo has
    threads (its output relays). Here a fresh interpreter sets the signal and
    execs; it checks that its parent is still the demo, since a demo that died
    first would never send it. The parent-death signal follows the thread
    that started the process: the demo starts them all from its main thread.
    The processes' own helpers (the sim's controller, the UI's 3D view and fit
    worker) end when their connection to their parent closes (child_process)."""
    return [sys.executable, "-c", _GUARD, str(os.getpid()), *argv]


@dataclass
class ProcessSpec:
    name: str
    argv: list[str]
    ends_demo: bool = False
    """Whether the demo ends with this process (the sim: the robot)."""


@dataclass
class Supervisor:
    specs: list[ProcessSpec]
    out: object = sys.stdout
    processes: dict[str, subprocess.Popen] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)
    _started_at: dict[str, float] = field(default_factory=dict)
    _restart_at: dict[str, float] = field(default_factory=dict)
    _reported: set[int] = field(default_factory=set)

    def start(self) -> None:
        """Starts every process (from the calling thread, which must outlive
        them: see orphan_guard_argv); a failure leaves the started ones to ``stop``."""
        for spec in self.specs:
            self._start(spec)

    def _start(self, spec: ProcessSpec) -> None:
        proc = subprocess.Popen(orphan_guard_argv(spec.argv), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, bufsize=1)
        self.processes[spec.name] = proc
        self._started_at[spec.name] = time.monotonic()
        threading.Thread(target=self._relay, args=(spec.name, proc), daemon=True).start()

    def _relay(self, name: str, proc: subprocess.Popen) -> None:
        for line in proc.stdout:
            self.say(f"[{name}] {line.rstrip()}")

    def say(self, text: str) -> None:
        with self._lock:
            print(text, file=self.out, flush=True)

    def first_exited(self) -> str | None:
        for name, proc in self.processes.items():
            if proc.poll() is not None:
                return name
        return None

    def supervise(self) -> int | None:
        """Handles the processes that exited since the last call (restarts or
        advice, see the module's doc); returns the demo's exit code once the
        demo should end, else None. Call it from the thread that called start."""
        now = time.monotonic()
        for spec in self.specs:
            if spec.name in self._restart_at and now >= self._restart_at[spec.name]:
                del self._restart_at[spec.name]
                self.say(f"drake-director demo: restarting the {spec.name}.")
                self._start(spec)
        for spec in self.specs:
            proc = self.processes.get(spec.name)
            if proc is None or proc.poll() is None or proc.pid in self._reported:
                continue
            self._reported.add(proc.pid)
            code = proc.returncode
            how = _how_it_ended(code)
            if spec.ends_demo:
                self.say(f"drake-director demo: the {spec.name} ended ({how}); stopping the rest.")
                return 1 if code < 0 else code
            ran = now - self._started_at[spec.name]
            running = [s.name for s in self.specs if s.name != spec.name and self.processes[s.name].poll() is None]
            text = (f"drake-director demo: the {spec.name} ended ({how}) after {ran:.0f} s; "
                    f"{' and '.join(running) or 'nothing'} keep{'s' if len(running) == 1 else ''} running; "
                    f"Ctrl-C stops the demo.")
            if code != 0 and ran >= RESTART_AFTER:
                self._restart_at[spec.name] = now + RESTART_DELAY
                text += f" Restarting the {spec.name} in {RESTART_DELAY:.0f} s."
            else:
                text += f" To start it again, run in another terminal:\n    {start_command(spec.argv)}"
            self.say(text)
        return None

    def stop(self, timeout: float = 10.0) -> None:
        """SIGTERM to each child, then SIGKILL to any that outlives timeout."""
        self._restart_at.clear()
        for proc in self.processes.values():
            if proc.poll() is None:
                proc.send_signal(signal.SIGTERM)
        deadline = time.monotonic() + timeout
        for proc in self.processes.values():
            try:
                proc.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()


def _how_it_ended(code: int) -> str:
    if code >= 0:
        return f"exit code {code}"
    try:
        return f"killed by {signal.Signals(-code).name}"
    except ValueError:
        return f"killed by signal {-code}"


def start_command(argv: list[str]) -> str:
    """A shell command that starts ``argv`` from another terminal, on this
    demo's LCM (inside the LCM sandbox: joining its network namespace)."""
    argv = list(argv)
    if argv[:3] == [sys.executable, "-m", "drake_director"]:
        script = Path(sys.executable).with_name("drake-director")
        argv = [str(script) if script.exists() else "drake-director", *argv[3:]]
    if os.environ.get("DRAKE_DIRECTOR_LCM_SANDBOX") == "1":
        enter = ["nsenter", "--target", str(os.getpid()), "--net"]
        if not _identity_uid_map():
            enter += ["--user", "--preserve-credentials"]
        argv = [*enter, "env", f"LCM_DEFAULT_URL={os.environ.get('LCM_DEFAULT_URL', '')}",
                "DRAKE_DIRECTOR_LCM_SANDBOX=1", *argv]
    return shlex.join(argv)


def _identity_uid_map() -> bool:
    try:
        return Path("/proc/self/uid_map").read_text().split() == ["0", "0", "4294967295"]
    except OSError:
        return True


def demo_processes(scenario: str, *, base: str, meshcat_port: int | None, headless: bool = True,
                   sequences: list[str] = ()) -> list[ProcessSpec]:
    """The sim and planner, and the UI unless headless; the Meshcat port goes
    to the UI's 3D view (headless: to the sim's own drawing)."""
    port = ["--meshcat-port", str(meshcat_port)] if meshcat_port is not None else []
    sim = [sys.executable, "-m", "drake_director", "sim", "--scenario", scenario, "--base", base]
    sim += ["--meshcat", *port] if headless else []
    planner = [sys.executable, "-m", "drake_director", "planner", "--scenario", scenario]
    specs = [ProcessSpec("sim", sim, ends_demo=True), ProcessSpec("planner", planner)]
    if not headless:
        ui = [sys.executable, "-m", "drake_director", "ui", "--scenario", scenario, *port]
        for name in sequences:
            ui += ["--sequence", name]
        specs.append(ProcessSpec("ui", ui))
    return specs


def demo_scenario(scenario: str, base: str = "floating") -> Scenario:
    """The world the demo's sim starts: the named scenario as its file has it
    (where its task sequence begins: the robot a few metres from the task's
    object, the object in the head camera's view)."""
    from drake_director.config.scenario import load_scenario

    return load_scenario(scenario, base=base)


def default_sequences(scenario: str) -> list[str]:
    """The task sequence named like the scenario, when there is one."""
    from drake_director.config.paths import TASK_SEQUENCES_DIR
    return [scenario] if (TASK_SEQUENCES_DIR / f"{scenario}.py").exists() else []


def run_demo(scenario: str, *, base: str = "floating", meshcat_port: int | None = None,
             duration: float | None = None, out=None, headless: bool = False,
             sequences: list[str] | None = None) -> int:
    from drake_director.ui.operator_ui import has_display

    out = out or sys.stdout
    demo_scenario(scenario, base)  # a bad scenario fails here, before any process starts
    if not headless and not has_display():
        print("drake-director demo: no display found (DISPLAY, WAYLAND_DISPLAY and QT_QPA_PLATFORM unset): "
              "running headless, without the operator UI.", file=out, flush=True)
        headless = True
    sequences = default_sequences(scenario) if sequences is None else sequences
    supervisor = Supervisor(demo_processes(scenario, base=base, meshcat_port=meshcat_port, headless=headless,
                                           sequences=sequences), out=out)
    stop = threading.Event()
    previous = {s: signal.signal(s, lambda *_: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)}
    print(f"drake-director demo: starting '{scenario}'; the Meshcat URL follows; Ctrl-C stops all.",
          file=out, flush=True)
    code = 0
    try:
        supervisor.start()
        deadline = None if duration is None else time.monotonic() + duration
        while not stop.is_set():
            ended = supervisor.supervise()
            if ended is not None:
                code = ended
                break
            if deadline is not None and time.monotonic() >= deadline:
                break
            stop.wait(0.2)
    finally:
        supervisor.stop()
        for s, handler in previous.items():
            signal.signal(s, handler)
    return code
