"""EVO end to end on a tiny rendered data set: odometry, EKF, flags, evaluation, CLI."""

import json
import shutil

import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")
pytest.importorskip("numba")
pytest.importorskip("evo")

from secplan.perception import evo
from secplan.perception.evo.dataset import iter_frames, load_dataset, read_tum
from secplan.perception.evo.evaluation import evaluate_arrays
from secplan.perception.evo.odometry import EmbeddedVisualOdometry, EvoConfig
from secplan.perception.evo.pipeline import run_evo
from secplan.perception.evo.so3 import exp_so3, log_so3

from secplan.cli.main import main
from secplan.errors import InputError

FRAMES = 36


@pytest.fixture(scope="module")
def line_set(tmp_path_factory):
    d = tmp_path_factory.mktemp("evo") / "line"
    evo.render("line", d, frames=FRAMES, progress=False)
    return d


def copy_set(src, dst):
    shutil.copytree(src, dst)
    return dst


def test_render_writes_a_complete_data_set(line_set):
    ds = load_dataset(line_set)
    assert len(ds.frame_times) == FRAMES
    assert len(list((line_set / "images").glob("*.png"))) == FRAMES
    t, p, _R = read_tum(line_set / "groundtruth.txt")
    assert len(t) == FRAMES and np.allclose(p[0], ds.initial_position)
    assert ds.imu["t"][-1] >= t[-1] - 0.01


def test_visual_motion_with_known_depths_is_millimetre_accurate(line_set):
    """Inverse estimation alone: poses feed the depth filter, the motion is estimated."""
    ds = load_dataset(line_set)
    _t, p, R = read_tum(line_set / "groundtruth.txt")
    vo = EmbeddedVisualOdometry(ds.camera)
    vo.reset(R[0], p[0])
    errs = []
    for k, _, img, _ in iter_frames(ds):
        res = vo.step(img, (R[max(k - 1, 0)], p[max(k - 1, 0)]), lambda r, k=k: (R[k], p[k]))
        if not res.degraded:
            errs.append(np.linalg.norm(res.position - p[k]))
            assert res.inliers >= 12 and np.all(np.linalg.eigvalsh(res.covariance) > 0)
    assert len(errs) > FRAMES // 2
    assert np.median(errs) < 0.005
    assert len(vo.points[vo.point_ok]) > 50


def test_evo_with_imu_follows_the_ground_truth(line_set, tmp_path):
    out = tmp_path / "traj.txt"
    res = evo.run(line_set, out)
    assert res.degraded == []
    m = evo.evaluate(out, line_set / "groundtruth.txt")
    assert m["path_length"] == pytest.approx(0.58, abs=0.02)
    assert m["ape_rmse"] < 0.03
    # the trajectory really is the estimate, not the ground truth
    assert m["ape_rmse"] > 0
    assert set(res.timings) == {"feature extraction", "optical flow", "motion computation", "depth filter update"}


def test_missing_and_unreadable_frames_are_flagged_not_fatal(line_set, tmp_path):
    d = copy_set(line_set, tmp_path / "broken")
    (d / "images" / "000020.png").unlink()
    (d / "images" / "000025.png").write_bytes(b"not a png")
    res = run_evo(load_dataset(d))
    reasons = dict(res.degraded)
    assert "missing frame" in reasons[20] and "unreadable" in reasons[25]
    assert len(res.times) == FRAMES and np.all(np.isfinite(res.positions))


def test_featureless_frames_are_degraded(line_set, tmp_path):
    d = copy_set(line_set, tmp_path / "blank")
    for k in range(24, 30):
        cv2.imwrite(str(d / "images" / f"{k:06d}.png"), np.full((480, 480), 90, np.uint8))
    res = run_evo(load_dataset(d))
    flagged = {k for k, _ in res.degraded}
    assert flagged & set(range(24, 31))
    assert any("too few" in why for _, why in res.degraded)


def test_imu_out_of_order_is_an_input_error(line_set, tmp_path):
    d = copy_set(line_set, tmp_path / "imu")
    lines = (d / "imu.txt").read_text().splitlines()
    lines[5], lines[6] = lines[6], lines[5]
    (d / "imu.txt").write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match="imu.txt: IMU time stamps out of order"):
        load_dataset(d)


