# Helpers for CLI contract tests: expect_exit CODE REGEX -- command...
fails=0
expect_exit() {
  local code=$1 regex=$2; shift 3
  local out rc
  out=$("$@" 2>&1); rc=$?
  if [[ $rc -ne $code ]]; then echo "FAIL (exit $rc, wanted $code): $*"; echo "$out" | head -5; fails=$((fails+1)); return; fi
  if ! grep -Eq -- "$regex" <<<"$out"; then echo "FAIL (no /$regex/): $*"; echo "$out" | head -5; fails=$((fails+1)); return; fi
  echo "ok: $*"
}
finish() { if [[ $fails -ne 0 ]]; then echo "$fails failure(s)"; exit 1; fi; echo "all passed"; }
