"""python/examples/ppo_torch.py, shortened: PyTorch PPO on BatchEnv learns."""

import importlib.util
import os

import pytest

torch = pytest.importorskip("torch", reason="the example needs python3-torch (scripts/install-deps.sh installs it)")

SOURCE = os.environ.get("FFR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def load_example():
    path = os.path.join(SOURCE, "python", "examples", "ppo_torch.py")
    spec = importlib.util.spec_from_file_location("ppo_torch", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_ppo_raises_the_training_mc_over_the_untrained_policy():
    example = load_example()
    # The step budget ends the run, never the clock: the example's default time limit would
    # cut it short on a loaded machine and make the outcome depend on its speed.
    args = example.parse_args(["--modules", "6", "--seed", "1", "--total-steps", "250000", "--target-mc", "0",
                               "--time-limit", "1e9"])
    history = example.train(args)
    window = [h for h in history if h["episodes"] == args.mc_window]
    assert window, "episodes finished"
    untrained, trained = window[0]["MC"], history[-1]["MC"]
    # Measured: 5.6 in the first full window, 32.9 after 250k agent-steps.
    assert trained > untrained + 15, (untrained, trained)
    assert history[-1]["agent_steps"] >= 250000
