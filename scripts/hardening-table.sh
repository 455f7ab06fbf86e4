#!/bin/bash
# Runs the bad and extreme inputs of the hardening issue against the release binary and
# prints a table: input, exit code, first line of stderr. Usage (after cargo build --release):
#   bash scripts/hardening-table.sh     (VKCURVES_BIN=path picks another binary)
# Works in a fresh temporary directory; needs python3 and mkfifo.
ROOT=$(cd "$(dirname "$0")/.." && pwd)
B=${VKCURVES_BIN:-$ROOT/target/release/vkcurves}
export VK_DRIVER_FILES=${VK_DRIVER_FILES:-/usr/share/vulkan/icd.d/lvp_icd.x86_64.json}
ok=$ROOT/scenes/hermite.toml
cd "$(mktemp -d)" || exit 1
scratch=$PWD
trap 'rm -rf "$scratch"' EXIT
run() { local d="$1"; shift; local f=$(mktemp); ( eval "$@" ) > /dev/null 2> $f; local rc=$?; echo "| $d | $rc | $(head -1 $f | cut -c1-160 | sed 's/|/\\|/g') |"; rm -f $f; }
echo "| input or situation | exit | first line of stderr |"
echo "|---|---|---|"
echo victim > victim.txt; mkdir -p d; ln -sf ../victim.txt d/.out.png.tmp-999
run "1. planted symlink at the old temp name, then render -o d/out.png" "$B render $ok -o d/out.png; cat victim.txt | grep -q victim || echo VICTIM-CHANGED >&2"
run "2. -o /dev/full" "$B render $ok -o /dev/full"
mkfifo fifo; run "2. -o a FIFO" "$B render $ok -o fifo"
ln -sf /proc/self/fd/1 tostdout; run "2. -o a symlink to /proc/self/fd/1" "$B render $ok -o tostdout"
touch private.png; chmod 600 private.png; run "2. -o an existing 0600 file" "$B render $ok -o private.png"; echo "  (mode after: $(stat -c %a private.png))"
cp $ok scene.toml; run "2. -o the input scene" "$B render scene.toml -o scene.toml"
cp $ROOT/tests/golden/hermite.png ref.png; run "2. compare --diff the expected image" "$B compare ref.png ref.png --diff ref.png"
python3 -c "
print('[canvas]\nwidth=100\nheight=100')
for i in range(2000): print('[[curve]]\nkind=\"line\"\npoints=[[0,0],[1,1]]')" > lines.toml
run "3. 2,000 lines at --samples 1048576 (eval)" "$B eval lines.toml --samples 1048576"
printf '[canvas]\nwidth = 8192\nheight = 8192\n[[curve]]\nkind = "line"\npoints = [[0,0],[8000,8000]]\n' > huge.toml
run "3. 8192x8192 render under ulimit -v 2.8 GB" "ulimit -v 2800000; $B render huge.toml -o huge.png"
run "4. eval /dev/zero" "$B eval /dev/zero"
python3 -c "
import random
r=random.Random(3)
print('[canvas]\nwidth=800\nheight=600\nview = { left = 0.0, right = 8.0, bottom = 0.0, top = 6.0 }')
for i in range(10):
  pts=[[round(r.uniform(0,8),2),round(r.uniform(0,6),2)] for _ in range(4)]
  print('[[curve]]\nkind=\"cubic\"\npoints=%s\nsamples=1048576\nwidth=3'%pts)" > ten.toml
