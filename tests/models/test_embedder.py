"""The trunk + two-layer perceptron embedder with its classifier head."""

import pytest
import torch
from torch import nn
from torchvision import models as tvm

from thesis_lib.models.embedder import (Embedder, StageFeatures, build_trunk, describe_trunk, is_representation_layer,
                                       strip_head)


def test_resnet18_embedder_shapes_and_ntu_sized_head():
    torch.manual_seed(0)
    model = Embedder(100, trunk="resnet18")  # NTU-120's 100 auxiliary classes (the public code fixed 21)
    assert model.feature_size == 512 and isinstance(model.trunk.fc, nn.Identity)
    linears = [m for m in model.embedder if isinstance(m, nn.Linear)]
    assert [(m.in_features, m.out_features) for m in linears] == [(512, 512), (512, 128)]  # two layers
    model.eval()
    emb = model(torch.rand(2, 3, 64, 64))
    assert emb.shape == (2, 128)
    assert model.classify(emb).shape == (2, 100)


def test_embedding_size_hidden_size_and_no_classifier():
    model = Embedder(None, trunk="resnet18", embedding_size=256, hidden_size=64)
    assert model.classifier is None
    assert model.embedder[0].out_features == 64 and model.embedder[-1].out_features == 256
    with pytest.raises(RuntimeError):
        model.classify(torch.zeros(1, 256))
    with pytest.raises(ValueError):
        Embedder(1)


def test_trunk_factories():
    # a torchvision-style factory with a Sequential classifier head (EfficientNet)
    trunk, n = build_trunk(lambda: tvm.efficientnet_b0(weights=None))
    assert n == 1280 and isinstance(trunk.classifier[-1], nn.Identity)
    # a factory returning a bare feature extractor: the feature size is measured
    def tiny():
        return nn.Sequential(nn.Conv2d(3, 8, 3), nn.AdaptiveAvgPool2d(1), nn.Flatten())

    model = Embedder(5, trunk=tiny, embedding_size=16)
    assert model.feature_size == 8 and model(torch.rand(3, 3, 20, 20)).shape == (3, 16)
    assert describe_trunk(tiny) == "tiny (as built by the factory)"
    with pytest.raises(TypeError):
        build_trunk(lambda: "not a module")
    _, none = strip_head(nn.Conv2d(3, 3, 1))
    assert none is None


def test_local_trunk_weights(tmp_path):
    torch.manual_seed(1)
    source = tvm.resnet18(weights=None)
    path = tmp_path / "resnet18.pth"
    torch.save(source.state_dict(), path)
    model = Embedder(4, trunk="resnet18", weights_path=path)
    assert torch.equal(model.trunk.conv1.weight, source.conv1.weight)
    assert describe_trunk("resnet18", path) == "resnet18 (pretrained:resnet18.pth)"
    with pytest.raises(FileNotFoundError):
        Embedder(4, weights_path=tmp_path / "absent.pth")


def test_the_trunk_representation_is_the_pooled_trunk_output_with_the_same_weights():
    torch.manual_seed(0)
    model = Embedder(5, trunk="resnet18").eval()
    x = torch.rand(2, 3, 32, 32)
    assert model.representation("embedding") is model
    trunk = model.representation("trunk")
    assert trunk(x).shape == (2, model.feature_size)
    torch.testing.assert_close(trunk(x), model.trunk(x).flatten(1))
    assert all(p is q for p, q in zip(trunk.parameters(), model.trunk.parameters()))  # a view, not a copy
    with pytest.raises(ValueError, match="representation layer"):
        model.representation("head")


def test_a_trunk_stage_representation_is_that_stage_output_pooled_over_space():
    torch.manual_seed(0)
    model = Embedder(5, trunk="resnet18").eval()
    x = torch.rand(2, 3, 32, 32)
    stage = model.representation("trunk.layer3")
    t = model.trunk
    by_hand = t.layer3(t.layer2(t.layer1(t.maxpool(t.relu(t.bn1(t.conv1(x))))))).mean((2, 3))
    assert stage(x).shape == (2, 256)
    torch.testing.assert_close(stage(x), by_hand)
    assert all(p is q for p, q in zip(stage.parameters(), model.trunk.parameters()))  # a view, not a copy
    assert not t.layer3._forward_hooks  # the hook is gone after the call
    with pytest.raises(ValueError, match="no submodule 'layer9'.*layer4"):
        model.representation("trunk.layer9")
    assert is_representation_layer("trunk.layer3") and not is_representation_layer("trunk.")


def test_a_stage_the_trunk_never_runs_is_a_clear_error_not_an_index_error():
    class Trunk(torch.nn.Module):  # holds a submodule that its forward skips
        def __init__(self):
            super().__init__()
            self.used, self.unused = torch.nn.Conv2d(3, 4, 3), torch.nn.Conv2d(3, 4, 3)

        def forward(self, x):
            return self.used(x).mean((2, 3))

    stage = StageFeatures(Trunk(), "unused")
    with pytest.raises(RuntimeError, match="never ran its submodule 'unused'"):
        stage(torch.rand(1, 3, 8, 8))
    assert StageFeatures(Trunk(), "used")(torch.rand(1, 3, 8, 8)).shape == (1, 4)
