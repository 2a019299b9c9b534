#!/usr/bin/env bash
# The training command of the cluster tests: misbehaves as BEHAVIOUR (lines
# "INDIVIDUAL MODE") says for this individual, then runs the given trainer.
#   trainer.sh BEHAVIOUR INDIVIDUAL OUT TRAINER ARGS...
# MODE: fail (exit 3), flaky (exit 3 in the first attempt's directory
# train-1), hang (sleep until killed), hang1 (hang in train-1), sleepN
# (sleep N seconds first).
set -u
behaviour="$1" individual="$2" out="$3"
shift 3
mode="$(awk -v i="$individual" '$1 == i { print $2 }' "$behaviour" 2>/dev/null)"
case "$mode" in
  fail) echo "trainer.sh: individual $individual fails on purpose"; exit 3 ;;
  flaky) [[ "$out" == */train-1 ]] && { echo "trainer.sh: the first attempt fails on purpose"; exit 3; } ;;
  hang) exec sleep 100000 ;;
  hang1) [[ "$out" == */train-1 ]] && exec sleep 100000 ;;
  sleep*) sleep "${mode#sleep}" ;;
esac
exec "$@"
