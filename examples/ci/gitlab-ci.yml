# Render tests with ashlight on GitLab CI: copy this file to .gitlab-ci.yml (or include it)
# and examples/ci/install-lavapipe.sh to ci/install-lavapipe.sh in your repository, and keep
# your suite in render-tests/suite.toml with its goldens beside it.
render-tests:
  image: rust:1-bookworm
  variables:
    ASHLIGHT_GIT: https://example.invalid/ashlight.git
    ASHLIGHT_REV: main
    VK_DRIVER_FILES: /usr/share/vulkan/icd.d/lvp_icd.x86_64.json
    # Cargo's home inside the project, so that GitLab can cache the ashlight build.
    CARGO_HOME: $CI_PROJECT_DIR/.cargo
  cache:
    key: ashlight-$ASHLIGHT_REV
    paths:
      - .cargo/bin/
      - .cargo/registry/
      - .cargo/git/
  before_script:
    - bash ci/install-lavapipe.sh
    - export PATH="$CARGO_HOME/bin:$PATH"
    - command -v ashlight || cargo install --locked --git "$ASHLIGHT_GIT" --branch "$ASHLIGHT_REV" ashlight-cli
  script:
    - ashlight test render-tests/suite.toml --jobs 2 --junit render-tests.xml --html render-report
  artifacts:
    when: always
    paths:
      - render-report/
      - render-tests.xml
      - render-tests/render-test-output/
    reports:
      junit: render-tests.xml
