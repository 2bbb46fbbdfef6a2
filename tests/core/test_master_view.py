"""The master arm view spec (mmlab.viz.master, lab issue 14): the joints where the two links put them (checked by an
independent computation), the tracking error, the shared force scale, the same frames as the top-down view, and
errors that name the field."""
import doctest
import json

import numpy as np
import pytest

from mmlab.viz import master as master_module
from mmlab.viz.master import FORCE_SHARE, TRAIL_SECONDS, master_arm_view
from mmlab.viz.scene import frame_indices

LENGTHS = (0.12, 0.08)  # m: unequal (paper 2's are 0.1 and 0.1), so that a swapped link would show
COUNT = 1201  # 12 s at 10 ms


def arm(**changes):
    """The arguments of master_arm_view for a swinging arm; ``changes`` replace some."""
    t = np.linspace(0.0, 12.0, COUNT)
    q = np.column_stack((0.7 + 0.35 * np.sin(0.5 * np.pi * t), 1.3 + 0.3 * np.sin(0.5 * np.pi * t + 0.8)))
    # the target: the hand (by hand, below) moved by a small rotating error of 3 mm
    c1, c12 = np.cos(q[:, 0]), np.cos(q[:, 0] + q[:, 1])
    s1, s12 = np.sin(q[:, 0]), np.sin(q[:, 0] + q[:, 1])
    hand = np.column_stack((LENGTHS[0] * c1 + LENGTHS[1] * c12, LENGTHS[0] * s1 + LENGTHS[1] * s12))
    target = hand + 0.003 * np.column_stack((np.cos(t), np.sin(t)))
    human = np.column_stack((0.5 * np.sin(np.pi * t), np.sin(np.pi * t)))  # paper 2's F_h [N]
    felt = np.column_stack((-0.2 * np.sin(0.5 * t), 0.1 * np.cos(0.5 * t)))
    args = {"title": "Master", "caption": "the operator's arm", "t": t, "q_m": q, "lengths": LENGTHS,
            "target": target, "human_force": human, "feedback_force": felt}
    args.update(changes)
    return args


def test_the_joints_are_where_the_links_put_them_and_the_error_is_the_hands_from_the_target():
    args = arm()
    spec = master_arm_view(**args, max_frames=300)
    json.dumps(spec)
    pick = frame_indices(COUNT, 300)
    assert spec["type"] == "master_arm" and len(spec["t"]) == len(pick) <= 300
    assert spec["t"][-1] == pytest.approx(12.0)
    q = args["q_m"][pick]
    points = np.array(spec["points"])
    assert points.shape == (len(pick), 3, 2)
    # an independent computation: link 1 from the base at angle q1, link 2 from the elbow at q1 + q2
    elbow = LENGTHS[0] * np.column_stack((np.cos(q[:, 0]), np.sin(q[:, 0])))
    hand = elbow + LENGTHS[1] * np.column_stack((np.cos(q[:, 0] + q[:, 1]), np.sin(q[:, 0] + q[:, 1])))
    assert np.abs(points[:, 0]).max() == 0.0, "the base is the frame's origin"
    assert np.abs(points[:, 1] - elbow).max() <= 0.5e-5 + 1e-12
    assert np.abs(points[:, 2] - hand).max() <= 0.5e-5 + 1e-12
    assert np.abs(np.hypot(*(points[:, 1] - points[:, 0]).T) - LENGTHS[0]).max() <= 1e-5
    assert np.abs(np.array(spec["q"]) - q).max() <= 0.5e-5 + 1e-12
    # |e_m| = |x_m - x_md|: 3 mm here, to 6 significant digits (finer than the positions: the ARC's is ~1e-5 m)
    assert np.abs(np.array(spec["error"]) - 0.003).max() <= 1e-8
    assert np.abs(np.array(spec["target"]) - args["target"][pick]).max() <= 0.5e-5 + 1e-12
    assert np.abs(np.array(spec["human_force"]) - args["human_force"][pick]).max() <= 0.5e-4 + 1e-12
    assert np.abs(np.array(spec["feedback_force"]) - args["feedback_force"][pick]).max() <= 0.5e-4 + 1e-12
    assert spec["lengths"] == [0.12, 0.08] and spec["workspace_radius"] == pytest.approx(0.2)
    assert spec["trail"] == TRAIL_SECONDS


