"""``jupp run`` end to end on the simulated Jupp: recording, errors, localhost-only serving.

The robot file's own hierarchy (robots/jupp.yaml: robot -> trunk -> legs, arms -> 19 joints,
gait running) is recorded for half a second of simulated time in MuJoCo and read back; values
are compared with the framework's snapshots and the 3D poses with MuJoCo's at the same times.
"""

from __future__ import annotations

import socket
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from inspect_rrd import at, blueprint_strings, latest_at, read_recording

from framework.recording import Recorder, close_recording, open_recording
from framework.recording.paths import t_ns
from framework.recording.sinks import start_web_server
from jupp.run import main as run_main

ROOT = Path(__file__).resolve().parents[2]
JUPP = str(ROOT / "robots" / "jupp.yaml")


@pytest.fixture(scope="module")
def jupp_recording(tmp_path_factory):
    from sim.rerun_world import MujocoWorldLog
    from sim.session import Session

    session = Session(JUPP, seed=0)
    rt = session.runtimes[0]
    rt.timing = True
    ups = rt.scheduler.units_per_s
    world = session.sim.world
    snaps: dict = {}
    poses: dict = {}
    pelvis = world.model.body("jupp/pelvis").id

    def keep(inst) -> None:
        tn = t_ns(Fraction(inst.tick, ups))
        for v in inst.layers:
            snaps[(v.path, tn)] = r = v.record()
            for i, m in enumerate(v.members):  # group members: (the group's record, row)
                snaps[(m, tn)] = (r, i)
        poses[tn] = world.data.xpos[pelvis].copy()

    rt.add_observer(keep)
    rec = rr.RecordingStream("jupp_test_run")
    recorder = Recorder(rt, rec, detail="default", world=MujocoWorldLog(world.model, world.data))
    path = tmp_path_factory.mktemp("jupp") / "jupp.rrd"
    open_recording(rec, recorder.blueprint, rrd=path)
    recorder.attach()
    session.run(0.5)
    recorder.detach()
    close_recording(rec)
    return snaps, poses, read_recording(path), path


def test_jupp_entities_and_layers(jupp_recording):
    _, _, rec, path = jupp_recording
    for a in ("jupp", "jupp/trunk", "jupp/trunk/left_leg", "jupp/trunk/imu", "jupp/camera"):
        assert any(k.startswith(f"agents/{a}/sensors/") or k.startswith(f"agents/{a}/actuators/")
                   for k in rec), a
    # the joints: one entity per quantity and limb, a series per joint
    assert rec["agents/jupp/trunk/left_leg/joints/pos_rad"]["SeriesLines:names"][1][0] == [
        "left_thigh_yaw", "left_hip_roll", "left_hip_pitch", "left_knee", "left_ankle_pitch",
        "left_ankle_roll"]
    assert rec["agents/jupp/trunk/joints/pos_rad"]["SeriesLines:names"][1][0] == ["trunk_pitch"]
    assert "agents/jupp/trunk/activation" in rec
    assert "world/bodies/jupp.pelvis" in rec and "world/bodies/jupp.pelvis/jupp.pelvis" in rec
    # a plot of one value: named by field with unit, one unit per plot
    names = rec["agents/jupp/trunk/left_leg/actuators/angle"]["SeriesLines:names"][1][0]
    assert names == ["leg_roll_rad [rad]", "leg_pitch_rad [rad]", "leg_yaw_rad [rad]",
                     "foot_roll_rad [rad]", "foot_pitch_rad [rad]"]
    assert rec["agents/jupp/trunk/left_leg/actuators/value"]["SeriesLines:names"][1][0] == [
        "leg_extension [1]"]
    assert rec["agents/jupp/trunk/sensors/velocity"]["SeriesLines:names"][1][0] == [
        "forward [m/s]", "left [m/s]"]  # gait_velocity, the plot's title
    assert "gait_velocity/ccw [rad/s]" in rec["agents/jupp/trunk/sensors/angular_velocity"][
        "SeriesLines:names"][1][0]  # beside attitude rates: a plot of several values
    per_child = rec["agents/jupp/trunk/left_leg/actuators_per_child/angle"]["SeriesLines:names"]
    assert "left_knee" in per_child[1][0]
    tabs = blueprint_strings(path, "ContainerBlueprint:display_name")
    assert {"overview", "robot", "trunk", "legs", "arms", "joints"} <= set(tabs)
    # the legs tab: one column per leg, named after it
    assert {"left_leg", "right_leg", "left_arm", "right_arm"} <= set(tabs)


