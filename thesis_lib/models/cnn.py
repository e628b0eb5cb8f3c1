"""EfficientNet classifiers for signal images (thesis §3.3.6).

The thesis classifies the sparse/dense signal images with an EfficientNet-B2 (Tan & Le 2019),
"a re-implementation and pre-trained weights" (§3.3.7). Here the network is torchvision's
``efficientnet_b2`` with a classification head of the dataset's class count (the public code
kept ImageNet's 1000-way head and let the labels use its first entries; we do not).

Nothing is downloaded: ImageNet weights, if wanted, come from a local ``.pth`` state dict
(``weights_path``), loaded with ``torch.load(..., weights_only=True)``; every tensor except the
final linear layer is copied, and the head keeps its fresh initialisation. The default is random
initialisation; results state which was used (``describe_init``).
"""

from __future__ import annotations

from pathlib import Path

import torch
from torch import nn
from torchvision import models as tvm

#: torchvision builders accepted as ``arch`` (B2 is the thesis' choice; the others allow
#: quick experiments and small tests with the same code path).
ARCHS = ("efficientnet_b0", "efficientnet_b1", "efficientnet_b2", "efficientnet_b3")


def efficientnet(num_classes: int, arch: str = "efficientnet_b2", weights_path: str | Path | None = None,
                 dropout: float | None = None) -> nn.Module:
    """An EfficientNet with a ``num_classes``-way head, randomly initialised or from local weights.

    ``weights_path`` is a state dict saved from torchvision's model of the same ``arch``
    (e.g. ImageNet weights); a missing or mismatching file raises. ``dropout`` overrides the
    architecture's classifier dropout (0.3 for B2).
    """
    if arch not in ARCHS:
        raise ValueError(f"unknown arch {arch!r}; expected one of {ARCHS}")
    if num_classes < 2:
        raise ValueError(f"num_classes must be >= 2, got {num_classes}")
    kwargs = {} if dropout is None else {"dropout": float(dropout)}
    model = tvm.get_model(arch, weights=None, num_classes=int(num_classes), **kwargs)
    if weights_path is not None:
        load_backbone_weights(model, weights_path)
    return model


def head(model: nn.Module) -> nn.Linear:
    """The final linear layer (``classifier[-1]`` in torchvision's EfficientNets)."""
    return model.classifier[-1]


def load_backbone_weights(model: nn.Module, weights_path: str | Path) -> list[str]:
    """Copy every tensor of a local state dict into ``model`` except the classification head.

    Returns the names of the skipped head tensors. Raises FileNotFoundError for a missing file
    and ValueError where the backbone tensors do not match (wrong architecture).
    """
    path = Path(weights_path)
    if not path.is_file():
        raise FileNotFoundError(f"pretrained weights not found: {path} (nothing is downloaded)")
    state = torch.load(path, map_location="cpu", weights_only=True)
    if isinstance(state, dict) and "state_dict" in state and isinstance(state["state_dict"], dict):
        state = state["state_dict"]
    own = model.state_dict()
    head_names = [n for n in own if n.startswith("classifier.")]
    backbone = {k: v for k, v in state.items() if k not in head_names}
    missing = [k for k in own if k not in head_names and k not in backbone]
    wrong = [k for k, v in backbone.items() if k not in own or own[k].shape != v.shape]
    if missing or wrong:
        raise ValueError(f"{path}: not a state dict of this architecture "
                         f"(missing {missing[:3]}{'...' if len(missing) > 3 else ''}, "
                         f"unexpected/mismatched {wrong[:3]}{'...' if len(wrong) > 3 else ''})")
    model.load_state_dict(backbone, strict=False)
    return head_names


def describe_init(weights_path: str | Path | None) -> str:
    """The initialisation as written into results: "random" or "pretrained:<file name>"."""
    return "random" if weights_path is None else f"pretrained:{Path(weights_path).name}"


__all__ = ["ARCHS", "efficientnet", "head", "load_backbone_weights", "describe_init"]
