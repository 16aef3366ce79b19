# CI of imcpitch on GitLab: the smoke campaign, its junit.xml in the merge
# request's test report, its report folder as an artefact, the JSBSim build
# cached. The Debian image of Rust lacks pip, which JSBSim's build needs to
# fetch its pinned source package: it is installed first.
smoke:
  image: rust:latest
  variables:
    JSBSIM_CACHE_DIR: "$CI_PROJECT_DIR/.jsbsim-cache"
    CARGO_HOME: "$CI_PROJECT_DIR/.cargo"
  cache:
    - key:
        files: [jsbsim-sys/build.rs]
      paths: [.jsbsim-cache]
    - key:
        files: [Cargo.lock]
      paths: [.cargo/registry, target]
  before_script:
    - apt-get update -qq && apt-get install -y -qq python3-pip >/dev/null
  script:
    - cargo build --release
    - target/release/imcpitch campaign campaigns/smoke.toml --out smoke --no-progress
  artifacts:
    when: always
    paths: [smoke/report.html, smoke/summary.md, smoke/verdict.json, smoke/runs.csv]
    reports:
      junit: smoke/junit.xml
