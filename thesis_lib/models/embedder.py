"""The SL-DML / Skeleton-DML embedding model (thesis Sec. 5.3.3, 5.4.3, 5.5.1).

"We use a ResNet18 architecture ... After the last feature layer, a two-layer perceptron to
transform the features into the embedding size is applied" (128 by default), and "a classifier
and embedding encoder are jointly optimized". So:

    image -> trunk (a CNN without its last layer) -> features
          -> embedder (Linear, ReLU, Linear)      -> embedding (128-d)
          -> classifier (Linear)                  -> logits over the auxiliary classes

Deviations from the public code (``raphaelmemmesheimer/sl-dml``, ``skeleton-dml``), each
following the thesis text or fixing a defect:

* the embedder is a two-layer perceptron as the text says; the public ``MLP([512, 128])`` was a
  single linear layer;
* the classifier has one output per auxiliary class (``num_classes``); the public code fixed it
  at 21 outputs, which fails for NTU-120's 100 auxiliary classes;
* the trunk is a parameter: ``"resnet18"`` (or any torchvision model name; random
  initialisation, optionally a local state dict, nothing downloaded) or a factory returning a
  torchvision-style module (e.g. an ImageNet EfficientNet-Lite from :mod:`thesis_lib.models.cnn`).
  Its last layer is found and replaced by the identity (:func:`strip_head`).

The classifier consumes the embedding (as in pytorch-metric-learning's ``TrainWithClassifier``
that the public code used), so the cross-entropy also shapes the embedding space.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import torch
from torch import nn

#: A trunk: a torchvision model name or a zero-argument factory returning a module.
Trunk = str | Callable[[], nn.Module]


def strip_head(model: nn.Module) -> tuple[nn.Module, int | None]:
    """Replace the final linear layer of a torchvision-style classifier by the identity.

    Handles ``model.fc`` (ResNet, RegNet, ...), ``model.classifier`` / ``model.head`` being a
    Linear or a Sequential ending in one (EfficientNet, MobileNet, ConvNeXt, ...). Returns the
    module and the feature size (the removed layer's ``in_features``), or ``(model, None)`` for a
    module without such a layer (taken to be a feature extractor already).
    """
    for attr in ("fc", "classifier", "head", "heads"):
        layer = getattr(model, attr, None)
        if isinstance(layer, nn.Linear):
            setattr(model, attr, nn.Identity())
            return model, layer.in_features
        if isinstance(layer, nn.Sequential) and len(layer) and isinstance(layer[-1], nn.Linear):
            n = layer[-1].in_features
            layer[-1] = nn.Identity()
            return model, n
    return model, None


def build_trunk(trunk: Trunk = "resnet18", weights_path: str | Path | None = None,
                probe_size: int = 64) -> tuple[nn.Module, int]:
    """The trunk without its last layer and its feature size.

    ``weights_path``: a local state dict of the *whole* torchvision model of that name (e.g.
    ImageNet weights saved from torchvision), loaded strictly with ``weights_only=True`` before
    the head is removed. Where no head is found the feature size is measured with one
    ``probe_size`` x ``probe_size`` forward pass.
    """
    if isinstance(trunk, str):
        from torchvision import models as tvm

        model = tvm.get_model(trunk, weights=None)
    elif callable(trunk):
        model = trunk()
        if not isinstance(model, nn.Module):
            raise TypeError(f"the trunk factory returned {type(model).__name__}, not an nn.Module")
    else:
        raise TypeError("trunk must be a torchvision model name or a factory returning an nn.Module")
    if weights_path is not None:
        path = Path(weights_path)
        if not path.is_file():
            raise FileNotFoundError(f"trunk weights not found: {path} (nothing is downloaded)")
        state = torch.load(path, map_location="cpu", weights_only=True)
        model.load_state_dict(state.get("state_dict", state) if isinstance(state, dict) else state)
    model, features = strip_head(model)
    if features is None:
        was_training = model.training
        model.eval()
        with torch.no_grad():
            out = model(torch.zeros(1, 3, probe_size, probe_size))
        model.train(was_training)
        features = int(out.flatten(1).shape[1])
    return model, int(features)


class Embedder(nn.Module):
    """Trunk + two-layer perceptron to the embedding, plus a classifier head.

    ``forward(x)`` returns the embedding (``B x embedding_size``); ``classify(embedding)`` the
    logits over the ``num_classes`` auxiliary classes (None: no classifier, metric loss only).
    ``hidden_size`` is the perceptron's hidden width (default: the trunk's feature size).
    """

    def __init__(self, num_classes: int | None, *, trunk: Trunk = "resnet18", embedding_size: int = 128,
                 hidden_size: int | None = None, weights_path: str | Path | None = None):
        super().__init__()
        if num_classes is not None and num_classes < 2:
            raise ValueError(f"num_classes must be >= 2 (or None), got {num_classes}")
        self.trunk, self.feature_size = build_trunk(trunk, weights_path)
        hidden = int(hidden_size or self.feature_size)
        self.embedder = nn.Sequential(nn.Linear(self.feature_size, hidden), nn.ReLU(inplace=True),
                                      nn.Linear(hidden, int(embedding_size)))
        self.classifier = nn.Linear(int(embedding_size), int(num_classes)) if num_classes else None
        self.embedding_size, self.num_classes = int(embedding_size), num_classes

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.embedder(self.trunk(x).flatten(1))

    def classify(self, embedding: torch.Tensor) -> torch.Tensor:
        if self.classifier is None:
            raise RuntimeError("this embedder has no classifier head (num_classes=None)")
        return self.classifier(embedding)

    def representation(self, layer: str = "embedding") -> nn.Module:
        """The module whose output one-shot evaluation compares, sharing this embedder's weights:
        ``"embedding"`` (this embedder, the thesis), ``"trunk"`` (the pooled trunk features before the
        perceptron) or ``"trunk.<name>"`` (the trunk's submodule ``<name>``, e.g. a ResNet's ``layer3``,
        its output averaged over space: :class:`StageFeatures`)."""
        if not is_representation_layer(layer):
            raise ValueError(f"representation layer must be one of {REPRESENTATION_LAYERS} or 'trunk.<submodule>', "
                             f"not {layer!r}")
        if layer == "embedding":
            return self
        if layer == "trunk":
            return nn.Sequential(self.trunk, nn.Flatten(1))
        return StageFeatures(self.trunk, layer[len(STAGE_PREFIX):])


class StageFeatures(nn.Module):
    """The output of one submodule of a trunk (e.g. a ResNet's ``layer3``), averaged over its spatial
    dimensions: ``B x C``. The trunk runs whole; a forward hook keeps the named stage's output.

    Why a stage before the last: a trunk's last stage specialises most to the classes it trained on
    (Yosinski et al. 2014, "How transferable are features in deep neural networks?"), and one-shot
    recognition asks it to tell apart classes it never saw.
    """

    def __init__(self, trunk: nn.Module, name: str):
        super().__init__()
        try:
            trunk.get_submodule(name)
        except AttributeError:
            names = [n for n, _ in trunk.named_children()]
            raise ValueError(f"the trunk ({type(trunk).__name__}) has no submodule {name!r}; "
                             f"its children: {names}") from None
        self.trunk, self.name = trunk, name

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        kept: list[torch.Tensor] = []
        hook = self.trunk.get_submodule(self.name).register_forward_hook(lambda m, i, out: kept.append(out))
        try:
            self.trunk(x)
        finally:
            hook.remove()
        if not kept:  # e.g. a submodule the trunk holds but its forward never calls
            raise RuntimeError(f"the trunk ({type(self.trunk).__name__}) never ran its submodule {self.name!r} "
                               f"in forward, so it has no features to give")
        out = kept[-1]
        return (out.mean(dim=tuple(range(2, out.dim()))) if out.dim() > 2 else out).flatten(1)


#: Where one-shot evaluation reads an :class:`Embedder`: its embedding (the thesis) or its trunk features;
#: ``"trunk.<submodule>"`` reads one stage of the trunk (:class:`StageFeatures`).
REPRESENTATION_LAYERS = ("embedding", "trunk")
STAGE_PREFIX = "trunk."


def is_representation_layer(layer: str) -> bool:
    """Whether ``layer`` names a representation :meth:`Embedder.representation` can give."""
    return layer in REPRESENTATION_LAYERS or (layer.startswith(STAGE_PREFIX) and len(layer) > len(STAGE_PREFIX))


def describe_trunk(trunk: Trunk, weights_path: str | Path | None = None) -> str:
    """The trunk as written into results, e.g. ``"resnet18 (random)"``."""
    if weights_path is not None:
        init = "pretrained:" + Path(weights_path).name
    else:
        init = "random" if isinstance(trunk, str) else "as built by the factory"
    name = trunk if isinstance(trunk, str) else getattr(trunk, "__name__", type(trunk).__name__)
    return f"{name} ({init})"


__all__ = ["Embedder", "StageFeatures", "is_representation_layer", "build_trunk", "strip_head", "describe_trunk", "Trunk"]
