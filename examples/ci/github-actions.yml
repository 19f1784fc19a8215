# Render tests with ashlight on GitHub Actions: copy this file to .github/workflows/ and
# examples/ci/install-lavapipe.sh to ci/install-lavapipe.sh in your repository, and keep
# your suite in render-tests/suite.toml with its goldens beside it.
name: render tests
on: [push, pull_request]

jobs:
  render-tests:
    runs-on: ubuntu-24.04
    env:
      # Where ashlight comes from, and which revision (its cache key).
      ASHLIGHT_GIT: https://example.invalid/ashlight.git
      ASHLIGHT_REV: main
      # lavapipe's ICD, so that images match goldens made on it.
      VK_DRIVER_FILES: /usr/share/vulkan/icd.d/lvp_icd.x86_64.json
      CI: "true"
    steps:
      - uses: actions/checkout@v4
      - name: Cache the ashlight build
        uses: actions/cache@v4
        with:
          path: |
            ~/.cargo/bin/ashlight
            ~/.cargo/registry
            ~/.cargo/git
          key: ashlight-${{ runner.os }}-${{ env.ASHLIGHT_REV }}
      - name: Install lavapipe
        run: bash ci/install-lavapipe.sh
      - name: Install ashlight
        run: |
          command -v ashlight || cargo install --locked --git "$ASHLIGHT_GIT" --branch "$ASHLIGHT_REV" ashlight-cli
      - name: Render tests
        run: |
          ashlight test render-tests/suite.toml --jobs 2 --junit render-tests.xml --html render-report
      - name: Upload the reports
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: render-report
          path: |
            render-report/
            render-tests.xml
            render-tests/render-test-output/
      - name: Publish the test results
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: render-tests.xml
