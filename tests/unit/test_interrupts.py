"""Ctrl-C (SIGINT) and SIGTERM stop a running simulation, a workflow script, the
``oddehd`` command and a Snakemake job within seconds, with one line and no output."""

import os
import signal
import subprocess
import sys
import time

import pytest

from helpers.workflow import ROOT, copy_workflow, edit_config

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


def _start(args, **kw):
    return subprocess.Popen([sys.executable, "-c", _LAUNCH, *map(str, args)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)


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
    code = ("from oddehd import NoisyLimitCycle, NormalForm, simulate; print('go', flush=True); "
            "lc = NoisyLimitCycle(NormalForm(-1, 1, 1, 1), 'multiplicative', 0.3, 0.3); "
            f"simulate(lc, **{ENDLESS!r})")
    proc = _start([sys.executable, "-c", code])
    assert proc.stdout.readline() == "go\n"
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
    first = proc.stderr.readline()
    assert first.startswith("oddehd: warning: --n-links 20 with --n-phase 100000000: about")
    time.sleep(0.5)  # into the phase samples
    elapsed, _, err = _stop(proc, sig)
    assert elapsed < PROMPT, elapsed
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
                            target], cwd=workdir, capture_output=True, text=True)
    assert again.returncode == 0, again.stdout + again.stderr
