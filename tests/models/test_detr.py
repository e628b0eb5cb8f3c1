"""DETR on 1-D segments: box ops, the Hungarian matcher on hand-made cases, the set criterion,
and a learning test on tiny synthetic "videos" whose segments must be found."""

import numpy as np
import pytest
import torch

from thesis_lib.models.box_ops_1d import cw_to_se, generalized_segment_iou, se_to_cw, segment_iou
from thesis_lib.models.detr import DETR, DetrConfig, LossWeights, SetCriterion, postprocess
from thesis_lib.models.matcher import HungarianMatcher



pytestmark = pytest.mark.usefixtures("one_thread")  # tests/conftest.py


TINY = dict(backbone="small", backbone_width=8, d_model=32, nheads=4, enc_layers=1, dec_layers=2,
            dim_feedforward=64, dropout=0.0, num_queries=6, pretrained=False)


def test_1d_iou_and_giou_by_hand():
    a = torch.tensor([[0.0, 1.0], [0.0, 2.0]])
    b = torch.tensor([[2.0, 3.0], [1.0, 3.0]])
    iou, giou = segment_iou(a, b), generalized_segment_iou(a, b)
    # disjoint [0,1],[2,3]: IoU 0, hull 3, union 2 -> GIoU -1/3; [0,2],[1,3]: IoU 1/3 = GIoU (hull = union)
    assert iou[0, 0] == pytest.approx(0.0) and giou[0, 0] == pytest.approx(-1 / 3)
    assert iou[1, 1] == pytest.approx(1 / 3) and giou[1, 1] == pytest.approx(1 / 3)
    se = torch.tensor([[0.1, 0.5]])
    assert torch.allclose(cw_to_se(se_to_cw(se)), se)


def _logits(classes, k=3, q=None):
    q = q or len(classes)
    x = torch.full((1, q, k + 1), -5.0)
    for i, c in enumerate(classes):
        x[0, i, c] = 5.0
    return x


def test_matcher_assigns_by_class_and_position():
    # query 0 says class 1 at 0.8, query 1 class 0 at 0.2, query 2 no-object somewhere else
    logits = _logits([1, 0, 3])
    segs = torch.tensor([[[0.8, 0.1], [0.2, 0.1], [0.5, 0.5]]])
    targets = [{"labels": torch.tensor([0, 1]), "segments": torch.tensor([[0.2, 0.1], [0.8, 0.1]])}]
    (q, j), = HungarianMatcher()(logits, segs, targets)
    assert dict(zip(j.tolist(), q.tolist())) == {0: 1, 1: 0}


def test_matcher_is_a_global_optimum_not_greedy():
    # Greedy on target 0 would take query 0 (its best), leaving target 1 the far query 1;
    # the assignment minimises the total cost instead: target 0 -> query 1, target 1 -> query 0.
    logits = _logits([0, 0])
    segs = torch.tensor([[[0.50, 0.2], [0.40, 0.2]]])
    targets = [{"labels": torch.tensor([0, 0]), "segments": torch.tensor([[0.45, 0.2], [0.52, 0.2]])}]
    (q, j), = HungarianMatcher(cost_class=0, cost_l1=1, cost_giou=0)(logits, segs, targets)
    assert dict(zip(j.tolist(), q.tolist())) == {0: 1, 1: 0}


def test_matcher_without_targets():
    (q, j), = HungarianMatcher()(_logits([0, 1]), torch.rand(1, 2, 2), [{"labels": torch.zeros(0, dtype=torch.int64),
                                                                          "segments": torch.zeros(0, 2)}])
    assert len(q) == len(j) == 0


def _targets():
    return [{"labels": torch.tensor([0, 2]), "segments": torch.tensor([[0.25, 0.2], [0.7, 0.3]])},
            {"labels": torch.tensor([1]), "segments": torch.tensor([[0.5, 0.4]])}]


def test_forward_shapes_aux_outputs_and_padding_mask():
    torch.manual_seed(0)
    model = DETR(DetrConfig(num_classes=3, **TINY))
    mask = torch.zeros(2, 64, dtype=torch.bool)
    mask[1, 40:] = True
    out = model(torch.randn(2, 3, 16, 64), mask)
    assert out["logits"].shape == (2, 6, 4) and out["segments"].shape == (2, 6, 2)
    assert len(out["aux"]) == 1 and out["aux"][0]["logits"].shape == (2, 6, 4)
    assert ((out["segments"] >= 0) & (out["segments"] <= 1)).all()
    post = postprocess(out)
    assert post[0]["labels"].max() < 3 and post[0]["segments"].shape == (6, 2)


def test_criterion_terms_and_the_loss_decreases():
    torch.manual_seed(0)
    model = DETR(DetrConfig(num_classes=3, **TINY))
    crit = SetCriterion(3, LossWeights())
    x = torch.randn(2, 3, 16, 64)
    opt = torch.optim.Adam(model.parameters(), lr=1e-3)
    losses = []
    for _ in range(40):
        out = crit(model(x), _targets())
        opt.zero_grad()
        out["loss"].backward()
        opt.step()
        losses.append(float(out["loss"].detach()))
    assert set(out) == {"loss", "ce", "l1", "giou", "cardinality_error"}
    assert not out["cardinality_error"].requires_grad  # logged only, as in DETR
    assert losses[-1] < 0.5 * losses[0]


