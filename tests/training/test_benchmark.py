import pytest

from thesis_lib.training.benchmark import bench_datamodule


@pytest.mark.slow
def test_benchmark_reports_both_feeds_and_ratio():
    r = bench_datamodule(n_images=24, size=32, batch_size=8, num_workers=0, steps=2, warmup=1, arch="efficientnet_b0")
    a, b = r["images_per_s"]["in_memory"], r["images_per_s"]["datamodule"]
    assert a > 0 and b > 0 and abs(r["ratio"] - b / a) < 1e-12
    assert r["config"]["num_workers"] == 0 and r["config"]["steps"] == 2