def test_metrics_of_a_shifted_trajectory():
    t = np.arange(100) * 0.1
    p = np.stack([t, np.zeros_like(t), np.zeros_like(t)], 1)
    R = np.broadcast_to(np.eye(3), (100, 3, 3))
    m = evaluate_arrays((t, p + [0, 0.3, 0.4], R), (t, p, R), rpe_delta=1.0)
    assert m["ape_rmse"] == pytest.approx(0.5)
    assert m["final_displacement"] == pytest.approx(0.5)
    assert m["rpe_rmse"] == pytest.approx(0.0, abs=1e-9)
    assert m["path_length"] == pytest.approx(9.9)
    with pytest.raises(InputError, match="^align: "):  # a straight line has no unique alignment
        evaluate_arrays((t, p + [0, 0.3, 0.4], R), (t, p, R), align=True)
    curve = np.stack([np.cos(t), np.sin(t), 0.1 * t], 1)
    assert evaluate_arrays((t, curve + [0, 0.3, 0.4], R), (t, curve, R), align=True)["ape_rmse"] < 1e-9


def test_config_refuses_too_short_tracks():
    with pytest.raises(InputError, match="at least 3 frames"):
        EvoConfig(min_track=2)
    with pytest.raises(InputError, match="pixel_sigma: must be a positive"):
        EvoConfig(pixel_sigma=0.0)


