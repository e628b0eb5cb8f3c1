import pytest
import torch

from thesis_lib.models.cnn import describe_init, efficientnet, head


@pytest.mark.parametrize("num_classes", [27, 120])
def test_head_has_the_dataset_class_count(num_classes):
    torch.manual_seed(0)
    model = efficientnet(num_classes).eval()
    assert head(model).out_features == num_classes
    with torch.no_grad():
        out = model(torch.rand(2, 3, 64, 64))
    assert out.shape == (2, num_classes)


def test_b2_is_the_default_architecture():
    model = efficientnet(6)
    # EfficientNet-B2's last feature stage has 1408 channels (B0: 1280)
    assert head(model).in_features == 1408


def test_local_weights_load_backbone_and_keep_fresh_head(tmp_path):
    torch.manual_seed(1)
    src = efficientnet(1000, arch="efficientnet_b0")  # stands in for an ImageNet checkpoint
    path = tmp_path / "imagenet_b0.pth"
    torch.save(src.state_dict(), path)
    dst = efficientnet(6, arch="efficientnet_b0", weights_path=path)
    for (name, a), b in zip(src.features.state_dict().items(), dst.features.state_dict().values()):
        assert torch.equal(a, b), name
    assert head(dst).out_features == 6
    assert describe_init(path) == "pretrained:imagenet_b0.pth" and describe_init(None) == "random"


def test_weights_of_another_architecture_are_refused(tmp_path):
    path = tmp_path / "b0.pth"
    torch.save(efficientnet(10, arch="efficientnet_b0").state_dict(), path)
    with pytest.raises(ValueError):
        efficientnet(10, arch="efficientnet_b2", weights_path=path)
    with pytest.raises(FileNotFoundError):
        efficientnet(10, weights_path=tmp_path / "absent.pth")


def test_checkpoint_with_code_is_refused(tmp_path):
    # weights_only=True: a pickle that would construct an arbitrary object is rejected
    path = tmp_path / "evil.pth"
    torch.save({"state_dict": {"x": torch.zeros(1)}, "obj": _Evil()}, path)
    with pytest.raises(Exception):
        efficientnet(10, weights_path=path)


class _Evil:
    pass
