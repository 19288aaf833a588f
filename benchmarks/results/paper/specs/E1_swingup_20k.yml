# Which float kernels make a run ("Reproducing a run" in BENCHMARKS.md): ddpg_paper on the
# swing-up, seed 0, 20k steps, paper.yml's settings. Run on 2026-12-18 from a clean worktree of
# commit 901ea8b on the AVX-512 machine, each in its own runs folder, as
#   python -m ddpg_sb3.bench run E1_swingup_20k.yml --runs-dir RUNS --num-cpus 1
# with no variable set (149.6 at 15k, 127.9 at 20k: the committed sweep's numbers), with
# ATEN_CPU_CAPABILITY=avx2 (the same), and with ATEN_CPU_CAPABILITY=avx2
# MKL_ENABLE_INSTRUCTIONS=AVX2 ONEDNN_MAX_CPU_ISA=AVX2
# NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL AVX512_SPR" (142.8 and 123.1).
name: E1_swingup_20k
algorithms:
  ddpg_paper: {}
envs: [ddpg_envs/CartpoleSwingup-v0]
seeds: [0]
budget: 20000
eval: {every: 5000, episodes: 5}
baselines: {episodes: 100}
