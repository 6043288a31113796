"""Offscreen rendering: frames with the hfield road under the wheels, changing as the car drives; mp4 output."""

import numpy as np
import pytest

import vv_mujoco as vv
from vv_mujoco.render import read_video, render_frames, write_video

pytestmark = pytest.mark.usefixtures("offscreen_gl")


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


def _side_camera_scale(sim, height):
    """Pixels per metre at the side camera's distance and the image row of height 0 (the level road)."""
    cam = sim.model.camera("side").id
    pixels_per_metre = height / (2 * -sim.model.cam_pos[cam][1] * np.tan(np.radians(sim.model.cam_fovy[cam]) / 2))
    return pixels_per_metre, height / 2 + sim.model.cam_pos[cam][2] * pixels_per_metre


def test_road_hfield_is_drawn_under_the_wheels():
    """Asserts the road strip is drawn where the road is: in the side view the image row of height 0 is road
    coloured (the checker material, R > G > B) across at least 90 % of the width, and the sky above is not."""
    sim = vv.Simulator(vv.presets.passenger_quarter_car(), vv.roads.CosineBump(0.05, 1.0, start=1.0), 10.0)
    frame = render_frames(sim, sim.run(0.2), fps=5, width=320, height=240)[0].astype(int)
    _, road_row = _side_camera_scale(sim, 240)
    road = (frame[..., 0] > frame[..., 2] + 5) & (frame[..., 1] > frame[..., 2])
    band = road[int(road_row) - 1:int(road_row) + 4].any(axis=0)
    assert band.mean() > 0.9, band.mean()
    assert not road[:20].any()


def test_side_view_is_fixed_to_the_road_so_the_body_heave_shows(tmp_path):
    """Asserts the quarter car's side camera does not follow the body: over an 8 cm bump the body's image moves by its
    simulated heave times the camera's pixels per metre (within 30 % and 2 pixels), several pixels in all."""
    car = vv.presets.passenger_quarter_car()
    sim = vv.Simulator(car, vv.roads.CosineBump(0.08, 2.0, start=1.0), 10.0)
    trajectory = sim.run(0.8)
    frames = render_frames(sim, trajectory, fps=100, width=480, height=360, camera="side")
    blue = (frames[..., 0] < 150) & (frames[..., 2] > 200)  # the body box (the sky is lighter, R > 180)
    rows = np.array([np.nonzero(b.any(axis=1))[0].mean() for b in blue])
    pixels_per_metre, _ = _side_camera_scale(sim, 360)
    heave = trajectory.body_disp[::40][: rows.size]
    k = int(np.argmax(np.abs(heave)))
    moved = rows[0] - rows[k]  # image rows grow downward
    assert moved == pytest.approx(heave[k] * pixels_per_metre, rel=0.3, abs=2.0), (moved, heave[k])
    assert abs(moved) > 4.0


def test_video_is_written_and_read_back(tmp_path):
    """Asserts write_video produces an mp4 that read_video reads back with the same frame count, size and rate, and
    frames close to the rendered ones (lossy codec: mean absolute difference under 8 of 255)."""
    sim, trajectory = _bump_run()
    frames = render_frames(sim, trajectory, fps=10, width=320, height=240)
    path = tmp_path / "bump.mp4"
    write_video(frames, path, fps=10)
    back, fps = read_video(path)
    assert back.shape == frames.shape and fps == pytest.approx(10.0)
    assert np.abs(back.astype(int) - frames.astype(int)).mean() < 8.0


def test_read_video_names_a_missing_file(tmp_path):
    """Asserts read_video raises FileNotFoundError naming the path."""
    with pytest.raises(FileNotFoundError, match="nothing.mp4"):
        read_video(tmp_path / "nothing.mp4")


def test_rollout_cli_writes_a_five_second_video_whose_frames_change(tmp_path, capsys):
    """Asserts `vv-mujoco rollout ID --policy skyhook --video out.mp4 --seconds 5` writes a 5 s mp4 (25 fps) whose
    frames are not blank and change as the car drives, and prints the episode metrics."""
    from vv_mujoco import cli

    path = tmp_path / "rollout.mp4"
    assert cli.main(["rollout", "vv_mujoco/BicycleCarActive-v0", "--policy", "skyhook", "--video", str(path),
                     "--seconds", "5", "--width", "240", "--height", "180"]) == 0
    printed = capsys.readouterr().out
    assert "a_w" in printed and "video: 126 frames at 25 fps" in printed
    frames, fps = read_video(path)
    assert frames.shape[0] == 126 and frames.shape[1:] == (180, 240, 3)
    assert frames.shape[0] / fps == pytest.approx(5.04, abs=0.05)
    assert all(frame.std() > 5 for frame in frames[::10])
    changes = [np.abs(a.astype(int) - b.astype(int)).mean() for a, b in zip(frames[:-10:10], frames[10::10])]
    assert min(changes) > 0.05, changes