def test_the_frames_are_the_top_down_views_for_the_same_run():
    """Both animated views of a run sample the same frames, so one playback clock shows the same instant in both."""
    from mmlab.viz.topdown import MAX_FRAMES
    t = np.round(np.arange(0.0, 15.0 + 0.0025, 0.005), 6)  # a 15 s run at 5 ms: 3001 samples
    args = arm(t=t, **{key: np.resize(value, (len(t), 2)) for key, value in arm().items()
                       if key in ("q_m", "target", "human_force", "feedback_force")})
    spec = master_arm_view(**args)
    assert spec["t"] == np.round(t[frame_indices(len(t), MAX_FRAMES)], 6).tolist()
    short = master_arm_view(**args, max_frames=7)
    assert short["t"] == np.round(t[frame_indices(len(t), 7)], 6).tolist()


def test_both_forces_share_one_scale_set_by_the_largest_of_either_over_the_whole_run():
    args = arm()
    felt = args["feedback_force"].copy()
    felt[601] = [3.0, 4.0]  # 5 N, larger than F_h's 1.12 N, at a sample the 100 frames skip (stride 13)
    pick = frame_indices(COUNT, 100)
    assert 601 not in pick
    spec = master_arm_view(**dict(args, feedback_force=felt), max_frames=100)
    assert spec["force_scale"] * 5.0 == pytest.approx(FORCE_SHARE * 0.2, rel=1e-5)
    largest_human = np.hypot(args["human_force"][:, 0], args["human_force"][:, 1]).max()
    spec = master_arm_view(**args)
    assert spec["force_scale"] * largest_human == pytest.approx(FORCE_SHARE * 0.2, rel=1e-5)
    spec = master_arm_view(**args, workspace_radius=0.25, force_scale=0.02, trail=2.5)
    assert (spec["workspace_radius"], spec["force_scale"], spec["trail"]) == (0.25, 0.02, 2.5)
    still = master_arm_view(**dict(args, human_force=0 * args["human_force"], feedback_force=0 * felt))
    assert still["force_scale"] == pytest.approx(FORCE_SHARE * 0.2), "no force at all: a scale all the same"


def _nan_at(array, k):
    out = np.array(array, dtype=float)
    out[k] = np.nan
    return out


@pytest.mark.parametrize("change, named", [
    (lambda a: {"q_m": a["q_m"][:-1]}, r"q_m: shape \(1200, 2\) does not match the 1201 samples of t"),
    (lambda a: {"q_m": a["q_m"][:, :1]}, r"q_m: shape \(1201, 1\)"),
    (lambda a: {"target": _nan_at(a["target"], 17)}, r"target: a value is not finite \(sample 17\)"),
    (lambda a: {"human_force": a["human_force"][::2]}, r"human_force: shape \(601, 2\)"),
    (lambda a: {"feedback_force": "felt"}, r"feedback_force: not an array of numbers"),
    (lambda a: {"lengths": (0.0, 0.1)}, r"lengths\[0\]: 0\.0 must be a positive number"),
    (lambda a: {"lengths": (0.1, float("nan"))}, r"lengths\[1\]: nan must be a positive number"),
    (lambda a: {"lengths": (0.1, 0.1, 0.1)}, r"lengths: \(0\.1, 0\.1, 0\.1\) is not the two link lengths"),
    (lambda a: {"lengths": 0.2}, r"lengths: 0\.2 is not the two link lengths"),
    (lambda a: {"workspace_radius": -0.2}, r"workspace_radius: -0\.2 must be a positive number"),
    (lambda a: {"force_scale": 0.0}, r"force_scale: 0\.0 must be a positive number"),
    (lambda a: {"trail": "long"}, r"trail: 'long' is not a number"),
    (lambda a: {"t": a["t"][::-1]}, r"t: times must increase"),
    (lambda a: {"t": []}, r"t: a non-empty 1-D array"),
    (lambda a: {"max_frames": 1}, r"max_frames: 1 must be a whole number >= 2"),
])
def test_bad_inputs_raise_naming_the_field(change, named):
    args = arm()
    args.update(change(args))
    with pytest.raises(ValueError, match="^" + named):
        master_arm_view(**args)


def test_the_modules_examples_run():
    """viz.master's docstring example prints what it says."""
    result = doctest.testmod(master_module, optionflags=doctest.NORMALIZE_WHITESPACE, verbose=False)
    assert result.attempted >= 1 and result.failed == 0, result
