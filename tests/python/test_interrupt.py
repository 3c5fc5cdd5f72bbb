"""Progress, Ctrl-C and the GIL: a run stopped by SIGINT checkpoints, raises KeyboardInterrupt and
continues bit for bit; the GIL is free while a stage runs."""

import json
import os
import signal
import threading

import numpy as np
import pytest
import talus
from conftest import case_path, comparable

SLOPE = case_path("slope_planar.toml")


@pytest.fixture(autouse=True)
def python_sigint_handler():
    """Python's own SIGINT handler, as in an interactive interpreter or a script run from a shell (a test
    runner may start the process with SIGINT ignored, and then Talus leaves SIGINT alone)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_progress_callback_sees_the_mechanics_steps(tmp_path):
    calls = []
    run = talus.Run(talus.load_case(SLOPE), out=tmp_path, threads=1, progress=lambda *a: calls.append(a))
    run.run()
    stages = {c[0] for c in calls}
    assert stages == {"mechanics"}  # the cut stage reports no progress
    finals = [c for c in calls if c[3]]
    assert len(finals) == 1 and finals[0][1] == run.summary["mechanics"]["steps"]
    assert finals[0][2] == 2000  # the step limit (relaxation)
    done = [c[1] for c in calls]
    assert done == sorted(done)


def test_progress_interval_zero_reports_every_step(tmp_path):
    # The interrupt tests below stop a run from its callback at a given step; with the default interval
    # (0.1 s) a fast machine may finish the case before the first call, so they ask for every step.
    calls = []
    run = talus.Run(talus.load_case(SLOPE), out=tmp_path, threads=1, progress=lambda *a: calls.append(a),
                    progress_interval=0)
    run.run()
    steps = run.summary["mechanics"]["steps"]
    during = [c[1] for c in calls if not c[3]]
    # The start, then one call per history record ([mechanics] history_interval steps apart).
    assert during[0] == 0 and during[-1] == steps
    assert during == sorted(during) and len(set(during)) >= 3


def test_negative_progress_interval_is_refused(tmp_path):
    run = talus.Run(talus.load_case(SLOPE), out=tmp_path, threads=1, progress=lambda *a: None,
                    progress_interval=-1)
    with pytest.raises(ValueError, match="progress_interval"):
        run.run()


def test_sigint_checkpoints_raises_and_restart_matches(tmp_path):
    straight = talus.Run(talus.load_case(SLOPE), out=tmp_path / "straight", threads=1, progress=False)
    straight.run()

    def interrupt(stage, done, total, final):
        if stage == "mechanics" and done >= 50 and not final:
            os.kill(os.getpid(), signal.SIGINT)

    stopped = talus.Run(talus.load_case(SLOPE), out=tmp_path / "stopped", threads=1, progress=interrupt,
                        progress_interval=0)
    with pytest.raises(KeyboardInterrupt, match="continue with talus.Run"):
        stopped.run()
    assert stopped.interrupted
    s = json.loads((tmp_path / "stopped" / "summary.json").read_text())
    assert s["status"] == "interrupted" and s["signal"] == "SIGINT"
    ckpt = tmp_path / "stopped" / "checkpoint.h5"
    assert ckpt.exists() and s["checkpoint"]["file"] == str(ckpt)
    assert 50 <= s["checkpoint"]["last_step"] < straight.summary["mechanics"]["steps"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # Python's handler is back

    resumed = talus.Run(talus.load_case(SLOPE), out=tmp_path / "resumed", threads=1, progress=False, restart=ckpt)
    resumed.run()
    assert comparable(resumed.summary) == comparable(straight.summary)
    np.testing.assert_array_equal(resumed.world.positions, straight.world.positions)
    assert resumed.world.state_hash() == straight.world.state_hash()


def test_callback_exception_stops_the_run_and_propagates(tmp_path):
    def fail(stage, done, total, final):
        if done >= 20:
            raise RuntimeError("enough")

    run = talus.Run(talus.load_case(SLOPE), out=tmp_path, threads=1, progress=fail, progress_interval=0)
    with pytest.raises(RuntimeError, match="enough"):
        run.run()
    assert run.summary["mechanics"]["stop_reason"] == "interrupted"
    assert run.summary["mechanics"]["steps"] < 2000
    assert run.summary["status"] == "error" and "enough" in run.summary["error"]


def test_gil_is_released_while_a_stage_runs(tmp_path):
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            stop.wait(0.001)

    run = talus.Run(talus.load_case(SLOPE, {"mechanics.max_steps": 200, "mechanics.ratio_max": 1e-30}),
                    out=tmp_path, threads=1, progress=False)
    run.run_stage("cut")
    t = threading.Thread(target=count)
    t.start()
    try:
        before = len(ticks)
        run.run_stage("mechanics")
        during = len(ticks) - before
    finally:
        stop.set()
        t.join()
    seconds = run.summary["timing"]["mechanics_s"]
    # A thread that sleeps 1 ms per tick ticks hundreds of times a second when the GIL is free; with the
    # GIL held for the whole stage it could not tick at all.
    assert during >= min(20, 100 * seconds), (during, seconds)


def test_world_run_is_interruptible(tmp_path):
    case = talus.load_case(case_path("verification/inclined_block.toml"))
    world = talus.World.from_case(case)

    def interrupt(stage, done, total, final):
        if done >= 100 and not final:
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        world.run(case, progress=interrupt, progress_interval=0)
    assert 100 <= world.steps < 4558
