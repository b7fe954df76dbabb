#!/bin/sh
# make-manpage.sh ROOTLESS OUT.1: the rootless(1) man page, made by help2man
# from the program's own --help and --version, with one section per command
# made from that command's --help, so the page cannot drift from the program.
set -eu
exe=${1:?usage: scripts/make-manpage.sh ROOTLESS OUT.1}
out=${2:?usage: scripts/make-manpage.sh ROOTLESS OUT.1}
inc=$(mktemp)
trap 'rm -f "$inc"' EXIT
{
  # the commands, in the order rootless --help lists them
  for cmd in $("$exe" --help | awk '/^commands:/ { on = 1; next } on && /^  [a-z]/ { print $1 } on && /^$/ { exit }'); do
    printf '[COMMAND: %s]\n' "$cmd" | tr 'a-z' 'A-Z'
    printf '.nf\n'
    # roff: a leading dot or quote starts a request, a backslash an escape
    "$exe" "$cmd" --help | sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"
    printf '.fi\n'
  done
  printf '[SEE ALSO]\nThe reference pages installed with the program (share/doc/rootless: README.md and docs/, with MODEL.md) and the example problems (share/rootless/problems).\n'
} >"$inc"
help2man --no-info --no-discard-stderr --section=1 \
  --name="gait planning for rootless redundant (snake) robots" \
  --include="$inc" --output="$out.tmp" "$exe"
mv "$out.tmp" "$out"
