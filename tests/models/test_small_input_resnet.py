import pytest
import torch

from thesis_lib.experiments import one_shot as dml
from thesis_lib.models.embedder import Embedder
from thesis_lib.models.small_input_resnet import resnet18_small_input


def test_small_input_stem_keeps_resolution_and_the_stages():
    model = resnet18_small_input().eval()
    x = torch.zeros(2, 3, 32, 32)
    with torch.no_grad():
        stem = model.maxpool(model.relu(model.bn1(model.conv1(x))))
        last = model.layer4(model.layer3(model.layer2(model.layer1(stem))))
    # torchvision's stem leaves 8 x 8 and the last stage 1 x 1 at 32 px; this one 32 x 32 and 4 x 4
    assert stem.shape[-2:] == (32, 32) and last.shape[-2:] == (4, 4)
    from torchvision.models import resnet18

    ref = resnet18(weights=None)
    ours = {k: v.shape for k, v in model.state_dict().items()}
    theirs = {k: v.shape for k, v in ref.state_dict().items()}
    assert ours.keys() == theirs.keys()
    assert [k for k in ours if ours[k] != theirs[k]] == ["conv1.weight"]  # 3x3 instead of 7x7


def test_trunk_name_builds_an_embedder_and_refuses_weights():
    trunk, weights, normalize = dml.trunk_from("resnet18_small_input")
    assert weights is None and normalize
    emb = Embedder(5, trunk=trunk)
    assert emb.feature_size == 512 and emb(torch.zeros(2, 3, 32, 32)).shape == (2, 128)
    with pytest.raises(ValueError, match="no pretrained weights"):
        dml.trunk_from("resnet18_small_input", "imagenet")
