"""Ctrl-C (SIGINT) and SIGTERM stop a running simulation, a workflow script, the
``oddehd`` command and a Snakemake job within seconds, with one line and no output."""

import gc
import os
import random
import select
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from helpers.workflow import HUMAN_SPERM_DATA, ROOT, copy_workflow, edit_config

#: Seconds within which an interrupted run must have ended (the goal is 2 s).
PROMPT = 3.0
#: A simulation that would run for days.
ENDLESS = dict(n_traj=10**9, t_run=100.0, dt=0.002)


#: Runs its arguments with SIGINT at its default disposition: a background test run may
#: have started us with SIGINT ignored, which children inherit, while a terminal's Ctrl-C
#: reaches a foreground process with the default one.  (Not a preexec_fn: that forks a
#: process that has JAX's threads, which JAX warns may deadlock.)
_LAUNCH = ("import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
           "os.execvp(sys.argv[1], sys.argv[1:])")


#: The processes a test started (killed at its end if still running: an endless
#: simulation left behind would take a core for the rest of the run).
_STARTED = []


@pytest.fixture(autouse=True)
def _no_process_left_behind():
    yield
    while _STARTED:
        proc = _STARTED.pop()
        if proc.poll() is None:
            try:  # its group, if it leads one (start_new_session: Snakemake and its jobs)
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                proc.kill()
            proc.communicate(timeout=60)


def _start(args, **kw):
    proc = subprocess.Popen([sys.executable, "-c", _LAUNCH, *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    _STARTED.append(proc)
    return proc


def _first_line(stream, timeout=120):
    """The first line a started process writes to ``stream`` (its stdout or stderr),
    waiting at most ``timeout`` seconds."""
    if not select.select([stream], [], [], timeout)[0]:
        raise AssertionError(f"no line within {timeout} s")
    return stream.readline()


def _wait_for(condition, what, timeout=120):
    deadline = time.time() + timeout
    while not condition():
        if time.time() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.1)


def _stop(proc, sig, group=False):
    """Send ``sig`` and return (seconds until the process ended, stdout, stderr)."""
    (os.killpg if group else os.kill)(proc.pid, sig)
    t0 = time.time()
    try:
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL) if group else proc.kill()
    return time.time() - t0, out, err


def test_sigint_stops_a_library_simulation():
    """simulate() in a plain script: a KeyboardInterrupt within a second (the threads'
    kernels check a stop flag), not when the simulation is done."""
    # A short run first: with a cold numba cache the kernels compile (seconds in LLVM,
    # where no signal is handled) before they can stop.
    code = ("from oddehd import NoisyLimitCycle, NormalForm, simulate; "
            "lc = NoisyLimitCycle(NormalForm(-1, 1, 1, 1), 'multiplicative', 0.3, 0.3); "
            "simulate(lc, n_traj=64, t_burn=0.0, t_run=0.01); print('go', flush=True); "
            f"simulate(lc, **{ENDLESS!r})")
    proc = _start([sys.executable, "-c", code])
    assert _first_line(proc.stdout) == "go\n"
    time.sleep(1.0)  # inside the kernels
    elapsed, _, err = _stop(proc, signal.SIGINT)
    assert elapsed < PROMPT, elapsed
    assert proc.returncode != 0 and "KeyboardInterrupt" in err


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_a_workflow_script_with_one_line(tmp_path, sig):
    """A workflow script run alone (oddehd.script.run): status 128 + the signal, one line
    on standard error and in the log, no output and no temporary file."""
    import json

    script = ROOT / "workflow" / "scripts" / "noise_statistics.py"
    params = {"noise": "multiplicative", "elasticity": {"ke": -1, "ko": 1, "kn": 1, "kno": 1},
              "D_r": 0.3, "D_theta": 0.3, "sweep": [0.3],
              "simulation": ENDLESS | {"t_burn": 1.0, "seed": 1, "sample_every": 10},
              "histogram": {"r_max": 3.0, "n_r": 10, "q_max": 2.5, "n_q": 10}}
    out, log = tmp_path / "noise.nc", tmp_path / "noise.log"
    proc = _start([sys.executable, str(script), "--output", f"noise={out}",
                   "--params", json.dumps(params), "--log", str(log)])
    _wait_for(lambda: log.exists() and "inputs" in log.read_text(), "the script's start")
    time.sleep(1.0)  # into the simulation
    elapsed, _, err = _stop(proc, sig)
    name = signal.Signals(sig).name
    assert elapsed < PROMPT, elapsed
    assert proc.returncode == 128 + sig
    assert err.strip().splitlines() == [
        f"noise_statistics.py: stopped by {name}; no output written"], err
    assert f"stopped by {name}" in log.read_text() and "Traceback" not in log.read_text()
    assert list(tmp_path.iterdir()) == [log]


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_command_line(tmp_path, sig):
    """``oddehd modulus`` with 1e8 phase samples: the estimated time is announced before
    the work starts, and Ctrl-C or SIGTERM then stops it in one line, writing nothing."""
    from helpers.cli import beat

    source = beat(tmp_path / "w.nc")
    out = tmp_path / "out.nc"
    proc = _start(["oddehd", "modulus", str(source), "-o", str(out), "--n-links", "20",
                   "--n-phase", "100000000", "--quiet"])
    first = _first_line(proc.stderr)
    assert first.startswith("oddehd: warning: --n-links 20 with --n-phase 100000000: about")
    time.sleep(0.5)  # into the phase samples
    elapsed, _, err = _stop(proc, sig)
    assert elapsed < PROMPT, elapsed
    assert proc.returncode == 128 + sig
    assert err.strip() == f"oddehd: stopped by {signal.Signals(sig).name}", err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.nc"]



