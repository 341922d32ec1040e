# Copyright (c) 2026, orchard_nav maintainers
# SPDX-License-Identifier: BSD-3-Clause
"""Local runs never touch the user's master: with a master of the user's on
11311 (or, when that port is taken, on the port the shell's ROS_MASTER_URI
names) and a hostile shell (ROS_HOSTNAME that does not resolve, ROS_IP of
another machine), a rostest and a ROS client started through tools/env.sh as
tools/run-tests.sh and tools/demo.sh start them register nothing there: no
node, no topic, no parameter."""
import os
import signal
import socket
import subprocess
import tempfile
import time

import pytest
import rosgraph

REPO = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def _port_free(port):
    s = socket.socket()
    try:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        s.bind(("127.0.0.1", port))
        return True
    except OSError:
        return False
    finally:
        s.close()


def _free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


@pytest.fixture
def user_master():
    """A roscore standing for the user's: on 11311 when free, else a free port."""
    port = 11311 if _port_free(11311) else _free_port()
    uri = "http://127.0.0.1:%d" % port
    home = tempfile.mkdtemp(prefix="user_master_")
    env = dict(os.environ, ROS_MASTER_URI=uri, ROS_IP="127.0.0.1", ROS_HOME=home,
               ROS_LOG_DIR=os.path.join(home, "log"))
    env.pop("ROS_HOSTNAME", None)
    core = subprocess.Popen(["roscore", "-p", str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    master = rosgraph.Master("/user_master_probe", master_uri=uri)
    deadline = time.time() + 30.0
    while True:
        try:
            master.getSystemState()
            # rosout registers shortly after the master answers
            if any(n == "/rosout" for _, nodes in master.getSystemState()[0] for n in nodes):
                break
        except Exception:
            pass
        assert core.poll() is None, "roscore on %d exited" % port
        assert time.time() < deadline, "roscore on %d did not come up" % port
        time.sleep(0.2)
    try:
        yield port, master
    finally:
        os.killpg(core.pid, signal.SIGINT)
        try:
            core.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(core.pid, signal.SIGKILL)
            core.wait()


def _graph(master):
    """Nodes, topics and parameter names the master holds."""
    pubs, subs, srvs = master.getSystemState()
    nodes = {n for group in (pubs, subs, srvs) for _, ns in group for n in ns}
    topics = {t for t, _ in pubs} | {t for t, _ in subs}
    return nodes, topics, set(master.getParamNames())


def test_local_runs_register_nothing_with_the_users_master(user_master):
    port, master = user_master
    before = _graph(master)
    hostile = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port,
                   ROS_HOSTNAME="no-such-host.invalid", ROS_IP="203.0.113.7")
    script = """
source tools/env.sh
orchard_private_master
echo "env $ROS_MASTER_URI $ROS_IP $ROS_HOSTNAME"
rostest orchard_perception test_mount_tf.test > "$1/rostest.log" 2>&1
echo "rostest $?"
timeout 20 rostopic pub -1 /private_master_probe std_msgs/String probe > /dev/null 2>&1
echo "client $?"
"""
    logs = tempfile.mkdtemp(prefix="private_master_")
    run = subprocess.Popen(["bash", "-c", script, "bash", logs], cwd=REPO, env=hostile,
                           stdout=subprocess.PIPE, universal_newlines=True)
    seen_nodes, seen_topics, seen_params = set(before[0]), set(before[1]), set(before[2])
    while run.poll() is None:  # what registers while the run goes on, not only after it
        nodes, topics, params = _graph(master)
        seen_nodes |= nodes
        seen_topics |= topics
        seen_params |= params
        time.sleep(0.2)
    out = dict(line.split(" ", 1) for line in run.stdout.read().splitlines() if " " in line)
    uri, ip, hostname = out["env"].split()
    assert uri.startswith("http://127.0.0.1:") and not uri.endswith(":%d" % port)
    assert (ip, hostname) == ("127.0.0.1", "127.0.0.1")
    with open(os.path.join(logs, "rostest.log")) as f:
        log = f.read()
    assert out["rostest"].strip() == "0", log[-2000:]
    assert "SUMMARY" in log and "* RESULT: SUCCESS" in log, log[-2000:]
    # the client found no master at the private port instead of the user's
    assert out["client"].strip() != "0"
    after = _graph(master)
    assert seen_nodes == before[0] and after[0] == before[0]
    assert seen_topics == before[1] and "/private_master_probe" not in after[1]
    assert seen_params == before[2] and after[2] == before[2]


@pytest.mark.parametrize("tool", ["tools/run-tests.sh", "tools/run-long-tests.sh", "tools/demo.sh",
                                  "tools/bench.sh"])
def test_tools_use_a_private_master(tool):
    """Each tool that starts ROS processes moves ROS_MASTER_URI off the user's
    master right after sourcing env.sh (run_trials, rostest and the record
    scripts start masters of their own on ports they pick)."""
    with open(os.path.join(REPO, tool)) as f:
        lines = [line.strip() for line in f]
    k = lines.index('source "$(dirname "$0")/env.sh"')
    assert lines[k + 1] == "orchard_private_master"
