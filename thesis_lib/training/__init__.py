"""Training loops (PyTorch Lightning): signal-image classification of Chapter 3 (``classification``)."""
