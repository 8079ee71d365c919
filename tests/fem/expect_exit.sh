#!/bin/sh
# expect_exit.sh CODE REGEX PROGRAM [ARGS...]: pass if PROGRAM exits with CODE and its output matches REGEX.
code="$1"; regex="$2"; shift 2
output=$("$@" 2>&1); status=$?
printf '%s\n' "$output"
[ "$status" = "$code" ] || { echo "expected exit status $code, got $status"; exit 1; }
printf '%s\n' "$output" | grep -Eq -- "$regex" || { echo "output does not match: $regex"; exit 1; }
