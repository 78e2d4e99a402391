# grade.yml - example GitHub Actions workflow for a student repository (or GitHub Classroom):
# grades kobukiNavigationStatechart.c on every push with Kobuki Studio and publishes the JUnit
# report as the job's test results. Copy to .github/workflows/grade.yml.
name: grade
on: [push, pull_request, workflow_dispatch]
jobs:
  grade:
    runs-on: ubuntu-22.04
    steps:
      - uses: actions/checkout@v4
      - name: Fetch Kobuki Studio
        uses: actions/checkout@v4
        with:
          repository: YOUR-COURSE/kobuki-studio     # where your course keeps Kobuki Studio
          path: kobuki-studio
      - name: Install build dependencies
        run: |
          sudo apt-get update
          sudo apt-get install -y --no-install-recommends cmake ninja-build libbox2d-dev libeigen3-dev
      - name: Build the headless grader
        run: |
          cmake -S kobuki-studio -B ks-build -G Ninja -DCMAKE_BUILD_TYPE=Release \
            -DKS_BUILD_GUI=OFF -DKS_BUILD_TESTS=OFF -DKS_BUILD_ARM=OFF
          cmake --build ks-build
      - name: Grade
        run: |
          ks-build/bin/kobuki-studio grade kobukiNavigationStatechart.c --suite navigation \
            --junit grade-junit.xml --json grade.json
      - name: Publish the report
        if: always()
        uses: actions/upload-artifact@v4
        with:
          name: grade-report
          path: |
            grade-junit.xml
            grade.json
      - name: Show the test results
        if: always()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: grade-junit.xml
