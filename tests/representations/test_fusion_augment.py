import numpy as np
import pytest

from thesis_lib.representations import render
from thesis_lib.representations._common import resample
from thesis_lib.representations.augment import AIS, perspective, rotate, stretch_width
from thesis_lib.representations.fusion import fuse, fuse_samples

from helpers import imu, ntu_skeleton


def test_resample_is_deterministic_linear_and_keeps_endpoints():
    x = np.arange(10.0)[:, None] * np.array([1.0, -2.0])
    y = resample(x, 19)
    assert y.shape == (19, 2) and np.allclose(y[:, 0], np.linspace(0, 9, 19))
    assert np.array_equal(resample(x, 19), y)
    assert np.array_equal(resample(x, 10), x)


def test_fuse_concatenates_after_resampling():
    a, b = np.random.default_rng(0).normal(size=(48, 60)), np.random.default_rng(1).normal(size=(160, 6))
    f = fuse([a, b])
    assert f.shape == (48, 66)
    assert np.array_equal(f[:, :60], a) and np.allclose(f[[0, -1], 60:], b[[0, -1]])
    assert fuse([a, b], length="max").shape == (160, 66) and fuse([a, b], length=100).shape == (100, 66)


def test_reduction_is_applied_per_part_before_fusion():
    t = 50
    small = np.stack([np.sin(np.arange(t)) * 0.01, np.zeros(t) + 1e-5 * np.arange(t)], 1)
    large = np.sin(np.arange(t))[:, None] * 100
    f = fuse([small, large], reduce=True)
    assert np.any(f[:, 0] != 0), "the small sensor's active signal survives"
    assert np.all(f[:, 1] == 0)


def test_fuse_samples_skeleton_and_inertial():
    sk, im = ntu_skeleton(frames=40, persons=1), imu()
    fused = fuse_samples([sk, im])
    assert fused.data.shape == (40, 81) and fused.label == sk.label
    assert fused.extra["fused"] == (("skeleton", 75), ("inertial", 6))
    assert render("sparse", fused).shape == (224, 224, 3)


def test_fuse_real_utd_pair(real_dataset):
    from thesis_lib.data import utd_mhad

    root = real_dataset("utd_mhad")
    sk = utd_mhad.read_skeleton(root / "Skeleton" / "a27_s1_t1_skeleton.mat")
    im = utd_mhad.read_inertial(root / "Inertial" / "a27_s1_t1_inertial.mat")
    fused = fuse_samples([sk, im])
    assert fused.data.shape == (sk.n_frames, 66)


def _ramp(h=40, w=60):
    img = np.zeros((h, w, 3), np.uint8)
    img[:, :, 0] = np.linspace(0, 255, w).astype(np.uint8)[None]
    img[10:30, 20:40, 1] = 200
    return img


def test_ais_is_seeded_and_keeps_the_size():
    img = _ramp()
    ais = AIS(p=1.0)
    a = ais(img, np.random.default_rng([0, 5]))
    b = ais(img, np.random.default_rng([0, 5]))
    c = ais(img, np.random.default_rng([1, 5]))
    assert a.shape == img.shape and a.dtype == img.dtype
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert np.array_equal(AIS(max_rotation=0, stretch=0, perspective=0)(img, np.random.default_rng(0)), img)
    with pytest.raises(TypeError):
        ais(img, 0)


def test_individual_transforms():
    img = _ramp()
    assert np.array_equal(rotate(img, 0.0), img)
    assert np.array_equal(perspective(img, np.zeros((4, 2))), img)
    r = rotate(img, 5.0, fill=255)
    assert r.shape == img.shape and (r[0, 0] == 255).all()  # a corner is uncovered by a small rotation
    slow = stretch_width(img, 2.0, interpolation="nearest")
    assert np.array_equal(slow[:, :30:2, 0], img[:, :15, 0])  # frame x now lies at column 2x
    fast = stretch_width(img, 0.5, fill=7)
    assert (fast[:, 30:] == 7).all()


def test_ais_inside_a_torch_dataset():
    torch = pytest.importorskip("torch")
    images = [_ramp() for _ in range(4)]
    ais = AIS(p=1.0)

    class DS(torch.utils.data.Dataset):
        def __len__(self):
            return len(images)

        def __getitem__(self, i):
            return torch.from_numpy(ais(images[i], np.random.default_rng([7, i])))

    batch1 = next(iter(torch.utils.data.DataLoader(DS(), batch_size=4)))
    batch2 = next(iter(torch.utils.data.DataLoader(DS(), batch_size=4)))
    assert batch1.shape == (4, 40, 60, 3) and torch.equal(batch1, batch2)
