#!/usr/bin/env bash
# Gradescope runs this once, from /autograder/source, when it builds the autograder's image.
# idlab is a static Linux x86_64 binary: there is nothing to install, only to make it
# executable and to see that it runs here, so that a broken package fails now, not on every
# student's submission.
set -eu
cd "$(dirname "$0")"
chmod +x idlab run_autograder
./idlab --version
