# The same check as .ci/run, for forks of the suite: `make test` on every push and pull
# request, and weekly so that a breaking upstream release is noticed even when nothing changed.
name: test
on:
  push:
  pull_request:
  schedule:
    - cron: "17 5 * * 1"   # Mondays 05:17 UTC
  workflow_dispatch:
jobs:
  test:
    runs-on: ubuntu-24.04
    timeout-minutes: 90
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.11"
      # Hosted runners ship Google Chrome; the browser tests drive it headless through Playwright
      # (no browser download). On a Debian machine, `apt-get install chromium` serves instead.
      - name: make test
        env:
          CI: "true"
        run: NPID_CHROMIUM="$(command -v google-chrome || command -v chromium)" make test
