"""The balance controller in a process of its own, ticked by the sim.

Why: in one process the plant's step and the controller's tick take turns
on one core and evict each other's caches, so each runs several times
slower than alone. Here the controller has the other core and its caches
to itself, and with the robot's control delay it computes a tick while the
plant takes its next step (with no delay, the sim waits for the torques).
Either way the motion is the one the controller gives in the sim's process.

The handover has to be cheap: a system call here costs 15-45 us inside the
loop (the caches are cold) and waking a sleeping process about 65 us, next
to a tick of about 200 us. So the time, state and torques travel through a
block of memory the two processes share, each side announcing its part by
bumping a counter there, and each side watches the other's counter without
sleeping: the sim for the torques (briefly: a child that is late has most
likely lost its core, and on a busy machine the sim's watching could be what
keeps it from one; the sim then sleeps on a pipe the child writes to), the
child for the next tick while ticks come close together (the sim stepping as
fast as it can rather than keeping to real time) and it finds a core
whenever it wants one (else its watching takes one from the sim). Otherwise
the child sleeps on a pipe, and the sim writes a byte to wake it. The header
also counts the child's ticks, the time it spent on them and the time it
waited for a core (``load``), for the sim's status. Commands in, status
messages out and answers to questions go over child_process's connection,
read only when the shared block says there are some. Sharing the state needs
stores seen in program order (x86); elsewhere the state and torques go over
the connection too.
The child ends when the pipe closes: on ``close``, or with the sim's
process (a sim is never garbage: see WholeBodyController.close).
"""

from __future__ import annotations

import dataclasses
import mmap
import os
import platform
import select
import subprocess
import tempfile
import time
import weakref

import numpy as np

from drake_director.control.commands import Command, check_command
from drake_director.control.controller import BalanceController
from drake_director.control.plan_reports import ControllerStatus, Publish
from drake_director.robot.joint_map import JointMap
from drake_director.config.robot_config import RobotConfig
from drake_director.control.wall_account import ControllerLoad, thread_schedstat

ORDERED_STORES = platform.machine().lower() in ("x86_64", "amd64")
"""Whether this machine shows one process's stores to another in order."""
# The shared block's header, then the state, then the torques (float64).
(_REQUESTS, _REPLIES, _ASLEEP, _TIME, _COMMAND, _ITEMS_IN, _ITEMS_OUT, _OK, _SIM_ASLEEP, _TICKS, _BUSY,
 _CPU_WAIT, _MAX_TICK) = range(13)
_HEADER = 13
_TICK, _STATUS, _TIMINGS = 1.0, 2.0, 3.0
_SPIN_GAP = 1.2e-3
"""The child watches for the next tick only while ticks come closer than this [s]."""
_SIM_SPIN = 3e-4
"""How long [s] the sim watches for a tick's torques before it sleeps until the child says they are there
(a tick takes about 0.2 ms, and normally ends while the plant steps)."""
_SCHEDSTAT_TICKS = 50
"""The child reads its time waiting for a core every this many ticks."""
_CROWDED = 0.05
"""The child stops watching for ticks (until its next read) when it waited for a core more than this share
of the time since the last read: the machine has no core to spare, and its watching would take one from the sim."""
START_TIMEOUT = 120.0
"""How long [s] the sim waits for the controller's process to start."""
SILENT_TICKS = 10
"""Control periods of wall time without an answer after which a stopped (or dead) child is lost: with the
sim's tick and the report, within 20 ticks of its last answer. (Only a child the kernel says is stopped or
gone: one that runs, or waits for a core, is slow, not lost, until HANG_AFTER.)"""
HANG_AFTER = 2.0
"""Wall seconds without an answer after which a child is lost whatever it seems to be doing (a busy loop);
long, since a child that runs, or waits for a core, is most likely slow (a loaded machine), not hung."""
FIRST_TICK_TIMEOUT = 30.0
"""Wall seconds a new child's first tick may take before it is lost as hung (its first solve warms up)."""
CLOSE_TIMEOUT = 1.0
"""Wall seconds a closed child has to exit before it is killed."""


class ControllerLost(RuntimeError):
    """The controller's process died or stopped answering; the text says which, for the operator."""


