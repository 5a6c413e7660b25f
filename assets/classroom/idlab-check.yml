# GitHub Classroom autograding for the idlab lab: copy this file into the students' template
# repository as .github/workflows/classroom.yml. On every push it runs `idlab check` on the
# student's control.rhai; idlab exits 0 only when every check of the guide passes, so the test
# gets its points only then (docs/instructors.md).
#
# Where idlab comes from (nothing is downloaded from outside GitHub and crates.io):
#
#   Option 1 (below): the instructor commits the static Linux x86_64 binary that
#     `cargo xtask autograder` builds (target/x86_64-unknown-linux-musl/release/idlab, the same
#     file as in autograder.zip) into the template repository as bin/idlab. It needs no libc
#     and no Rust on the runner, and grades in seconds.
#
#   Option 2: the template repository holds idlab's source (for example as a git submodule in
#     idlab/), and the runner's preinstalled Rust builds it, its crates from crates.io
#     (a few minutes each push). Replace the setup-command and the command's bin/idlab by:
#       setup-command: cargo build --release --locked -p idlab-cli --manifest-path idlab/Cargo.toml && mkdir -p bin && cp idlab/target/release/idlab bin/idlab
#     and raise the timeout to 15.
#
# Step 4 (the gravity-only script): add `--gravity-script gravity.rhai` to the command once the
# students hand it in. Students can run the same command on their own machine: the markdown it
# prints is the table in this workflow's log.
name: Autograding Tests
'on':
  - push
  - repository_dispatch
permissions:
  checks: write
  actions: read
  contents: read
jobs:
  run-autograding-tests:
    runs-on: ubuntu-latest
    if: github.actor != 'github-classroom[bot]'
    steps:
      - name: Checkout code
        uses: actions/checkout@v4
      - name: idlab check
        id: idlab-check
        uses: classroom-resources/autograding-command-grader@v1
        with:
          test-name: idlab check
          setup-command: chmod +x bin/idlab
          command: bin/idlab check --script control.rhai --format markdown
          timeout: 5
          max-score: 10
      - name: Autograding Reporter
        uses: classroom-resources/autograding-grading-reporter@v1
        env:
          IDLAB-CHECK_RESULTS: "${{steps.idlab-check.outputs.result}}"
        with:
          runners: idlab-check
