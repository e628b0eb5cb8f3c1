"""A real 2-process DDP run on CPU (gloo) through ``fit_and_test`` with ``strategy="ddp"``."""

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

SCRIPT = textwrap.dedent('''
    import json, sys
    from pathlib import Path
    import lightning as L
    import numpy as np
    import torch
    sys.path.insert(0, {helpers!r})
    from cnn_training_helpers import colour_images, tiny_net
    from thesis_lib.training.classification import SignalImageDataModule, TrainConfig, fit_and_test

    out = Path({out!r})

    class Record(L.Callback):
        def __init__(self):
            self.seen = []
        def on_train_batch_start(self, trainer, pl_module, batch, batch_idx):
            self.seen += batch[2].tolist()
        def on_train_end(self, trainer, pl_module):
            flat = torch.cat([p.detach().flatten() for p in pl_module.parameters()]).double()
            (out / f"rank{{trainer.global_rank}}.json").write_text(json.dumps(
                {{"world": trainer.world_size, "seen": self.seen, "weights": flat.tolist()}}))

    imgs, y = colour_images(8, size=12)
    idx = np.arange(len(y))
    dm = SignalImageDataModule(imgs, y, idx[idx % 4 != 0], [], idx[idx % 4 == 0], batch_size=4, num_workers=0)
    cfg = TrainConfig(max_epochs=1, min_epochs=1, lr=0.05, batch_size=4, selection="last", early_stopping_patience=None,
                      accelerator="cpu", devices=2, strategy="ddp", num_workers=0)
    torch.manual_seed(0)
    res = fit_and_test(dm, cfg, log_dir=str(out / "logs"), run_name="ddp", num_classes=3, model=tiny_net(3),
                       callbacks=[Record()])
    (out / f"test{{torch.distributed.get_rank()}}.json").write_text(json.dumps(
        {{"indices": res.indices.tolist(), "n": int(res.confusion.sum())}}))
''')


@pytest.mark.slow
@pytest.mark.timeout(180)
def test_two_process_ddp_on_cpu(tmp_path):
    script = tmp_path / "ddp_run.py"
    script.write_text(SCRIPT.format(helpers=str(Path(__file__).parent), out=str(tmp_path)))
    env = {**os.environ, "OMP_NUM_THREADS": "1", "PL_DISABLE_FORK": "1"}
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=170)
    assert proc.returncode == 0, proc.stderr[-3000:]
    r0, r1 = (json.loads((tmp_path / f"rank{r}.json").read_text()) for r in (0, 1))
    assert r0["world"] == r1["world"] == 2
    # DistributedSampler: the ranks train on disjoint halves of the 18 training samples
    assert not set(r0["seen"]) & set(r1["seen"]) and len(r0["seen"]) + len(r1["seen"]) == 18
    # gradients were all-reduced: both replicas end with identical weights
    assert r0["weights"] == r1["weights"]
    # the gathered test predictions cover the 6 test samples exactly once on every rank
    for r in (0, 1):
        t = json.loads((tmp_path / f"test{r}.json").read_text())
        assert sorted(t["indices"]) == list(range(0, 24, 4)) and t["n"] == 6
