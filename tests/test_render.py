"""Offscreen rendering: frames with the hfield road under the wheels, changing as the car drives; mp4 output."""

import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco.render import render_frames, write_video


def _bump_run():
    sim = vv.Simulator(vv.presets.jazar_full_car(), vv.roads.CosineBump(0.08, 0.8, start=2.0), 10.0)
    return sim, sim.run(1.2)


def test_frames_are_nonempty_and_change_as_the_car_moves():
    """Asserts frames have the requested shape, are not blank, and differ while the car drives over a bump."""
    sim, trajectory = _bump_run()
    frames = render_frames(sim, trajectory, fps=10, width=320, height=240, camera="chase")
    assert frames.shape == (12, 240, 320, 3) and frames.dtype == np.uint8
    assert all(frame.std() > 5 for frame in frames)
    changes = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames[:-1], frames[1:])]
    assert min(changes) > 0.05, changes


def test_road_hfield_is_drawn_under_the_wheels():
    """Asserts the road strips are visible: the lower half of the side view has more lit pixels than blank sky."""
    sim = vv.Simulator(vv.presets.passenger_quarter_car(), vv.roads.CosineBump(0.05, 1.0, start=1.0), 10.0)
    frame = render_frames(sim, sim.run(0.2), fps=5, width=320, height=240)[0]
    assert frame[150:].mean() > 5 * max(frame[:40].mean(), 1.0)


def test_video_is_written(tmp_path):
    """Asserts write_video produces a non-empty mp4 from rendered frames."""
    sim, trajectory = _bump_run()
    frames = render_frames(sim, trajectory, fps=10, width=320, height=240)
    path = tmp_path / "bump.mp4"
    write_video(frames, path, fps=10)
    assert path.stat().st_size > 1000


def test_rollout_cli_writes_a_five_second_video_whose_frames_change(tmp_path, capsys):
    """Asserts `vv-mujoco rollout ID --policy skyhook --video out.mp4 --seconds 5` writes a 5 s mp4 (25 fps) whose
    frames are not blank and change as the car drives, and prints the episode metrics."""
    import mediapy

    from vv_mujoco import cli

    path = tmp_path / "rollout.mp4"
    assert cli.main(["rollout", "vv_mujoco/BicycleCarActive-v0", "--policy", "skyhook", "--video", str(path),
                     "--seconds", "5", "--width", "240", "--height", "180"]) == 0
    printed = capsys.readouterr().out
    assert "a_w" in printed and "video: 126 frames at 25 fps" in printed
    frames = mediapy.read_video(str(path))
    assert frames.shape[0] == 126 and frames.shape[1:] == (180, 240, 3)
    assert frames.shape[0] / frames.metadata.fps == pytest.approx(5.04, abs=0.05)
    assert all(frame.std() > 5 for frame in frames[::10])
    changes = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames[:-10:10], frames[10::10])]
    assert min(changes) > 0.05, changes