def test_jupp_values_equal_snapshots(jupp_recording):
    snaps, poses, rec, _ = jupp_recording
    legs = rec["agents/jupp/trunk/left_leg/actuators/angle"]["Scalars:scalars"]
    knees = rec["agents/jupp/trunk/left_leg/joints/pos_rad"]
    knee = knees["SeriesLines:names"][1][0].index("left_knee")
    # default detail: body parts (83.3 Hz) every 3rd tick, joints (180 Hz) every 12th, rows
    # equal to both neighbours left out: the latest-at value at every sampled tick is the
    # snapshot's
    leg_grid = [t_ns(Fraction(36 * k, 1000)) for k in range(14)]  # [0, 0.5) s
    assert {int(t) for t in legs[0]} <= set(leg_grid) and int(legs[0][0]) == 0
    for tn in leg_grid:
        snap = snaps[("jupp/trunk/left_leg", tn)]["actuators"]
        want = np.ravel(snap["leg_command"])[:5].astype(float).tolist()  # the angles
        assert latest_at(legs, tn) == want, tn
    knee_grid = [t_ns(Fraction(12 * k, 180)) for k in range(8)]
    assert [int(t) for t in knees["Scalars:scalars"][0]] == knee_grid  # moving joints: all kept
    for tn in knee_grid:
        group, i = snaps[("left_knee", tn)]
        want = float(np.asarray(group["sensors"]["pos_rad"])[i])
        assert at(knees["Scalars:scalars"], tn)[knee] == want
    body = rec["world/bodies/jupp.pelvis"]["Transform3D:translation"]
    assert len(body[0]) >= 10  # 20 Hz over 0.5 s
    for tn in body[0]:
        assert at(body, int(tn))[0] == pytest.approx(poses[int(tn)], abs=1e-6)


