#!/usr/bin/env bash
# The HTML reports opened in a real browser: headless Chromium loads a run's, a sweep's and a
# plan's report and a comparison's, takes a screenshot of each, and the test fails on any console message (a script error, a
# resource that did not load) or an image that did not decode (naturalWidth 0, read by a wrapper
# page that frames the report). Exit 77 (ctest: skipped) with one line where Chromium is absent.
set -uo pipefail
walkex="$1"
assets="$2"
skip() { echo "report.chromium: skipped: $*"; exit 77; }
fail() { echo "report.chromium: FAILED: $*"; exit 1; }
command -v chromium > /dev/null || skip "chromium not installed (scripts/install-deps installs it)"
t="$(mktemp -d /tmp/walkex-report.XXXXXX)"
trap 'rm -rf "$t"' EXIT
export WALKEX_ASSETS="$assets"
"$walkex" run drive_curb_lf --set duration_s=3 --out "$t/run" > /dev/null 2>&1 || true
"$walkex" report "$t/run" > /dev/null 2> "$t/report.err" || fail "walkex report on a run: $(cat "$t/report.err")"
"$walkex" sweep "$assets/sweeps/smoke.yaml" -j 2 --progress none --out "$t/sweep" > /dev/null 2>&1 || true
[ -f "$t/sweep/report.html" ] || fail "walkex sweep wrote no report.html"
"$walkex" sweep compare "$t/sweep" "$t/sweep" --out "$t/compare/sweep-compare.json" > /dev/null 2>&1 ||
  fail "walkex sweep compare"
"$walkex" report "$t/compare" > /dev/null 2> "$t/report.err" || fail "walkex report on a comparison: $(cat "$t/report.err")"
"$walkex" plan plan_drive_crab --out "$t/plan" > /dev/null 2>&1 || fail "walkex plan plan_drive_crab"
"$walkex" report "$t/plan" > /dev/null 2> "$t/report.err" || fail "walkex report on a plan: $(cat "$t/report.err")"
browser=(chromium --headless=new --no-sandbox --disable-gpu --user-data-dir="$t/profile"
         --allow-file-access-from-files --virtual-time-budget=5000)
for kind in run sweep plan compare; do
  page="$t/$kind/report.html"
  cat > "$t/$kind/check.html" <<'HTML'
<!DOCTYPE html><html><body><iframe id="f" src="report.html"></iframe><script>
document.getElementById('f').onload = function () {
  var imgs = this.contentDocument.images, bad = 0;
  for (var i = 0; i < imgs.length; i++) if (!(imgs[i].complete && imgs[i].naturalWidth > 0)) bad++;
  document.body.setAttribute('data-result', 'images=' + imgs.length + ' bad=' + bad);
};
</script></body></html>
HTML
  timeout 120 "${browser[@]}" --enable-logging=stderr --v=0 --window-size=1200,900 \
    --screenshot="$t/$kind.png" "file://$page" > /dev/null 2> "$t/$kind.log"
  [ -s "$t/$kind.png" ] || fail "$kind: no screenshot"
  if grep -q "CONSOLE" "$t/$kind.log"; then fail "$kind: console: $(grep CONSOLE "$t/$kind.log" | head -3)"; fi
  result="$(timeout 120 "${browser[@]}" --dump-dom "file://$t/$kind/check.html" 2> /dev/null |
            grep -o 'data-result="[^"]*"')"
  case "$result" in
    *"bad=0"*) ;;
    *) fail "$kind: images: ${result:-the page did not load}" ;;
  esac
  # A run's page has frames and plots, a sweep's and a plan's their plots (which need matplotlib).
  if [ "$kind" != compare ] && /usr/bin/python3 -c 'import matplotlib' 2> /dev/null; then
    case "$result" in *"images=0 "*) fail "$kind: the report has no images";; esac
  fi
  echo "report.chromium: $kind: $result, screenshot $(stat -c %s "$t/$kind.png") bytes"
done
