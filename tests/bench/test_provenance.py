"""machine_info: what a run records about the float kernels it ran on. The same commit, versions
and seed give other returns when the kernels differ (BENCHMARKS.md, "Reproducing a run")."""

import json

import numpy as np
import torch

from ddpg_sb3.bench.provenance import KERNEL_ENV_VARS, machine_info


def test_records_the_kernel_levels_of_torch_and_numpy():
    info = machine_info()
    assert info["torch_cpu_capability"] == torch.backends.cpu.get_cpu_capability()
    assert all(flag.startswith("avx") for flag in info["cpu_avx_flags"])
    if info["numpy_simd"] is not None:  # numpy's dispatch list is a private module
        assert set(info["numpy_simd"]) <= set(np._core._multiarray_umath.__cpu_dispatch__)
    json.dumps(info)  # it goes into run.json and attempts.jsonl


def test_records_exactly_the_kernel_variables_that_are_set(monkeypatch):
    for name in KERNEL_ENV_VARS:
        monkeypatch.delenv(name, raising=False)
    assert machine_info()["kernel_env"] == {}
    monkeypatch.setenv("MKL_ENABLE_INSTRUCTIONS", "AVX2")
    monkeypatch.setenv("ONEDNN_MAX_CPU_ISA", "AVX2")
    monkeypatch.setenv("OMP_NUM_THREADS", "1")  # not a kernel choice
    assert machine_info()["kernel_env"] == {
        "MKL_ENABLE_INSTRUCTIONS": "AVX2",
        "ONEDNN_MAX_CPU_ISA": "AVX2",
    }
