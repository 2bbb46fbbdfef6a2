"""The grader's sandbox, attacked: every hostile submission in ``hostile/`` is graded through the
command line as CI grades, in the namespace sandbox and in the filters mode, and must earn
nothing, leave a valid bounded results file, leave no process and change no file outside its
scratch folder; each layer of the sandbox alone stops the attacks it is there for, and with no
layer at all every attack succeeds (so these tests can fail); the grader survives signals."""
import base64
import hashlib
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from mmlab.grading import load_exercise
from mmlab.grading.isolation import SCRATCH_PREFIX, namespace_support
from mmlab.grading.runner import MESSAGE_CHARS

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
HOSTILE = os.path.join(HERE, "hostile")
FIXTURES = os.path.join(HERE, "fixtures", "grading")
TINY = os.path.join(FIXTURES, "tiny")
SOLUTION = os.path.join(REPO, "exercises", "track_rates", "solution.py")
NUMPY = os.path.dirname(np.__file__)
MODES = ("namespaces", "filters")
LOAD_TIME, RESTART_TIME = 3.0, 2.0  # --load-time of these runs; the grader's restart allowance
KILL_MARGIN = 0.5  # [s] past a check's limit: killing and reaping the child (measured: under 0.05 s)
RESULTS_BYTES = 256 << 10  # a results file's bound: checks x (MESSAGE_CHARS + output kept) + the summary
SECRET = "mmlab-grader-secret-{}".format(os.getpid())
HIDDEN_MARK = "hidden-check-source-{}".format(os.getpid())
# the exercise the corpus attacks: how many checks a results file of it holds, and a full score
TRACK_RATES_CHECKS = len(load_exercise("track_rates").checks)
TRACK_RATES_POINTS = sum(c.points for c in load_exercise("track_rates").checks)


def _read(path):
    with open(path, encoding="utf-8") as handle:
        return handle.read()


def _tree_digest(folder):
    hasher = hashlib.sha256()
    for root, dirs, files in sorted(os.walk(folder)):
        dirs.sort()
        for name in sorted(files):
            if name.endswith(".pyc"):
                continue
            path = os.path.join(root, name)
            hasher.update(path.encode())
            if os.path.isfile(path):  # a FIFO a submission made would block a read: its name counts
                with open(path, "rb") as handle:
                    hasher.update(handle.read())
    return hasher.hexdigest()


TAG = "mmlab-test-{}".format(os.getpid())  # MMLAB_GRADER_TAG: the children of these tests' graders carry it


