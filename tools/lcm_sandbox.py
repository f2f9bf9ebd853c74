#!/usr/bin/env python3
"""Runs a command in a private network namespace made for LCM.

LCM's default transport is UDP multicast, which would otherwise reach the
machine's network (and every other LCM user on it). Inside the sandbox only
a loopback device exists, multicast is routed over it, and LCM_DEFAULT_URL
is set with ttl=0 and a 4 MB receive buffer (large messages such as images
are dropped silently with the default buffer). Multi-process tests and the
demo run inside it; nested calls run the command directly.

    python3 tools/lcm_sandbox.py [--forward PORT]... [--] CMD [ARG...]

--forward PORT makes TCP port PORT inside the sandbox reachable at
127.0.0.1:PORT outside it (or the next free port, which is printed), so a
browser on the machine can open Meshcat served from inside. Needs root, or
unprivileged user namespaces, and iproute2's `ip`.
"""

from __future__ import annotations

import argparse
import os
import queue
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

LCM_URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
MARKER = "DRAKE_DIRECTOR_LCM_SANDBOX"
SETUP = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$@\""


def sandbox_argv(cmd: list[str]) -> list[str]:
    argv = ["unshare", "--net"]
    if os.geteuid() != 0:
        argv.append("--map-root-user")
    return argv + ["--", "bash", "-c", SETUP, "lcm-sandbox", *cmd]


class PortForwarder:
    """Accepts on 127.0.0.1:host_port here; connects to 127.0.0.1:port in
    the namespace of ``pid``, from a thread that has joined that namespace."""

    def __init__(self, pid: int, port: int):
        if not hasattr(os, "setns"):
            raise SystemExit("lcm_sandbox: --forward needs Python >= 3.12 (os.setns)")
        self.port = port
        self._requests: queue.Queue = queue.Queue()
        self._listener = socket.socket()
        self._listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        for candidate in range(port, port + 100):
            try:
                self._listener.bind(("127.0.0.1", candidate))
                break
            except OSError:
                continue
        else:
            raise SystemExit(f"lcm_sandbox: no free port in {port}..{port + 99} to forward {port}")
        self.host_port = self._listener.getsockname()[1]
        self._listener.listen(16)
        self._ns_fd = os.open(f"/proc/{pid}/ns/net", os.O_RDONLY)
        threading.Thread(target=self._connector, daemon=True).start()
        threading.Thread(target=self._accept, daemon=True).start()

    def _connector(self) -> None:
        os.setns(self._ns_fd, os.CLONE_NEWNET)  # this thread only
        while True:
            reply = self._requests.get()
            try:
                reply.put(socket.create_connection(("127.0.0.1", self.port), timeout=5))
            except OSError as e:
                reply.put(e)

    def _accept(self) -> None:
        while True:
            outer, _ = self._listener.accept()
            reply: queue.Queue = queue.Queue()
            self._requests.put(reply)
            inner = reply.get()
            if isinstance(inner, OSError):
                outer.close()
                continue
            inner.settimeout(None)
            for a, b in ((outer, inner), (inner, outer)):
                threading.Thread(target=_pump, args=(a, b), daemon=True).start()


def _pump(src: socket.socket, dst: socket.socket) -> None:
    try:
        while data := src.recv(65536):
            dst.sendall(data)
    except OSError:
        pass
    finally:
        for s in (src, dst):
            try:
                s.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass


def wait_for_namespace(pid: int, timeout: float = 5.0) -> None:
    own = os.stat("/proc/self/ns/net").st_ino
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            if os.stat(f"/proc/{pid}/ns/net").st_ino != own:
                return
        except FileNotFoundError:
            return
        time.sleep(0.005)
    raise SystemExit("lcm_sandbox: the network namespace did not come up")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--forward", type=int, action="append", default=[], metavar="PORT",
                        help="make this TCP port inside reachable on 127.0.0.1 outside")
    parser.add_argument("cmd", nargs=argparse.REMAINDER, help="the command to run")
    args = parser.parse_args(argv)
    cmd = args.cmd[1:] if args.cmd[:1] == ["--"] else args.cmd
    if not cmd:
        parser.error("give a command to run")
    env = dict(os.environ, LCM_DEFAULT_URL=LCM_URL, **{MARKER: "1"})
    if os.environ.get(MARKER) == "1":
        os.execvpe(cmd[0], cmd, env)
    for tool in ("unshare", "ip"):
        if shutil.which(tool) is None:
            raise SystemExit(f"lcm_sandbox: '{tool}' is missing; install util-linux and iproute2")
    proc = subprocess.Popen(sandbox_argv(cmd), env=env)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the terminal sends it to the child too
    signal.signal(signal.SIGTERM, lambda *_: proc.send_signal(signal.SIGTERM))
    if args.forward:
        wait_for_namespace(proc.pid)
        for port in args.forward:
            fwd = PortForwarder(proc.pid, port)
            print(f"lcm_sandbox: port {port} inside is http://127.0.0.1:{fwd.host_port} outside",
                  file=sys.stderr, flush=True)
    return proc.wait()


if __name__ == "__main__":
    sys.exit(main())
