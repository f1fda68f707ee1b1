#!/bin/sh
# expect_exit.sh CODE REGEX COMMAND [ARG...]
# Runs COMMAND; passes if it exits with status CODE and its output (stdout and stderr)
# matches the extended regular expression REGEX. For tests that expect a refusal.
code=$1
regex=$2
shift 2
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out"
if [ "$rc" -ne "$code" ]; then
  echo "expect_exit: '$*' exited with $rc, expected $code"
  exit 1
fi
if ! printf '%s\n' "$out" | grep -E -q -- "$regex"; then
  echo "expect_exit: the output of '$*' does not match /$regex/"
  exit 1
fi
echo "expect_exit: exit status $rc and /$regex/ as expected"
