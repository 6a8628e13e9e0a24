# Hosted CI: the same entry point as the project's own CI (.ci/run).
name: ci
on:
  push:
  pull_request:
jobs:
  test:
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      - name: .ci/run
        run: bash .ci/run
