"""tools/lcm_sandbox.py: a private network with multicast on loopback only."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
import urllib.request


from conftest import ROOT, SANDBOX_MARKER

TOOL = [sys.executable, str(ROOT / "tools" / "lcm_sandbox.py")]


def fresh_env() -> dict:
    """An environment that makes the tool build a new namespace even when
    the suite itself runs in one."""
    env = dict(os.environ)
    env.pop(SANDBOX_MARKER, None)
    env.pop("LCM_DEFAULT_URL", None)
    return env


def test_inside_there_is_only_loopback_with_multicast_and_a_4mb_lcm_buffer():
    out = subprocess.run(
        [*TOOL, "--", "bash", "-c", "ip -o link; echo; ip route; echo; echo $LCM_DEFAULT_URL"],
        env=fresh_env(), capture_output=True, text=True, timeout=60, check=True,
    ).stdout
    links, routes, url = out.strip().split("\n\n")
    assert [re.split(r":\s+", line)[1] for line in links.splitlines()] == ["lo"]
    assert "MULTICAST" in links and "UP" in links
    assert routes.strip() == "224.0.0.0/4 dev lo scope link"
    assert url.strip() == "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"


def test_exit_codes_pass_through():
    result = subprocess.run([*TOOL, "bash", "-c", "exit 7"], env=fresh_env(), timeout=60)
    assert result.returncode == 7


def test_nested_calls_run_the_command_in_the_same_sandbox():
    out = subprocess.run(
        [*TOOL, "--", "bash", "-c",
         f"readlink /proc/self/ns/net; {sys.executable} {ROOT / 'tools' / 'lcm_sandbox.py'} "
         "-- readlink /proc/self/ns/net"],
        env=fresh_env(), capture_output=True, text=True, timeout=60, check=True,
    ).stdout.split()
    assert len(out) == 2 and out[0] == out[1]
    assert out[0] != os.readlink("/proc/self/ns/net")


def test_a_forwarded_port_reaches_a_server_inside(tmp_path):
    (tmp_path / "index.html").write_text("hello from inside")
    port = 18431
    proc = subprocess.Popen(
        [*TOOL, "--forward", str(port), "--", sys.executable, "-m", "http.server", str(port),
         "--bind", "127.0.0.1", "--directory", str(tmp_path)],
        env=fresh_env(), stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
    )
    try:
        line = proc.stderr.readline()
        outside = int(re.search(r"http://127\.0\.0\.1:(\d+) outside", line).group(1))
        body = None
        for _ in range(100):
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{outside}/index.html", timeout=5) as r:
                    body = r.read().decode()
                break
            except OSError:
                time.sleep(0.05)
        assert body == "hello from inside"
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def test_without_a_command_it_says_what_to_do():
    result = subprocess.run([*TOOL], env=fresh_env(), capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert "give a command to run" in result.stderr
