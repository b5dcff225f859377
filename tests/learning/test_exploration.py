"""Action choice: masks are never broken; exploration weights bias random actions."""

from __future__ import annotations

import numpy as np
import pytest

from kb_agent.errors import KBAgentError
from kb_agent.learning.exploration import (check_mask, check_weights, greedy_action, linear_epsilon,
                                           random_action)


def test_random_actions_respect_the_mask():
    rng = np.random.default_rng(0)
    mask = np.array([False, True, False, True, False])
    drawn = {random_action(rng, 5, mask) for _ in range(500)}
    assert drawn == {1, 3}


def test_weights_bias_random_actions_proportionally():
    rng = np.random.default_rng(0)
    weights = np.array([1.0, 1.0, 6.0, 0.0])
    counts = np.bincount([random_action(rng, 4, None, weights) for _ in range(8000)], minlength=4)
    assert counts[3] == 0
    assert counts[2] / 8000 == pytest.approx(0.75, abs=0.03)
    assert counts[0] / 8000 == pytest.approx(0.125, abs=0.02)


def test_weights_and_mask_together_fall_back_to_uniform_over_allowed():
    rng = np.random.default_rng(0)
    weights = np.array([0.0, 0.0, 1.0])
    mask = np.array([True, True, False])  # the only weighted action is masked here
    drawn = [random_action(rng, 3, mask, weights) for _ in range(400)]
    assert set(drawn) == {0, 1}


def test_greedy_skips_masked_best_action():
    q = np.array([5.0, 1.0, 3.0])
    assert greedy_action(q) == 0
    assert greedy_action(q, np.array([False, True, True])) == 2


def test_linear_epsilon():
    assert linear_epsilon(0, 1.0, 0.1, 100) == 1.0
    assert linear_epsilon(50, 1.0, 0.1, 100) == pytest.approx(0.55)
    assert linear_epsilon(1000, 1.0, 0.1, 100) == 0.1
    assert linear_epsilon(0, 1.0, 0.1, 0) == 0.1


@pytest.mark.parametrize("weights", [[1.0, 2.0], [-1.0, 1.0, 1.0], [0.0, 0.0, 0.0], [np.nan, 1.0, 1.0]])
def test_bad_weights_are_refused(weights):
    with pytest.raises(KBAgentError):
        check_weights(np.array(weights), 3)


def test_bad_masks_are_refused():
    with pytest.raises(KBAgentError, match="allows no action"):
        check_mask(np.zeros(3, bool), 3)
    with pytest.raises(KBAgentError, match="shape"):
        check_mask(np.ones(4, bool), 3)