def _process_state(pid: int) -> str:
    """The kernel's one-letter state of process ``pid`` (R, S, D, T, t, Z, X; "" if gone)."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as f:
            return f.read().rsplit(b")", 1)[1].split()[0].decode()
    except (OSError, IndexError):
        return ""


def _watch(buf: np.ndarray, k: int, seen: float, spin: float) -> bool:
    """Whether counter ``k`` passed ``seen`` within ``spin`` s of watching."""
    if buf[k] != seen:
        return True
    end = time.perf_counter() + spin
    while buf[k] == seen:
        if time.perf_counter() > end:
            return False
    return True


def _shared_block(fd: int, size: int) -> tuple[mmap.mmap, np.ndarray]:
    memory = mmap.mmap(fd, 8 * size)
    return memory, np.frombuffer(memory, dtype=np.float64)


class ControllerProcess:
    """A BalanceController in a child process, with BalanceController's
    interface: ``tick``, ``receive``, ``status`` and ``timings``.
    ``shared_state`` False sends the state and torques over the connection
    (the default where stores are not seen in order)."""

    def __init__(self, robot: RobotConfig, sim_joints: JointMap, publish: Publish | None, *,
                 shared_state: bool = ORDERED_STORES, **options):
        self._silent_after = SILENT_TICKS * robot.balance.control_period
        self._answered = 0
        """Replies received: the first may take long (see FIRST_TICK_TIMEOUT)."""
        from drake_director.comms.child_process import start_child  # a fresh interpreter: no threads inherited
        nx, nu = sim_joints.num_positions + sim_joints.num_velocities, len(sim_joints.actuated)
        size = _HEADER + nx + nu
        wake_r, self._wake = os.pipe()
        self._replied, replied_w = os.pipe()
        os.set_blocking(self._replied, False)
        os.set_blocking(replied_w, False)
        with tempfile.TemporaryFile(dir="/dev/shm" if os.path.isdir("/dev/shm") else None) as file:
            file.truncate(8 * size)
            self._memory, self._buf = _shared_block(file.fileno(), size)
            try:
                self._proc, self._conn = start_child(
                    "drake_director.control.controller_process:_serve", robot, sim_joints, publish is not None,
                    options, shared_state, file.fileno(), wake_r, replied_w, size, name="controller",
                    fds=(file.fileno(), wake_r, replied_w))
            finally:
                os.close(wake_r)
                os.close(replied_w)
        self._x = self._buf[_HEADER:_HEADER + nx]
        self._tau = self._buf[_HEADER + nx:]
        self._shared_state = shared_state
        self._sent = 0.0
        self._publish = publish
        self._pending: list[Command] = []
        self._in_flight = False
        self._torques: np.ndarray | None = None
        self._started = False
        self.asleep = 0.0
        """Seconds the sim slept waiting for torques (see load)."""
        self._closer = weakref.finalize(self, _close, self._proc, self._conn, self._wake, self._replied)

    # --- BalanceController's interface ------------------------------------------
    def tick(self, t: float, x: np.ndarray) -> np.ndarray:
        self.send(t, x)
        return self.collect()

    def send(self, t: float, x: np.ndarray) -> None:
        """Starts a tick and returns at once: ``collect`` gives its torques."""
        self._collect_in_flight()
        self._buf[_TIME] = t
        items = [self._pending] if self._pending else []
        if self._shared_state:
            self._x[:] = x
        else:
            items.append(np.asarray(x, dtype=float).tobytes())
        self._pending = []
        self._send(_TICK, items)
        self._in_flight = True

    def collect(self) -> np.ndarray | None:
        """The torques of the tick last sent, waiting for them (None: none
        was sent since the last collect)."""
        self._collect_in_flight()
        tau, self._torques = self._torques, None
        return tau

    def _collect_in_flight(self) -> None:
        if not self._in_flight:
            return
        self._in_flight = False
        replies = self._receive_replies()  # [status messages if any] (+ the torques)
        self._torques = self._tau.copy() if self._shared_state else np.frombuffer(replies.pop(), dtype=float)
        for channel, data in replies[0] if replies else ():
            self._publish(channel, data)

    def receive(self, command: Command) -> None:
        """A typed command, sent to the child with the next tick."""
        self._pending.append(check_command(command))

    @property
    def process(self) -> subprocess.Popen:
        """The child process."""
        return self._proc

    @property
    def status(self) -> ControllerStatus:
        """As of the last tick (without the tick times: see timings)."""
        self._collect_in_flight()
        self._send(_STATUS, [])
        return self._receive_replies()[0]

    def timings(self) -> dict:
        self._collect_in_flight()
        self._send(_TIMINGS, [])
        return self._receive_replies()[0]

    def load(self) -> ControllerLoad:
        """The child's ticks so far, the seconds it computed them and waited
        for a core (read without asking it), and the seconds the sim slept
        waiting for its torques."""
        buf = self._buf
        return ControllerLoad(int(buf[_TICKS]), float(buf[_BUSY]), float(buf[_CPU_WAIT]), self.asleep)

    def take_max_tick(self) -> float:
        """The longest tick [s] the child computed since the last call (read without asking it)."""
        longest, self._buf[_MAX_TICK] = float(self._buf[_MAX_TICK]), 0.0
        return longest

    def close(self) -> None:
        self._closer()

    def abandon(self) -> None:
        """Kills the child (lost: it is not asked to finish anything) and closes."""
        if self._proc.poll() is None:
            self._proc.kill()
        self._closer()

    def ready(self) -> bool:
        """Whether the child has built its controller, without waiting
        (raises, as wait_until_started, if it could not)."""
        if self._started:
            return True
        if self._proc.poll() is not None or self._conn.poll(0):
            self.wait_until_started()
            return True
        return False

    def wait_until_started(self) -> None:
        """Returns once the child has built its controller (the first tick
        waits for this anyway); raises if it could not."""
        if self._started:
            return
        self._started = True
        if not self._conn.poll(START_TIMEOUT):
            raise RuntimeError(f"the balance controller's process did not start within {START_TIMEOUT:.0f} s")
        ready = self._recv()
        if ready != "ready":
            raise RuntimeError(f"the balance controller's process did not start: {ready}")

    # --- the handover ------------------------------------------------------------
    def _send(self, command: float, items: list) -> None:
        """Hands the child a request: the shared block's header, and ``items``
        over the connection."""
        if not self._closer.alive:
            raise RuntimeError("the balance controller's process was closed; build the sim again")
        self.wait_until_started()
        buf = self._buf
        buf[_COMMAND] = command
        buf[_ITEMS_IN] = len(items)
        try:
            for item in items:
                self._conn.send(item)
            self._sent += 1.0
            buf[_REQUESTS] = self._sent  # after the state: stores are seen in order
            if buf[_ASLEEP]:
                os.write(self._wake, b"w")
        except OSError:
            raise ControllerLost(self._ended()) from None

    def _receive_replies(self) -> list:
        """Waits for the child's answer to the last request: the items it
        sends back."""
        buf = self._buf
        if not _watch(buf, _REPLIES, self._sent - 1.0, _SIM_SPIN):
            start = time.perf_counter()
            buf[_SIM_ASLEEP] = 1.0
            while buf[_REPLIES] != self._sent:
                # (A wake-up lost between the child's store and ours costs one timeout.)
                if select.select([self._replied], [], [], 1e-3)[0]:
                    if not os.read(self._replied, 4096):  # the child's end closed: it is gone
                        buf[_SIM_ASLEEP] = 0.0
                        raise ControllerLost(self._ended())
                elif self._proc.poll() is not None:
                    buf[_SIM_ASLEEP] = 0.0
                    raise ControllerLost(self._ended())
                else:
                    self._check_silence(time.perf_counter() - start)
            buf[_SIM_ASLEEP] = 0.0
            self.asleep += time.perf_counter() - start
        self._answered += 1
        replies = [self._recv() for _ in range(int(buf[_ITEMS_OUT]))]
        if not buf[_OK]:
            raise ControllerLost(f"the balance controller failed in its process:\n{replies[0]}")
        return replies

    def _recv(self):
        try:
            return self._conn.recv()
        except (EOFError, OSError):
            raise ControllerLost(self._ended()) from None

    def _check_silence(self, waited: float) -> None:
        """Raises ControllerLost when the child has not answered for
        SILENT_TICKS control periods and is stopped (or gone), or for
        HANG_AFTER whatever it is doing."""
        if waited < self._silent_after:
            return
        state = _process_state(self._proc.pid)
        if state in ("T", "t", "Z", "X", "") or waited > (HANG_AFTER if self._answered else FIRST_TICK_TIMEOUT):
            self._buf[_SIM_ASLEEP] = 0.0
            what = {"T": "stopped", "t": "stopped (traced)", "Z": "dead", "X": "dead", "": "gone"}.get(state, "hung")
            raise ControllerLost(f"the balance controller's process (pid {self._proc.pid}) is {what}: no torques "
                                 f"for {1e3 * waited:.0f} ms")

    def _ended(self) -> str:
        try:
            code = self._proc.wait(timeout=0.02)  # (a killed child is reaped at once: its signal says how)
        except subprocess.TimeoutExpired:
            code = None
        what = f"exit code {code}" if code is not None else "its connection closed"
        if code is not None and code < 0:
            what = f"killed by signal {-code}"
        return f"the balance controller's process (pid {self._proc.pid}) ended ({what})"


def _close(proc: subprocess.Popen, conn, wake: int, replied: int) -> None:
    from drake_director.comms.child_process import end_child
    os.close(wake)  # the child's pipe ends: it exits
    conn.close()
    end_child(proc, timeout=CLOSE_TIMEOUT)
    os.close(replied)


def _serve(conn, robot: RobotConfig, sim_joints: JointMap, publishes: bool, options: dict, shared_state: bool,
           fd: int, wake: int, replied: int, size: int) -> None:
    """The child: builds the controller, then answers ticks and questions
    until the sim closes the pipe."""
    memory, buf = _shared_block(fd, size)
    os.close(fd)
    outbox: list[tuple[str, bytes]] = []
    try:
        core = BalanceController(robot, sim_joints, (lambda c, d: outbox.append((c, d))) if publishes else None,
                                 **options)
    except Exception as e:  # noqa: BLE001 - the sim reports it at its first tick
        conn.send(f"{type(e).__name__}: {e}")
        return
    conn.send("ready")
    nx = core.state_size
    x, tau = buf[_HEADER:_HEADER + nx], buf[_HEADER + nx:]
    seen, gap = 0.0, np.inf
    answered = time.perf_counter()
    crowded, read_at, waited = False, answered, thread_schedstat()[1]
    while True:
        if not _watch(buf, _REQUESTS, seen, 2.0 * gap if gap < _SPIN_GAP and not crowded else 0.0):
            buf[_ASLEEP] = 1.0
            while buf[_REQUESTS] == seen:
                # (A wake-up lost between the sim's store and ours costs one timeout.)
                if select.select([wake], [], [], 1e-3)[0] and not os.read(wake, 4096):
                    return  # the sim closed the pipe
            buf[_ASLEEP] = 0.0
        seen += 1.0
        now = time.perf_counter()
        gap = now - answered if gap == np.inf else 0.8 * gap + 0.2 * (now - answered)
        try:
            items = [conn.recv() for _ in range(int(buf[_ITEMS_IN]))]
            command = buf[_COMMAND]
            if command == _TICK:
                state = x if shared_state else np.frombuffer(items.pop(), dtype=float)
                for order in items[0] if items else ():  # typed commands, decoded by the sim
                    core.receive(order)
                started = time.perf_counter()
                torques = core.tick(float(buf[_TIME]), state)
                took = time.perf_counter() - started
                buf[_BUSY] += took
                if took > buf[_MAX_TICK]:
                    buf[_MAX_TICK] = took
                buf[_TICKS] += 1.0
                if buf[_TICKS] % _SCHEDSTAT_TICKS == 0:
                    now, wait = time.perf_counter(), thread_schedstat()[1]
                    crowded = wait - waited > _CROWDED * (now - read_at)
                    read_at, waited = now, wait
                    buf[_CPU_WAIT] = wait
                replies = [list(outbox)] if outbox else []  # mostly none: no system call
                if shared_state:
                    tau[:] = torques
                else:
                    replies.append(torques.tobytes())
                outbox.clear()
            elif command == _STATUS:
                replies = [dataclasses.replace(core.status, tick_ms=[])]
            else:
                replies = [core.timings()]
            buf[_OK] = 1.0
        except (EOFError, OSError):
            return
        except Exception:  # noqa: BLE001 - the sim raises it, with this traceback
            import traceback
            outbox.clear()
            replies = [traceback.format_exc()]
            buf[_OK] = 0.0
        buf[_ITEMS_OUT] = len(replies)
        for item in replies:
            conn.send(item)
        buf[_REPLIES] = seen  # after the torques: stores are seen in order
        if buf[_SIM_ASLEEP]:
            try:
                os.write(replied, b"r")
            except BlockingIOError:
                pass  # the pipe is full of wake-ups already
        answered = time.perf_counter()
