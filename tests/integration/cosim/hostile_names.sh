# A scenario's name, its outputs.directory and --out are data, never code: with quotes,
# semicolons, backquotes and $( ) in them the run and its report run as usual, the plots are
# made, and no command hidden in them runs (no PWNED file appears anywhere).
source "$(dirname "$0")/common.sh"
cd "$WORK"  # where a command escaping a shell string would write, and outputs.directory's base
HOSTILE="n';touch PWNED;' \`touch PWNED\` \$(touch PWNED)"
sed -e "s|^name: \"sdof-damper\"|name: \"$HOSTILE\"|" \
    -e "s|outputs { directory: \"[^\"]*\"|outputs { directory: \"out-$HOSTILE\"|" \
    -e "s|duration: 0.5 .*|duration: 0.1|" "$SCENARIO" > hostile.pbtxt
grep -F "PWNED" hostile.pbtxt

check_run() {  # LOG DIR
  echo "--- $2"
  grep -q "^done: 1 case(s)" "$1" || { cat "$1"; fail "the run into $2 did not finish"; }
  if command -v gnuplot > /dev/null; then
    for png in frf.png control.png damping.png energy.png; do
      [ -s "$2/$png" ] || { cat "$2/plots/gnuplot.log"; fail "$2/$png was not made"; }
    done
  fi
}

"$PDSIM" run hostile.pbtxt > by-name.log 2>&1 || { cat by-name.log; fail "the run into outputs.directory failed"; }
check_run by-name.log "out-$HOSTILE"
"$PDSIM" run hostile.pbtxt --out "$WORK/o';touch PWNED;'\`touch PWNED\`" > by-flag.log 2>&1 ||
  { cat by-flag.log; fail "the run into --out failed"; }
check_run by-flag.log "$WORK/o';touch PWNED;'\`touch PWNED\`"
found=$(find "$WORK" -name PWNED; ls /PWNED 2>/dev/null || true)
[ -z "$found" ] || fail "a command from a name ran: $found"
echo PASS