def test_cli_run_and_eval_json(line_set, tmp_path, capsys):
    traj = tmp_path / "t.txt"
    assert main(["evo", "run", str(line_set), "-o", str(traj), "--quiet", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["frames"] == FRAMES and summary["degraded_frames"] == 0
    assert main(["evo", "eval", str(traj), str(line_set / "groundtruth.txt"), "--json"]) == 0
    m = json.loads(capsys.readouterr().out)
    assert {"ape_rmse", "rpe_rmse", "final_displacement", "path_length"} <= set(m)


def test_cli_run_takes_the_tracking_options(line_set, tmp_path, capsys):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    assert main(["evo", "run", str(line_set), "-o", str(a), "--quiet"]) == 0
    assert main(["evo", "run", str(line_set), "-o", str(b), "--quiet", "--pixel-sigma", "0.3", "--derotate"]) == 0
    capsys.readouterr()
    assert main(["evo", "run", str(line_set), "-o", str(tmp_path / "n.txt"), "--quiet", "--no-refine"]) == 0
    capsys.readouterr()
    pa, pb, pn = read_tum(a)[1], read_tum(b)[1], read_tum(tmp_path / "n.txt")[1]
    assert pa.shape == pb.shape == pn.shape
    assert not np.allclose(pa, pb) and not np.allclose(pa, pn)  # the options reach the odometry
    assert main(["evo", "run", str(line_set), "-o", str(tmp_path / "c.txt"), "--pixel-sigma", "-1"]) == 2
    assert "--pixel-sigma" in capsys.readouterr().err
    assert not (tmp_path / "c.txt").exists()
    assert main(["evo", "run", str(line_set), "-o", str(tmp_path / "f.txt"), "--quiet", "--map-heading", "fused"]) == 0
    assert read_tum(tmp_path / "f.txt")[1].shape == pa.shape
    with pytest.raises(SystemExit) as bad:
        main(["evo", "run", str(line_set), "-o", str(tmp_path / "g.txt"), "--map-heading", "gyro"])
    assert bad.value.code == 2 and "--map-heading" in capsys.readouterr().err
    assert not (tmp_path / "g.txt").exists()


def test_the_visual_map_heading_lets_the_filter_learn_the_gyro_bias(tmp_path):
    """A gyro that reads 0.03 rad/s too much about z, over the whole 4 s line. With the map
    built from the fused poses the heading error goes into the map and the visual rotation
    agrees with it; with the visual heading in the map the filter sees the error and learns
    the bias."""
    evo.render("line", tmp_path / "line", progress=False)
    ds = load_dataset(tmp_path / "line")
    ds.imu = dict(ds.imu, gyro=ds.imu["gyro"] + np.array([0.0, 0.0, 0.03]))
    _t, _p, R_true = read_tum(tmp_path / "line" / "groundtruth.txt")
    yaw = {}
    for mode in ("fused", "visual"):
        res = run_evo(ds, map_heading=mode)
        E = R_true[-1].T @ res.rotations[-1]
        yaw[mode] = abs(np.arctan2(E[1, 0], E[0, 0]))
    assert yaw["fused"] > 0.05  # the bias stays in the end heading (0.12 rad uncorrected; measured 0.099)
    assert yaw["visual"] < 0.5 * yaw["fused"]  # measured 0.031


def test_map_heading_must_be_known(line_set):
    with pytest.raises(InputError, match="map_heading"):
        run_evo(load_dataset(line_set), map_heading="gyro")


def test_cli_errors_are_one_line_exit_2(tmp_path, capsys):
    assert main(["evo", "run", str(tmp_path / "nope"), "-o", str(tmp_path / "x.txt")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("secplan: error:") and err.count("\n") == 1
    bad = tmp_path / "bad.txt"
    bad.write_text("0 1 2\n")
    assert main(["evo", "eval", str(bad), str(bad)]) == 2
    assert "bad.txt:1: expected 8 numbers" in capsys.readouterr().err
    assert not (tmp_path / "x.txt").exists()


def test_cli_render_small(tmp_path, capsys):
    assert main(["evo", "render", "--scenario", "liftoff", "-o", str(tmp_path / "l"), "--frames", "3", "--quiet"]) == 0
    assert "wrote 3 frames" in capsys.readouterr().out
    assert main(["evo", "render", "--scenario", "lift", "-o", str(tmp_path / "x"), "--quiet"]) == 2


def test_prior_pose_predicts_where_features_are_tracked(line_set):
    """Gyro-aided tracking: the prior pose puts LK's start next to the feature's new pixel."""
    ds = load_dataset(line_set)
    _t, p, R = read_tum(line_set / "groundtruth.txt")
    vo = EmbeddedVisualOdometry(ds.camera, EvoConfig(predict_flow=False))
    vo.reset(R[0], p[0])
    pred_err, flow = [], []
    for k, _, img, _ in iter_frames(ds):
        if k >= 2 and vo.point_ok.sum() > 20:
            guess = vo._predicted_pixels(R[k], p[k])
            ids, before = vo.ids.copy(), vo.px.copy()
            ok = vo.point_ok.copy()
        else:
            guess = None
        vo.step(img, (R[max(k - 1, 0)], p[max(k - 1, 0)]), lambda r, k=k: (R[k], p[k]))
        if guess is not None:
            idx = {i: j for j, i in enumerate(vo.ids.tolist())}
            for j in np.flatnonzero(ok):
                if ids[j] in idx:
                    pred_err.append(np.linalg.norm(guess[j] - vo.px[idx[ids[j]]]))
                    flow.append(np.linalg.norm(before[j] - vo.px[idx[ids[j]]]))
    assert len(pred_err) > 200
    # the prediction is sub-pixel and much closer than "no motion" (the last pixel)
    assert np.median(pred_err) < 0.1
    assert np.median(pred_err) < 0.5 * np.median(flow)


def test_visual_rotation_does_not_override_the_gyro_but_position_is_fused():
    """EKF decision (docs/evo.md): a visual rotation counts only to the rotation floor."""
    from secplan.perception.evo.ekf import ImuEkf
    from secplan.perception.evo.so3 import exp_so3, log_so3

    ekf = ImuEkf(np.eye(3), np.zeros(3), np.zeros(3))
    ekf.propagate(np.array([0.0, 0.0, 9.81]), np.zeros(3), 1 / 30)
    R_vo = exp_so3(np.radians([0.0, 0.0, 1.0]))
    c_vo = ekf.p + np.array([0.01, 0.0, 0.0])
    ekf.update_pose(R_vo, c_vo, np.eye(6) * 1e-10)
    moved_deg = np.degrees(np.linalg.norm(log_so3(ekf.R)))
    assert 0.0 < moved_deg < 0.1  # the gyro's 1 mrad beats a 10 mrad floor
    assert ekf.p[0] > 0.005  # the position follows the visual estimate


def test_anchor_rotation_cancels_a_drift_common_to_the_map(line_set):
    """Relative rotation over a window: both poses are solved against one map, so a rotation
    of the whole map (its slow drift) shows in the absolute pose but not in the relative one."""
    ds = load_dataset(line_set)
    _t, p, R = read_tum(line_set / "groundtruth.txt")
    vo = EmbeddedVisualOdometry(ds.camera)
    vo.reset(R[0], p[0])
    a, k = 15, 30
    for j, _, img, _ in iter_frames(ds):
        vo.step(img, (R[max(j - 1, 0)], p[max(j - 1, 0)]), lambda r, j=j: (R[j], p[j]))
        if j == a:
            vo.mark_anchor(R[a], p[a])
        if j == k:
            break
    drift = exp_so3(np.radians([0.0, 0.0, 2.0]))
    vo.points = p[k] + (vo.points - p[k]) @ drift.T
    sel = np.flatnonzero(vo.point_ok)
    R_k, _c, inl, _cov = vo._gauss_newton(vo.points[sel], vo.point_cov[sel], vo.px[sel], R[k], p[k])
    assert inl.sum() >= 12
    assert np.degrees(np.linalg.norm(log_so3(R[k].T @ R_k))) > 1.5  # the absolute pose follows the map
    rel, cov = vo.anchor_rotation(R_k)
    err = np.linalg.norm(log_so3((R[a].T @ R[k]).T @ rel))
    assert err < 1e-3  # rad: the common drift cancels
    assert np.all(np.linalg.eigvalsh(cov) > 0)


def test_relative_heading_teaches_the_gyro_bias_but_not_roll_and_pitch():
    """EKF decision (docs/evo.md): the windowed visual rotation is fused for the heading only."""
    from secplan.perception.evo.ekf import EkfNoise, ImuEkf

    bias = np.array([0.0, 0.0, 3e-3])
    ekf = ImuEkf(np.eye(3), np.zeros(3), np.zeros(3), EkfNoise(vo_floor_rot=1.0, vo_floor_pos=1.0))
    for _ in range(5):
        ekf.clone_anchor()
        for _ in range(100):  # 0.5 s hovering; the gyro reads only its bias
            ekf.propagate(np.array([0.0, 0.0, 9.81]), bias, 0.005)
        # truth: no rotation, but the visual pitch is off by 1 mrad (ignored: gravity sees it)
        ekf.update_relative_rotation(exp_so3(np.array([0.0, 1e-3, 0.0])), np.eye(3) * 1e-8)
    assert ekf.bg[2] == pytest.approx(3e-3, rel=0.2)
    assert abs(ekf.bg[1]) < 1e-5


def test_pipeline_with_windowed_relative_heading_follows_the_ground_truth(line_set, tmp_path):
    from secplan.perception.evo.ekf import EkfNoise

    res = run_evo(load_dataset(line_set), noise=EkfNoise(rel_window=10))
    _t, p, R = read_tum(line_set / "groundtruth.txt")
    m = evaluate_arrays((res.times, res.positions, res.rotations), (_t, p, R))
    assert res.degraded == []
    assert 0 < m["ape_rmse"] < 0.03


def test_tracks_that_jump_are_outliers_and_do_not_move_the_pose(line_set):
    """Robustness of the inverse estimation: at frame 12 every tenth track jumps 8 px (it
    slid onto another feature, or the feature moved). The Huber weight keeps the pose on the
    other tracks, and the outlier gate takes the jumped ones out of the inliers and drops them."""
    ds = load_dataset(line_set)
    _t, p, R = read_tum(line_set / "groundtruth.txt")

    class Jumpy(EmbeddedVisualOdometry):
        jumped = np.zeros(0, np.int64)

        def _track(self, prev, img, guess=None):
            super()._track(prev, img, guess)
            if self.frames == 12:
                hit = self.point_ok & (self.ids % 10 == 0)
                self.px[hit] += np.array([8.0, -4.0])
                Jumpy.jumped = self.ids[hit].copy()

    vo = Jumpy(ds.camera)
    vo.reset(R[0], p[0])
    for k, _, img, _ in iter_frames(ds):
        used_before = int(vo.point_ok.sum())
        res = vo.step(img, (R[max(k - 1, 0)], p[max(k - 1, 0)]), lambda r, k=k: (R[k], p[k]))
        if k == 12:
            assert len(Jumpy.jumped) >= 5
            assert not res.degraded
            # least squares without the Huber weight is off by 3 cm here
            assert np.linalg.norm(res.position - p[k]) < 0.008
            assert res.inliers <= used_before - len(Jumpy.jumped) + 1
            assert np.isin(Jumpy.jumped, vo.ids).sum() <= 1
            break
    else:
        pytest.fail("frame 12 not reached")


def test_cli_runs_several_recordings_on_a_local_cluster(line_set, tmp_path, capsys):
    """Several DIRs: one task each; the trajectories of single runs, a missing data set is
    its own error and the others finish."""
    a = copy_set(line_set, tmp_path / "in" / "a")
    b = copy_set(line_set, tmp_path / "in" / "b")
    single = tmp_path / "single.txt"
    assert main(["evo", "run", str(a), "-o", str(single), "--quiet"]) == 0
    out, res = tmp_path / "out", tmp_path / "r.jsonl"
    capsys.readouterr()
    rc = main(["evo", "run", str(a), str(b), str(tmp_path / "in" / "missing"), "-o", str(out),
               "--quiet", "--json", "--jobs", "2", "--results", str(res)])
    captured = capsys.readouterr()
    assert rc == 2 and "missing" in captured.err
    summary = json.loads(captured.out)
    assert set(summary) == {"a", "b"} and summary["a"]["frames"] == FRAMES
    assert (out / "a.txt").read_text() == single.read_text() == (out / "b.txt").read_text()
    recs = {r["task"]: r["status"] for r in map(json.loads, res.read_text().splitlines())}
    assert recs == {"a": "ok", "b": "ok", "missing": "error"}
