#!/bin/sh
# kill_during_write.sh SIGNAL WHEN DIR OUT COMMAND...: runs COMMAND, which writes DIR/OUT (a
# new file in a fresh DIR), in the background and sends it SIGNAL (TERM, INT, KILL) when WHEN
# says: "open" as soon as COMMAND has a file in DIR open (its unnamed file or its hidden
# temporary, seen in /proc/PID/fd), or after WHEN seconds. Passes when nothing partial is left:
# DIR empty if COMMAND died of the signal before its output was complete, else only OUT, and
# then OUT exactly as a run left alone writes it (the signal may come before the write, during
# it, or after it while the program ends: in every case nothing partial is left).
sig=$1; when=$2; dir=$3; out=$4; shift 4
given=$dir
rm -rf "$dir" "$dir.ref" && mkdir -p "$dir" || exit 1
dir=$(cd "$dir" && pwd -P)
# OUT is whole: byte for byte what COMMAND writes when not killed (into DIR.ref instead).
same_as_unkilled() {
  mkdir -p "$given.ref" || return 1
  for a in "$@"; do
    if [ "$a" = "$given/$out" ]; then set -- "$@" "$given.ref/$out"; else set -- "$@" "$a"; fi
    shift
  done
  "$@" >/dev/null 2>&1 && cmp -s "$given.ref/$out" "$dir/$out"
  ok=$?
  rm -rf "$given.ref"
  return $ok
}
# A background job of a script starts with SIGINT ignored: give COMMAND every default back.
env --default-signal "$@" >/dev/null 2>&1 &
pid=$!
running() {
  state=$(sed 's/.*) //' /proc/$pid/stat 2>/dev/null | cut -d' ' -f1)
  [ -n "$state" ] && [ "$state" != Z ]
}
seen=no
if [ "$when" = open ]; then
  i=0
  while [ $i -lt 1200 ] && running; do  # up to 60 s
    for fd in /proc/$pid/fd/*; do
      case "$(readlink "$fd" 2>/dev/null)" in "$dir"/*) seen=yes ;; esac
    done
    [ $seen = yes ] && break
    sleep 0.05; i=$((i + 1))
  done
else
  sleep "$when"
fi
kill -s "$sig" $pid 2>/dev/null
wait $pid; code=$?
left=$(ls -A "$dir" | tr '\n' ' ')
if [ $code -gt 128 ] && [ "$(kill -l $((code - 128)))" = "$sig" ]; then
  if [ "$left" = "$out " ] && same_as_unkilled "$@"; then
    echo "ok: killed by $sig after its output was complete"; exit 0
  fi
  if [ -n "$left" ]; then echo "killed by $sig (output open: $seen), but left: $left"; exit 1; fi
  echo "ok: killed by $sig (output open: $seen), nothing left"
elif [ $code -eq 0 ]; then
  if [ "$left" != "$out " ]; then echo "finished, but the folder holds: $left"; exit 1; fi
  echo "ok: finished before the signal, only $out"
else
  echo "unexpected exit $code; the folder holds: $left"; exit 1
fi
