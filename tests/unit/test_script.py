"""The workflow scripts' entry point, oddehd.script.run, in a process of its own."""

import os
import subprocess
import sys
import textwrap

import pytest
import xarray as xr

SCRIPT = textwrap.dedent('''
    """A workflow-style script."""
    import sys

    import numpy as np
    import xarray as xr

    from oddehd.io import write_netcdf
    from oddehd.script import run


    def main(input, output, params, stamp):
        if params.get("fail"):
            raise RuntimeError("asked to fail")
        print("to stdout", flush=False)
        sys.stderr.write("to stderr")
        ds = xr.Dataset({"v": ("x", np.arange(4.0) * params["scale"], {"units": "1"})})
        write_netcdf(stamp(ds, "test"), output["out"])


    run(main, None, __doc__)
    raise SystemExit("run returned instead of ending the process")
''')


@pytest.mark.parametrize("fail", [False, True])
def test_run_ends_the_process_with_its_output_and_log_complete(tmp_path, fail):
    """On success the process ends inside run (status 0) with the output, the log's last
    line and the block-buffered standard streams all written; a failure propagates."""
    script = tmp_path / "step.py"
    script.write_text(SCRIPT)
    out, log = tmp_path / "out.nc", tmp_path / "step.log"
    params = '{"scale": 2.0, "fail": true}' if fail else '{"scale": 2.0}'
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}  # buffered pipes
    proc = subprocess.run([sys.executable, str(script), "--output", f"out={out}",
                           "--params", params, "--log", str(log)],
                          capture_output=True, text=True, env=env, timeout=600)
    lines = log.read_text().splitlines()
    if fail:
        assert proc.returncode == 1 and "RuntimeError: asked to fail" in proc.stderr
        assert any(line.endswith("failed") for line in lines) and not out.exists()
        return
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == "to stdout\n" and proc.stderr == "to stderr"
    assert lines[-1].endswith(": done")
    assert xr.load_dataset(out).v.values.tolist() == [0.0, 2.0, 4.0, 6.0]
