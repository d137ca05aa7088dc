# `cmake --install` and `cpack` of the build: the installed programs run the installed example
# scenarios from a prefix elsewhere (finding their services and the DDS configuration there), and
# the Debian package holds the same files and names its runtime dependencies.
# Extra argument: the build directory.
source "$(dirname "$0")/common.sh"
BUILD=$6
cmake --install "$BUILD" --prefix "$WORK/stage" > "$WORK/install.log" 2>&1 || { cat "$WORK/install.log"; fail "cmake --install failed"; }
mv "$WORK/stage" "$WORK/moved"  # nothing may point back into the place it was installed to
P=$WORK/moved
for f in bin/pdsim bin/pdsim-dem bin/pdsim-dem-serve bin/pdsim-adapter bin/pdsim-coupled \
         share/pdsim/dds/loopback.xml share/pdsim/scenarios/sdof-damper.pbtxt share/doc/pdsim/README.md \
         share/doc/pdsim/scenario-reference.md; do
  [ -f "$P/$f" ] || fail "$f was not installed"
done
cd "$WORK"
"$P/bin/pdsim" run "$P/share/pdsim/scenarios/sdof-linear.pbtxt" --out "$WORK/run" > run.log 2>&1 || { cat run.log; fail "the installed pdsim run failed"; }
grep -q '"completed": true' "$WORK/run/summary.json" || fail "the installed run did not complete"
"$P/bin/pdsim-dem" run "$P/share/pdsim/scenarios/hertz-steel-bead.pbtxt" --out "$WORK/bead" --backend cpu > bead.log 2>&1 \
  || { cat bead.log; fail "the installed pdsim-dem run failed"; }
cpack -G DEB -B "$WORK/package" --config "$BUILD/CPackConfig.cmake" > cpack.log 2>&1 || { cat cpack.log; fail "cpack failed"; }
deb=$(ls "$WORK"/package/pdsim_*_amd64.deb)
dpkg-deb -I "$deb" > control.txt
cat control.txt
for dep in libddsc0debian libprotobuf32 libspdlog1.10; do grep -q "Depends:.*$dep" control.txt || fail "the package does not depend on $dep"; done
dpkg-deb -c "$deb" > contents.txt
for f in ./usr/bin/pdsim ./usr/bin/pdsim-dem-serve ./usr/share/pdsim/dds/loopback.xml ./usr/share/pdsim/scenarios/gear-pair-short.pbtxt; do
  grep -q " $f\$" contents.txt || fail "the package lacks $f"
done
echo PASS