def test_run_records_and_says_how_to_open(tmp_path, capsys):
    out = tmp_path / "out" / "r.rrd"
    assert run_main([JUPP, "--duration", "0.3", "--rrd", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"recording saved to {out}" in text and "open it with:" in text
    assert "--serve-web --bind 127.0.0.1" in text
    assert "simulated 0.300 s" in text
    rec = read_recording(out)
    assert "agents/jupp/trunk/actuators/velocity" in rec and "log" in rec


def test_missing_demo_is_a_clear_error(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert run_main(["demos/striker.yaml", "--rrd", "out/striker.rrd"]) == 2
    err = capsys.readouterr().err
    # run outside the repo root: the repo-relative demo is suggested
    assert "'demos/striker.yaml' does not exist" in err
    assert f"did you mean {ROOT / 'demos' / 'striker.yaml'}" in err
    assert not (tmp_path / "out").exists()
    assert run_main(["demos/nosuch.yaml"]) == 2
    err = capsys.readouterr().err
    assert "'demos/nosuch.yaml' does not exist" in err and "did you mean" not in err


def test_directory_argument_is_reported_as_a_directory(capsys):
    assert run_main([str(ROOT / "demos")]) == 2
    err = capsys.readouterr().err
    assert "is a directory, not a composition file" in err
    named = err.split("it holds e.g. ")[1].strip().split(", ")
    assert named and all((ROOT / "demos" / n).is_file() for n in named), named


def test_viewer_without_display_says_so(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert run_main([JUPP, "--viewer", "--duration", "0.1"]) == 2
    err = capsys.readouterr().err
    assert "no display" in err and "--rrd" in err and "--serve" in err


@pytest.mark.parametrize("args", [
    ["--duration", "0"], ["--duration", "-1"], ["--duration", "inf"], ["--duration", "nan"],
    ["--duration", "soon"], ["--seed", "-1"], ["--detail", "everything"],
])
def test_bad_arguments(args, capsys):
    with pytest.raises(SystemExit) as exc:
        run_main([JUPP, *args])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert f"argument {args[0]}" in err and "Traceback" not in err


def _listening_addresses(port: int) -> set[str]:
    """Local addresses with a LISTEN socket on ``port`` (Linux /proc/net/tcp, tcp6)."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            local, state = line.split()[1], line.split()[3]
            addr, p = local.split(":")
            if int(p, 16) == port and state == "0A":
                found.add(addr)
    return found


def test_serve_binds_localhost_only():
    server = start_web_server(grpc_port=0, web_port=0)
    try:
        for port in (server.grpc_port, server.web_port):
            assert _listening_addresses(port) == {"0100007F"}, port  # 127.0.0.1, nothing else
        assert server.web_url.startswith(f"http://127.0.0.1:{server.web_port}/")
        rec = rr.RecordingStream("jupp_test_serve")
        rec.set_sinks(rr.GrpcSink(server.grpc_url))
        rec.log("x", rr.TextLog("hello"))
        rec.flush()
        rec.disconnect()
        with socket.create_connection(("127.0.0.1", server.web_port), timeout=5):
            pass
    finally:
        server.stop()
    assert server.proc.poll() is not None


def test_run_serve_prints_the_address(capsys):
    assert run_main([JUPP, "--duration", "0.1", "--serve", "--serve-seconds", "0"]) == 0
    text = capsys.readouterr().out
    assert "web viewer (localhost only): http://127.0.0.1:" in text


def test_recording_does_not_change_the_run(tmp_path):
    """Observing is read-only: the same seed gives the same physics with or without a recorder."""
    from sim.rerun_world import MujocoWorldLog
    from sim.session import Session

    def final_state(record: bool) -> np.ndarray:
        session = Session(JUPP, seed=4)
        rec = None
        if record:
            rt = session.runtimes[0]
            rt.timing = True
            rec = rr.RecordingStream("jupp_test_readonly")
            w = session.sim.world
            recorder = Recorder(rt, rec, detail="full", world=MujocoWorldLog(w.model, w.data))
            open_recording(rec, recorder.blueprint, rrd=tmp_path / "ro.rrd")
            recorder.attach()
        session.run(0.3)
        if rec is not None:
            recorder.detach()
            close_recording(rec)
        return session.sim.world.data.qpos.copy()

    assert np.array_equal(final_state(False), final_state(True))


def test_blueprint_groups_each_legs_series(jupp_recording):
    from inspect_rrd import blueprint_containers

    containers = blueprint_containers(jupp_recording[3])
    for leg in ("left_leg", "right_leg"):
        origins = containers[leg]
        base = f"agents/jupp/trunk/{leg}"
        # the leg interface values (leg_command) by family, and the joint targets it sends down
        assert f"{base}/actuators/angle" in origins and f"{base}/actuators/value" in origins
        assert f"{base}/actuators_per_child/angle" in origins
    # the trunk's tab leaves out its per-leg commands: they are the legs' own values, next tab
    trunk = containers["trunk plots"]
    assert "agents/jupp/trunk/sensors/angle" in trunk  # phi_trunk, the central clock
    assert not [o for o in trunk if "actuators_per_child" in o]
    # the joints tab: a column per limb, a row per joint quantity
    assert containers["left_leg joints"] == [
        f"agents/jupp/trunk/left_leg/joints/{v}"
        for v in ("pos_rad", "target_rad", "error_rad", "vel_rad_s", "duty")]
