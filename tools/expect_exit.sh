#!/usr/bin/env bash
# expect_exit.sh CODE PATTERN COMMAND...: runs COMMAND, passes when it exits with CODE and its output matches PATTERN.
code=$1 pattern=$2
shift 2
output=$("$@" 2>&1)
got=$?
if [[ $got != "$code" ]]; then echo "exit $got, expected $code: $output"; exit 1; fi
if ! grep -qE -- "$pattern" <<<"$output"; then echo "output does not match '$pattern': $output"; exit 1; fi
echo "ok"
