"""The dynamics registry and the one model interface: names, registration, and the two built-in
models agreeing through the interface on random reachable motions, for the packaged and a varied
leg."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from helpers import assert_close, random_reachable_feet

from leg_pin.dynamics import (
    DynamicsModel,
    DynamicsResult,
    available_models,
    get_model,
    register_model,
    registry,
)
from leg_pin.dynamics.hand import HandModel
from leg_pin.errors import DynamicsModelError, LegPinError

#: Relative agreement of the two models through the interface (relative to each quantity's largest
#: |value|).
AGREEMENT_RTOL = 1e-9
FIELDS = ("tau", "lengths", "ldot", "lddot")


def _isolate_registry(monkeypatch):
    """Give the registry private copies of its tables; ``monkeypatch`` puts the originals back on
    undo."""
    monkeypatch.setattr(registry, "_FACTORIES", dict(registry._FACTORIES))
    monkeypatch.setattr(registry, "_TIMED", set(registry._TIMED))
    return registry._FACTORIES


@pytest.fixture
def isolated_registry(monkeypatch):
    """The registry's tables, restored after the test (registrations made in a test do not leak)."""
    return _isolate_registry(monkeypatch)


def random_motion(n: int, seed: int, params=None):
    """Seeded random reachable feet (N, 3) [m] with random v [m/s], a [m/s^2] and ground force
    [N]."""
    rng = np.random.default_rng(seed)
    p = random_reachable_feet(n, seed, params)
    v = rng.normal(scale=0.5, size=(n, 3))
    a = rng.normal(scale=5.0, size=(n, 3))
    f = rng.normal(scale=200.0, size=(n, 3)) + np.array([0.0, 0.0, 800.0])
    return p, v, a, f


def test_unknown_name_names_the_available_models():
    with pytest.raises(DynamicsModelError, match="mujo") as err:
        get_model("mujo")
    for name in available_models():
        assert name in str(err.value)
    assert {"hand", "pinocchio"} <= set(available_models())
    assert isinstance(err.value, LegPinError) and isinstance(err.value, ValueError)


@pytest.mark.parametrize("bad", ["", "Hand", "two words", "9lives", "a-b", None, 3])
def test_register_rejects_bad_names(isolated_registry, bad):
    with pytest.raises(DynamicsModelError, match="lower-case identifier"):
        register_model(bad, HandModel)
    assert bad not in isolated_registry


def test_register_rejects_duplicates_unless_replace(isolated_registry):
    with pytest.raises(DynamicsModelError, match="'hand' is already registered"):
        register_model("hand", HandModel)

    class Doubled(HandModel):
        name = "doubled"

        def inverse_dynamics(self, p, v, a, f_ground=None, *, t=None):
            r = super().inverse_dynamics(p, v, a, f_ground, t=t)
            return DynamicsResult(self.name, 2.0 * r.tau, r.lengths, r.ldot, r.lddot)

    register_model("doubled", Doubled)
    assert available_models()[-1] == "doubled"
    with pytest.raises(DynamicsModelError, match="'doubled' is already registered"):
        register_model("doubled", HandModel)
    p, v, a, f = random_motion(5, seed=1)
    base = get_model("hand").inverse_dynamics(p, v, a, f).tau
    assert_close(
        get_model("doubled").inverse_dynamics(p, v, a, f).tau,
        2.0 * base,
        rtol=1e-15,
        what="doubled",
    )
    register_model("doubled", HandModel, replace=True)
    assert_close(
        get_model("doubled").inverse_dynamics(p, v, a, f).tau, base, rtol=1e-15, what="replaced"
    )
    # A "module:attribute" factory is imported on first use.
    register_model("by_path", "leg_pin.dynamics.hand:HandModel")
    assert isinstance(get_model("by_path"), HandModel)


def test_isolated_registrations_are_undone():
    """What the isolated_registry fixture does, in one test: a registration (new or replacing, timed
    or not) is visible inside and gone afterwards, the tables exactly as before."""
    before = (dict(registry._FACTORIES), set(registry._TIMED))
    with pytest.MonkeyPatch.context() as monkeypatch:
        _isolate_registry(monkeypatch)
        register_model("leaky", HandModel, timed=True)
        register_model("hand", "leg_pin.dynamics.hand:HandModel", replace=True, timed=True)
        assert "leaky" in available_models() and isinstance(get_model("leaky"), HandModel)
        assert not {"leaky", "hand"} & set(available_models(timed=False))
    assert (registry._FACTORIES, registry._TIMED) == before
    assert "leaky" not in available_models() and "hand" in available_models(timed=False)
    with pytest.raises(DynamicsModelError, match="'leaky'"):
        get_model("leaky")


@pytest.mark.parametrize("name", ["hand", "pinocchio"])
def test_built_in_models_satisfy_the_protocol(name, params):
    model = get_model(name, params)
    assert isinstance(model, DynamicsModel)
    assert model.name == name and model.params is params


def test_hand_and_pinocchio_agree_through_the_interface(params):
    p, v, a, f = random_motion(40, seed=2024, params=params)
    hand = get_model("hand", params).inverse_dynamics(p, v, a, f)
    pin_result = get_model("pinocchio", params).inverse_dynamics(p, v, a, f)
    assert (hand.model, pin_result.model, len(hand), len(pin_result)) == (
        "hand",
        "pinocchio",
        40,
        40,
    )
    for field in FIELDS:
        assert_close(
            getattr(pin_result, field), getattr(hand, field), rtol=AGREEMENT_RTOL, what=field
        )
    # Swing (no ground force) through the same interface.
    swing_hand = get_model("hand", params).inverse_dynamics(p, v, a)
    swing_pin = get_model("pinocchio", params).inverse_dynamics(p, v, a)
    assert_close(
        swing_pin.tau, swing_hand.tau, rtol=AGREEMENT_RTOL, what="tau without ground force"
    )
    assert np.abs(swing_hand.tau - hand.tau).max() > 1.0  # the ground force matters


def test_a_varied_leg_changes_the_forces_and_both_models_still_agree(params):
    varied = params.replace(geometry__l7=0.14)
    assert varied.geometry.l7 != params.geometry.l7
    p, v, a, f = random_motion(30, seed=7, params=params)
    base = get_model("hand", params).inverse_dynamics(p, v, a, f)
    hand = get_model("hand", varied).inverse_dynamics(p, v, a, f)
    pin_model = get_model("pinocchio", varied)
    pin_result = pin_model.inverse_dynamics(p, v, a, f)
    assert pin_model.params is varied
    # l7 is the swing crank: the swing cylinder's force and length change well beyond round-off.
    assert np.abs(hand.tau[:, 2] - base.tau[:, 2]).max() > 1e-3 * np.abs(base.tau[:, 2]).max()
    assert np.abs(hand.lengths - base.lengths).max() > 1e-4
    for field in FIELDS:
        assert_close(
            getattr(pin_result, field),
            getattr(hand, field),
            rtol=AGREEMENT_RTOL,
            what=f"varied {field}",
        )


def test_looking_up_the_hand_model_does_not_import_pinocchio():
    code = (
        "import sys\n"
        "import numpy as np\n"
        "from leg_pin.dynamics import get_model\n"
        "model = get_model('hand')\n"
        "r = model.inverse_dynamics("
        "np.array([[0.0, 0.0, -0.8]]), np.zeros((1, 3)), np.zeros((1, 3)))\n"
        "model.velocity_map(np.array([[0.0, 0.0, -0.8]]))\n"
        "assert np.isfinite(r.tau).all()\n"
        "print('pinocchio' in sys.modules, 'mujoco' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False False", out.stdout + out.stderr
