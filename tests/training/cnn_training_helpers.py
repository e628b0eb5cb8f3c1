import numpy as np
import pytest
import torch
from torch import nn


def tiny_net(num_classes: int) -> nn.Module:
    """A few-thousand-parameter CNN: same training code path as EfficientNet, seconds to train."""
    return nn.Sequential(nn.Conv2d(3, 8, 3, padding=1), nn.BatchNorm2d(8), nn.ReLU(), nn.AdaptiveAvgPool2d(1),
                         nn.Flatten(), nn.Linear(8, num_classes))


def colour_images(n_per_class: int, num_classes: int = 3, size: int = 16, seed: int = 0):
    """Images whose dominant colour channel is the class: trivially separable."""
    rng = np.random.default_rng(seed)
    labels = np.repeat(np.arange(num_classes), n_per_class)
    imgs = rng.integers(0, 60, size=(len(labels), size, size, 3)).astype(np.uint8)
    for i, y in enumerate(labels):
        imgs[i, :, :, y % 3] += 150
    return imgs, labels


