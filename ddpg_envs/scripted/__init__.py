"""Hand-written controllers: evidence that each task is physically sound and its reward means
what it says, baselines for the benchmark tables, and the demo's actors."""
