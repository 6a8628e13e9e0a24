"""What the tests share: running the workflow in a copy, the figure baselines, the
command in-process, the config README."""
