"""Animation frames of the ASLIP (torso, hip, leg; Poulakakis (2009) §3) and
of the ES-SLIP (§4.2) drawn where the models' kinematics put them: the toe
from the generated stance kinematics (:mod:`hopsim.models.generated.aslip_eqs`)
and the touchdown guard (3.4), the torso 2L long at the pitch θ of the state."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image, ImageSequence

from hopsim import simulate
from hopsim.control import close_loop
from hopsim.control.slip_embedding import SLIPEmbedding
from hopsim.models import aslip as a
from hopsim.models.aslip import ASLIP
from hopsim.models.es_slip import ESSLIP
from hopsim.models.generated import aslip_eqs as eqs
from hopsim.viz import animate
from hopsim.viz.animate import _scene, frame_times, sample_at, skeleton
from hopsim.viz.frame import run_data

DT = 2e-3
ROUND_OFF = 1e-12
# frames interpolate the samples linearly: the toe of an interpolated stance
# state is off the ground by O(a dt²) ≲ 10 m/s² · (2 ms)² / 8
INTERPOLATION = 1e-4


def scene_of(traj, fps=25):
    d = run_data(traj)
    times, speed = frame_times(float(d.t[0]), float(d.t[-1]), fps)
    ys, modes = sample_at(d.t, d.y, d.mode, times)
    return _scene(traj, d, times, speed, dpi=50), ys, modes


def drawn(scene, k):
    """(leg, joints, body) line data and the COM disc's centre of frame ``k``."""
    scene.update(k)
    art = scene.artists
    data = [np.column_stack(art[n].get_data()).astype(float) for n in ("leg", "joints", "body")]
    return (*data, np.asarray(art["com"].center, float))


@pytest.fixture(scope="module")
def aslip_run():
    """The passive ASLIP of aslip-passive: flight, a stance, a flight, the fall."""
    m = ASLIP()
    return simulate(m, m.state(), t_end=0.6, dt_sample=DT)


def test_aslip_frames_follow_its_kinematics(aslip_run):
    m, p = aslip_run.model, aslip_run.model.pack()
    (td,) = [e for e in aslip_run.events if e.kind == "touchdown"]
    q_td = np.array([td.y_after[a.LEG], td.y_after[a.PHI], td.y_after[a.TH]])
    toe_x = td.y_after[a.X] - eqs.com_position(q_td, p)[0]  # the COM relative to the toe
    scene, ys, modes = scene_of(aslip_run)
    assert {int(k) for k in modes} == {a.FLIGHT, a.STANCE}
    for k in range(len(ys)):
        y = ys[k]
        leg, joints, body, com = drawn(scene, k)
        foot, hip = leg
        bottom, top = body
        # the COM disc at the state's COM, the middle of a 2L torso at pitch θ
        np.testing.assert_allclose(com, y[[a.X, a.Y]], atol=ROUND_OFF)
        np.testing.assert_allclose(0.5 * (bottom + top), com, atol=ROUND_OFF)
        assert np.hypot(*(top - bottom)) == pytest.approx(2 * m.params.L, abs=ROUND_OFF)
        assert math.atan2(*(top - bottom)[::-1]) == pytest.approx(y[a.TH], abs=ROUND_OFF)
        # the leg from the toe to the hip (the torso's lower end), l long
        np.testing.assert_allclose(hip, bottom, atol=ROUND_OFF)
        np.testing.assert_allclose(joints, leg, atol=ROUND_OFF)
        assert np.hypot(*(hip - foot)) == pytest.approx(y[a.LEG], abs=ROUND_OFF)
        q = np.array([y[a.LEG], y[a.PHI], y[a.TH]])
        if modes[k] == a.STANCE:
            # the toe stays where it landed; hip and COM from the generated (3.6)
            np.testing.assert_allclose(foot, (toe_x, 0.0), atol=INTERPOLATION)
            np.testing.assert_allclose(hip - foot, eqs.hip_position(q, p), atol=ROUND_OFF)
            np.testing.assert_allclose(com - foot, eqs.com_position(q, p), atol=ROUND_OFF)
        else:  # the toe's height is the touchdown guard (3.4)
            assert foot[1] == pytest.approx(a.guard(a.TOUCHDOWN, 0.0, y, p), abs=ROUND_OFF)


def test_aslip_animation_gif(aslip_run, tmp_path):
    (gif,) = [p for p in animate(aslip_run, tmp_path, fps=10, dpi=40) if p.suffix == ".gif"]
    assert gif.name == "aslip.gif"
    with Image.open(gif) as im:
        frames = [np.asarray(f.convert("RGB")) for f in ImageSequence.Iterator(im)]
    assert len(frames) == frame_times(aslip_run.t[0], aslip_run.t[-1], fps=10)[0].size
    assert not np.array_equal(frames[0], frames[-1])


def test_es_slip_frames_put_the_foot_on_its_leg():
    m = ESSLIP()
    run = simulate(m, m.state(), t_end=0.8, dt_sample=DT)
    scene, ys, modes = scene_of(run)
    stance = m.system.phase_index("stance")
    assert stance in modes
    for k in range(len(ys)):
        y = ys[k]
        leg, joints, body, com = drawn(scene, k)
        foot, top = leg  # no skeleton declared: the leg from the foot to the COM
        np.testing.assert_allclose(top, com, atol=ROUND_OFF)
        np.testing.assert_allclose(joints, [foot], atol=ROUND_OFF)  # the foot's dot only
        r, alpha = y[m.state_names.index("r")], y[m.state_names.index("alpha")]
        np.testing.assert_allclose(foot - com, r * np.array([math.sin(alpha), -math.cos(alpha)]),
                                   atol=ROUND_OFF)  # fmt: skip
        if modes[k] == stance:
            assert foot[1] == pytest.approx(0.0, abs=INTERPOLATION)
        assert body.size == 0  # a point mass: no body lines


def test_closed_loop_draws_its_plants_skeleton():
    plant = ASLIP(unloaded_liftoff=0.0, r0=1.15)
    loop = close_loop(plant, SLIPEmbedding.for_plant(plant))
    assert loop.skeleton == ASLIP.skeleton
    y = np.zeros(len(loop.state_names))
    y[: len(plant.state_names)] = plant.state()
    assert skeleton(loop, loop.drawing(y, a.FLIGHT)) == ASLIP.skeleton


def test_skeleton_names_only_drawn_points():
    class Bad:
        name = "bad"
        skeleton = (("foot", "knee"),)

    with pytest.raises(ValueError, match="names knee, which its drawing"):
        skeleton(Bad(), {"com": np.zeros(2), "foot": np.zeros(2)})
