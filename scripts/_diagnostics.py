"""Helpers the diagnostic probes share: a test pass in the middle of a training, which must leave it as it was.

A probe that tests a copy of the network after an epoch (``probe_signal_selection``,
``probe_signal_recipe --running-bn-too``, ``probe_one_shot_selection``) draws from the random
generators (a DataLoader's base seed, drop-connect in a batch-norm recalibration); restoring them
afterwards keeps the training, and so its final-epoch cell, the same as without the probe.
"""
from __future__ import annotations

import contextlib
import random

import numpy as np
import torch

from thesis_lib.metrics.classification import accuracy


@contextlib.contextmanager
def preserved_random_state():
    """Run the body, then restore torch's, numpy's and Python's random states."""
    states = torch.get_rng_state(), np.random.get_state(), random.getstate()
    try:
        yield
    finally:
        torch.set_rng_state(states[0])
        np.random.set_state(states[1])
        random.setstate(states[2])


def loader_accuracy(net: torch.nn.Module, loader) -> float:
    """Accuracy (%) of ``net`` in evaluation mode over a loader of (image, label, index) batches."""
    net.eval()
    labels, predictions = [], []
    with torch.no_grad():
        for x, y, _ in loader:
            labels.append(y)
            predictions.append(net(x).argmax(1))
    return 100.0 * accuracy(torch.cat(labels).numpy(), torch.cat(predictions).numpy())
