"""ResNet-18 for small inputs: the stem that keeps a 32 px image's resolution.

torchvision's ResNet-18 opens with a 7x7 stride-2 convolution and a stride-2 max-pool, made for
224 px ImageNet images: a 32 px signal image leaves the stem as 8 x 8 and reaches the last stage
as 1 x 1. He et al. (2016, Sec. 4.2) use a 3x3 stride-1 first convolution and no max-pool for
CIFAR's 32 px images; :func:`resnet18_small_input` is torchvision's ResNet-18 with that stem, the
residual stages unchanged (same parameters bar the stem's kernel, 16x the stem's output positions).

Measured as a Chapter-5 trunk candidate with ``scripts/probe_one_shot_recipe.py`` (``trunk:
resnet18_small_input``): it keeps less of what the images' pixels hold than torchvision's stem, so
notebook 04 does not use it (README). The thesis's ResNet-18 at 224 px needs no such change.
"""

from __future__ import annotations

from torch import nn


def resnet18_small_input(num_classes: int = 1000) -> nn.Module:
    """torchvision ``resnet18`` (random init) with a 3x3 stride-1 ``conv1`` and no max-pool."""
    from torchvision.models import resnet18

    model = resnet18(weights=None, num_classes=num_classes)
    model.conv1 = nn.Conv2d(3, 64, kernel_size=3, stride=1, padding=1, bias=False)
    nn.init.kaiming_normal_(model.conv1.weight, mode="fan_out", nonlinearity="relu")  # as torchvision's
    model.maxpool = nn.Identity()
    return model


__all__ = ["resnet18_small_input"]
