#!/bin/sh
# expect_exit.sh CODE PATTERN COMMAND...: passes when COMMAND exits with CODE and prints PATTERN
# (an extended regular expression, case-insensitive). CTest's PASS_REGULAR_EXPRESSION would ignore
# the exit code, so both are checked here.
code_wanted="$1"
pattern="$2"
shift 2
output=$("$@" 2>&1)
code=$?
printf '%s\n' "$output"
[ "$code" -eq "$code_wanted" ] || { echo "expected exit code $code_wanted, got $code"; exit 1; }
printf '%s' "$output" | grep -Eqi -- "$pattern" || { echo "expected the message to mention: $pattern"; exit 1; }
