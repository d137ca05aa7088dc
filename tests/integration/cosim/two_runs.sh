# (d) Two runs at once on one machine do not interfere: each gets its own run id (DDS
# partition) and both give exactly the results of a run alone.
source "$(dirname "$0")/common.sh"
"$PDSIM" run "$SCENARIO" --out "$WORK/alone" > "$WORK/alone.log" 2>&1 || { cat "$WORK/alone.log"; fail "run alone failed"; }
"$PDSIM" run "$SCENARIO" --out "$WORK/first" > "$WORK/first.log" 2>&1 &
first=$!
"$PDSIM" run "$SCENARIO" --out "$WORK/second" > "$WORK/second.log" 2>&1 &
second=$!
wait $first || { cat "$WORK/first.log"; fail "first concurrent run failed"; }
wait $second || { cat "$WORK/second.log"; fail "second concurrent run failed"; }
head -1 "$WORK/first.log" "$WORK/second.log"
[ "$(head -1 "$WORK/first.log")" != "$(head -1 "$WORK/second.log")" ] || fail "same run id"
"$COMPARE" "$WORK/alone/summary.json" "$WORK/first/summary.json" 0
"$COMPARE" "$WORK/alone/summary.json" "$WORK/second/summary.json" 0
echo PASS
