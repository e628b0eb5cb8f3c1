"""DETR's transformer: positions enter the queries and keys of every attention layer."""

import pytest
import torch

from thesis_lib.models.transformer import Transformer

pytestmark = pytest.mark.usefixtures("one_thread")  # tests/conftest.py


def test_positions_steer_attention_without_entering_the_values():
    torch.manual_seed(0)
    tf = Transformer(16, 2, 2, 2, 32, 0.0).eval()
    src = torch.ones(1, 5, 16)  # identical tokens: only their positions tell them apart
    pos, query = torch.randn(1, 5, 16), torch.randn(1, 3, 16)
    memory, hs = tf(src, pos, query)
    assert hs.shape == (2, 1, 3, 16) and memory.shape == (1, 5, 16)
    # the values carry no position: equal tokens stay equal in the encoder whatever their positions
    assert torch.allclose(memory[0, 0], memory[0, 4], atol=1e-5)
    # distinct content, moved positions: the encoder's output changes (keys and queries see them)
    varied = torch.randn(1, 5, 16)
    a, _ = tf(varied, pos, query)
    b, _ = tf(varied, pos.roll(1, dims=1), query)
    assert not torch.allclose(a, b, atol=1e-4)
    # the queries are positional too: different query positions read different outputs
    _, h2 = tf(varied, pos, query.flip(1))
    assert torch.allclose(h2[-1, 0].flip(0), tf(varied, pos, query)[1][-1, 0], atol=1e-5)  # permutation-equivariant
    assert not torch.allclose(h2[-1, 0, 0], h2[-1, 0, 2], atol=1e-4)


def test_padded_keys_are_ignored():
    torch.manual_seed(0)
    tf = Transformer(16, 2, 1, 1, 32, 0.0).eval()
    src, pos, query = torch.randn(1, 6, 16), torch.randn(1, 6, 16), torch.randn(1, 2, 16)
    mask = torch.tensor([[False, False, False, False, True, True]])
    _, a = tf(src, pos, query, key_padding_mask=mask)
    src2 = src.clone()
    src2[0, 4:] = 100.0  # whatever sits in the padding
    _, b = tf(src2, pos, query, key_padding_mask=mask)
    assert torch.allclose(a, b, atol=1e-5)