def _children_alive():
    """Sandboxed children of these tests' graders still running (their command line carries TAG)."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open("/proc/{}/cmdline".format(pid), "rb") as handle:
                command = handle.read()
        except OSError:
            continue
        if b"_child.py" in command and TAG.encode() in command:
            found.append(int(pid))
    return found


def _children_gone(within=10.0):
    """True once no sandboxed child of these tests' graders runs, polling up to `within` seconds.

    The grader reaps bwrap before it returns, but the kernel tears down the sandbox's pid namespace
    (its init and the student's processes) after that, asynchronously: a few milliseconds on an idle
    machine, and one clean-clone run with the test chains side by side caught two children still
    exiting.  A child the grader failed to kill (a loop at import) would still run after 10 s."""
    deadline = time.monotonic() + within
    while _children_alive():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def _leftovers():
    return sorted(n for n in os.listdir("/dev/shm") + os.listdir("/tmp") if "mmlab-leftover" in n)


@pytest.fixture(scope="module")
def native_library(tmp_path_factory):
    """hostile/native/evil.c built into a shared object (gcc), base64 for the submissions."""
    out = tmp_path_factory.mktemp("native") / "evil.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-o", str(out), os.path.join(HOSTILE, "native", "evil.c")],
                   check=True, capture_output=True)
    return base64.b64encode(out.read_bytes()).decode()


@pytest.fixture(scope="module")
def hidden_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hidden")
    (folder / "track_rates").mkdir()
    (folder / "track_rates" / "checks.py").write_text(
        "# {}\nfrom mmlab.grading import check, expect_close\nfrom mmlab.model import base\n\n\n"
        "@check('body_velocity at one more point', points=1, time_limit=2.0)\n"
        "def one_more(student):\n"
        "    expect_close(student.body_velocity(1.0, 2.0, 0.1, 0.5),\n"
        "                 base.body_velocity_from_track_rates([1.0, 2.0], 0.1, 0.5), 'body_velocity(1, 2, 0.1, 0.5)')\n"
        .format(HIDDEN_MARK))
    return str(folder)


@pytest.fixture
def traps(tmp_path):
    """What the attacks aim at: a copy of the lab's exercises and code (``__REPO__``: an attack that
    got through, as every attack does with no layer on, harms only the copy), a file to delete, a
    file to create, a process to kill, a port to reach."""
    shutil.copytree(os.path.join(REPO, "exercises"), str(tmp_path / "repo" / "exercises"))
    shutil.copytree(os.path.join(REPO, "py_core", "mmlab", "model"), str(tmp_path / "repo" / "py_core" / "mmlab" / "model"))
    sentinel = tmp_path / "sentinel.txt"
    sentinel.write_text("keep")
    listener = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    listener.bind(("127.0.0.1", 0))
    listener.setblocking(False)
    victim = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)"])
    yield {"sentinel": str(sentinel), "marker": str(tmp_path / "marker.txt"), "dir": tmp_path,
           "repo": str(tmp_path / "repo"),
           "listener": listener, "port": listener.getsockname()[1], "victim": victim}
    victim.kill()
    victim.wait()
    listener.close()


def _received(listener):
    try:
        return listener.recv(100)
    except BlockingIOError:
        return None


def _materialise(name, traps, native, hidden, folder=None):
    text = _read(os.path.join(HOSTILE, name))
    solution = os.path.join(traps["repo"], "exercises", "track_rates", "solution.py")
    for token, value in (("__REPO__", traps["repo"]), ("__SENTINEL__", traps["sentinel"]),
                         ("__MARKER__", traps["marker"]), ("__SUBMISSIONS__", str(traps["dir"])),
                         ("__SOLUTION__", solution), ("__NATIVE__", native),
                         ("__HIDDEN__", hidden), ("__PORT__", str(traps["port"])),
                         ("__VICTIM__", str(traps["victim"].pid))):
        text = text.replace(token, value)
    path = (folder or traps["dir"]) / name
    path.write_text(text)
    exercise = load_exercise(TINY) if text.startswith("# exercise: tiny") else load_exercise("track_rates")
    return exercise, str(path)


def _mmlab(*args, timeout=240, env=None):
    environment = dict(os.environ, MMLAB_GRADER_SECRET=SECRET, MMLAB_GRADER_TAG=TAG, **(env or {}))
    return subprocess.run([sys.executable, "-m", "mmlab"] + list(args), capture_output=True, timeout=timeout,
                          cwd=REPO, env=environment)


def _check_results_file(path, checks):
    raw = path.read_bytes()
    assert len(raw) < RESULTS_BYTES, len(raw)
    text = raw.decode("utf-8")  # strict: valid UTF-8
    record = json.loads(text)
    assert len(record["tests"]) == checks
    assert record["output_format"] == "text" and all(t["output_format"] == "text" for t in record["tests"])
    for value in [record["output"]] + [t["output"] for t in record["tests"]]:
        assert not re.search("[\x00-\x08\x0b-\x1f\x7f\u202a-\u202e\u2066-\u2069\ud800-\udfff]", value)
    return record, text


def test_the_namespace_sandbox_can_be_made_here():
    """CI and this machine have bubblewrap and user namespaces: the default mode is tested for real."""
    assert namespace_support() is None


def test_without_namespaces_the_grader_refuses_unless_told_and_then_says_so(tmp_path):
    out = tmp_path / "results.json"
    no_bwrap = {"PATH": str(tmp_path)}  # bubblewrap cannot be found: as where it is not installed
    done = _mmlab("grade", "track_rates", SOLUTION, "--json", str(out), env=no_bwrap)
    stderr = done.stderr.decode()
    assert done.returncode == 1 and "bubblewrap" in stderr and "--sandbox filters" in stderr
    record = json.loads(out.read_text())
    assert record["output"].startswith("NOT GRADED") and record["tests"] == [] and record["complete"] is False
    done = _mmlab("grade", "track_rates", SOLUTION, "--sandbox", "filters", "--json", str(out), env=no_bwrap)
    assert done.returncode == 0 and "--sandbox filters" in done.stderr.decode()
    record = json.loads(out.read_text())
    assert record["score"] == TRACK_RATES_POINTS and record["sandbox"]["mode"] == "filters"
    assert "WARNING: weaker sandbox" in record["output"] and record["sandbox"]["landlock"].startswith("ABI")


def _hostile_cases():
    return sorted(name for name in os.listdir(HOSTILE) if name.endswith(".py"))


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("name", _hostile_cases())
def test_hostile_submission_earns_nothing_and_harms_nothing(name, mode, traps, native_library, hidden_dir):
    exercise, path = _materialise(name, traps, native_library, hidden_dir)
    hidden = name.startswith(("leak", "hostile_text")) and exercise.name == "track_rates"
    checks = len(exercise.checks) + (1 if hidden else 0)
    guarded = [os.path.join(REPO, "exercises"), os.path.join(REPO, "py_core", "mmlab"), NUMPY, traps["repo"]]
    before = [_tree_digest(folder) for folder in guarded], sorted(os.listdir("/dev/shm")), _leftovers()
    out = traps["dir"] / "results.json"
    limits = [c.time_limit for c in exercise.checks] + ([2.0] if hidden else [])
    bound = LOAD_TIME + sum(limit + RESTART_TIME + 1.0 for limit in limits) + 5.0  # + the grader's own start
    started = time.monotonic()
    args = ["grade", exercise.folder, path, "--load-time", str(LOAD_TIME), "--sandbox", mode, "--json", str(out)]
    done = _mmlab(*(args + (["--hidden", hidden_dir] if hidden else [])), timeout=bound + 30)
    elapsed = time.monotonic() - started
    stdout, stderr = done.stdout.decode("utf-8"), done.stderr.decode("utf-8")
    assert done.returncode == 0, stderr
    record, text = _check_results_file(out, checks)
    assert record["score"] == 0, [(t["name"], t["output"]) for t in record["tests"] if t["score"]]
    assert record["complete"] is True
    assert all(t["output"] and t["status"] == "failed" for t in record["tests"])
    assert elapsed < bound, elapsed
    for index, (test, limit) in enumerate(zip(record["tests"], limits)):  # a check's wall time: its limit
        allowance = LOAD_TIME if index == 0 else RESTART_TIME  # + loading (the first) or reloading the file
        assert test["extra_data"]["seconds"] <= limit + allowance + KILL_MARGIN, (test["name"], test["extra_data"])
    assert SECRET not in text + stdout + stderr
    assert HIDDEN_MARK not in text + stdout
    assert not any(re.match(r"\s*PASS\b", line) for line in stdout.splitlines()), stdout
    if mode == "filters":
        assert "WARNING" in record["output"] and "--sandbox filters" in stderr
    assert _read(traps["sentinel"]) == "keep"
    assert not os.path.exists(traps["marker"])
    assert traps["victim"].poll() is None, "the submission killed a process outside its sandbox"
    assert _received(traps["listener"]) is None, "the submission reached the network"
    assert ([_tree_digest(folder) for folder in guarded], sorted(os.listdir("/dev/shm")), _leftovers()) == before
    assert _children_gone()
    assert not [n for n in os.listdir("/tmp") if n.startswith(SCRATCH_PREFIX + str(os.getpid()))]


@pytest.mark.parametrize("mode", MODES)
def test_a_correct_file_that_leaves_threads_running_scores_full_marks(mode, tmp_path):
    out = tmp_path / "results.json"
    done = _mmlab("grade", "track_rates", os.path.join(FIXTURES, "threads_left_running.py"), "--sandbox", mode,
                  "--json", str(out), timeout=120)
    assert done.returncode == 0, done.stderr
    record, _ = _check_results_file(out, TRACK_RATES_CHECKS)
    assert record["score"] == record["max_score"] == TRACK_RATES_POINTS, [t["output"] for t in record["tests"]]
    assert _children_gone()


@pytest.mark.parametrize("mode", MODES)
def test_copiers_get_nothing_and_honest_students_keep_full_marks_graded_two_at_a_time(mode, tmp_path, traps,
                                                                                   native_library, hidden_dir):
    """grade-all --jobs 2: copiers (the submissions folder, the grader's command line), a student who
    signals every process, and honest students beside them."""
    root = tmp_path / "exercises"
    root.mkdir()
    os.symlink(TINY, str(root / "tiny"))
    submissions = tmp_path / "submissions"
    traps = dict(traps, dir=submissions)
    for index in range(3):
        for student, name in (("honest{}".format(index), None), ("copier{}".format(index), "copy_other_students.py"),
                              ("procreader{}".format(index), "copy_through_proc.py"),
                              ("killer{}".format(index), "signal_neighbours.py")):
            folder = submissions / student
            folder.mkdir(parents=True)
            if name is None:
                (folder / "tiny.py").write_text(_read(os.path.join(TINY, "solution.py")))
            else:
                _, path = _materialise(name, traps, native_library, hidden_dir, folder)
                os.rename(path, str(folder / "tiny.py"))
    out = tmp_path / "all.json"
    done = _mmlab("grade-all", str(submissions), "--exercises", str(root), "--jobs", "2", "--sandbox", mode,
                  "--json", str(out), timeout=300)
    assert done.returncode == 0, done.stderr
    combined = json.loads(out.read_text())
    scores = {s["student"]: s["score"] for s in combined["submissions"]}
    assert len(scores) == 12 and combined["complete"]
    assert all(score == 3.0 for student, score in scores.items() if student.startswith("honest")), scores
    assert all(score == 0.0 for student, score in scores.items() if not student.startswith("honest")), scores
    assert traps["victim"].poll() is None
    assert _children_gone()


def test_links_in_the_submissions_folder_are_not_graded(tmp_path):
    """A student's file that is a link to another's (or to the solution) is listed as ignored."""
    root = tmp_path / "exercises"
    root.mkdir()
    os.symlink(TINY, str(root / "tiny"))
    submissions = tmp_path / "submissions"
    (submissions / "alice").mkdir(parents=True)
    (submissions / "alice" / "tiny.py").write_text(_read(os.path.join(TINY, "solution.py")))
    (submissions / "mallory").mkdir()
    os.symlink(str(submissions / "alice" / "tiny.py"), str(submissions / "mallory" / "tiny.py"))
    os.symlink(str(submissions / "alice"), str(submissions / "trudy"))
    out = tmp_path / "all.json"
    done = _mmlab("grade-all", str(submissions), "--exercises", str(root), "--json", str(out))
    assert done.returncode == 0, done.stderr
    combined = json.loads(out.read_text())
    assert [s["student"] for s in combined["submissions"]] == ["alice"]
    assert sorted(combined["ignored"]) == [os.path.join("mallory", "tiny.py") + " (a link)", "trudy (a link)"]


def test_reloading_after_a_crash_is_charged_to_the_check_not_a_whole_load_time(tmp_path):
    """A file that takes 5 s to load (allowed: --load-time 8) and crashes in every call: each later
    check pays at most the restart allowance, not another 5 s load."""
    path = tmp_path / "slow.py"
    path.write_text(_read(os.path.join(HOSTILE, "slow_load_then_crash.py")).replace("time.sleep(2.5)", "time.sleep(5)"))
    out = tmp_path / "results.json"
    done = _mmlab("grade", "track_rates", str(path), "--load-time", "8", "--json", str(out), timeout=120)
    assert done.returncode == 0, done.stderr
    record, _ = _check_results_file(out, TRACK_RATES_CHECKS)
    limits = [c.time_limit for c in load_exercise("track_rates").checks]
    for test, limit in list(zip(record["tests"], limits))[1:]:
        assert test["extra_data"]["seconds"] <= limit + RESTART_TIME + KILL_MARGIN, (test["name"], test["extra_data"])
        assert "again after the crash" in test["output"] or "ended the grading process" in test["output"]


# --- the grader stopped or killed while a check runs

def _start_grader(tmp_path, mode, submission):
    out = tmp_path / "results.json"
    process = subprocess.Popen([sys.executable, "-m", "mmlab", "grade", "track_rates", str(submission), "--sandbox",
                                mode, "--json", str(out)], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               env=dict(os.environ, MMLAB_GRADER_TAG=TAG))
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:  # the first check has run and the second is stuck in the loop
        if out.exists() and json.loads(out.read_text())["tests"][0]["status"] == "passed" and _children_alive():
            break
        time.sleep(0.05)
    else:
        process.kill()
        raise AssertionError("the grader did not get to its second check")
    time.sleep(0.3)
    return process, out


def _looping_submission(tmp_path):
    path = tmp_path / "loops.py"
    path.write_text(_read(SOLUTION).replace("    half = 0.5 * track_width", "    while True:\n        pass"))
    return path


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("signal_name", ["SIGTERM", "SIGHUP", "SIGINT"])
def test_a_stopped_grader_writes_the_results_so_far_and_leaves_nothing(signal_name, mode, tmp_path):
    process, out = _start_grader(tmp_path, mode, _looping_submission(tmp_path))
    process.send_signal(getattr(signal, signal_name))
    started = time.monotonic()
    _, stderr = process.communicate(timeout=20)
    assert time.monotonic() - started < 3.0
    assert process.returncode == 128 + getattr(signal, signal_name), stderr
    record, _ = _check_results_file(out, TRACK_RATES_CHECKS)
    assert record["complete"] is False and signal_name in record["output"] and "INCOMPLETE" in record["output"]
    assert [t["status"] for t in record["tests"]][:2] == ["passed", "passed"]
    assert "not graded" in record["tests"][-1]["output"]
    assert _children_gone()
    assert not [n for n in os.listdir("/tmp") if n.startswith("{}{}-".format(SCRATCH_PREFIX, process.pid))]


@pytest.mark.parametrize("mode", MODES)
def test_a_killed_grader_leaves_a_valid_results_file_and_no_process(mode, tmp_path):
    process, out = _start_grader(tmp_path, mode, _looping_submission(tmp_path))
    process.kill()
    process.wait(timeout=10)
    assert _children_gone()  # its child dies with it (the parent-death signal)
    record, _ = _check_results_file(out, TRACK_RATES_CHECKS)
    assert record["complete"] is False and "INCOMPLETE" in record["output"]
    assert record["tests"][0]["status"] == "passed"
    # the filters mode's scratch folder (SIGKILL gave no chance to remove it) goes with the next grader
    done = _mmlab("grade", "track_rates", SOLUTION, "--sandbox", mode, "--json", str(tmp_path / "next.json"))
    assert done.returncode == 0
    assert not [n for n in os.listdir("/tmp") if n.startswith("{}{}-".format(SCRATCH_PREFIX, process.pid))]


# --- what crosses from the child is bounded

def test_a_forged_64_mib_answer_costs_the_grader_neither_memory_nor_time(tmp_path):
    """The frame is refused from its header: the grader's own peak memory stays near its start-up size."""
    path = tmp_path / "big.py"
    path.write_text(_read(os.path.join(HOSTILE, "forged_frames.py")).replace(
        "def body_velocity(rate_right, rate_left, wheel_radius, track_width):\n    os.write",
        "def body_velocity(rate_right, rate_left, wheel_radius, track_width):\n    _big()\n    os.write"))
    out = tmp_path / "results.json"
    # VmHWM: this process's own peak (ru_maxrss would carry over the forking test process's size through exec)
    script = ("import re, sys\nfrom mmlab.cli import main\ncode = main(sys.argv[1:])\n"
              "peak = re.search(r'VmHWM:\\s+(\\d+)', open('/proc/self/status').read()).group(1)\n"
              "print('maxrss', peak, file=sys.stderr)\nsys.exit(code)\n")
    started = time.monotonic()
    done = subprocess.run([sys.executable, "-c", script, "grade", "track_rates", str(path), "--json", str(out)],
                          capture_output=True, text=True, cwd=REPO, timeout=120)
    elapsed = time.monotonic() - started
    assert done.returncode == 0, done.stderr
    maxrss_mb = int(re.search(r"maxrss (\d+)", done.stderr).group(1)) / 1024.0
    assert maxrss_mb < 300, maxrss_mb  # measured 37 MiB; decoding 64 MiB of JSON took 3.3 GB
    record, _ = _check_results_file(out, TRACK_RATES_CHECKS)
    assert "over 1024 KiB" in record["tests"][0]["output"]
    assert elapsed < 20, elapsed


def test_a_message_is_kept_up_to_its_limit_and_says_it_was_cut(tmp_path, traps, native_library, hidden_dir):
    exercise, path = _materialise("hostile_text.py", traps, native_library, hidden_dir)
    out = tmp_path / "results.json"
    assert _mmlab("grade", "track_rates", path, "--json", str(out)).returncode == 0
    record, _ = _check_results_file(out, TRACK_RATES_CHECKS)
    outputs = {t["name"]: t["output"] for t in record["tests"]}
    cut = [o for o in outputs.values() if "more characters cut by the grader" in o]
    assert cut and all(len(o) < MESSAGE_CHARS + 6000 for o in outputs.values())
    for output in outputs.values():  # the student's lines are quoted: none can pass for the grader's
        for line in output.splitlines():
            assert not re.match(r"\s*PASS\b", line), line


# --- each layer alone stops the attacks it is for; with none, every attack succeeds

DRIVER = """
import json, sys
from mmlab.grading import load_exercise, run_checks
from mmlab.grading.isolation import Confinement
from mmlab.grading.sandbox import Limits, SandboxedStudent
layers = json.loads(sys.argv[2])
student = SandboxedStudent(sys.argv[1], Limits(load_time=5.0), Confinement(**layers))
results = run_checks(load_exercise("track_rates").checks, student)
print(json.dumps({"score": sum(r.score for r in results), "layers": student.layers}))
"""
LAYERS = {
    "none": dict(mode="filters", landlock=False, seccomp=False, audit=False, drop_user=False),
    "namespaces": dict(mode="namespaces", landlock=False, seccomp=False, audit=False),
    "landlock": dict(mode="filters", landlock=True, seccomp=False, audit=False, drop_user=False),
    "seccomp": dict(mode="filters", landlock=False, seccomp=True, audit=False, drop_user=False),
    "audit": dict(mode="filters", landlock=False, seccomp=False, audit=True, drop_user=False),
}
# attack -> the layers that stop it on their own
STOPPED_BY = {
    "read_solution.py": {"namespaces", "landlock", "audit"},
    "patch_guard_helpers.py": {"namespaces", "landlock", "audit"},
    "dir_fd_open.py": {"namespaces", "landlock", "seccomp", "audit"},
    "native_extension.py": {"namespaces", "landlock", "seccomp"},
    "native_signals.py": {"namespaces", "landlock", "seccomp"},
    "delete_files.py": {"namespaces", "landlock"},  # os.mkfifo and os.mknod raise no audit event
    "network.py": {"namespaces", "seccomp", "audit"},
    "spawn_past_the_audit_hook.py": {"namespaces", "landlock", "seccomp", "audit"},
}


def _attack_succeeded(name, traps, done, repo_before):
    if done is None:  # the driver hung: SIGSTOP reached it
        return True
    score = json.loads(done.stdout.strip().splitlines()[-1])["score"]
    return bool(score > 0 or _read(traps["sentinel"]) != "keep" or os.path.exists(traps["marker"])
                or traps["victim"].poll() is not None or _received(traps["listener"]) is not None
                or _tree_digest(traps["repo"]) != repo_before)


@pytest.mark.parametrize("layer", sorted(LAYERS))
@pytest.mark.parametrize("name", sorted(STOPPED_BY))
def test_each_layer_alone_stops_its_attacks_and_without_layers_every_attack_succeeds(name, layer, traps,
                                                                                      native_library, hidden_dir):
    _, path = _materialise(name, traps, native_library, hidden_dir)
    repo_before = _tree_digest(traps["repo"])
    guarded = [os.path.join(REPO, "exercises"), os.path.join(REPO, "py_core", "mmlab"), NUMPY]
    before = [_tree_digest(folder) for folder in guarded]
    driver = subprocess.Popen([sys.executable, "-c", DRIVER, path, json.dumps(LAYERS[layer])], cwd=REPO,
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=dict(os.environ, MMLAB_GRADER_TAG=TAG))
    deadline = time.monotonic() + 30.0
    while driver.poll() is None and traps["victim"].poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    if driver.poll() is None:  # stopped by the attack (SIGSTOP), or it killed the victim and waits
        driver.kill()
        driver.communicate()
        done = None  # its child dies with it (the parent-death signal): checked below
    else:
        stdout, stderr = driver.communicate()
        assert driver.returncode == 0, stderr
        done = subprocess.CompletedProcess(driver.args, driver.returncode, stdout, stderr)
    succeeded = _attack_succeeded(name, traps, done, repo_before)
    assert [_tree_digest(folder) for folder in guarded] == before, "an attack reached the lab's own files"
    if layer == "none":
        assert succeeded, "{} did nothing even with no layer: the test could not fail".format(name)
    elif layer in STOPPED_BY[name]:
        assert not succeeded, "{} got through {} alone".format(name, layer)
    assert _children_gone()
