"""``python -m thesis_lib segment``: one skeleton file -> official prediction lines -> the scorer."""

import json
import lzma

import numpy as np
import pytest
import torch

from thesis_lib.__main__ import main
from thesis_lib.metrics.segmentation import read_proposals
from thesis_lib.models.detr import DETR, DetrConfig
from thesis_lib.training.detection import save_checkpoint

TINY = DetrConfig(num_classes=51, num_queries=5, d_model=32, nheads=4, enc_layers=1, dec_layers=1, dim_feedforward=64,
                  backbone="small", backbone_width=8, pretrained=False)


pytestmark = pytest.mark.usefixtures("one_thread")  # tests/conftest.py


@pytest.fixture
def checkpoint(tmp_path):
    torch.manual_seed(0)
    path = tmp_path / "detr.pt"
    rep = dict(normalization="nRM", features="pva", encoding="RGB", k=3, order="tssi", second="none")
    save_checkpoint(path, DETR(TINY), representation=rep, height=32, frames_per_px=2.0, window=64, nms_iou=0.5)
    return path


def _skeleton_file(path, frames=300, seed=0):
    """A PKU-MMD skeleton text file: 150 floats per frame (person 2 absent, all zeros)."""
    rng = np.random.default_rng(seed)
    body = np.cumsum(rng.normal(0, 0.01, (frames, 75)), axis=0) + rng.normal(0, 0.3, 75)
    rows = np.concatenate([body, np.zeros((frames, 75))], axis=1)
    text = "\n".join(" ".join(f"{v:.5f}" for v in r) for r in rows) + "\n"
    if path.suffix == ".xz":
        path.write_bytes(lzma.compress(text.encode()))
    else:
        path.write_text(text)
    return path


def test_round_trip_through_the_scorer(tmp_path, checkpoint, capsys):
    skel = _skeleton_file(tmp_path / "0036-M.txt")
    gt, pred = tmp_path / "gt", tmp_path / "pred"
    gt.mkdir()
    (gt / "0036-M.txt").write_text("3,10,80,2\n7,120,200,2\n3,220,290,2\n")
    assert main(["segment", str(skel), "--checkpoint", str(checkpoint), "--out", str(pred / "0036-M.txt")]) == 0
    props = read_proposals(pred / "0036-M.txt")  # the official format, label 1..51
    lines = (pred / "0036-M.txt").read_text().splitlines()
    assert len(props) == len(lines) > 0
    assert all(0 <= s <= e <= 300 for s, e in zip(props.start, props.end))
    assert ((props.confidence > 0) & (props.confidence <= 1)).all()
    capsys.readouterr()
    assert main(["evaluate", "segmentation", "--gt", str(gt), "--pred", str(pred)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert {"mAP_action", "mAP_video", "mAP_action_present"} <= set(result)


def test_xz_file_and_stdout_give_the_same_segments(tmp_path, checkpoint, capsys):
    plain = _skeleton_file(tmp_path / "0036-M.txt")
    (tmp_path / "xz").mkdir()
    packed = _skeleton_file(tmp_path / "xz" / "0036-M.txt.xz")
    assert main(["segment", str(plain), "--checkpoint", str(checkpoint)]) == 0
    a = capsys.readouterr().out
    assert main(["segment", str(packed), "--checkpoint", str(checkpoint)]) == 0
    assert capsys.readouterr().out == a and a.count("\n") > 0


def test_a_bad_checkpoint_or_skeleton_exits_2(tmp_path, checkpoint, capsys):
    skel = _skeleton_file(tmp_path / "0036-M.txt")
    bad = tmp_path / "bad.pt"
    torch.save({"weights": torch.zeros(1)}, bad)
    assert main(["segment", str(skel), "--checkpoint", str(bad)]) == 2
    broken = tmp_path / "0037-M.txt"
    broken.write_text("1 2 3\n")
    assert main(["segment", str(broken), "--checkpoint", str(checkpoint)]) == 2
    assert "error" in capsys.readouterr().err


def test_an_fp16_checkpoint_is_half_the_size_and_loads_back_to_fp32(tmp_path):
    from thesis_lib.training.detection import load_checkpoint

    torch.manual_seed(0)
    model = DETR(TINY)
    rep = dict(normalization="nRM", features="pva", encoding="RGB", k=3, order="tssi", second="none")
    full, half = tmp_path / "full.pt", tmp_path / "half.pt"
    for path, h in ((full, False), (half, True)):
        save_checkpoint(path, model, representation=rep, height=32, frames_per_px=2.0, window=64, nms_iou=0.5, half=h)
    assert half.stat().st_size < 0.6 * full.stat().st_size
    loaded, _ = load_checkpoint(half)
    for (k, a), b in zip(model.state_dict().items(), loaded.state_dict().values()):
        assert b.dtype == a.dtype, k  # fp32 again in the rebuilt model
        if a.is_floating_point():
            torch.testing.assert_close(b, a, atol=2e-3, rtol=2e-3)  # fp16 rounding only
        else:
            assert torch.equal(a, b), k
