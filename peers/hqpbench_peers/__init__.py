"""hqpbench peers harness: solve exported QPs with the field's solvers.

The harness only solves and records; the Rust program judges the solutions
with the suite's own metrics.
"""

FORMAT = "hqpbench-peers/1"
