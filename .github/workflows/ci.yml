# CI of imcpitch on GitHub Actions: build (JSBSim's compile cached), the
# tests, and the smoke campaign, whose verdict shows in the run's own views:
# junit.xml as a check run with one test per run (action-junit-report), the
# verdict and the failure line in the job summary, the report folder as an
# artefact. The campaign's exit status is the verdict's (1: a requirement
# failed); piping its output elsewhere does not change it.
name: ci

on:
  push:
  pull_request:

permissions:
  contents: read
  checks: write

env:
  CARGO_TERM_COLOR: always
  # JSBSim is compiled once (about 3 minutes on 2 cores) into this folder,
  # cached across runs by its build script's inputs.
  JSBSIM_CACHE_DIR: ${{ github.workspace }}/.jsbsim-cache

jobs:
  test:
    runs-on: ubuntu-latest
    timeout-minutes: 40
    steps:
      - uses: actions/checkout@v4
      - uses: actions/setup-python@v5
        with:
          python-version: "3.12"  # pip fetches JSBSim's pinned source package
      - uses: dtolnay/rust-toolchain@stable
        with:
          components: rustfmt, clippy
      - name: Cache the JSBSim build
        uses: actions/cache@v4
        with:
          path: .jsbsim-cache
          key: jsbsim-${{ runner.os }}-${{ hashFiles('jsbsim-sys/build.rs', 'jsbsim-sys/shim/**') }}
      - name: Cache cargo
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/registry
            ~/.cargo/git
            target
          key: cargo-${{ runner.os }}-${{ hashFiles('Cargo.lock') }}
          restore-keys: cargo-${{ runner.os }}-
      - run: cargo fmt --all -- --check
      - run: cargo clippy --all-targets -- -D warnings
      - run: cargo test
      - run: cargo build --release
      - name: Smoke campaign (its exit status is the verdict)
        run: target/release/imcpitch campaign campaigns/smoke.toml --out smoke --no-progress
      - name: Verdict in the job summary
        if: always()
        run: |
          if [ -f smoke/summary.md ]; then sed -n '1,40p' smoke/summary.md >> "$GITHUB_STEP_SUMMARY"; fi
      - name: Test results (one test per campaign run)
        if: always()
        uses: mikepenz/action-junit-report@v5
        with:
          report_paths: smoke/junit.xml
          check_name: smoke campaign
          require_tests: true
      - name: Report folder
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: smoke-report
          path: |
            smoke/report.html
            smoke/summary.md
            smoke/verdict.json
            smoke/junit.xml
            smoke/runs.csv