@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_the_commands_imports_is_one_line(tmp_path, sig):
    """Ctrl-C or SIGTERM in the command's first two seconds, while it imports its
    modules: one line and status 128 + the signal (Python's default was a
    KeyboardInterrupt traceback, or a silent end), within the watchdog's grace."""
    from helpers.cli import beat

    from oddehd.stopping import GRACE_SECONDS

    source = beat(tmp_path / "w.nc")
    code = ("import signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
            "from oddehd.cli import run; print('xarray' in sys.modules, flush=True); "
            "run(sys.argv[1:])")
    proc = subprocess.Popen([sys.executable, "-c", code, "modulus", str(source), "-o",
                             str(tmp_path / "out.nc"), "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _STARTED.append(proc)
    assert _first_line(proc.stdout) == "False\n"  # the command's imports are still to come
    time.sleep(0.1)
    elapsed, _, err = _stop(proc, sig)
    assert elapsed < GRACE_SECONDS + PROMPT, elapsed
    assert proc.returncode == 128 + sig
    assert err.strip() == f"oddehd: stopped by {signal.Signals(sig).name}", err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w.nc"]

@pytest.mark.workflow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_to_snakemake_stops_its_running_job(tmp_path, sig):
    """The signal to Snakemake's process group (what Ctrl-C in a terminal sends): the
    noise job ends within seconds, Snakemake exits without a traceback, leaves no output,
    no temporary file and no stale lock (the next run needs no --unlock)."""
    workdir = copy_workflow(tmp_path)
    edit_config(workdir, lambda c: c["noise"]["simulation"].update(n_traj=10**9))
    target = "results/noise/multiplicative.nc"
    proc = _start([sys.executable, "-m", "snakemake", "--cores", "2", target],
                  cwd=workdir, start_new_session=True)
    log = workdir / "logs" / "noise" / "multiplicative.log"
    _wait_for(lambda: log.exists() and "inputs" in log.read_text(), "the noise job's start")
    time.sleep(1.5)
    elapsed, out, err = _stop(proc, sig, group=True)
    text = out + err
    assert elapsed < 2 * PROMPT, (elapsed, text[-2000:])
    assert proc.returncode != 0
    assert "Traceback" not in text, text[-3000:]
    assert f"stopped by {signal.Signals(sig).name}" in log.read_text()
    assert not (workdir / target).exists()
    assert not [p for p in (workdir / "results").rglob(".*tmp*")]
    again = subprocess.run([sys.executable, "-m", "snakemake", "--cores", "1", "--dry-run",
                            target], cwd=workdir, capture_output=True, text=True,
                           timeout=600)
    assert again.returncode == 0, again.stdout + again.stderr


def test_a_stop_lost_in_a_gc_callback_is_raised_at_the_next_safe_point(tmp_path, monkeypatch):
    """A signal whose handler runs inside a garbage-collection callback (where JAX's
    ``_xla_gc_callback`` swallowed the exception: a lost SIGTERM, an output and status 0)
    is recorded there and raised before the output is renamed into place."""
    from oddehd import stopping
    from oddehd.atomic import atomic_write
    from oddehd.stopping import Stopped, stop_on_signals, stop_requested

    # The watchdog would end this worker on a slow machine (its own test runs in a child).
    monkeypatch.setattr(stopping, "_hard_stop", lambda *args: None)

    fired = []

    def callback(phase, info):
        if phase == "start" and not fired:
            fired.append(phase)
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)  # the handler runs here, inside the callback

    out = tmp_path / "out.nc"
    with pytest.raises(Stopped) as stopped:
        with stop_on_signals(print):
            # Only within the block: a collection outside it would send SIGTERM to this
            # worker with the default handler (a crashed worker hangs xdist's loadgroup).
            gc.callbacks.append(callback)
            try:
                gc.collect()
            finally:
                gc.callbacks.remove(callback)
            assert fired and stop_requested() == signal.SIGTERM
            with atomic_write(out) as tmp:
                Path(tmp).write_text("finished")
    assert stopped.value.signum == signal.SIGTERM
    assert list(tmp_path.iterdir()) == []


def test_a_stop_during_an_import_lets_the_import_finish(tmp_path, monkeypatch):
    """A signal whose handler runs inside an import is recorded, not raised there (a
    library stopped half-way through its import aborted the interpreter's teardown: 1 of
    300 commands signalled while importing), and raised at the next safe point."""
    from oddehd import stopping
    from oddehd.stopping import Stopped, check_stop, stop_on_signals, stop_requested

    monkeypatch.setattr(stopping, "_hard_stop", lambda *args: None)
    (tmp_path / "slow_library.py").write_text(
        "import os, signal, time\n"
        "os.kill(os.getpid(), signal.SIGTERM)\n"
        "time.sleep(0.05)  # the handler runs here, inside the import\n"
        "INITIALISED = True\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "slow_library", raising=False)
    imported = []
    with pytest.raises(Stopped) as stopped:
        with stop_on_signals(print):
            import slow_library
            imported.append(slow_library.INITIALISED)
            assert stop_requested() == signal.SIGTERM
            check_stop()
    assert imported == [True] and stopped.value.signum == signal.SIGTERM


#: Runs ``oddehd`` with a garbage collection every 100 allocations (allocation pressure:
#: JAX's gc callback runs all the time), saying "go" once the handlers are about to be
#: installed.
_PRESSED = ("import gc, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
            "gc.set_threshold(100, 1, 1); from oddehd.cli import run; "
            "print('go', flush=True); run(sys.argv[1:])")


def _signal_a_fit(source, out, sig, after):
    proc = subprocess.Popen([sys.executable, "-c", _PRESSED, "noise", str(source), "-o",
                             str(out), "--noise", "additive", "--estimator", "parametric",
                             "--no-model-selection", "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _STARTED.append(proc)
    assert _first_line(proc.stdout) == "go\n"
    time.sleep(after)
    proc.send_signal(sig)
    t0 = time.time()
    try:
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, err.strip().splitlines(), out.exists(), round(time.time() - t0, 1)


#: Seconds within which each of the stress test's runs must end: four run at a time on a
#: shared machine, so a run can wait for a core (one of 50 took over 6 s in CI's run of
#: 2026-12-21; how promptly one run stops is tested alone, within PROMPT).
STRESS_BOUND = 30.0


@pytest.mark.parametrize("n_signals", [
    3, pytest.param(50, marks=pytest.mark.validation)])
def test_every_signal_stops_a_jax_fit_under_allocation_pressure(tmp_path, n_signals):
    """``oddehd noise`` (SFI on JAX) gets SIGTERM or SIGINT at a random time of its fit,
    four runs at a time: every one stops it (within STRESS_BOUND) with one line, status 128 +
    the signal, and no output (before the stop requests were checked at safe points,
    1 in 12 such runs wrote its output and exited 0; raised into JAX's native callbacks,
    2 in 100 aborted the process)."""
    from helpers.cli import trajectory_file

    source = trajectory_file(tmp_path / "q.nc", n=6400)
    rng = random.Random(n_signals)
    runs = [(tmp_path / f"out{k}.nc", rng.choice([signal.SIGTERM, signal.SIGINT]),
             rng.uniform(0.2, 5.0)) for k in range(n_signals)]
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda run: _signal_a_fit(source, *run), runs))
    failed = [(after, sig.name, result) for (_, sig, after), result in zip(runs, results)
              if result[:3] != (128 + sig, [f"oddehd: stopped by {sig.name}"], False)
              or result[3] >= STRESS_BOUND]
    assert not failed, f"{len(failed)} of {n_signals}: {failed}"


def test_a_recorded_stop_without_a_safe_point_is_ended_by_the_watchdog(tmp_path):
    """With a library that calls Python back from native code loaded, the handler only
    records the request; a loop that reaches no safe point is ended by the watchdog
    within GRACE_SECONDS, with one line, status 128 + the signal, and the temporary
    file being written removed."""
    from oddehd.stopping import GRACE_SECONDS

    tmp = tmp_path / ".out.nc.tmp"
    code = ("import sys, types, time; sys.modules['jaxlib'] = types.ModuleType('jaxlib'); "
            "from oddehd.stopping import stop_on_signals, temporary; "
            "say = lambda name: print('stopped by', name, file=sys.stderr); "
            f"open({str(tmp)!r}, 'w').close(); "
            f"ctx = stop_on_signals(say); ctx.__enter__(); reg = temporary({str(tmp)!r}); "
            "reg.__enter__(); print('go', flush=True)\n"
            "while True: sum(range(1000))")
    proc = _start([sys.executable, "-c", code])
    assert _first_line(proc.stdout) == "go\n"
    elapsed, _, err = _stop(proc, signal.SIGTERM)
    assert GRACE_SECONDS <= elapsed < GRACE_SECONDS + PROMPT, elapsed
    assert proc.returncode == 128 + signal.SIGTERM
    assert err.strip() == "stopped by SIGTERM", err
    assert not tmp.exists()


@pytest.mark.workflow
def test_signals_stop_the_workflows_jax_job(built_workflow, tmp_path):
    """The noise fit's script (SFI on JAX, then the SDE), run alone on the built inputs,
    gets SIGTERM or SIGINT at random times: each run stops with one line in the log and
    on standard error, status 128 + the signal, no output and no temporary file."""
    import json

    import xarray as xr

    results = built_workflow / "results" / "human_sperm" / "data"
    params = json.loads(xr.open_dataset(results / "noise_fit.nc").attrs["parameters"])
    script = ROOT / "workflow" / "scripts" / "noise_fit.py"
    rng = random.Random(7)

    def one(k):
        sig = (signal.SIGTERM, signal.SIGINT)[k % 2]
        folder = tmp_path / f"run{k}"
        folder.mkdir()
        out, log = folder / "fit.nc", folder / "fit.log"
        proc = _start([sys.executable, str(script), "--input", f"basis={results}/shape_basis.nc",
                       "--input", f"waveform={results}/waveform.nc", "--input",
                       f"data={HUMAN_SPERM_DATA}", "--output", f"fit={out}",
                       "--params", json.dumps(params), "--log", str(log)])
        _wait_for(lambda: log.exists() and "inputs" in log.read_text(), "the script's start")
        time.sleep(rng.uniform(0.5, 8.0))
        elapsed, _, err = _stop(proc, sig)
        name = signal.Signals(sig).name
        return (proc.returncode == 128 + sig and elapsed < 2 * PROMPT
                and err.strip().splitlines() == [f"noise_fit.py: stopped by {name}; no output "
                                                 "written"]
                and sorted(p.name for p in folder.iterdir()) == ["fit.log"]), (k, elapsed, err)

    with ThreadPoolExecutor(2) as pool:
        results_ = list(pool.map(one, range(4)))
    assert all(ok for ok, _ in results_), [info for ok, info in results_ if not ok]