run "5. 10 cubics at samples = 1048576 (render)" "$B render ten.toml -o ten.png"
run "6. compare a a > /dev/full" "$B compare ref.png ref.png > /dev/full"
run "6. info \| head -0" "$B info | head -0; exit \${PIPESTATUS[0]}"
run "6. eval \| head -1" "$B eval $ok | head -1 >/dev/null; exit \${PIPESTATUS[0]}"
python3 -c "print('[[curve]]\nkind=\"line\"\npoints=[[0,0],[1,1]]\ncolor=\"' + 'a'*200_000_000 + '\"')" > bigcolor.toml
run "7. a 200 MB color string" "$B eval bigcolor.toml"
cp $ok "new
line.toml"; printf '[[curve]]\nkind = "line"\npoints = [[0, 0]]\n' > "bad
name.toml"; run "7. a newline in a bad scene's file name" "$B eval 'bad
name.toml'"
printf '[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\n\n[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\nwidth = "4"\n' > type.toml
run "8. width = \"4\" in curve 1" "$B eval type.toml"
printf '[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\n\n[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\nwidht = 4\n' > key.toml
run "8. widht = 4 in curve 1" "$B eval key.toml"
printf '[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\ncolor = "#+f+f+f"\n' > color.toml
run "9. color = \"#+f+f+f\"" "$B eval color.toml"
run "10. a 255-byte output name" "$B render $ok -o $(printf 'n%.0s' {1..251}).png"
run "10. output into a missing directory (before any work)" "$B render $ok -o missing/out.png"
printf '[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\nwidth = 1e-300\n' > thin.toml
run "10. width = 1e-300" "$B eval thin.toml"
printf '[canvas]\nview = { left = 0.0, right = 1e-45, bottom = 0.0, top = 1.0 }\n[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\n' > view.toml
run "10. a view 1e-45 wide" "$B eval view.toml"
printf '[[curve]]\nkind = "line"\npoints = [[0,0,0,0],[1,1]]\n' > w0.toml
run "10. a point with w = 0" "$B eval w0.toml"
run "10. VKCURVES_VALIDATION=yes (on)" "VKCURVES_VALIDATION=yes $B render $ok -o v.png"
run "10. VKCURVES_VALIDATION=maybe" "VKCURVES_VALIDATION=maybe $B info"
run "10. a usage error (unknown flag)" "$B render --nope"
mkdir -p suite; cp $ok suite/a.toml
run "11. test DIR > /dev/full" "$B test suite --out out > /dev/full"
run "11. test DIR --bless > /dev/full" "$B test suite --bless --out out > /dev/full"
run "11. test --html at a failure image under --out" "$B test suite --out out --html out/a-actual.png"
mkdir -p -- "-s p;'q'"; cp $ok -- "-s p;'q'/a b.toml"
run "11. the printed bless command of a case in DIR \"-s p;'q'\", pasted into sh" "cmd=\$($B test --out out -- \"-s p;'q'\" | grep -o '\`[^\`]*\`' | head -1 | tr -d '\`'); PATH=\$(dirname $B):\$PATH sh -c \"\$cmd\" >&2"
run "12. eval -o x.csv --format npy" "$B eval $ok -o x.csv --format npy"
run "12. render -o out.jpg" "$B render $ok -o out.jpg"
run "12. render --out-dir no/such" "$B render $ok --out-dir no/such"
run "12. compare a missing file" "$B compare ref.png missing.png"
cp $ROOT/tests/golden/widths.png other.png; run "12. compare images of different sizes (stdout)" "$B compare ref.png other.png >&2"
run "12. render -o x.png/" "$B render $ok -o x.png/"
printf '[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\ncolor = "steelblu"\n' > css.toml; run "12. color = \"steelblu\" (a CSS name misspelt)" "$B eval css.toml"
printf '[[curve]]\nkind = "path"\nd = "M 0 0 L 2,,2"\n' > commas.toml; run "13. path d = \"M 0 0 L 2,,2\"" "$B eval commas.toml"
run "13. test --out /dev/null" "$B test suite --out /dev/null"
printf '\n[test]\nbudget = "1e-400%%"\n' >> suite/a.toml; run "13. budget = \"1e-400%\" in [test]" "$B test suite --out out"
mkdir -p s21; cp $ok s21/a.toml; ln -sf nowhere.png s21/a.png; printf '[test]\nscene = "../gone.toml"\n' > s21/b.toml
run "13. a dangling-symlink reference and a scene pointer to a missing file (their ERROR lines)" "$B test s21 --out out | grep ERROR >&2; exit \${PIPESTATUS[0]}"
run "13. render vkcurves-test.toml" "touch s21/vkcurves-test.toml; $B render s21/vkcurves-test.toml -o x.png"
python3 -c "
print('[[curve]]\nkind=\"cubic\"\npoints=[[0,0],[1,3],[2,-3],[3,0]]\nsamples=1048576\n' * 64)" > slow.toml
run "14. SIGTERM during eval -o (exit 143, no temporary left)" "$B eval slow.toml --backend cpu -o sig.csv & p=\$!; sleep 0.5; kill -TERM \$p; wait \$p; rc=\$?; ls -a | grep -q '^\.sig' && echo TEMP-LEFT >&2; exit \$rc"
run "14. SIGINT during eval -o (exit 130)" "$B eval slow.toml --backend cpu -o sig.csv & p=\$!; sleep 0.5; kill -INT \$p; wait \$p"
printf '[[curve]]\nkind = "bezier-spline"\npoints = [[2,3],[2,3],[2,3],[2,3],[2,3],[2,3],[2,3]]\n' > point.toml
run "14. check of a spline whose points are all equal (its cusps)" "$B check point.toml | grep -E 'cusps|still' | tr '\n' ';' >&2"
printf '[[curve]]\nkind = "path"\nd = "M-65.4,9z"\n[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\n' > dot.toml
run "14. render a path d = \"M-65.4,9z\" beside a line" "$B render dot.toml -o dot.png"
printf '[[curve]]\nkind = "path"\nd = "M 1 2"\n[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\n' > lone.toml
run "14. render a path d = \"M 1 2\" (a lone move-to)" "$B render lone.toml -o lone.png"
printf '[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\nwidth = 4\n' > noview.toml
{ printf '[canvas]\nview = "auto"\n'; cat noview.toml; } > autoview.toml
{ printf '[canvas]\nview = { left = 0, right = 800, bottom = 0, top = 600 }\n'; cat noview.toml; } > pixelview.toml
run "14. no view vs view = \"auto\" (compare: same)" "$B render noview.toml -o nv.png && $B render autoview.toml -o av.png && $B compare nv.png av.png >&2"
run "14. no view vs the old 800x600 pixel view (compare: differ)" "$B render pixelview.toml -o pv.png && $B compare nv.png pv.png >&2"
printf '[[curve]]\nkind = "cubic"\npoints = [[0,0],[1,3],[3,3],[4,0]]\n[[curve]]\nkind = "line"\npoints = [[0,0],[4,0]]\n' > two.toml
run "14. render --at 0.5 --construction --curve 5 (2 curves)" "$B render two.toml --at 0.5 --construction --curve 5 -o two.png"
run "14. render --at 0.5 --curve 1 (no --construction)" "$B render two.toml --at 0.5 --curve 1 -o two.png"
run "14. render on a terminal (script gives a pty)" "script -qec '$B render $ok -o tty.png' /dev/null | tr -d '\r' >&2"
run "14. render in a pipe (quiet)" "$B render $ok -o pipe.png 2>&1 | cat >&2"
python3 -c "
import sys
sys.stdout.write('[[curve]]\nkind = \"line\"\npoints = [[0, 0], [1, 1]]\ndash = [' + '1,' * 59_999_999 + '1]\n')" > dash.toml
run "15. a 120 MB scene: one dash of 60 M entries, check under ulimit -v 3 GB" "ulimit -v 3000000; $B check dash.toml"
python3 -c "
import sys
sys.stdout.write('[[curve]]\nkind = \"bezier-spline\"\npoints = [' + '[1.25, 2.5], ' * 4_200_000 + '[1, 1]]\n')" > points.toml
run "15. a 54 MB points array, check under ulimit -v 3 GB" "ulimit -v 3000000; $B check points.toml"
python3 -c "
import sys
el = '{kind = \"line\", points = [[0, 0], [1, 1]]}, '
sys.stdout.write('curve = [' + el * ((9 << 20) // len(el)) + ']\n')" > inline.toml
run "15. a 9 MiB scene of inline tables (read whole)" "$B check inline.toml"
printf '[canvas]\nwidth = 6.0\n[[curve]]\nkind = "line"\npoints = [[0,0],[1,1]]\n' > w6.toml
run "15. canvas width = 6.0" "$B eval w6.toml"
