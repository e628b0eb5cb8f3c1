"""DETR's transformer (Carion et al. 2020, §3.2 and its Fig. 10), on a 1-D token sequence.

What distinguishes it from a plain ``torch.nn.Transformer``, and why it matters for detection:

* the positional encoding is added to the *queries and keys* of every attention layer, never to
  the values or the residual stream: each layer can attend by position (where in time) while it
  carries content (what action) forward. Adding it once at the input lets the encoder wash it out,
  and the decoder then has no way to address a time step (DETR's ablation: AP 40.6 with
  positions at every layer, 32.8 without spatial positions);
* the object queries are positional too: added to the decoder's self-attention queries/keys and
  to its cross-attention queries, while the decoder's content starts at zero;
* every decoder layer's output, through the shared final LayerNorm, is returned for the
  auxiliary decoding losses.

Post-norm layers with ReLU, as DETR's default; weights Xavier-uniform as DETR initialises them.
"""

from __future__ import annotations

import torch
from torch import nn


class EncoderLayer(nn.Module):
    def __init__(self, d_model: int, nheads: int, dim_feedforward: int, dropout: float):
        super().__init__()
        self.self_attn = nn.MultiheadAttention(d_model, nheads, dropout=dropout, batch_first=True)
        self.ffn = nn.Sequential(nn.Linear(d_model, dim_feedforward), nn.ReLU(), nn.Dropout(dropout),
                                 nn.Linear(dim_feedforward, d_model))
        self.norm1, self.norm2 = nn.LayerNorm(d_model), nn.LayerNorm(d_model)
        self.drop1, self.drop2 = nn.Dropout(dropout), nn.Dropout(dropout)

    def forward(self, src, pos, key_padding_mask=None):
        q = k = src + pos
        src = self.norm1(src + self.drop1(self.self_attn(q, k, src, key_padding_mask=key_padding_mask,
                                                         need_weights=False)[0]))
        return self.norm2(src + self.drop2(self.ffn(src)))


class DecoderLayer(nn.Module):
    def __init__(self, d_model: int, nheads: int, dim_feedforward: int, dropout: float):
        super().__init__()
        self.self_attn = nn.MultiheadAttention(d_model, nheads, dropout=dropout, batch_first=True)
        self.cross_attn = nn.MultiheadAttention(d_model, nheads, dropout=dropout, batch_first=True)
        self.ffn = nn.Sequential(nn.Linear(d_model, dim_feedforward), nn.ReLU(), nn.Dropout(dropout),
                                 nn.Linear(dim_feedforward, d_model))
        self.norm1, self.norm2, self.norm3 = nn.LayerNorm(d_model), nn.LayerNorm(d_model), nn.LayerNorm(d_model)
        self.drop1, self.drop2, self.drop3 = nn.Dropout(dropout), nn.Dropout(dropout), nn.Dropout(dropout)

    def forward(self, tgt, memory, pos, query_pos, tgt_mask=None, memory_key_padding_mask=None):
        q = k = tgt + query_pos
        tgt = self.norm1(tgt + self.drop1(self.self_attn(q, k, tgt, attn_mask=tgt_mask, need_weights=False)[0]))
        att = self.cross_attn(tgt + query_pos, memory + pos, memory, key_padding_mask=memory_key_padding_mask,
                              need_weights=False)[0]
        tgt = self.norm2(tgt + self.drop2(att))
        return self.norm3(tgt + self.drop3(self.ffn(tgt)))


class Transformer(nn.Module):
    """``forward(src, pos, query_pos, ...) -> (memory, hs)``: ``src``/``pos`` B x n x d, ``query_pos``
    B x Q x d; ``hs`` is L x B x Q x d, every decoder layer's normalised output."""

    def __init__(self, d_model: int = 256, nheads: int = 8, enc_layers: int = 6, dec_layers: int = 6,
                 dim_feedforward: int = 2048, dropout: float = 0.1):
        super().__init__()
        self.encoder = nn.ModuleList(EncoderLayer(d_model, nheads, dim_feedforward, dropout) for _ in range(enc_layers))
        self.decoder = nn.ModuleList(DecoderLayer(d_model, nheads, dim_feedforward, dropout) for _ in range(dec_layers))
        self.decoder_norm = nn.LayerNorm(d_model)
        for p in self.parameters():
            if p.dim() > 1:
                nn.init.xavier_uniform_(p)

    def encode(self, src, pos, key_padding_mask=None):
        memory = src
        for layer in self.encoder:
            memory = layer(memory, pos, key_padding_mask)
        return memory

    def decode(self, tgt, memory, pos, query_pos, *, key_padding_mask=None, tgt_mask=None):
        """L x B x Q x d: every decoder layer's output through the final norm."""
        hs = []
        for layer in self.decoder:
            tgt = layer(tgt, memory, pos, query_pos, tgt_mask, key_padding_mask)
            hs.append(self.decoder_norm(tgt))
        return torch.stack(hs)

    def forward(self, src, pos, query_pos, *, key_padding_mask=None, tgt_mask=None, tgt=None):
        memory = self.encode(src, pos, key_padding_mask)
        tgt = torch.zeros_like(query_pos) if tgt is None else tgt
        return memory, self.decode(tgt, memory, pos, query_pos, key_padding_mask=key_padding_mask, tgt_mask=tgt_mask)


__all__ = ["EncoderLayer", "DecoderLayer", "Transformer"]
