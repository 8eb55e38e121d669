#!/bin/sh
# expect_exit_2.sh PATTERN COMMAND...: passes when COMMAND exits with 2 and prints PATTERN.
pattern="$1"
shift
output=$("$@" 2>&1)
code=$?
printf '%s\n' "$output"
[ "$code" -eq 2 ] || { echo "expected exit code 2, got $code"; exit 1; }
printf '%s' "$output" | grep -qi -- "$pattern" || { echo "expected the message to mention: $pattern"; exit 1; }
