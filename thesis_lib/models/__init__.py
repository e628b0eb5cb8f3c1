"""Models: the EfficientNet-B2 signal-image classifier of Chapter 3 (``cnn``)."""