def test_no_object_weight_is_eos_coef():
    crit = SetCriterion(3, LossWeights(eos_coef=0.1))
    assert crit.empty_weight.tolist() == pytest.approx([1, 1, 1, 0.1])


def synthetic_videos(n, seed, width=192, height=16, classes=3):
    """Each instance of class c lights colour channel c over its columns, full height."""
    from thesis_lib.training.detection import VideoImage

    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        img = rng.integers(0, 30, (height, width, 3)).astype(np.uint8)
        starts = np.sort(rng.choice(np.arange(4, width - 44, 48), size=3, replace=False)) + rng.integers(0, 4, 3)
        lengths = rng.integers(16, 40, 3)
        labels = rng.integers(0, classes, 3)
        for c, s, l in zip(labels, starts, lengths):
            img[:, s:s + l, c] = 255
        out.append(VideoImage(f"{i:04d}-M", img, labels, starts.astype(float), (starts + lengths).astype(float), width))
    return out


@pytest.mark.parametrize("two_stage, epochs", [(False, 60), (True, 30)])
def test_detr_learns_to_find_segments_on_synthetic_videos(two_stage, epochs):
    from thesis_lib.metrics.segmentation import evaluate
    from thesis_lib.training.detection import DetectionTrainConfig, fit_detr, ground_truth, predict_detr

    torch.manual_seed(0)
    train, test = synthetic_videos(16, 0), synthetic_videos(4, 1)
    model = DETR(DetrConfig(num_classes=3, two_stage=two_stage, **{**TINY, "backbone_width": 16, "d_model": 64,
                                                                    "num_queries": 8}))
    cfg = DetectionTrainConfig(epochs=epochs, crops_per_video=1, window=192, batch_size=8, lr=1e-3, lr_backbone=1e-3,
                               warmup_steps=10, seed=0)
    fit = fit_detr(model, train, cfg)
    assert fit.history[-1]["loss"] < 0.5 * fit.history[0]["loss"]
    preds = {v.name: predict_detr(model, v, 192) for v in test}
    res = evaluate(ground_truth(test), preds, 0.5)
    assert res["mAP_video"] > 0.5, res


def test_query_denoising_adds_a_masked_group_per_copy_and_is_off_at_inference():
    torch.manual_seed(0)
    model = DETR(DetrConfig(num_classes=3, dn_groups=2, **TINY))
    out = model.train()(torch.randn(2, 3, 16, 64), None, _targets())
    dn = out["dn"]
    assert dn["logits"].shape == (2, 2, 4, 4)  # layers x batch x (groups x max instances) x (K+1)
    assert dn["valid"].tolist() == [[True, True, True, True], [True, False, True, False]]
    assert out["logits"].shape == (2, 6, 4)
    mask = model.denoising_queries(_targets(), 2, "cpu")["mask"]
    assert mask[:6, 6:].all() and not mask[6:, :6].any() and mask[6:8, 8:].all() and not mask[6:8, 6:8].any()
    loss = SetCriterion(3)(out, _targets())["loss"]
    loss.backward()
    assert model.label_enc.weight.grad is not None
    assert "dn" not in model.eval()(torch.randn(1, 3, 16, 64), None, _targets()[:1])


def test_two_stage_selects_one_query_per_unpadded_token_and_trains_its_proposals():
    torch.manual_seed(0)
    model = DETR(DetrConfig(num_classes=3, two_stage=True, **{**TINY, "num_queries": 3}))
    images, mask = torch.randn(2, 3, 16, 128), torch.zeros(2, 128, dtype=torch.bool)
    mask[1, 64:] = True  # image 1: only 4 of its 8 tokens are real
    out = model.train()(images, mask, _targets())
    assert out["logits"].shape == (2, 3, 4) and out["segments"].shape == (2, 3, 2)
    assert out["enc"]["logits"].shape == (2, 8, 4) and len(out["aux"]) == 1
    crit = SetCriterion(3)
    loss = crit(out, _targets())["loss"]
    without = crit({k: v for k, v in out.items() if k != "enc"}, _targets())["loss"]
    assert loss > without  # the proposals' set loss is part of the objective
    loss.backward()
    assert model.enc_class.weight.grad.abs().sum() > 0 and model.query_pos_head.layers[0].weight.grad is not None
    # the decoder refines the selected proposals: with no decoder correction a query is its proposal
    with torch.no_grad():
        for layer in model.segment_embed.layers:
            layer.weight.zero_(), layer.bias.zero_()
        out0 = model.eval()(images, mask)
    enc = out0["enc"]["segments"]
    for b in range(2):
        hits = (out0["segments"][b][:, None, :] - enc[b][None]).abs().sum(-1).min(1).values
        assert (hits < 1e-5).all()
        if b == 1:  # no query comes from a padded token
            own = (out0["segments"][b][:, None, :] - enc[b][None]).abs().sum(-1).argmin(1)
            assert (own < 4).all()
    with pytest.raises(ValueError, match="two_stage"):
        DETR(DetrConfig(num_classes=3, two_stage=True, dn_groups=2, **TINY))

