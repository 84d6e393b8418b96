"""Synthetic flights, IMU synthesis and the EKF of EVO."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from secplan.perception.evo.ekf import ImuEkf, dead_reckoning
from secplan.perception.evo.scenarios import ImuNoise, make_scenario, synthesize_imu, true_motion
from secplan.perception.evo.so3 import (
    exp_so3,
    log_so3,
    matrix_to_quat,
    quat_to_matrix,
    with_heading_of,
)

from secplan.errors import InputError


@pytest.mark.parametrize(
    "name, length, tol",
    [("line", 2.0, 0.01), ("liftoff", 1.5, 0.01), ("circle", 2 * np.pi, 0.02), ("indoor", 3 * np.pi * 3, 0.1), ("urban", 393.0, 3.0)],
)
def test_scenario_lengths_match_the_thesis_set_up(name, length, tol):
    assert make_scenario(name).trajectory.length() == pytest.approx(length, abs=tol)


def test_heading_modes():
    t = np.linspace(0.5, 3.0, 20)
    _, R_fixed = make_scenario("circle_fixed").trajectory.pose(t)
    _, R_tan = make_scenario("circle").trajectory.pose(t)
    yaw_fixed = np.arctan2(R_fixed[:, 1, 0], R_fixed[:, 0, 0])
    yaw_tan = np.unwrap(np.arctan2(R_tan[:, 1, 0], R_tan[:, 0, 0]))
    assert np.ptp(yaw_fixed) < 1e-9
    assert np.ptp(yaw_tan) > 1.0


def test_unknown_scenario_is_an_input_error():
    with pytest.raises(InputError, match="did you mean 'urban'"):
        make_scenario("urbn")


@pytest.mark.parametrize("name", ["square", "circle"])
def test_exact_imu_integrates_back_to_the_ground_truth(name):
    sc = make_scenario(name)
    imu = synthesize_imu(sc.trajectory, 400.0, None)
    t = sc.frame_times()
    p, R = sc.trajectory.pose(t)
    v0 = true_motion(sc.trajectory, np.array([0.0]))[1][0]
    P, Rs = dead_reckoning(imu["t"], imu["acc"], imu["gyro"], R[0], p[0], v0, t)
    assert np.linalg.norm(P - p, axis=1).max() < 0.05  # first-order integration over ~15 s
    assert np.degrees(np.linalg.norm(log_so3(np.einsum("nji,njk->nik", R, Rs)), axis=1)).max() < 0.1


def test_imu_noise_and_bias_are_what_the_model_says():
    sc = make_scenario("line")
    clean = synthesize_imu(sc.trajectory, 200.0, None)
    noisy = synthesize_imu(sc.trajectory, 200.0, ImuNoise(accel_walk=0, gyro_walk=0), seed=3)
    bias = noisy["acc_bias"]
    assert np.linalg.norm(bias, axis=1) == pytest.approx(0.05)  # constant bias, random direction
    white = noisy["acc"] - clean["acc"] - bias
    sigma = 0.01 * np.sqrt(200)  # density times sqrt(rate)
    assert white.std(axis=0) == pytest.approx([sigma] * 3, rel=0.1)
    assert np.abs(white.mean(axis=0)).max() < 4 * sigma / np.sqrt(len(white))


def test_ekf_update_pulls_towards_the_measurement_and_shrinks_covariance():
    f = ImuEkf(np.eye(3), np.zeros(3), np.zeros(3))
    for _ in range(100):
        f.propagate(np.array([0, 0, 9.81]), np.zeros(3), 0.01)
    before = np.trace(f.P[:3, :3])
    cov = np.diag([1e-6] * 3 + [1e-4] * 3)
    f.update_pose(exp_so3(np.array([0, 0, 0.01])), np.array([0.1, 0, 0]), cov)
    assert 0.0 < f.p[0] < 0.1
    assert np.trace(f.P[:3, :3]) < before


def test_quaternion_round_trip():
    rng = np.random.default_rng(1)
    R = exp_so3(rng.normal(size=(50, 3)))
    np.testing.assert_allclose(quat_to_matrix(matrix_to_quat(R)), R, atol=1e-12)
    np.testing.assert_allclose(exp_so3(log_so3(R)), R, atol=1e-10)


_vec = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3).map(np.array)


@settings(max_examples=60, deadline=None)
@given(_vec, st.floats(-3.1, 3.1), _vec)
def test_with_heading_of_keeps_the_tilt_and_takes_the_heading(tilt, turn, other):
    """The map's rotation in EVO+IMU: the heading from vision, roll and pitch from the filter."""
    R_tilt = exp_so3(tilt)
    Rz = exp_so3(np.array([0.0, 0.0, turn]))
    # differing only by a turn about world z, the heading is taken exactly
    np.testing.assert_allclose(with_heading_of(Rz @ R_tilt, R_tilt), Rz @ R_tilt, atol=1e-9)
    # for any other rotation, the body still sees gravity as R_tilt does
    out = with_heading_of(exp_so3(other), R_tilt)
    np.testing.assert_allclose(out.T @ np.array([0.0, 0.0, 1.0]), R_tilt.T @ np.array([0.0, 0.0, 1.0]), atol=1e-9)
    np.testing.assert_allclose(out @ out.T, np.eye(3), atol=1e-9)
